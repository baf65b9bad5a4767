"""Questions over real, noisy captions: the EGG robot's ReMEmbR memory (35 VideoRefer captions).

The file is ``shared/data/egg_remembr_captions.json`` (MIT, © T.-P. Nguyen; see that folder's
README): captions only, no objects or rooms — a graph with an event layer alone. The questions
and answers were written by hand from reading the captions.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from eggraph.clock import NS_PER_S
from eggraph.graph import EventGroundingGraph
from eggraph.reason.base import Modality
from eggraph.reason.memory import Memory

CAPTIONS = Path(__file__).resolve().parents[3] / "shared" / "data" / "egg_remembr_captions.json"


@pytest.fixture(scope="module")
def memory() -> Memory:
    """A memory of the 35 captions, each a 20 s event at the robot's position (UTC)."""
    if not CAPTIONS.is_file():
        pytest.skip(f"{CAPTIONS} is not there")
    graph = EventGroundingGraph("UTC")
    records = json.loads(CAPTIONS.read_text(encoding="utf-8"))
    for record in sorted(records.values(), key=lambda r: r["time"]):
        graph.add_event(
            record["time"],
            record["time"] + 20 * NS_PER_S,
            record["summary"],
            position=tuple(record["position"]),
        )
    return Memory(graph)


def test_activities_in_real_captions_are_found(memory: Memory) -> None:
    """Washing dishes, laptops and kettles are found in the captions' own words."""
    assert (
        memory.ask("When was the person first seen washing dishes?").value == "2025-07-12 13:23:59"
    )
    assert memory.ask("Did the person ever use a laptop?").value is True
    assert memory.ask("Was anyone seen cooking?").value is False
    assert memory.ask("How many times did someone pour water from a kettle?").value == "2"


def test_a_graph_without_rooms_answers_where_with_the_robot_position(memory: Memory) -> None:
    """With no room layer, "where" falls back on the position the robot observed from."""
    answer = memory.ask("Where was the person using the laptop?", Modality.POSITION)
    assert answer.confidence > 0
    assert len(answer.value) == 3

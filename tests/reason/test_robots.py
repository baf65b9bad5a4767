"""Questions that name a robot of a fleet are answered from that robot's events only."""

from __future__ import annotations

from pathlib import Path

import pytest

from eggraph import Memory
from eggraph.reason.robots import read_robots
from tests.store.records import S, make_records

FLEET = frozenset({"r1", "r2", "spot"})


@pytest.mark.parametrize(
    ("question", "robots", "rewritten"),
    [
        ("What did robot 2 see in the office?", {"r2"}, "What did you see in the office?"),
        ("what did r2 see", {"r2"}, "what did you see"),
        ("Did robot #1 see the mug?", {"r1"}, "Did you see the mug?"),
        ("Where was robot two's last event?", {"r2"}, "Where was your last event?"),
        ("What did spot see in the kitchen?", {"spot"}, "What did you see in the kitchen?"),
        ("What did robot 7 see?", set(), "What did robot 7 see?"),
        ("Where is the red mug?", set(), "Where is the red mug?"),
        ("How many cups did I use on day 2?", set(), "How many cups did I use on day 2?"),
    ],
)
def test_robot_names_are_read_and_spoken_to(
    question: str, robots: set[str], rewritten: str
) -> None:
    assert read_robots(question, FLEET) == (frozenset(robots), rewritten)


def test_a_single_robot_or_none_restricts_nothing() -> None:
    assert read_robots("what did robot 1 see?", frozenset({"r1"})) == (
        frozenset(),
        "what did robot 1 see?",
    )
    assert read_robots("what did the robot see?", frozenset({"robot", "r2"}))[0] == frozenset()


def _fleet(tmp_path: Path) -> tuple[Memory, list[dict]]:
    first = make_records(12, seed=1, batch="a")
    for record in first:
        record["location"] = "kitchen"
    second = make_records(6, seed=2, batch="b")
    for record in second:
        record["location"] = "office"
        record["start"] += 30 * S  # between the first robot's events, never at the same time
        record["end"] += 30 * S
    memory = Memory.open(tmp_path / "fleet.db")
    memory.observe_many(first, robot="r1")
    memory.observe_many(second, robot="r2")
    return memory, second


def test_counts_come_from_the_named_robots_events(tmp_path: Path) -> None:
    memory, second = _fleet(tmp_path)
    with memory:
        by_r2 = sum("red_mug_0" in r["objects"] for r in second)
        answer = memory.ask("How many times did robot two see someone move the mug?")
        assert answer.value == str(by_r2)
        assert answer.explanation.startswith("only events seen by r2")
        every = memory.ask("How many times did someone move the mug?")
        assert int(every.value) > by_r2
        assert memory.ask("Which room did r2 watch?").value == "office"
        assert memory.ask("In which room did robot 1 see events?").value == "kitchen"


def test_answers_from_the_shared_map_are_not_promised(tmp_path: Path) -> None:
    """Positions are not tagged by robot: where r1 last saw the phone may be another's sighting."""
    memory, _ = _fleet(tmp_path)
    with memory:
        answer = memory.ask("Where did robot 1 see the phone last?")
        assert answer.confidence <= 0.5
        assert "shared map" in answer.explanation

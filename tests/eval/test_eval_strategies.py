"""Strategies (Tables I–II rows): edgeless views, baselines' views, and the caption memory."""

from __future__ import annotations

import pytest

from eggraph.errors import EggError
from eggraph.eval.captions import CaptionAnswerer, CaptionMemory
from eggraph.eval.strategies import STRATEGIES, EdgelessView, get_strategy
from eggraph.formats.reference import view_to_reference_dict
from eggraph.graph import View
from eggraph.prune import Selection, TimeWindow
from eggraph.reason.base import Modality

from .scene import TablePlanner, at, tiny_scene


def test_the_registry_holds_the_tables_rows() -> None:
    assert list(STRATEGIES) == [
        "egg", "egg-no-edges", "egg-full", "spatial-only", "event-only", "caption-memory",
    ]  # fmt: skip
    assert all(get_strategy(name).name == name for name in STRATEGIES)
    with pytest.raises(EggError, match="expected one of egg, egg-no-edges"):
        get_strategy("remembr")


def test_edgeless_view_hides_role_edges_but_keeps_nodes_and_locations() -> None:
    graph = tiny_scene()
    full = graph.view()
    edgeless = EdgelessView.of(full)
    assert edgeless.spatial == full.spatial
    assert edgeless.events == full.events
    assert {e.kind for e in edgeless.event_edge_list()} == {"location"}
    assert any(e.kind == "role" for e in full.event_edge_list())
    shown = view_to_reference_dict(edgeless)
    assert shown["edges"]["event_object_edges"] == {}
    assert all(ev["involved_object_ids"] == [] for ev in shown["nodes"]["event_nodes"].values())
    assert shown["nodes"]["event_nodes"]["11"]["location"] == "office"
    narrowed = edgeless.with_nodes({2, 5}, {11})
    assert isinstance(narrowed, EdgelessView)
    assert narrowed.event_edge_list() == []


def test_egg_no_edges_prunes_like_egg() -> None:
    graph = tiny_scene()
    planner = TablePlanner(default=Selection(objects=frozenset({2})))
    egg = get_strategy("egg").retrieve(graph, "q", planner, at("2025-07-12 12:00:00"))
    edgeless = get_strategy("egg-no-edges").retrieve(graph, "q", planner, at("2025-07-12 12:00:00"))
    assert isinstance(edgeless.view, EdgelessView)
    assert (edgeless.view.spatial, edgeless.view.events) == (egg.view.spatial, egg.view.events)
    assert egg.staged is not None
    assert egg.staged.case == "objects"


def test_baseline_views() -> None:
    graph = tiny_scene()
    planner = TablePlanner()
    now = at("2025-07-12 12:00:00")
    spatial = get_strategy("spatial-only").retrieve(graph, "q", planner, now).view
    events = get_strategy("event-only").retrieve(graph, "q", planner, now).view
    full = get_strategy("egg-full").retrieve(graph, "q", planner, now).view
    assert set(spatial.spatial) == {0, 1, 2, 3, 4, 5}
    assert set(spatial.events) == set()
    assert spatial.event_edge_list() == []
    assert set(events.events) == {10, 11, 12}
    assert set(events.spatial) == set()
    assert events.event_edge_list() == []
    assert full.is_whole_graph


# -- the caption memory ---------------------------------------------------------------------------


def test_caption_text_retrieval_ranks_by_tf_idf_cosine() -> None:
    memory = CaptionMemory(tiny_scene())
    sims = memory.similarities("Who washed the blue mug?")
    assert max(sims, key=sims.__getitem__) == 12
    assert memory.retrieve("Who washed the blue mug?", k=1) == [12]
    assert memory.similarities("quantum chromodynamics") == {10: 0.0, 11: 0.0, 12: 0.0}
    assert memory.retrieve("quantum chromodynamics") == []


def test_caption_retrieval_adds_the_nearest_in_time_and_in_position() -> None:
    memory = CaptionMemory(tiny_scene())
    window = (at("2025-07-12 10:15:00"), at("2025-07-12 10:25:00"))
    assert memory.retrieve("quantum", window=window, k=1) == [11]
    assert memory.retrieve("quantum", places=[(0.6, -0.4, 1.0)], k=1) == [12]
    assert memory.retrieve("the blue mug", window=window, k=1) == [11, 12]


def test_caption_memory_strategy_asks_only_the_planner_s_first_stage() -> None:
    graph = tiny_scene()
    window = TimeWindow(at("2025-07-12 09:50:00"), at("2025-07-12 10:20:00"))
    planner = TablePlanner(
        default=Selection(time=window, rooms=frozenset({1}), objects=frozenset({3}))
    )
    shown = get_strategy("caption-memory").retrieve(graph, "quantum", planner, 0)
    assert set(shown.view.events) == {10, 11, 12}  # k = 6 > 3 captions by time and by position
    assert set(shown.view.spatial) == set()
    assert isinstance(shown.answerer, CaptionAnswerer)
    entry = shown.context["captions"][0]
    assert set(entry) == {"id", "caption", "start", "end", "position"}
    assert entry["start"] == "2025-07-12 09:00:00"


def _answer(question: str, modality: Modality) -> object:
    graph = tiny_scene()
    memory = CaptionMemory(graph)
    view = View(graph, frozenset(), frozenset(memory.retrieve(question)))
    return CaptionAnswerer(memory).answer(question, modality, view, 0).value


def test_caption_answerer_answers_from_captions_times_and_positions_only() -> None:
    assert _answer("What did the person do with the blue mug?", Modality.TEXT) == (
        "The person washes the blue mug in the sink."
    )
    assert _answer("Did the person wash the blue mug?", Modality.BINARY) is True
    assert _answer("Did the person wash the kettle with soap?", Modality.BINARY) is False
    assert _answer("When was the red mug first used?", Modality.TIME_POINT) == "2025-07-12 09:00:00"
    assert _answer("When was the red mug last used?", Modality.TIME_POINT) == "2025-07-12 10:00:00"
    assert _answer("When did the laptop work end?", Modality.TIME_POINT) == "2025-07-12 10:10:00"
    assert _answer("When did the person work on the laptop?", Modality.TIME_INTERVAL) == [
        "2025-07-12 10:00:00",
        "2025-07-12 10:10:00",
    ]
    assert _answer("How long did the person work on the laptop?", Modality.DURATION) == 600.0
    assert _answer("Where was the blue mug washed?", Modality.POSITION) == [0.6, -0.4, 1.2]
    assert _answer("Which mugs were used?", Modality.NODE) == []
    assert _answer("quantum chromodynamics?", Modality.TEXT) == "unknown"

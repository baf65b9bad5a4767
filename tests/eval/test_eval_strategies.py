"""Strategies (Tables I–II rows): edgeless views, baselines' views, and the caption memory."""

from __future__ import annotations

import pytest

from eggraph.errors import EggError
from eggraph.eval.captions import CaptionAnswerer, CaptionMemory
from eggraph.eval.strategies import STRATEGIES, get_strategy, restricted_copy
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


def test_the_edgeless_copy_keeps_every_id_but_no_role_edge() -> None:
    graph = tiny_scene()
    copy = restricted_copy(graph, roles=False)
    assert copy.timezone == graph.timezone
    assert set(copy.rooms) == set(graph.rooms)
    assert set(copy.objects) == set(graph.objects)
    assert set(copy.events) == set(graph.events)
    assert copy.spatial_edges == graph.spatial_edges
    located = {i: e for i, e in graph.event_edges.items() if e.kind == "location"}
    assert copy.event_edges == located
    assert copy.objects[2].positions == graph.objects[2].positions
    assert [copy.events[i].room for i in (10, 11, 12)] == [0, 1, 0]
    assert copy.objects_of_event(11) == []
    assert graph.objects_of_event(11) == [5, 2]
    shown = view_to_reference_dict(copy.view())
    assert shown["edges"]["event_object_edges"] == {}
    assert all(ev["involved_object_ids"] == [] for ev in shown["nodes"]["event_nodes"].values())
    assert shown["nodes"]["event_nodes"]["11"]["location"] == "office"


def test_copies_without_events_or_objects_drop_every_edge_to_them() -> None:
    graph = tiny_scene()
    spatial = restricted_copy(graph, events=False)
    assert (set(spatial.objects), spatial.events, spatial.event_edges) == ({2, 3, 4, 5}, {}, {})
    assert spatial.spatial_edges == graph.spatial_edges
    eventful = restricted_copy(graph, objects=False)
    assert (eventful.objects, eventful.spatial_edges) == ({}, {})
    assert {e.kind for e in eventful.event_edges.values()} == {"location"}
    assert eventful.events_in_room(1) == [11]


def test_egg_no_edges_prunes_like_egg_and_shows_the_nodes_over_the_edgeless_copy() -> None:
    graph = tiny_scene()
    planner = TablePlanner(default=Selection(objects=frozenset({2})))
    now = at("2025-07-12 12:00:00")
    strategy = get_strategy("egg-no-edges")
    egg = get_strategy("egg").retrieve(graph, "q", planner, now)
    edgeless = strategy.retrieve(graph, "q", planner, now)
    assert (edgeless.view.spatial, edgeless.view.events) == (egg.view.spatial, egg.view.events)
    assert edgeless.view.graph is not graph
    assert graph.events_of(2)
    assert edgeless.view.graph.events_of(2) == []  # unreachable through the graph too
    assert strategy.retrieve(graph, "q", planner, now).view.graph is edgeless.view.graph
    assert egg.staged is not None
    assert egg.staged.case == "objects"


def test_baseline_views_hold_only_their_representation() -> None:
    graph = tiny_scene()
    planner = TablePlanner()
    now = at("2025-07-12 12:00:00")
    spatial = get_strategy("spatial-only").retrieve(graph, "q", planner, now).view
    events = get_strategy("event-only").retrieve(graph, "q", planner, now).view
    full = get_strategy("egg-full").retrieve(graph, "q", planner, now).view
    assert set(spatial.spatial) == {0, 1, 2, 3, 4, 5}
    assert set(spatial.events) == set()
    assert spatial.graph.events == {}
    assert set(events.events) == {10, 11, 12}
    assert set(events.spatial) == set()
    assert events.graph.objects == {}
    assert events.event_edge_list() == []
    assert full.is_whole_graph
    assert full.graph is graph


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

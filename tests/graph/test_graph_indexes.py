"""The graph's indexes answer exactly what a scan of its records answers."""

from __future__ import annotations

import re

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from eggraph.clock import format_wall, parse_wall
from eggraph.errors import EggError, GraphError
from eggraph.graph import EventGroundingGraph, EventNode, ObservationPose, Pose
from tests.graph.random_graphs import S, graphs

BASE = 1_750_000_000 * S


@settings(max_examples=80, deadline=None)
@given(graph=graphs, a=st.integers(-200, 900), b=st.integers(-200, 900), t=st.integers(-10, 900))
def test_window_and_adjacency_queries_match_a_scan(
    graph: EventGroundingGraph, a: int, b: int, t: int
) -> None:
    lo, hi = BASE + min(a, b) * S, BASE + max(a, b) * S
    events = graph.events.values()
    assert sorted(graph.events_within(lo, hi)) == sorted(
        e.id for e in events if lo <= e.start and e.end <= hi
    )
    assert sorted(graph.events_overlapping(lo, hi)) == sorted(
        e.id for e in events if e.start <= hi and e.end >= lo
    )
    for obj in graph.objects:
        scan = {e.event for e in graph.event_edges.values() if e.node == obj}
        assert set(graph.events_of(obj)) == scan
    for room in graph.rooms:
        assert set(graph.events_in_room(room)) == {e.id for e in events if e.room == room}
        when = BASE + t * S
        scan = {
            e.child for e in graph.spatial_edges.values() if e.parent == room and e.valid_at(when)
        }
        assert set(graph.objects_in_room_at(room, when)) == scan
    starts = [graph.events[i].start for i in graph.events_in_order()]
    assert starts == sorted(starts)


def test_events_added_out_of_order_are_indexed_by_start() -> None:
    graph = EventGroundingGraph()
    for start in (50, 10, 30, 10, 70):
        graph.add_event(start * S, start * S + 5 * S, f"at {start}")
    assert [graph.events[i].start // S for i in graph.events_in_order()] == [10, 10, 30, 50, 70]
    assert sorted(graph.events[i].start // S for i in graph.events_within(10 * S, 35 * S)) == [
        10,
        10,
        30,
    ]


def test_event_position_is_the_mean_camera_position() -> None:
    graph = EventGroundingGraph()
    poses = [ObservationPose(i * S, Pose((float(i), 2.0 * i, 1.0))) for i in range(3)]
    event = graph.add_event(0, 2 * S, "looked", poses=poses)
    assert event.position == pytest.approx((1.0, 2.0, 1.0))


def test_ids_are_unique_across_node_kinds_and_names_are_unique() -> None:
    graph = EventGroundingGraph()
    room = graph.add_room("office")
    mug = graph.add_object("red_mug_0", "mug")
    event = graph.add_event(0, 1, "x", room=room.id, roles={mug.id: "used"})
    assert len({room.id, mug.id, event.id}) == 3
    with pytest.raises(GraphError, match="already exists"):
        graph.add_object("red_mug_0", "mug")
    with pytest.raises(GraphError, match="already used"):
        graph.add_object("blue_mug_0", "mug", id=room.id)
    with pytest.raises(GraphError, match="before it starts"):
        graph.add_event(5, 1, "backwards")
    with pytest.raises(GraphError, match="not an object node"):
        graph.add_event(0, 1, "dangling", roles={999: "ghost"})


def test_position_history_stays_sorted_and_answers_at_a_time() -> None:
    graph = EventGroundingGraph()
    mug = graph.add_object("mug_0", "mug")
    for t, x in ((30, 3.0), (10, 1.0), (20, 2.0)):
        mug.add_position(t * S, (x, 0.0, 0.0))
    assert [p.t // S for p in mug.positions] == [10, 20, 30]
    sample = mug.position_at(25 * S)
    assert sample is not None
    assert sample.position[0] == 2.0
    assert mug.position_at(5 * S) is None
    assert [p.position[0] for p in mug.positions_within(15 * S, 30 * S)] == [2.0, 3.0]


def test_wall_clock_text_round_trips_in_the_scene_timezone() -> None:
    ns = parse_wall("2025-07-21 15:30:00", "Europe/Helsinki")
    assert format_wall(ns, "Europe/Helsinki") == "2025-07-21 15:30:00"
    assert format_wall(ns, "UTC") == "2025-07-21 12:30:00"
    with pytest.raises(EggError, match="unknown IANA timezone"):
        EventGroundingGraph("Mars/Olympus")


def test_event_edges_read_like_a_dict_of_every_event_edge() -> None:
    graph = EventGroundingGraph()
    room = graph.add_room("office")
    mug, cup = graph.add_object("mug_0", "mug"), graph.add_object("cup_0", "cup")
    first = graph.add_event(0, 1, "x", room=room.id, roles={mug.id: "used"})
    late = graph.add_event_edge(first.id, cup.id, "moved", id=40)
    expected = {e.id: e for e in graph.edges_of_event(first.id)}
    assert dict(graph.event_edges) == expected and len(graph.event_edges) == 3
    assert graph.event_edges[40] is late and 40 in graph.event_edges and 39 not in graph.event_edges
    # the id index, built by the lookups above, follows later additions
    second = graph.add_event(2, 3, "y", roles={cup.id: "used"})
    (added,) = graph.edges_of_event(second.id)
    assert graph.event_edges[added.id] is added and added.id == 41
    assert graph.event_edges == {**expected, added.id: added}
    assert added in graph.event_edges.values()
    with pytest.raises(GraphError, match="edge id 40 is already used"):
        graph.add_event_edge(second.id, mug.id, id=40)
    with pytest.raises(GraphError, match="edge id 1 is already used"):
        graph.add_spatial_edge(room.id, mug.id, 0, id=1)


def test_add_records_checks_like_add_and_leaves_the_graph_unchanged_on_failure() -> None:
    source = EventGroundingGraph()
    room = source.add_room("office")
    mug = source.add_object("mug_0", "mug")
    late = source.add_event(50, 60, "late", room=room.id, roles={mug.id: "used"})
    early = source.add_event(10, 20, "early", room=room.id)
    inclusion = source.add_spatial_edge(room.id, mug.id, 10)
    edges = [e for ev in (late, early) for e in source.edges_of_event(ev.id)]

    graph = EventGroundingGraph()
    fresh = [EventNode(e.id, e.start, e.end, e.summary, e.room) for e in (late, early)]
    graph.add_records(
        rooms=[room],
        objects=[mug],
        events=fresh,
        spatial_edges=[inclusion],
        event_edges=edges,
    )
    assert graph.events_in_order() == [early.id, late.id]
    assert list(graph.events_within(0, 30)) == [early.id]
    assert graph.events_of(mug.id) == [late.id] and graph.events_in_room(room.id) == [
        late.id,
        early.id,
    ]
    assert graph.add_object("cup_0", "cup").id == early.id + 1  # ids go on after the records'
    assert graph.add_event_edge(early.id, mug.id).id == inclusion.id + 1

    empty = EventGroundingGraph()
    bad = EventNode(99, 5, 1, "bad")
    for records, message in (
        ({"rooms": [room, room]}, "rooms[1].id: node id"),
        ({"objects": [mug], "events": [bad]}, "events[0].end: event ends (1) before"),
        ({"events": [late]}, "events[0].id: event 2 already has edges"),
        ({"events": [EventNode(7, 0, 1, "x", room.id)]}, "events[0].room: event room"),
        ({"rooms": [room], "spatial_edges": [inclusion]}, "spatial_edges[0].child: spatial edge"),
        ({"rooms": [room], "objects": [mug], "event_edges": edges}, "event_edges[0].event"),
    ):
        with pytest.raises(GraphError, match=re.escape(message)):
            empty.add_records(**records)
        assert not empty.rooms and not empty.objects and not empty.events


def test_closing_an_edge_finds_it_without_comparing_edges(monkeypatch: pytest.MonkeyPatch) -> None:
    # A room that held thousands of objects: closing one of its edges must not search its list
    # by equality (that made a year's build quadratic).
    from eggraph.graph import SpatialEdge

    graph = EventGroundingGraph()
    kitchen, office = graph.add_room("kitchen"), graph.add_room("office")
    mugs = [graph.add_object(f"mug_{i}", "mug") for i in range(2000)]
    edges = [graph.add_spatial_edge(kitchen.id, m.id, i * S) for i, m in enumerate(mugs)]

    def no_equality(self: SpatialEdge, other: object) -> bool:
        raise AssertionError("spatial edges compared by equality")

    monkeypatch.setattr(SpatialEdge, "__eq__", no_equality)
    closed = graph.close_spatial_edge(edges[3].id, 5000 * S)
    graph.add_spatial_edge(office.id, mugs[3].id, 5000 * S)
    assert graph.children_edges(kitchen.id)[3] is closed
    assert graph.parent_edges(mugs[3].id)[0] is closed
    assert graph.room_of_object_at(mugs[3].id, 6000 * S) == office.id
    assert graph.room_of_object_at(mugs[3].id, 100 * S) == kitchen.id
    again = graph.close_spatial_edge(edges[3].id, 4000 * S)  # a second close: found by identity
    assert graph.children_edges(kitchen.id)[3] is again

"""Native and reference JSON: lossless round trips, id preservation, and one-line errors."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from hypothesis import given, settings

import eggraph
from eggraph.errors import FormatError
from eggraph.formats.native import graph_to_native
from eggraph.formats.reference import graph_to_reference
from eggraph.graph import EventGroundingGraph, ObservationPose, Pose
from tests.graph.random_graphs import graphs, make_graph


def native_doc(graph: EventGroundingGraph) -> dict[str, object]:
    return json.loads(json.dumps(graph_to_native(graph)))


@settings(max_examples=40, deadline=None)
@given(graph=graphs)
def test_native_round_trip_is_lossless(
    tmp_path_factory: pytest.TempPathFactory, graph: EventGroundingGraph
) -> None:
    path = tmp_path_factory.mktemp("native") / "g.json"
    graph.objects and next(iter(graph.objects.values())).add_state(1, "full")
    eggraph.save(graph, path)
    again = eggraph.load(path)
    assert native_doc(again) == native_doc(graph)
    assert again.timezone == "Europe/Helsinki"


def test_reference_round_trip_keeps_node_ids_and_facts(tmp_path: Path) -> None:
    graph = make_graph(7, rooms=3, objects=5, events=10)
    path = tmp_path / "ref.json"
    eggraph.save(graph, path, format="reference")
    doc = json.loads(path.read_text())
    assert set(doc["nodes"]["object_nodes"]) == {str(i) for i in graph.objects}
    again = eggraph.load(path, timezone="Europe/Helsinki")
    assert set(again.objects) == set(graph.objects)
    assert set(again.events) == set(graph.events)
    for eid, event in graph.events.items():
        other = again.events[eid]
        assert other.summary == event.summary
        assert other.start == event.start - event.start % 10**9  # one-second resolution
        assert sorted(again.objects_of_event(eid)) == sorted(graph.objects_of_event(eid))
        room = graph.rooms[event.room].name if event.room is not None else None
        assert (again.rooms[other.room].name if other.room is not None else None) == room
    # derived rooms get ids after every node id of the file, and inclusion edges come back
    assert min(again.rooms) > max([*graph.objects, *graph.events])
    assert len(again.spatial_edges) == len(graph.spatial_edges)


def test_reference_times_do_not_depend_on_the_machine_timezone(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    graph = make_graph(3)
    path = tmp_path / "ref.json"
    monkeypatch.setenv("TZ", "America/New_York")
    eggraph.save(graph, path, format="reference")
    first = path.read_text()
    monkeypatch.setenv("TZ", "Asia/Tokyo")
    eggraph.save(graph, path, format="reference")
    assert path.read_text() == first


@pytest.mark.parametrize(
    ("text", "fragment"),
    [
        ('{"format": "eggraph", "version": 1, "rooms": [', "malformed or truncated JSON"),
        ('{"format": "eggraph", "version": 99}', "unknown format version 99"),
        (
            '{"format": "eggraph", "version": 1, "objects": {"id": [1], "name": ["a"]}}',
            "objects: missing column 'object_class'",
        ),
        (
            '{"format": "eggraph", "version": 1, "event_edges": {"id": [0], "event": [5], "node": [6]}}',
            "event_edges[0].event: event edge names unknown event 5",
        ),
        (
            '{"format": "eggraph", "version": 1, "events": {"id": [0], "start": [9], "end": [3]}}',
            "events[0].end: event ends (3) before it starts (9)",
        ),
        (
            '{"format": "eggraph", "version": 1, "events": {"id": [0, 1], "start": [1, "x"], '
            '"end": [3, 4]}}',
            "events[1].start: bad value",
        ),
        (
            '{"format": "eggraph", "version": 1, "events": {"id": [0, 1], "start": [1], "end": [3]}}',
            "events.start: 1 values for 2 rows",
        ),
        (
            '{"format": "eggraph", "version": 1, "rooms": {"id": [4], "name": ["a"]}, '
            '"objects": {"id": [5, 4], "name": ["b", "c"], "object_class": ["mug", "mug"]}}',
            "objects[1].id: node id 4 is already used",
        ),
        (
            '{"format": "eggraph", "version": 1, "objects": {"id": [1, 2], "name": ["b", "b"], '
            '"object_class": ["mug", "mug"]}}',
            "objects[1].name: object 'b' already exists",
        ),
        (
            '{"format": "eggraph", "version": 1, "rooms": {"id": [0], "name": ["a"]}, '
            '"spatial_edges": {"id": [0], "parent": [0], "child": [7], "start": [0]}}',
            "spatial_edges[0].child: spatial edge names unknown node 7",
        ),
        (
            '{"format": "eggraph", "version": 1, "rooms": {"id": [0], "name": ["a"]}, '
            '"objects": {"id": [1], "name": ["b"], "object_class": ["mug"]}, '
            '"spatial_edges": {"id": [3], "parent": [0], "child": [1], "start": [0]}, '
            '"event_edges": {"id": [3], "event": [1], "node": [0]}}',
            "event_edges[0].event: event edge names unknown event 1",
        ),
        (
            '{"format": "eggraph", "version": 1, "rooms": {"id": [0], "name": ["a"]}, '
            '"events": {"id": [1], "start": [0], "end": [0]}, '
            '"spatial_edges": {"id": [3], "parent": [0], "child": [0], "start": [0]}, '
            '"event_edges": {"id": [3], "event": [1], "node": [0]}}',
            "event_edges[0].id: edge id 3 is already used",
        ),
        (
            '{"format": "eggraph", "version": 1, "events": {"id": [0], "start": [0], "end": [0], '
            '"poses": [2], "pose_t": [0], "pose_camera": [0, 0, 0, 0, 0, 0, 1]}}',
            "events.pose_t: 1 values for 2 rows",
        ),
        (
            '{"format": "eggraph", "version": 1, "events": {"id": [0], "start": [0], "end": [0], '
            '"position": [1, null, 2]}}',
            "events[0].position: expected [x, y, z] or three nulls",
        ),
        (
            '{"format": "eggraph", "version": 1, "events": {"id": [0], "start": [0], '
            '"end": [1000000000000000000000000000000]}}',
            "events[0].end: 1000000000000000000000000000000 is outside the 64-bit range",
        ),
        (
            '{"format": "eggraph", "version": 1, "objects": {"id": [1], "name": ["b"], '
            '"object_class": ["mug"], "positions": [1], "position_t": [-1e30], '
            '"position_xyz": [0, 0, 0]}}',
            "objects[0].position_t: -1000000000000000019884624838656 is outside",
        ),
        (
            '{"format": "eggraph", "version": 1, "events": {"id": [0], "start": [0], "end": [0], '
            '"position": [1, Infinity, 2]}}',
            "events[0].position: non-finite coordinate inf",
        ),
        ('{"hello": 1}', "not a graph file"),
    ],
)
def test_bad_files_fail_with_one_line_naming_file_and_field(
    tmp_path: Path, text: str, fragment: str
) -> None:
    path = tmp_path / "bad.json"
    path.write_text(text)
    with pytest.raises(FormatError) as caught:
        eggraph.load(path)
    message = caught.value.one_line()
    assert fragment in message
    assert str(path) in message
    assert "\n" not in message


def test_save_is_atomic_and_leaves_the_old_file_on_failure(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    graph = make_graph(1)
    path = tmp_path / "g.json"
    eggraph.save(graph, path)
    before = path.read_text()

    def interrupted(_fd: int) -> None:
        raise OSError("disk full")

    from eggraph import fileio

    monkeypatch.setattr(fileio.os, "fsync", interrupted)
    with pytest.raises(OSError, match="disk full"):
        eggraph.save(make_graph(2, events=20), path)
    assert path.read_text() == before
    assert [p.name for p in tmp_path.iterdir()] == ["g.json"]


def test_native_round_trip_keeps_sparse_and_optional_fields(tmp_path: Path) -> None:
    graph = EventGroundingGraph("Europe/Helsinki")
    graph.attributes["ingested"] = {"events": {"abc": 1}}
    kitchen = graph.add_room(
        "kitchen", (1.0, 2.0, 0.0), bounds=((0.0, 0.0, 0.0), (4.0, 4.0, 3.0)), layer="room"
    )
    graph.add_room("hall", attributes={"observed_poses": 3})
    mug = graph.add_object("mug_0", "mug", "a red mug", attributes={"appearance": [0.5]})
    mug.add_position(20, (1.0, 1.0, 0.8))
    mug.add_position(10, (0.5, 1.0, 0.8))  # out of order: the history stays sorted
    mug.add_state(15, "full")
    cam, base = Pose((1.0, 2.0, 1.2), (0.0, 0.0, 0.7, 0.7)), Pose((1.0, 2.0, 0.0))
    graph.add_event(
        10,
        30,
        "poured",
        room=kitchen.id,
        roles={mug.id: "poured into"},
        poses=[ObservationPose(10, cam, base), ObservationPose(30, cam)],
        position=(9.0, 9.0, 9.0),  # not the poses' mean
        attributes={"source": "test"},
    )
    graph.add_event(40, 40, "seen")  # no room, no poses, no position
    edge = graph.add_spatial_edge(kitchen.id, mug.id, 10)
    graph.add_spatial_edge(kitchen.id, mug.id, 50, relation="near")
    graph.close_spatial_edge(edge.id, 45)
    graph.add_event_edge(graph.events_in_order()[1], mug.id, "late edge", id=99)
    graph.add_event_edge(graph.events_in_order()[0], kitchen.id, "early id", id=50)
    path = tmp_path / "g.json"
    eggraph.save(graph, path)
    again = eggraph.load(path)
    assert native_doc(again) == native_doc(graph)
    assert [p.t for p in again.object_named("mug_0").positions] == [10, 20]
    assert not again.events[graph.events_in_order()[1]].has_attributes
    assert dict(again.event_edges.items()) == dict(graph.event_edges.items())
    assert again.event_edges[99].role == "late edge"


def test_a_reference_file_with_a_non_finite_position_fails_at_load(tmp_path: Path) -> None:
    doc = graph_to_reference(make_graph(2, rooms=1, objects=2, events=2))
    node = next(iter(doc["nodes"]["object_nodes"].values()))["attributes"]
    stamp = next(iter(node["timestamped_position"]))
    node["timestamped_position"][stamp] = [float("nan"), 0.0, 0.0]
    path = tmp_path / "ref.json"
    path.write_text(json.dumps(doc))
    with pytest.raises(FormatError, match=r"objects\['.*'\]\.positions: non-finite coordinate nan"):
        eggraph.load(path)

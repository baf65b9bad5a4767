"""Native and reference JSON: lossless round trips, id preservation, and one-line errors."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from hypothesis import given, settings

import eggraph
from eggraph.errors import FormatError
from eggraph.formats.native import graph_to_native
from eggraph.graph import EventGroundingGraph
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
            '{"format": "eggraph", "version": 1, "objects": [{"id": 1, "name": "a"}]}',
            "objects[0]: missing key 'object_class'",
        ),
        (
            '{"format": "eggraph", "version": 1, "event_edges": [{"id": 0, "event": 5, "node": 6}]}',
            "event_edges[0]",
        ),
        (
            '{"format": "eggraph", "version": 1, "events": [{"id": 0, "start": 9, "end": 3}]}',
            "ends (3) before it starts (9)",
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

    from eggraph.formats import io

    monkeypatch.setattr(io.os, "fsync", interrupted)
    with pytest.raises(OSError, match="disk full"):
        eggraph.save(make_graph(2, events=20), path)
    assert path.read_text() == before
    assert [p.name for p in tmp_path.iterdir()] == ["g.json"]

"""Hydra / Spark-DSG scene graphs become the EGG's spatial layer, through either reader."""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest
from typer.testing import CliRunner

import eggraph
from eggraph.cli import app
from eggraph.errors import EggError, SourceError
from eggraph.graph import EventGroundingGraph
from eggraph.importers.hydra import import_hydra, spark_dsg_available

from .shared import HYDRA, current_format, need

runner = CliRunner()


def layers(graph: EventGroundingGraph) -> dict[str, int]:
    found: dict[str, int] = {}
    for room in graph.rooms.values():
        found[room.layer] = found.get(room.layer, 0) + 1
    return found | {"object": len(graph.objects)}


def test_the_apartment_becomes_rooms_objects_places_and_a_building() -> None:
    graph, report = import_hydra(need(HYDRA), labels="uhumans2", reader="json")
    assert layers(graph) == {"object": 7, "place": 185, "room": 1, "building": 1}
    assert report.agents_skipped == 102
    assert sorted(o.object_class for o in graph.objects.values()) == [
        "chair",
        "chair",
        "chair",
        "lamp",
        "lamp",
        "table",
        "table",
    ]
    chair = graph.object_named("chair_0")
    assert chair.attributes["dsg_id"] == "O(0)"
    assert chair.positions[0].position == pytest.approx((-13.2168, -3.7464, 1.4928), abs=1e-4)
    box = chair.attributes["bounding_box"]
    assert box["min"] == pytest.approx([-13.7204, -4.3097, 0.9992], abs=1e-4)
    room = graph.room_named("room_0")
    building = graph.room_named("building_0")
    # Every object is contained in the one room (through its place, or by position where its
    # place hangs off no room), and the room in the building.
    for obj in graph.objects.values():
        assert graph.room_of_object_at(obj.id, 0) == room.id
        assert any(
            e.relation == "at" and graph.rooms[e.parent].layer == "place"
            for e in graph.parent_edges(obj.id)
        )
    assert [e.child for e in graph.children_edges(building.id)] == [room.id]
    places = [e for e in graph.children_edges(room.id) if e.child in graph.rooms]
    assert len(places) == 135
    adjacent = [e for e in graph.spatial_edges.values() if e.relation == "adjacent"]
    assert adjacent and all(
        graph.rooms[e.parent].layer == graph.rooms[e.child].layer == "place" for e in adjacent
    )
    # Hydra left the room's box invalid: it gets the box of what is under it.
    assert room.bounds is not None
    lo, hi = room.bounds
    for obj in graph.objects.values():
        x, y, _ = obj.positions[0].position
        assert lo[0] <= x <= hi[0] and lo[1] <= y <= hi[1]


def test_legacy_and_current_formats_give_the_same_graph(tmp_path: Path) -> None:
    legacy, _ = import_hydra(need(HYDRA), labels="uhumans2", reader="json")
    current_file = tmp_path / "current.json"
    current_file.write_text(json.dumps(current_format(json.loads(HYDRA.read_text()))))
    current, report = import_hydra(current_file, labels="uhumans2", reader="json")
    assert report.version == "1.1.3"
    assert_same(legacy, current)


def assert_same(a: EventGroundingGraph, b: EventGroundingGraph, tolerance: float = 1e-5) -> None:
    assert [(r.name, r.layer) for r in a.rooms.values()] == [
        (r.name, r.layer) for r in b.rooms.values()
    ]
    assert [(o.name, o.object_class) for o in a.objects.values()] == [
        (o.name, o.object_class) for o in b.objects.values()
    ]
    for x, y in zip(a.objects.values(), b.objects.values(), strict=True):
        assert math.dist(x.positions[0].position, y.positions[0].position) < tolerance
        for key in ("min", "max"):
            assert x.attributes["bounding_box"][key] == pytest.approx(
                y.attributes["bounding_box"][key], abs=1e-4
            )
    assert [(e.parent, e.child, e.relation) for e in a.spatial_edges.values()] == [
        (e.parent, e.child, e.relation) for e in b.spatial_edges.values()
    ]


@pytest.mark.skipif(not spark_dsg_available(), reason="spark-dsg (extra 'hydra') not installed")
def test_spark_dsg_reads_what_the_json_reader_reads(tmp_path: Path) -> None:
    import spark_dsg

    via_json, _ = import_hydra(need(HYDRA), labels="uhumans2", reader="json")
    via_spark, report = import_hydra(HYDRA, labels="uhumans2", reader="spark-dsg")
    assert report.reader == "spark-dsg"
    assert_same(via_json, via_spark)
    # spark-dsg's own current-format file reads the same through both readers.
    saved = tmp_path / "saved.json"
    spark_dsg.DynamicSceneGraph.load(str(HYDRA)).save(str(saved), include_mesh=False)
    assert_same(via_json, import_hydra(saved, labels="uhumans2", reader="json")[0])
    assert_same(via_json, import_hydra(saved, labels="uhumans2", reader="spark-dsg")[0])


def test_without_spark_dsg_the_error_names_the_extra(monkeypatch: pytest.MonkeyPatch) -> None:
    import builtins

    real_import = builtins.__import__

    def no_spark(name: str, *args: object, **kwargs: object) -> object:
        if name == "spark_dsg":
            raise ImportError(name)
        return real_import(name, *args, **kwargs)  # type: ignore[arg-type]

    monkeypatch.setattr(builtins, "__import__", no_spark)
    with pytest.raises(SourceError, match=r"pip install 'eggraph\[hydra\]'"):
        import_hydra(need(HYDRA), reader="spark-dsg")
    # auto falls back on the JSON reader.
    _, report = import_hydra(HYDRA, reader="auto")
    assert report.reader == "json"


def test_unknown_labels_become_label_classes_and_are_reported() -> None:
    graph, report = import_hydra(need(HYDRA), reader="json")
    assert {o.object_class for o in graph.objects.values()} == {"label_5", "label_11", "label_16"}
    assert set(report.unmapped_labels) == {5, 11, 16}
    with pytest.raises(EggError, match="unknown label map 'nyu'"):
        import_hydra(HYDRA, labels="nyu")


def test_places_can_be_left_out() -> None:
    graph, _ = import_hydra(
        need(HYDRA), labels="uhumans2", reader="json", skip_layers=frozenset({"place"})
    )
    assert layers(graph) == {"object": 7, "room": 1, "building": 1}
    room = graph.room_named("room_0")
    assert all(graph.room_of_object_at(o, 0) == room.id for o in graph.objects)


def test_cli_imports_and_a_question_is_answered(tmp_path: Path) -> None:
    labels = tmp_path / "labels.yaml"
    labels.write_text("5: chair\n11: lamp\n16: table\n")
    out = tmp_path / "apartment.json"
    result = runner.invoke(
        app,
        [
            "import",
            "hydra",
            str(need(HYDRA)),
            "--labels",
            str(labels),
            "--reader",
            "json",
            "-o",
            str(out),
        ],
    )
    assert result.exit_code == 0, result.output
    assert "7 objects" in result.stdout
    memory = eggraph.Memory(eggraph.load(out))
    assert memory.ask("Where is the lamp?").value == "room 0"
    assert memory.ask("How many chairs are there?").value == "3"
    assert memory.ask("Which tables are in room 0?").value == ["table_0", "table_1"]


@pytest.mark.parametrize(
    ("text", "fragment"),
    [
        ("[]", "(top level): expected an object"),
        ('{"nodes": 3}', "nodes: expected a list of nodes"),
        (
            '{"nodes": [{"id": 1, "layer": 2, "attributes": {"position": [0, 0]}}]}',
            "nodes[0].attributes.position: expected 3 numbers",
        ),
        (
            '{"nodes": [{"id": "x", "layer": 2, "attributes": {}}]}',
            "nodes[0].id: expected an integer",
        ),
        ('{"nodes": [], "edges": [{"source": 1}]}', "edges[0].target: expected an integer"),
        (
            '{"SPARK_DSG_header": {"version": 3}, "nodes": []}',
            "SPARK_DSG_header.version: expected a version object",
        ),
    ],
)
def test_bad_scene_graphs_are_one_line_and_exit_2(tmp_path: Path, text: str, fragment: str) -> None:
    path = tmp_path / "bad.json"
    path.write_text(text)
    out = tmp_path / "out.json"
    result = runner.invoke(app, ["import", "hydra", str(path), "--reader", "json", "-o", str(out)])
    assert result.exit_code == 2
    (line,) = result.stderr.strip().splitlines()
    assert fragment in line and str(path) in line
    assert not out.exists()

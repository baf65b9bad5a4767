"""Caption memories become events with poses, rooms and grounded objects."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from typer.testing import CliRunner

import eggraph
from eggraph.cli import app
from eggraph.clock import NS_PER_S, format_wall
from eggraph.graph import EventGroundingGraph
from eggraph.importers.captions import import_captions
from eggraph.importers.nouns import mentions

from .shared import CAPTIONS, need

runner = CliRunner()
T0 = 1_752_326_639_382_840_064


def test_the_real_memory_becomes_35_events_in_a_kitchen_and_an_office() -> None:
    graph, report = import_captions(need(CAPTIONS), timezone="Europe/Helsinki")
    assert report.events == len(graph.events) == 35
    assert report.rooms_added == ["kitchen", "office"]
    assert graph.timezone == "Europe/Helsinki"
    first = graph.events[graph.events_in_order()[0]]
    assert first.start == T0 and first.end == T0 + 20 * NS_PER_S
    assert first.poses[0].camera.position == (2.851, 0.357, 0.0)
    assert first.room == graph.room_named("kitchen").id
    # "washing dishes", "using the brush": roles from the sentence; the person is not an object.
    roles = {
        graph.objects[e.node].object_class: e.role
        for e in graph.edges_of_event(first.id)
        if e.kind == "role"
    }
    assert roles["dish"] == "patient (wash)"
    assert roles["brush"] == "instrument (use)"
    assert roles["counter"] == "surface"
    assert not {"person", "shirt", "glasses", "kitchen"} & set(roles)
    assert not any(o.object_class in {"person", "object0"} for o in graph.objects.values())
    # One mug per room, reused by every caption there.
    mugs = sorted(o.name for o in graph.objects.values() if o.object_class == "mug")
    assert mugs == ["mug_0", "mug_1"]
    kitchen_mug = next(
        o
        for o in graph.objects.values()
        if o.object_class == "mug"
        and graph.room_of_object_at(o.id, 2**62) == graph.room_named("kitchen").id
    )
    assert len(graph.events_of(kitchen_mug.id)) > 10


def test_questions_over_the_imported_memory() -> None:
    graph, _ = import_captions(need(CAPTIONS))
    memory = eggraph.Memory(graph)
    assert memory.ask("When was the person first seen washing dishes?").value == format_wall(
        T0, "UTC"
    )
    assert memory.ask("Where is the kettle?").value == "kitchen"
    assert memory.ask("Where was the water bottle filled?").value == "office"
    assert memory.ask("Did the person ever use a laptop?").value is True


def test_a_spatial_layer_locates_captions_and_grounds_their_objects(tmp_path: Path) -> None:
    spatial = EventGroundingGraph("UTC")
    kitchen = spatial.add_room("kitchen", (3, 0, 0), bounds=((0, -2, 0), (5, 2, 3)))
    spatial.add_room("office", (-3, -5, 0), bounds=((-6, -8, 0), (-1, -3, 3)))
    kettle = spatial.add_object("kettle_7", "kettle")
    kettle.add_position(0, (3.5, 0.5, 0.9))
    spatial.add_spatial_edge(kitchen.id, kettle.id, 0)
    path = tmp_path / "memory.json"
    path.write_text(
        json.dumps(
            {
                "a": {
                    "summary": "A person <object0> is pouring water from a kettle into a mug.",
                    "time": T0,
                    "position": [3.0, 0.1, 0.0],
                    "theta": 0.3,
                },
                "b": {
                    "summary": "He is holding a kettle.",
                    "time": T0 + 60 * NS_PER_S,
                    "position": [-3.0, -5.0, 0.0],
                    "theta": 0.0,
                },
                "c": {
                    "summary": "Nothing to see.",
                    "time": T0 + 120 * NS_PER_S,
                    "position": [30.0, 30.0],
                },
            }
        )
    )
    graph, report = import_captions(path, graph=spatial, timezone="Europe/Helsinki")
    assert graph is spatial and graph.timezone == "Europe/Helsinki"
    assert report.rooms_added == [] and report.outside_rooms == 1
    a, b, c = (graph.events[i] for i in graph.events_in_order())
    assert a.room == kitchen.id and c.room is None
    assert {e.node: e.role for e in graph.edges_of_event(a.id) if e.kind == "role"}[
        kettle.id
    ] == "source"
    assert report.objects_grounded == 1
    # The office has no kettle: a new one is made there, not the kitchen's.
    (office_kettle,) = [graph.objects[n] for n in graph.objects_of_event(b.id)]
    assert office_kettle.id != kettle.id and office_kettle.name == "kettle_0"


def test_nouns_skip_the_person_and_what_they_wear() -> None:
    found = mentions(
        "A man <object0> in a blue shirt and glasses is putting dishes into the dishwasher with a sponge."
    )
    assert [(m.object_class, m.role) for m in found] == [
        ("dish", "patient"),
        ("dishwasher", "destination"),
        ("sponge", "instrument"),
    ]
    assert [m.object_class for m in mentions("He fills a water bottle; the bottle is blue.")] == [
        "water_bottle"
    ]


@pytest.mark.parametrize(
    ("doc", "fragment"),
    [
        ("3", "expected an object of captions by id, or a list"),
        ('{"a": {"time": 1, "position": [0, 0]}}', "a.summary: expected a string"),
        (
            '{"a": {"summary": "", "time": 1e30, "position": [0, 0]}}',
            "a.time: expected a time in ns",
        ),
        (
            '{"a": {"summary": "", "time": 1000000000000000000000000000000, "position": [0, 0]}}',
            "a.time: expected a time in ns",
        ),
        (
            '{"a": {"summary": "", "time": 1, "position": [0, "x"]}}',
            "a.position[1]: expected a number",
        ),
        (
            '{"a": {"summary": "", "time": 1, "position": [0, 0], "theta": NaN}}',
            "a.theta: expected a finite number",
        ),
    ],
)
def test_bad_memories_are_one_line_and_exit_2(tmp_path: Path, doc: str, fragment: str) -> None:
    path = tmp_path / "bad.json"
    path.write_text(doc)
    out = tmp_path / "out.json"
    result = runner.invoke(app, ["import", "captions", str(path), "-o", str(out)])
    assert result.exit_code == 2
    (line,) = result.stderr.strip().splitlines()
    assert fragment in line and str(path) in line
    assert not out.exists()


def test_cli_attaches_to_a_spatial_graph_file(tmp_path: Path) -> None:
    spatial = tmp_path / "spatial.json"
    g = EventGroundingGraph()
    g.add_room("kitchen", (3, 0, 0), bounds=((0, -2, 0), (5, 2, 3)))
    eggraph.save(g, spatial)
    out = tmp_path / "graph.json"
    result = runner.invoke(
        app,
        [
            "import",
            "captions",
            str(need(CAPTIONS)),
            "--spatial",
            str(spatial),
            "--timezone",
            "Europe/Helsinki",
            "-o",
            str(out),
        ],
    )
    assert result.exit_code == 0, result.output
    assert "captions outside every room" in result.stdout
    graph = eggraph.load(out)
    assert graph.timezone == "Europe/Helsinki" and len(graph.events) == 35

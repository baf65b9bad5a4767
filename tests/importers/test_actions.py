"""Action-step logs become events with composed captions, roles, and hands as manner."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from typer.testing import CliRunner

import eggraph
from eggraph.cli import app
from eggraph.graph import EventGroundingGraph
from eggraph.importers.actions import import_actions

runner = CliRunner()

STEPS = [
    {
        "start": "2026-01-05 08:00:00",
        "end": "2026-01-05 08:00:04",
        "location": "kitchen",
        "triplets": [
            ["person", "verb", "pick-up"],
            ["pick-up", "dobj", "knife"],
            ["pick-up", "with", "hand2"],
            ["knife", "from", "drawer"],
        ],
    },
    {
        "start": "2026-01-05 08:00:05",
        "end": "2026-01-05 08:00:20",
        "location": "kitchen",
        "triplets": [
            ["person", "verb", "cut"],
            ["cut", "dobj", "tomato"],
            ["cut", "with", "knife"],
            ["tomato", "on", "cutting-board"],
            ["cut", "with", "left-hand"],
        ],
    },
    {
        "start": "2026-01-05 08:00:21",
        "end": "2026-01-05 08:00:24",
        "location": "kitchen",
        "triplets": [
            ["person", "verb", "put"],
            ["put", "dobj", "knife"],
            ["knife", "into", "sink"],
        ],
    },
]


def write(path: Path, steps: list[dict[str, object]]) -> Path:
    path.write_text("".join(json.dumps(s) + "\n" for s in steps))
    return path


def roles(graph: EventGroundingGraph, event: int) -> dict[str, str]:
    return {
        graph.objects[e.node].name: e.role for e in graph.edges_of_event(event) if e.kind == "role"
    }


def test_each_step_is_an_event_with_a_caption_roles_and_hands_as_manner(tmp_path: Path) -> None:
    graph, report = import_actions(write(tmp_path / "log.jsonl", STEPS), timezone="Europe/Helsinki")
    assert report.events == 3 and report.rooms_added == ["kitchen"]
    pick, cut, put = (graph.events[i] for i in graph.events_in_order())
    assert pick.summary == "The person picks up the knife from the drawer with hand2."
    assert roles(graph, pick.id) == {"knife_0": "patient", "drawer_0": "source"}
    assert pick.attributes["manner"] == ["with hand2"]
    assert roles(graph, cut.id) == {
        "tomato_0": "patient",
        "knife_0": "instrument",
        "cutting_board_0": "surface",
    }
    assert cut.attributes["manner"] == ["with left-hand"]
    assert roles(graph, put.id) == {"knife_0": "patient", "sink_0": "destination"}
    assert not any("hand" in o.name or o.name.startswith("person") for o in graph.objects.values())
    assert cut.end - cut.start == 15 * 10**9
    assert pick.room == graph.room_named("kitchen").id
    memory = eggraph.Memory(graph)
    assert memory.ask("When was the knife picked up?").value == "2026-01-05 08:00:00"
    assert memory.ask("How long did the cutting take?").value == 15.0


def test_objects_are_grounded_to_a_spatial_layer(tmp_path: Path) -> None:
    spatial = EventGroundingGraph("UTC")
    kitchen = spatial.add_room("kitchen")
    drawer = spatial.add_object("drawer_3", "drawer")
    spatial.add_spatial_edge(kitchen.id, drawer.id, 0)
    graph, report = import_actions(write(tmp_path / "log.jsonl", STEPS[:1]), graph=spatial)
    assert report.objects_grounded == 1
    assert roles(graph, graph.events_in_order()[0])["drawer_3"] == "source"


@pytest.mark.parametrize(
    ("line", "fragment"),
    [
        ("[1, 2]", ":1: expected a JSON object"),
        ('{"start": 0, "triplets": []}', "triplets: expected a non-empty list"),
        (
            '{"start": 0, "triplets": [["a", "b"]]}',
            "triplets[0]: expected [subject, relation, object]",
        ),
        (
            '{"start": 0, "triplets": [["person", "dobj", "x"]]}',
            "expected one [actor, 'verb', verb] triplet, found 0",
        ),
        (
            '{"start": 1e40, "triplets": [["person", "verb", "go"]]}',
            "start: expected ns since the epoch",
        ),
        (
            '{"start": "yesterday", "triplets": [["person", "verb", "go"]]}',
            "start: expected 'YYYY-MM-DD HH:MM:SS'",
        ),
        (
            '{"start": 5, "end": 1, "triplets": [["person", "verb", "go"]]}',
            "end: end 1 is before start 5",
        ),
        ('{"triplets": [["person", "verb", "go"]]}', "start: missing key"),
        ("", "no steps"),
    ],
)
def test_bad_logs_are_one_line_and_exit_2(tmp_path: Path, line: str, fragment: str) -> None:
    path = tmp_path / "bad.jsonl"
    path.write_text(line + "\n")
    out = tmp_path / "out.json"
    result = runner.invoke(app, ["import", "actions", str(path), "-o", str(out)])
    assert result.exit_code == 2
    (message,) = result.stderr.strip().splitlines()
    assert fragment in message and str(path) in message
    assert not out.exists()


def test_cli_writes_a_graph_that_loads(tmp_path: Path) -> None:
    out = tmp_path / "graph.json"
    result = runner.invoke(
        app,
        [
            "import",
            "actions",
            str(write(tmp_path / "log.jsonl", STEPS)),
            "--timezone",
            "Europe/Helsinki",
            "-o",
            str(out),
        ],
    )
    assert result.exit_code == 0, result.output
    assert len(eggraph.load(out).events) == 3

"""``egg info``, ``egg prune`` and ``egg convert`` as a user runs them."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from typer.testing import CliRunner

import eggraph
from eggraph.cli import app
from eggraph.clock import format_wall, parse_wall
from eggraph.prune import (
    Selection,
    TimeWindow,
    location_prune,
    object_prune,
    staged_prune,
    time_prune,
)
from tests.graph.random_graphs import make_graph

runner = CliRunner()


@pytest.fixture
def graph_file(tmp_path: Path) -> Path:
    path = tmp_path / "g.json"
    eggraph.save(make_graph(11, rooms=3, objects=6, events=20), path)
    return path


def test_info_reports_counts_span_and_timezone(graph_file: Path) -> None:
    result = runner.invoke(app, ["info", str(graph_file), "--json"])
    assert result.exit_code == 0, result.output
    facts = json.loads(result.output)
    assert facts["events"] == 20
    assert facts["timezone"] == "Europe/Helsinki"
    assert facts["rooms"] == ["room_0", "room_1", "room_2"]


def test_prune_applies_operators_in_the_order_given(graph_file: Path) -> None:
    graph = eggraph.load(graph_file)
    tz = graph.timezone
    span = graph.time_span()
    assert span is not None
    start, end = span[0], span[0] + (span[1] - span[0]) // 2
    window = f"{format_wall(start, tz)}..{format_wall(end, tz)}"
    obj = next(iter(graph.objects.values()))
    result = runner.invoke(
        app, ["prune", str(graph_file), "--time", window, "--objects", obj.name, "--json"]
    )
    assert result.exit_code == 0, result.output
    kept = json.loads(result.output)
    # the window is given at one-second resolution, as wall-clock text
    whole_seconds = TimeWindow(
        parse_wall(format_wall(start, tz), tz), parse_wall(format_wall(end, tz), tz)
    )
    expected_time_first = object_prune(time_prune(graph.view(), whole_seconds), [obj.id])
    assert kept == expected_time_first.summary()
    reversed_order = runner.invoke(
        app, ["prune", str(graph_file), "--objects", obj.name, "--rooms", "room_1", "--json"]
    )
    assert (
        json.loads(reversed_order.output)
        == location_prune(
            object_prune(graph.view(), [obj.id]), [graph.room_named("room_1").id]
        ).summary()
    )


def test_prune_staged_runs_the_three_stages(graph_file: Path) -> None:
    graph = eggraph.load(graph_file)
    obj = next(iter(graph.objects.values()))
    result = runner.invoke(
        app,
        [
            "prune",
            str(graph_file),
            "--staged",
            "--objects",
            obj.name,
            "--rooms",
            "room_0,room_2",
            "--json",
        ],
    )
    assert result.exit_code == 0, result.output
    rooms = frozenset({graph.room_named("room_0").id, graph.room_named("room_2").id})
    expected = staged_prune(
        graph, Selection(rooms=rooms, objects=frozenset({obj.id}))
    ).view.summary()
    assert json.loads(result.output) == expected


def test_convert_writes_reference_json_that_loads_back(graph_file: Path, tmp_path: Path) -> None:
    out = tmp_path / "ref.json"
    result = runner.invoke(app, ["convert", str(graph_file), str(out), "--to", "reference"])
    assert result.exit_code == 0, result.output
    assert "event_nodes" in json.loads(out.read_text())["nodes"]
    assert len(eggraph.load(out).events) == 20


@pytest.mark.parametrize(
    ("args", "fragment"),
    [
        (["prune", "{g}", "--rooms", "attic"], "--rooms: no room named 'attic'"),
        (["prune", "{g}", "--objects", "unicorn_0"], "--objects: no object named 'unicorn_0'"),
        (
            ["prune", "{g}", "--time", "2025-07-21 10:00:00..2025-07-21 09:00:00"],
            "before it starts",
        ),
        (["prune", "{g}", "--time", "yesterday"], "--time: expected START..END"),
        (["prune", "{g}", "--events", "x"], "--events: no event with id 'x'"),
        (["info", "{missing}"], "no such file"),
        (["convert", "{g}", "{out}", "--to", "yaml"], "unknown format 'yaml'"),
    ],
)
def test_bad_input_is_one_line_with_exit_status_2_and_nothing_written(
    graph_file: Path, tmp_path: Path, args: list[str], fragment: str
) -> None:
    out = tmp_path / "out.json"
    filled = [a.format(g=graph_file, missing=tmp_path / "nope.json", out=out) for a in args]
    result = runner.invoke(app, filled)
    assert result.exit_code == 2
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1
    assert fragment in lines[0]
    assert not out.exists()

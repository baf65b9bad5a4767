"""The issue's two bad files, as a user meets them: one line and exit status 2, at load."""

from __future__ import annotations

import json
from pathlib import Path

from typer.testing import CliRunner

from eggraph.cli import app
from eggraph.formats.native import dumps_native
from tests.graph.random_graphs import make_graph

runner = CliRunner()


def test_a_time_too_large_fails_when_the_graph_loads_not_when_it_is_asked(tmp_path: Path) -> None:
    doc = json.loads(dumps_native(make_graph(3, rooms=2, objects=3, events=4)))
    doc["events"]["end"][0] = 10**30
    path = tmp_path / "g.json"
    path.write_text(json.dumps(doc))
    for args in (["ask", str(path), "When was the mug last used?"], ["info", str(path)]):
        result = runner.invoke(app, args)
        assert result.exit_code == 2
        (line,) = result.stderr.strip().splitlines()
        assert (
            line.startswith(f"egg: {path}: events[0].end: ") and "outside the 64-bit range" in line
        )


def test_a_camera_file_that_is_not_utf8_ends_the_build_with_one_line(tmp_path: Path) -> None:
    dataset = tmp_path / "ds"
    (dataset / "batch_1").mkdir(parents=True)
    (dataset / "batch_1" / "event_0001.yaml").write_text("location: kitchen\n")
    (dataset / "camera.yaml").write_bytes(b"fx: \xff\xfe\n")
    out = tmp_path / "g.json"
    result = runner.invoke(app, ["build", str(dataset), "-o", str(out), "--no-progress"])
    assert result.exit_code == 2
    (line,) = result.stderr.strip().splitlines()
    assert "camera.yaml: not UTF-8 text" in line
    assert not out.exists()

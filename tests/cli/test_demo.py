"""``egg demo`` runs the whole pipeline — simulate, build, evaluate, ask — with no key."""

from __future__ import annotations

import json
from pathlib import Path

from typer.testing import CliRunner

from eggraph.cli import app


def test_demo_simulates_builds_evaluates_and_answers(tmp_path: Path) -> None:
    out = tmp_path / "demo"
    result = CliRunner().invoke(app, ["demo", "-o", str(out), "--days", "1", "--seed", "4"])
    assert result.exit_code == 0, result.output
    assert (out / "graph.json").is_file()
    summary = json.loads((out / "results" / "summary.json").read_text())
    text = json.dumps(summary)
    for strategy in (
        "egg",
        "egg-full",
        "spatial-only",
        "event-only",
        "egg-no-edges",
        "caption-memory",
    ):
        assert f'"{strategy}"' in text
    assert "A_all" in result.output
    assert "Which mug was used most often for coffee?" in result.output


def test_demo_refuses_to_delete_a_folder_that_is_not_a_simulated_dataset(tmp_path: Path) -> None:
    precious = tmp_path / "demo" / "dataset"
    precious.mkdir(parents=True)
    (precious / "thesis.tex").write_text("years of work")
    result = CliRunner().invoke(app, ["demo", "-o", str(tmp_path / "demo")])
    assert result.exit_code == 2
    assert "holds no simulated dataset" in result.output
    assert (precious / "thesis.tex").read_text() == "years of work"


def test_demo_checks_the_reasoner_before_any_work(tmp_path: Path) -> None:
    result = CliRunner().invoke(app, ["demo", "-o", str(tmp_path / "demo"), "--reasoner", "oracle"])
    assert result.exit_code == 2
    assert "unknown reasoner 'oracle'" in result.output
    assert not (tmp_path / "demo").exists()

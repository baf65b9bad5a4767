"""End to end: the simulator's dataset → ``egg build`` → positions and identities against truth.

One simulated day with a tiny camera (160×120, intrinsics scaled) keeps the test to seconds; the
bounds below are for that resolution (at 800×600 the builder does better, see bench_build.py).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from eggraph.cli import app
from eggraph.formats import load
from eggraph.ingest import build_graph
from eggraph.ingest.scoring import score_build

sim = pytest.importorskip("eggraph.sim")


@pytest.fixture(scope="module")
def rendered(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """One simulated day rendered at 160×120 (seed 1)."""
    root = tmp_path_factory.mktemp("sim") / "day"
    sim.simulate(
        root, seed=1, days=1, camera=sim.CameraSpec().scaled(160, 120), progress=False, questions=0
    )
    return root


@pytest.fixture(scope="module")
def records(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The same day as observation records (``render=False``)."""
    root = tmp_path_factory.mktemp("sim") / "records"
    sim.simulate(root, seed=1, days=1, render=False, progress=False, questions=0)
    return root


def test_every_simulated_event_is_built_with_positions_near_the_truth(rendered: Path) -> None:
    report = build_graph(rendered, progress=False)
    truth = sim.load_truth(rendered)
    observed = [a for a in truth.activities if a.observed]
    assert report.events_added == len(observed) and not report.skipped
    assert report.graph.timezone == truth.timezone
    assert {r.name for r in report.graph.rooms.values()} <= set(truth.rooms)
    score = score_build(report, rendered)
    portable = score.portable_errors
    assert len(score.errors) >= 3 * len(observed)
    assert score.percentile(50) <= 0.035  # all objects, furniture included, at 160×120
    assert np.median(portable) <= 0.035
    # A carried object half hidden by the person is placed at what is visible of it.
    assert np.mean(np.asarray(portable) <= 0.10) >= 0.9


def test_appearance_reid_recovers_the_simulated_identities(rendered: Path) -> None:
    report = build_graph(rendered, reid="appearance", progress=False)
    score = score_build(report, rendered)
    assert score.f1 >= 0.95
    named = build_graph(rendered, progress=False).graph
    assert len(report.graph.objects) == len(named.objects)


def test_records_give_the_truth_positions_exactly(records: Path) -> None:
    report = build_graph(records, progress=False)
    assert report.events_added > 0 and not report.skipped
    score = score_build(report, records)
    assert max(score.errors) < 1e-9


def test_egg_build_on_the_simulator_output_then_append_changes_nothing(
    rendered: Path, tmp_path: Path
) -> None:
    out = tmp_path / "graph.json"
    runner = CliRunner()
    result = runner.invoke(
        app,
        [
            "build",
            str(rendered),
            "-o",
            str(out),
            "--no-progress",
            "--truth",
            str(rendered / "truth.json"),
        ],
    )
    assert result.exit_code == 0, result.output
    assert "position error median" in result.output and "F1 1.000" in result.output
    first = load(out)
    again = runner.invoke(
        app, ["build", str(rendered), "-o", str(out), "--append", "--no-progress"]
    )
    assert again.exit_code == 0, again.output
    assert "0 added" in again.output
    assert len(load(out).events) == len(first.events)

"""``egg eval`` as a user runs it, on a saved tiny graph with the test's explicit reasoner."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from typer.testing import CliRunner

import eggraph
from eggraph.cli import app
from eggraph.reason import registry

from .scene import tiny_scene
from .test_eval_runner import REASONER

QA = """query|modality|answer
Which room was the red mug last used in?|text|office
Was the blue mug washed?|binary|1
What did the person use while working?|node|['laptop_0', 'red_mug_0']
"""


@pytest.fixture
def setup(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> tuple[Path, Path]:
    """A saved graph, a QA CSV, and the test reasoner registered as ``table``."""
    monkeypatch.setitem(registry.REASONERS, "table", lambda graph: REASONER)
    graph = tmp_path / "graph.json"
    eggraph.save(tiny_scene(), graph)
    qa = tmp_path / "qa.csv"
    qa.write_text(QA, encoding="utf-8")
    return graph, qa


def test_eval_writes_the_reports_and_prints_the_table(
    setup: tuple[Path, Path], tmp_path: Path
) -> None:
    graph, qa = setup
    out = tmp_path / "results"
    args = ["eval", str(graph), "--qa", str(qa), "--reasoner", "table", "-s", "egg", "-s",
            "egg-no-edges", "--trials", "2", "--now", "2025-07-12 12:00:00", "-o", str(out)]  # fmt: skip
    result = CliRunner().invoke(app, args)
    assert result.exit_code == 0, result.output
    assert "egg-no-edges" in result.output
    lines = (out / "questions.jsonl").read_text(encoding="utf-8").splitlines()
    header = json.loads(lines[0])["header"]
    assert header["strategies"] == ["egg", "egg-no-edges"]
    assert header["trials"] == 2
    assert header["now"] == "2025-07-12 12:00:00"
    assert header["qa"] == str(qa)
    assert len(lines) == 1 + 2 * 2 * 3
    assert {json.loads(line)["now"] for line in lines[1:]} == {"2025-07-12 12:00:00"}
    summary = json.loads((out / "summary.json").read_text(encoding="utf-8"))
    by_name = {s["strategy"]: s for s in summary["summaries"]}
    assert by_name["egg"]["metrics"]["F1_binary"] == 1.0
    assert by_name["egg-no-edges"]["metrics"]["F1_node"] == 0.0
    assert (out / "scores.png").is_file()


@pytest.mark.parametrize(
    ("extra", "message"),
    [
        (["--strategy", "hydra"], "egg: --strategy: unknown strategy 'hydra'"),
        (["--reasoner", "oracle"], "egg: --reasoner: unknown reasoner 'oracle'"),
        (["--judge", "human"], "egg: --judge: unknown judge 'human'"),
        (["--now", "noon"], "egg: --now: expected 'YYYY-MM-DD HH:MM:SS'"),
    ],
)
def test_bad_options_are_one_line_and_exit_2(
    setup: tuple[Path, Path], tmp_path: Path, extra: list[str], message: str
) -> None:
    graph, qa = setup
    args = ["eval", str(graph), "--qa", str(qa), "--reasoner", "table", "-o", str(tmp_path / "r")]
    result = CliRunner().invoke(app, [*args, *extra])
    assert result.exit_code == 2
    assert result.output.strip().startswith(message)
    assert len(result.output.strip().splitlines()) == 1


def test_a_bad_qa_file_names_its_line(setup: tuple[Path, Path], tmp_path: Path) -> None:
    graph, _ = setup
    qa = tmp_path / "bad.csv"
    qa.write_text("Where?|text|office\nWas it?|binary|perhaps\n", encoding="utf-8")
    result = CliRunner().invoke(app, ["eval", str(graph), "--qa", str(qa), "--reasoner", "table"])
    assert result.exit_code == 2
    assert result.output.strip() == (
        f"egg: {qa}: line 2: answer: binary answer must be 0 or 1, got 'perhaps'"
    )


def test_missing_graph_and_missing_qa_are_one_line_errors(tmp_path: Path) -> None:
    result = CliRunner().invoke(app, ["eval", str(tmp_path / "nope.json"), "--qa", "x.csv"])
    assert result.exit_code == 2
    assert "QA file not found" in result.output
    folder = tmp_path / "dataset"
    folder.mkdir()
    result = CliRunner().invoke(app, ["eval", str(folder)])
    assert result.exit_code == 2
    assert result.output.strip() == (
        "egg: --qa: no QA set given and none found in the source folder"
    )

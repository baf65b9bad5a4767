"""``egg build``: writes the graph atomically, appends, and fails in one line with exit 2."""

from __future__ import annotations

from pathlib import Path

from egg_synth import RED, WHITE, Square, SynthDataset
from typer.testing import CliRunner

from eggraph.cli import app
from eggraph.formats import load

runner = CliRunner()


def test_egg_build_writes_a_loadable_graph_and_a_summary(tmp_path: Path) -> None:
    ds = SynthDataset(tmp_path / "ds")
    ds.event(1, "kitchen", [Square("red_mug_0", "mug", RED, 30, 40)])
    out = tmp_path / "graph.json"
    result = runner.invoke(app, ["build", str(tmp_path / "ds"), "-o", str(out), "--no-progress"])
    assert result.exit_code == 0, result.output
    assert "1 added" in result.output and f"wrote {out}" in result.output
    g = load(out)
    assert g.timezone == "Europe/Helsinki"
    assert [o.name for o in g.objects.values()] == ["red_mug_0"]


def test_egg_build_append_extends_the_existing_file(tmp_path: Path) -> None:
    ds = SynthDataset(tmp_path / "ds")
    ds.event(1, "kitchen", [Square("red_mug_0", "mug", RED, 30, 40)])
    out = tmp_path / "graph.json"
    args = ["build", str(tmp_path / "ds"), "-o", str(out), "--no-progress", "--reid", "appearance"]
    assert runner.invoke(app, args).exit_code == 0
    ds.event(2, "kitchen", [Square("m", "mug", RED, 31, 40), Square("n", "mug", WHITE, 90, 40)])
    result = runner.invoke(app, [*args, "--append"])
    assert result.exit_code == 0, result.output
    assert "1 added, 1 already in the graph" in result.output
    g = load(out)
    assert len(g.events) == 2
    assert sorted(o.name for o in g.objects.values()) == ["red_mug_0", "white_mug_0"]


def test_a_failed_build_leaves_the_old_file_intact_and_says_why_in_one_line(tmp_path: Path) -> None:
    ds = SynthDataset(tmp_path / "ds")
    _, path = ds.event(1, "kitchen", [Square("red_mug_0", "mug", RED, 30, 40)])
    out = tmp_path / "graph.json"
    out.write_text("old contents")
    path.write_text("from_frame: [\n")
    result = runner.invoke(app, ["build", str(tmp_path / "ds"), "-o", str(out), "--no-progress"])
    assert result.exit_code == 2
    assert "Traceback" not in result.output
    lines = result.output.strip().splitlines()
    assert lines[0].startswith("egg: skipped batch_1/event_000.yaml: ")
    assert lines[-1].endswith(f"no event could be built (1 skipped); {out} not written")
    assert out.read_text() == "old contents"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["ds", "graph.json"]  # no temp files left


def test_unknown_options_fail_in_one_line(tmp_path: Path) -> None:
    ds = SynthDataset(tmp_path / "ds")
    ds.event(1, "kitchen", [Square("red_mug_0", "mug", RED, 30, 40)])
    for flag, value, expected in (
        ("--reid", "psychic", "unknown re-identification 'psychic'"),
        ("--captioner", "psychic", "unknown captioner 'psychic'"),
        ("--timezone", "Mars/Olympus", "unknown IANA timezone"),
    ):
        result = runner.invoke(
            app, ["build", str(tmp_path / "ds"), "-o", str(tmp_path / "g.json"), flag, value]
        )
        assert result.exit_code == 2
        assert expected in result.output
        assert len(result.output.strip().splitlines()) == 1

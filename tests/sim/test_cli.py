"""``egg sim`` writes and checks datasets; bad use is a one-line error with exit status 2."""

from __future__ import annotations

from pathlib import Path

from typer.testing import CliRunner

from eggraph.cli import app

runner = CliRunner()


def test_egg_sim_writes_a_dataset_that_egg_sim_check_passes(tmp_path: Path) -> None:
    out = tmp_path / "demo"
    result = runner.invoke(
        app,
        [
            "sim",
            "--seed",
            "4",
            "--days",
            "1",
            "--width",
            "128",
            "--questions",
            "10",
            "--quiet",
            "-o",
            str(out),
        ],
    )
    assert result.exit_code == 0, result.output
    assert (out / "batch_1" / "image_odometry.json").is_file()
    assert "observed events" in result.output
    checked = runner.invoke(app, ["sim", "--check", str(out)])
    assert checked.exit_code == 0, checked.output
    assert "pass" in checked.output


def test_egg_sim_no_render_writes_records(tmp_path: Path) -> None:
    out = tmp_path / "records"
    result = runner.invoke(app, ["sim", "--days", "2", "--no-render", "--quiet", "-o", str(out)])
    assert result.exit_code == 0, result.output
    assert (out / "observations.jsonl").stat().st_size > 0
    assert not list(out.glob("batch_*"))


def test_missing_output_or_bad_check_folder_exit_2(tmp_path: Path) -> None:
    result = runner.invoke(app, ["sim", "--days", "1"])
    assert result.exit_code == 2 and "-o DIR" in result.output
    empty = tmp_path / "empty"
    empty.mkdir()
    result = runner.invoke(app, ["sim", "--check", str(empty)])
    assert result.exit_code == 2 and "camera.yaml" in result.output
    result = runner.invoke(app, ["sim", "--days", "0", "--no-render", "-o", str(tmp_path / "x")])
    assert result.exit_code == 2 and "days" in result.output


def test_check_of_a_missing_folder_is_one_line_and_exit_2(tmp_path: Path) -> None:
    result = CliRunner().invoke(app, ["sim", "--check", str(tmp_path / "nope")])
    assert result.exit_code == 2
    assert result.output.strip() == f"egg: {tmp_path / 'nope'}: no such dataset folder"

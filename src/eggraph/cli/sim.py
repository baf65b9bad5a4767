"""``egg sim``: write a simulated EGG-layout dataset, or self-check one with ``--check``."""

from __future__ import annotations

import time
from pathlib import Path

import typer
from rich.console import Console
from rich.table import Table

from eggraph.cli.common import fail_on_egg_error
from eggraph.errors import EggError
from eggraph.sim import CameraSpec, check_dataset, simulate
from eggraph.sim.dataset import (
    DEFAULT_FRAMES_PER_EVENT,
    DEFAULT_OBSERVE_FRACTION,
    DEFAULT_QUESTIONS,
)


def register(app: typer.Typer) -> None:
    """Add the ``sim`` command to ``app``."""

    @app.command("sim")
    def sim(
        out: Path | None = typer.Option(
            None, "-o", "--out", help="Folder to write the dataset to."
        ),
        seed: int = typer.Option(
            1, "--seed", help="Random seed: same seed and options, same bytes."
        ),
        days: int = typer.Option(3, "--days", help="Number of simulated days."),
        rooms: int | None = typer.Option(None, "--rooms", help="Number of rooms (default 5)."),
        objects: int | None = typer.Option(
            None, "--objects", help="Portable objects (default 18)."
        ),
        no_render: bool = typer.Option(
            False, "--no-render", help="Write observations.jsonl instead of RGB-D frames."
        ),
        activities_per_day: int | None = typer.Option(
            None, "--activities-per-day", help="Fixed activity count per day (default: by habit)."
        ),
        observe_fraction: float = typer.Option(
            DEFAULT_OBSERVE_FRACTION,
            "--observe-fraction",
            help="How often the robot is there (0..1; 1 = always).",
        ),
        frames_per_event: int = typer.Option(
            DEFAULT_FRAMES_PER_EVENT, "--frames-per-event", help="Frames per event (≥ 2)."
        ),
        questions: int = typer.Option(
            DEFAULT_QUESTIONS, "--questions", help="Number of questions to generate."
        ),
        width: int | None = typer.Option(None, "--width", help="Image width (intrinsics scale)."),
        height: int | None = typer.Option(
            None, "--height", help="Image height (intrinsics scale)."
        ),
        check: Path | None = typer.Option(
            None, "--check", help="Self-check the dataset in this folder instead of writing one."
        ),
        quiet: bool = typer.Option(False, "--quiet", help="No progress bars."),
    ) -> None:
        """Simulate a robot watching a person's days; write frames, truth and questions."""
        with fail_on_egg_error():
            if check is not None:
                raise typer.Exit(_check(check))
            if out is None:
                raise EggError("give an output folder with -o DIR (or --check DIR)", field="-o")
            camera = CameraSpec()
            if width is not None or height is not None:
                w = width or round((height or camera.height) * camera.width / camera.height)
                h = height or round(w * camera.height / camera.width)
                camera = camera.scaled(w, h)
            began = time.perf_counter()
            summary = simulate(
                out,
                seed=seed,
                days=days,
                rooms=rooms,
                objects=objects,
                render=not no_render,
                camera=camera,
                progress=not quiet,
                activities_per_day=activities_per_day,
                observe_fraction=observe_fraction,
                frames_per_event=frames_per_event,
                questions=questions,
            )
            elapsed = time.perf_counter() - began
        table = Table(title=f"egg sim → {summary.out_dir}", show_header=False)
        rows = [
            ("seed / days", f"{summary.seed} / {summary.days}"),
            (
                "rooms / objects / fixtures",
                f"{summary.rooms} / {summary.objects} / {summary.fixtures}",
            ),
            ("activities / observed events", f"{summary.activities} / {summary.observed_events}"),
            ("frames", f"{summary.frames}" if summary.rendered else "none (--no-render)"),
            ("questions (answerable)", f"{summary.questions} ({summary.answerable_questions})"),
            ("involved objects never in view", f"{summary.unseen_objects}"),
            ("written", f"{summary.bytes_written / 1e6:.1f} MB in {elapsed:.1f} s"),
        ]
        for key, value in rows:
            table.add_row(key, value)
        Console().print(table)


def _check(root: Path) -> int:
    """Run the self-check, print its table and return the exit status (0 pass, 1 fail)."""
    report = check_dataset(root)
    table = Table(title=f"egg sim --check {root}")
    table.add_column("measure")
    table.add_column("value", justify="right")
    table.add_row("events / masks back-projected", f"{report.events} / {report.masks}")
    table.add_row("masks skipped (no surface or no depth)", f"{report.skipped}")
    table.add_row("median error vs rendered surface points", f"{report.median_m * 100:.2f} cm")
    table.add_row("95th percentile", f"{report.p95_m * 100:.2f} cm")
    table.add_row("max", f"{report.max_m * 100:.2f} cm")
    table.add_row("median distance to object centre", f"{report.centre_median_m * 100:.2f} cm")
    verdict = "pass" if report.passed else "FAIL"
    table.add_row("verdict", f"{verdict} (median ≤ {report.tolerance_m * 100:.1f} cm)")
    console = Console()
    console.print(table)
    for error in report.worst(3):
        console.print(
            f"  worst: {error.event} {error.name} frame {error.frame}: "
            f"{error.surface_error_m * 100:.2f} cm over {error.pixels} px"
        )
    return 0 if report.passed else 1

"""Benchmark: the simulator's targets — the default demo, a year of records, the self-check.

How it is made: (1) ``simulate(seed=1, days=3)`` with the default 800×600 camera, rendered — the
``egg sim --seed 1 -o data/demo`` dataset — timed and measured on disk, then ``check_dataset``
back-projects every mask; (2) a year without rendering: ``--no-render --days 365
--activities-per-day 280 --observe-fraction 1 --frames-per-event 2`` (the robot sees every
activity, so every activity is an event record; two poses per record), timed. Wall time is this
machine's (shared, so it varies with what else runs); CPU time adds this process and the forked
writers (truth log and records are written by two children while the questions are made).
Targets from the issue: demo ≤ 50 MB and ≤ 60 s on 2 cores; ≥ 10^5 events in ≤ 60 s; check
median ≤ 1 cm.

Run: ``.venv/bin/python bench/bench_sim.py [--skip-year] [--keep DIR]``.
"""

from __future__ import annotations

import argparse
import resource
import shutil
import tempfile
import time
from pathlib import Path

from eggraph.sim import check_dataset, simulate


def _cpu() -> float:
    own = resource.getrusage(resource.RUSAGE_SELF)
    children = resource.getrusage(resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime + children.ru_utime + children.ru_stime


def _size(root: Path) -> int:
    return sum(p.stat().st_size for p in root.rglob("*") if p.is_file())


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--skip-year", action="store_true", help="only the demo and the check")
    parser.add_argument("--keep", type=Path, help="write the datasets here instead of a temp dir")
    args = parser.parse_args()
    base = args.keep or Path(tempfile.mkdtemp(prefix="bench-sim-"))
    rows: list[tuple[str, str, str, str]] = []
    try:
        demo = base / "demo"
        wall, cpu = time.perf_counter(), _cpu()
        summary = simulate(demo, seed=1, days=3, progress=False)
        wall, cpu = time.perf_counter() - wall, _cpu() - cpu
        size = _size(demo) / 1e6
        rows.append(
            (
                "demo: seed 1, 3 days, 800×600",
                "events / frames / questions",
                f"{summary.observed_events} / {summary.frames} / {summary.questions} "
                f"({summary.answerable_questions} answerable)",
                "~30 / – / ~100",
            )
        )
        rows.append(("", "wall / CPU", f"{wall:.1f} s / {cpu:.1f} s", "≤ 60 s"))
        rows.append(("", "size on disk", f"{size:.1f} MB", "≤ 50 MB"))
        check_wall = time.perf_counter()
        report = check_dataset(demo)
        check_wall = time.perf_counter() - check_wall
        rows.append(("egg sim --check (demo)", "masks", f"{report.masks}", ""))
        rows.append(
            (
                "",
                "median / p95 / max error",
                f"{report.median_m * 1000:.2f} / "
                f"{report.p95_m * 1000:.1f} / {report.max_m * 1000:.1f} mm",
                "median ≤ 10 mm",
            )
        )
        rows.append(("", "median to object centre", f"{report.centre_median_m * 100:.1f} cm", ""))
        rows.append(("", "wall", f"{check_wall:.1f} s", ""))
        if not args.skip_year:
            year = base / "year"
            wall, cpu = time.perf_counter(), _cpu()
            summary = simulate(
                year,
                seed=1,
                days=365,
                render=False,
                activities_per_day=280,
                observe_fraction=1.0,
                frames_per_event=2,
                progress=False,
            )
            wall, cpu = time.perf_counter() - wall, _cpu() - cpu
            rows.append(
                (
                    "no-render: 365 days, 280/day, all seen",
                    "events",
                    f"{summary.observed_events:,}",
                    "≥ 100,000",
                )
            )
            rows.append(("", "wall / CPU", f"{wall:.1f} s / {cpu:.1f} s", "≤ 60 s"))
            rows.append(("", "size on disk", f"{_size(year) / 1e6:.0f} MB", ""))
    finally:
        if args.keep is None:
            shutil.rmtree(base, ignore_errors=True)
    widths = [max(len(r[i]) for r in rows) for i in range(4)]
    header = ("run", "measure", "value", "target")
    widths = [max(w, len(h)) for w, h in zip(widths, header, strict=True)]
    for line in (header, tuple("-" * w for w in widths), *rows):
        print("  ".join(cell.ljust(w) for cell, w in zip(line, widths, strict=True)))


if __name__ == "__main__":
    main()

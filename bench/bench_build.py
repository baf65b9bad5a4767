"""Benchmark ``egg build``: events/s and RGB-D frames/s on 800×600 simulator data, beside the floor.

The floor is the time to only read the frames the builder reads (decode each colour PNG, load each
depth .npy, with the same number of threads): what any builder of this dataset pays before it
measures anything. The build rows run the whole builder (parse YAML and odometry, rasterize,
back-project, appearance, re-identification, graph assembly). The target is ≥ 20 events/s on 2
cores; the process is pinned to the first ``--cores`` CPUs when it can be. Accuracy against the
truth log is printed under the table (position errors, re-identification pairwise P/R/F1).

Run:  .venv/bin/python bench/bench_build.py [--days 3] [--dataset DIR] [--cores 2] [--repeat 3]
(without ``--dataset`` it simulates ``--days`` days at 800×600 into a temporary folder first).
Rates are from the best of ``--repeat`` runs (timeit's rule: on a shared machine the other runs
measure the neighbours); the median is shown beside it.
"""

from __future__ import annotations

import argparse
import os
import statistics
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import cv2
import numpy as np
import yaml
from rich.console import Console
from rich.table import Table

from eggraph.ingest import BuildReport, build_graph
from eggraph.ingest.layout import color_frame, depth_frame, discover
from eggraph.ingest.scoring import score_build


def frames_used(root: Path) -> list[tuple[Path, Path]]:
    """Return the (colour, depth) files of every frame an object of interest is masked in."""
    pairs: list[tuple[Path, Path]] = []
    for _, files in discover(root).batches:
        for path in files:
            spec = yaml.load(path.read_text(), Loader=yaml.CSafeLoader)
            image_dir = root / spec["image_path"]
            ids = sorted(
                {
                    o[k]
                    for o in spec["objects_of_interest"].values()
                    for k in ("first_frame", "last_frame")
                }
            )
            pairs += [(color_frame(image_dir, f), depth_frame(image_dir, f)) for f in ids]
    return pairs


def read_only(pairs: list[tuple[Path, Path]], workers: int) -> float:
    """Return the seconds to decode every colour frame and load every depth frame."""

    def read(pair: tuple[Path, Path]) -> int:
        colour = cv2.imread(str(pair[0]), cv2.IMREAD_COLOR)
        depth = np.load(pair[1])
        return int(colour is not None) + int(depth.size > 0)

    began = time.perf_counter()
    with ThreadPoolExecutor(max_workers=workers) as pool:
        list(pool.map(read, pairs))
    return time.perf_counter() - began


def timed_build(root: Path, reid: str, workers: int) -> tuple[float, BuildReport]:
    began = time.perf_counter()
    report = build_graph(root, reid=reid, progress=False, workers=workers)
    return time.perf_counter() - began, report


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument(
        "--dataset", type=Path, help="an existing rendered dataset (default: simulate)"
    )
    parser.add_argument("--days", type=int, default=3, help="days to simulate without --dataset")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--cores", type=int, default=2, help="CPUs to pin to and threads to use")
    parser.add_argument("--repeat", type=int, default=3, help="runs per row (the median is shown)")
    args = parser.parse_args()

    pinned = "not pinned"
    if hasattr(os, "sched_setaffinity") and (os.cpu_count() or 1) > args.cores:
        os.sched_setaffinity(0, set(range(args.cores)))
        pinned = f"pinned to CPUs 0..{args.cores - 1}"
    cv2.setNumThreads(args.cores)
    console = Console(width=110)
    with tempfile.TemporaryDirectory(prefix="bench_build_") as scratch:
        root = args.dataset
        if root is None:
            from eggraph.sim import simulate

            root = Path(scratch) / "sim"
            console.print(f"simulating {args.days} day(s), seed {args.seed}, 800×600 …")
            simulate(root, seed=args.seed, days=args.days, progress=False)
        pairs = frames_used(root)
        events = discover(root).event_count

        rows: list[tuple[str, list[float]]] = []
        rows.append(
            ("read frames only (floor)", [read_only(pairs, args.cores) for _ in range(args.repeat)])
        )
        reports: dict[str, BuildReport] = {}
        for reid in ("name", "appearance"):
            runs = [timed_build(root, reid, args.cores) for _ in range(args.repeat)]
            rows.append((f"egg build --reid {reid}", [t for t, _ in runs]))
            reports[reid] = runs[0][1]
        floor = min(rows[0][1])

        frames = reports["name"].frames_read
        table = Table(
            title=f"egg build on {root.name}: {events} events, {frames} RGB-D frames read "
            f"(800×600), {args.cores} threads, {pinned}, best of {args.repeat}",
            title_justify="left",
        )
        for column in ("what", "best s", "median s", "events/s", "frames/s", "× floor"):
            table.add_column(column, justify="left" if column == "what" else "right")
        for what, times in rows:
            best = min(times)
            table.add_row(
                what,
                f"{best:.3f}",
                f"{statistics.median(times):.3f}",
                f"{events / best:.1f}",
                f"{len(pairs) / best:.1f}",
                f"{best / floor:.2f}",
            )
        console.print(table)
        console.print("target: ≥ 20 events/s for the build rows")

        truth = root / "truth.json"
        if truth.exists():
            for reid, report in reports.items():
                score = score_build(report, truth)
                portable = score.portable_errors
                console.print(
                    f"--reid {reid}: position error median {score.percentile(50) * 100:.1f} cm, "
                    f"p95 {score.percentile(95) * 100:.1f} cm over {len(score.errors)} samples "
                    f"(portable objects: median {np.median(portable) * 100:.1f} cm, "
                    f"p95 {np.percentile(portable, 95) * 100:.1f} cm); re-id pairwise "
                    f"P {score.precision:.3f} R {score.recall:.3f} F1 {score.f1:.3f}; support "
                    f"P {score.support_precision:.3f} R {score.support_recall:.3f}"
                )


if __name__ == "__main__":
    main()

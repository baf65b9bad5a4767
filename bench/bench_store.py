"""Benchmark the store: a year built into SQLite, ingest rates, opening a big store, crash trials.

- year: ``egg build``'s store path over a records dataset (default: the issue's year, made with
  ``egg sim --seed 12 --days 365 --no-render --activities-per-day 280 --observe-fraction 1``);
- ingest: events/s appended with ``observe_many`` (batches of 500) into SQLite, and into
  PostgreSQL when ``--pg URL`` is given;
- open: a store of ``--open-events`` synthetic events (bench_graph's graph) opened in a fresh
  process and asked a first question, the resident bytes per event of the opened memory, and
  the cost per event of appending ``--append-events`` records to it — and the same for a
  10^4-event store, whose per-event append cost the big store's should stay within 1.5× of;
- kills: ``--kills N`` SIGKILLs of an ingest at random moments; each time the store must pass its
  integrity check, hold every append that returned, and a re-run must add each missing event once.

Run:  .venv/bin/python bench/bench_store.py --year DIR [--pg URL] [--open-events 1000000] [--kills 50]
"""

from __future__ import annotations

import argparse
import json
import os
import random
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from rich.console import Console
from rich.table import Table

sys.path.insert(0, str(Path(__file__).resolve().parent))

from bench_graph import BASE, MINUTE, build
from eggraph import Memory
from eggraph.store import Store

BENCH = str(Path(__file__).resolve().parent)

WORKER = """
import json, sys
from eggraph import Memory
with Memory.open(sys.argv[1], dataset="bench") as memory:
    for line in open(sys.argv[2]):
        memory.observe(line)
        r = json.loads(line)
        print(r["batch"] + "/" + r["event"], flush=True)
"""


def year(dataset: Path, folder: Path) -> dict[str, str]:
    """Build the dataset into a new SQLite store through ``egg build --store``."""
    db = folder / "year.db"
    began = time.perf_counter()
    subprocess.run(
        [
            str(Path(sys.executable).parent / "egg"),
            "build",
            str(dataset),
            "--store",
            str(db),
            "--no-progress",
        ],
        check=True,
        stdout=subprocess.DEVNULL,
    )
    seconds = time.perf_counter() - began
    with Store.open(db, create=False) as store:
        events = store.count("events")
    return {"year build into SQLite": f"{events:,} events in {seconds:.1f} s"}


def ingest_rate(location: str, lines: list[str]) -> float:
    """Return events/s appended to ``location`` by ``observe_many`` in batches of 500."""
    with Memory.open(location, dataset="rate") as memory:
        began = time.perf_counter()
        for i in range(0, len(lines), 500):
            memory.observe_many(lines[i : i + 500])
        return len(lines) / (time.perf_counter() - began)


OPENER = """
import json, sys, time
sys.path.insert(0, sys.argv[3])
from bench_graph import rss_bytes
from eggraph import Memory
import eggraph.reason.offline  # its import (WordNet, lemmas) is not the store's
before = rss_bytes()
began = time.perf_counter()
memory = Memory.open(sys.argv[1], create=False)
opened = time.perf_counter() - began
answer = memory.ask("Which mug was used most often for coffee?")
first = time.perf_counter() - began
per_event = (rss_bytes() - before) / len(memory.graph.events)
lines = open(sys.argv[2]).read().splitlines() if sys.argv[2] else []
began = time.perf_counter()
for i in range(0, len(lines), 100):
    memory.observe_many(lines[i : i + 100])
append = (time.perf_counter() - began) / max(1, len(lines))
print(json.dumps([opened, first, str(answer.value), per_event, append]))
"""


def open_and_ask(n: int, folder: Path, lines: list[str]) -> dict[str, str]:
    """Put an ``n``-event graph in a store; in a fresh process time opening it, a first answer
    and appending ``lines`` (batches of 100), and take the resident bytes per event.

    A fresh process, because the one that built the graph has its freed memory at hand: opening
    the store there reused it and showed too few resident bytes.
    """
    db = folder / f"open{n}.db"
    # The store's events end before the appended records begin: appending in time order is
    # the case whose cost must stay flat (one into the middle moves the index's tail).
    first = json.loads(lines[0])["start"] if lines else BASE + n * MINUTE
    with Store.open(db) as store:
        store.put(build(n, base=first - (n + 1) * MINUTE))
    records = folder / "append.jsonl"
    records.write_text("\n".join(lines) + "\n" if lines else "")
    out = subprocess.run(
        [sys.executable, "-c", OPENER, str(db), str(records) if lines else "", BENCH],
        check=True,
        capture_output=True,
        text=True,
    ).stdout
    opened, first, answer, per_event, append = json.loads(out.splitlines()[-1])
    rows = {
        f"open a {n:,}-event SQLite store": f"{opened:.2f} s",
        f"… and answer a first question ({n:,})": f"{first:.2f} s ({answer})"[:60],
        f"resident bytes per event, opened + asked ({n:,})": f"{per_event:,.0f}",
    }
    if lines:
        rows[f"append {len(lines):,} in batches of 100 ({n:,}), per event"] = (
            f"{append * 1e3:.2f} ms"
        )
    return rows


def kills(trials: int, lines: list[str], folder: Path) -> dict[str, str]:
    """Kill an ingest ``trials`` times at random moments; check and resume each time."""
    records = folder / "kill.jsonl"
    records.write_text("\n".join(lines) + "\n")
    rng = random.Random(0)
    ok = 0
    for trial in range(trials):
        db = folder / f"kill{trial}.db"
        worker = subprocess.Popen(
            [sys.executable, "-c", WORKER, str(db), str(records)],
            stdout=subprocess.PIPE,
            stderr=subprocess.DEVNULL,
            text=True,
        )
        time.sleep(rng.uniform(1.0, 4.0))
        worker.send_signal(signal.SIGKILL)
        out, _ = worker.communicate()
        returned = set(out.split())
        clean, held = True, not returned  # killed before it made the store: nothing returned
        if db.exists():
            with Store.open(db, create=False) as store:
                clean = store.integrity_problems() == []
                held = returned <= store.known_sources("robot", "bench")
        subprocess.run(
            [sys.executable, "-c", WORKER, str(db), str(records)], check=True, capture_output=True
        )
        with Store.open(db, create=False) as store:
            once = store.count("events") == store.count("sources") == len(lines)
        ok += clean and held and once
        db.unlink()
    return {"kill -9 trials passed": f"{ok} / {trials}"}


class _Rows(dict[str, str]):
    """The table's rows, each also printed as it is measured (a long run shows progress)."""

    def update(self, more: dict[str, str]) -> None:  # type: ignore[override]
        for key, value in more.items():
            self[key] = value

    def __setitem__(self, key: str, value: str) -> None:
        print(f"{key}: {value}", flush=True)
        super().__setitem__(key, value)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--year", type=Path, help="records dataset of the year (observations.jsonl)"
    )
    parser.add_argument("--pg", help="postgresql:// URL of an empty database for the ingest rate")
    parser.add_argument("--rate-events", type=int, default=5000)
    parser.add_argument("--open-events", type=int, default=100_000)
    parser.add_argument("--kills", type=int, default=0)
    parser.add_argument(
        "--append-events", type=int, default=1000, help="records appended to each opened store"
    )
    args = parser.parse_args()
    rows = _Rows()
    with tempfile.TemporaryDirectory(prefix="egg-bench-store-") as tmp:
        folder = Path(tmp)
        if args.year is not None:
            rows.update(year(args.year, folder))
            with (args.year / "observations.jsonl").open() as handle:
                lines = [next(handle).strip() for _ in range(args.rate_events)]
            rows["ingest into SQLite"] = (
                f"{ingest_rate(str(folder / 'rate.db'), lines):,.0f} events/s"
            )
            if args.pg:
                rows["ingest into PostgreSQL"] = f"{ingest_rate(args.pg, lines):,.0f} events/s"
        appended = lines[: args.append_events] if args.year is not None else []
        if appended:
            rows.update(open_and_ask(10_000, folder, appended))
        rows.update(open_and_ask(args.open_events, folder, appended))
        if args.year is not None and args.kills:
            rows.update(kills(args.kills, lines[:300], folder))
    table = Table(title="egg store", show_header=False)
    for key, value in rows.items():
        table.add_row(key, value)
    Console().print(table)
    print(f"command: {' '.join(sys.argv)}  (cores: {os.cpu_count()})")


if __name__ == "__main__":
    main()

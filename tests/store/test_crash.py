"""A process killed while it appends leaves a clean store holding every append that returned."""

from __future__ import annotations

import json
import os
import random
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from eggraph.store import Store, is_url
from tests.store.records import make_records

ROOT = Path(__file__).resolve().parents[2]


def run_worker(location: str, records: Path, robot: str) -> subprocess.Popen[str]:
    return subprocess.Popen(
        [sys.executable, "-m", "tests.store.ingest_worker", location, str(records), robot],
        cwd=ROOT,
        stdout=subprocess.PIPE,
        stderr=subprocess.DEVNULL,
        text=True,
        env={**os.environ, "PYTHONPATH": str(ROOT)},
    )


def kill_and_check(location: str, records: Path, count: int, delay: float) -> int:
    """Kill an ingest after ``delay`` s; check the store; re-run it; return events before."""
    worker = run_worker(location, records, "r1")
    time.sleep(delay)
    worker.send_signal(signal.SIGKILL)
    out, _ = worker.communicate()
    returned = {line.split()[0] for line in out.splitlines() if line.strip()}
    held: set[str] = set()
    if is_url(location) or Path(location).exists():  # a slow start can be killed before it
        with Store.open(location, create=False) as store:
            assert store.integrity_problems() == []
            held = store.known_sources("r1", "crash")
            store.load()
    assert returned <= held
    again = run_worker(location, records, "r1")
    again.communicate(timeout=300)
    assert again.returncode == 0
    with Store.open(location, create=False) as store:
        assert store.integrity_problems() == []
        assert store.count("events") == count
        assert len(store.known_sources("r1", "crash")) == count
        graph = store.load()
    assert len(graph.events) == count
    return len(held)


@pytest.mark.parametrize("trial", range(3))
def test_killed_sqlite_ingest_keeps_what_returned_and_resumes_exactly_once(
    tmp_path: Path, trial: int
) -> None:
    records = tmp_path / "records.jsonl"
    lines = [json.dumps(r, sort_keys=True) for r in make_records(120, seed=trial)]
    records.write_text("\n".join(lines) + "\n")
    delay = random.Random(trial).uniform(1.5, 4.0)
    kill_and_check(str(tmp_path / "m.db"), records, 120, delay)


def test_killed_postgres_ingest_keeps_what_returned(tmp_path: Path, pg_url: str) -> None:
    records = tmp_path / "records.jsonl"
    lines = [json.dumps(r, sort_keys=True) for r in make_records(80, seed=7)]
    records.write_text("\n".join(lines) + "\n")
    Store.open(pg_url).close()
    kill_and_check(pg_url, records, 80, 2.5)

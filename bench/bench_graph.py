"""Benchmark the core graph: operators and the staged strategy at 10^3..10^6 events, RAM, load/save.

Each graph has 10 rooms, events/10 objects and one event a minute (2 objects each, one
observation pose), so a fixed 50-minute window, one object's history, or 10 chosen events are
fixed-size results whatever the graph's size: the times should stay flat as n grows.

Run:  .venv/bin/python bench/bench_graph.py [--sizes 1000 10000 100000 1000000]
"""

from __future__ import annotations

import argparse
import gc
import random
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

from rich.console import Console
from rich.table import Table

import eggraph
from eggraph.graph import EventGroundingGraph, ObservationPose, Pose
from eggraph.prune import (
    Selection,
    TimeWindow,
    event_prune,
    history_expand,
    location_prune,
    object_prune,
    staged_prune,
    time_prune,
)

S = 1_000_000_000
MINUTE = 60 * S
BASE = 1_750_000_000 * S


def rss_bytes() -> int:
    """Return the resident set size of this process (Linux)."""
    with Path("/proc/self/statm").open() as handle:
        return int(handle.read().split()[1]) * 4096


def build(n_events: int, seed: int = 0, base: int = BASE) -> EventGroundingGraph:
    """Return a random graph with ``n_events`` events, one a minute from ``base`` (ns)."""
    rng = random.Random(seed)
    graph = EventGroundingGraph("Europe/Helsinki")
    rooms = [graph.add_room(f"room_{i}", (i * 4.0, 0.0, 0.0)).id for i in range(10)]
    objects = [
        graph.add_object(f"object_{i}", "mug", "a mug").id for i in range(max(2, n_events // 10))
    ]
    for k in range(n_events):
        start = base + k * MINUTE
        a, b = rng.sample(objects, 2)
        room = rooms[rng.randrange(10)]
        graph.add_event(
            start,
            start + 40 * S,
            "person makes coffee",
            room=room,
            roles={a: "mug used for coffee", b: "placed on the table"},
            poses=(ObservationPose(start, Pose((1.0, 2.0, 1.2))),),
        )
        graph.objects[a].add_position(start, (1.0, 2.0, 0.8))
    return graph


def best_of(fn: Callable[[], object], repeat: int = 30) -> float:
    """Return the best wall time of ``fn`` in milliseconds."""
    best = float("inf")
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best * 1000


def time_graph(n: int, path: Path) -> dict[str, float]:
    """Build a graph of ``n`` events, time the operators on it, and save it to ``path``."""
    gc.collect()
    before = rss_bytes()
    t0 = time.perf_counter()
    graph = build(n)
    build_s = time.perf_counter() - t0
    gc.collect()
    per_event = (rss_bytes() - before) / n
    mid = BASE + (n // 2) * MINUTE
    window = TimeWindow(mid, mid + 50 * MINUTE)
    obj = graph.objects_of_event(graph.events_in_order()[n // 2])[0]
    chosen_events = frozenset(graph.events_in_order()[n // 2 : n // 2 + 10])
    room = next(iter(graph.rooms))
    full = graph.view()
    windowed = time_prune(full, window)
    selection = Selection(window, frozenset(graph.rooms), frozenset({obj}), chosen_events)
    row = {
        "events": float(n),
        "F^T ms": best_of(lambda: time_prune(full, window)),
        "F^L ms": best_of(lambda: location_prune(windowed, [room])),
        "F^O ms": best_of(lambda: object_prune(full, [obj])),
        "F^E ms": best_of(lambda: event_prune(full, chosen_events)),
        "F^H ms": best_of(lambda: history_expand(graph, windowed, [obj])),
        "staged ms": best_of(lambda: staged_prune(graph, selection)),
        "bytes/event": per_event,
        "build s": build_s,
    }
    t0 = time.perf_counter()
    eggraph.save(graph, path)
    row["save s"] = time.perf_counter() - t0
    return row


def measure(n: int) -> dict[str, float]:
    """Return one table row: operator times, RAM per event, build, save and load times."""
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "g.json"
        row = time_graph(n, path)
        gc.collect()
        t0 = time.perf_counter()
        eggraph.load(path)
        row["load s"] = time.perf_counter() - t0
    return row


def main() -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--sizes", type=int, nargs="+", default=[1000, 10_000, 100_000, 1_000_000])
    args = parser.parse_args()
    rows = [measure(n) for n in args.sizes]
    table = Table(
        title="eggraph core: pruning a fixed-size result from growing graphs (best of 30)"
    )
    for key in rows[0]:
        table.add_column(key, justify="right")
    for row in rows:
        table.add_row(
            *(f"{v:,.0f}" if k in {"events", "bytes/event"} else f"{v:.3f}" for k, v in row.items())
        )
    console = Console(width=170)
    console.print(table)
    first, last = rows[0]["staged ms"], rows[-1]["staged ms"]
    console.print(
        f"staged growth {int(rows[0]['events']):,} → {int(rows[-1]['events']):,} events: {last / first:.2f}×"
    )
    console.print(
        "command: .venv/bin/python bench/bench_graph.py --sizes " + " ".join(map(str, args.sizes))
    )


if __name__ == "__main__":
    main()

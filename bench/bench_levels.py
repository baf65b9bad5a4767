"""Benchmark: the levels above the events over a simulated year (issue 14).

How it is made: the graph of ``egg sim --seed 12 --days 365 --no-render --activities-per-day
280 --observe-fraction 1`` (102,200 events), built once and given with ``--graph``. Measured:
deriving the levels from scratch (what a load does on first use), folding events in one at a
time (the last ``--append`` events re-added to a copy, the levels read after each), the year's
totals from the periods against counting every event, the native file's bytes per event with
and without the levels extension, and the levels' memory per event (tracemalloc). Times are
wall-clock on this machine, one thread, best of ``--repeat``.

Run: ``.venv/bin/python bench/bench_levels.py --graph year.json``.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
import tracemalloc
from collections.abc import Callable
from pathlib import Path

from eggraph import load
from eggraph.formats.native import graph_to_native
from eggraph.graph import EventGroundingGraph, Levels, levels_of


def _best(repeat: int, run: Callable[[], object]) -> float:
    times = []
    for _ in range(repeat):
        began = time.perf_counter()
        run()
        times.append(time.perf_counter() - began)
    return min(times)


def _empty_like(graph: EventGroundingGraph) -> EventGroundingGraph:
    """Return a graph with ``graph``'s rooms and objects and no event."""
    copy = EventGroundingGraph(graph.timezone)
    for room in graph.rooms.values():
        copy.add_room(room.name, room.position, id=room.id)
    for obj in graph.objects.values():
        copy.add_object(obj.name, obj.object_class, obj.caption, id=obj.id)
    return copy


def _add(target: EventGroundingGraph, graph: EventGroundingGraph, event_id: int) -> None:
    """Add ``graph``'s event ``event_id`` with its roles to ``target``."""
    event = graph.events[event_id]
    roles = {e.node: e.role for e in graph.edges_of_event(event_id) if e.kind == "role"}
    target.add_event(
        event.start, event.end, event.summary, room=event.room, roles=roles, id=event_id
    )


def _appended(graph: EventGroundingGraph, count: int) -> float:
    """Return the levels' cost (s) per event of adding ``graph``'s last ``count`` events one at
    a time to a copy of the rest and reading the levels after each — the time beyond the same
    adds to a copy without levels."""
    order = graph.events_in_order()
    head, tail = order[:-count], order[-count:]
    took = []
    for with_levels in (True, False):
        copy = _empty_like(graph)
        for event_id in head:
            _add(copy, graph, event_id)
        levels = levels_of(copy) if with_levels else None
        began = time.perf_counter()
        for event_id in tail:
            _add(copy, graph, event_id)
            if levels is not None:
                levels.current()
        took.append(time.perf_counter() - began)
    return (took[0] - took[1]) / count


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--graph", type=Path, required=True, help="a built graph file")
    parser.add_argument("--append", type=int, default=2000, help="events folded one at a time")
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    graph = load(args.graph)
    n = len(graph.events)
    derive = _best(args.repeat, lambda: Levels(graph).current())
    levels = levels_of(graph)
    per_event = _appended(graph, args.append)
    from_periods = _best(args.repeat, lambda: levels.totals(None, None))
    by_events = _best(args.repeat, lambda: levels.aggregate(graph.events))
    doc = graph_to_native(graph)
    full = len(json.dumps(doc, ensure_ascii=False, separators=(",", ":")))
    extension = len(json.dumps(doc["levels"], ensure_ascii=False, separators=(",", ":")))
    tracemalloc.start()
    before = tracemalloc.get_traced_memory()[0]
    held = Levels(graph).current()
    memory = tracemalloc.get_traced_memory()[0] - before
    tracemalloc.stop()
    graph_bytes = (full - extension) / n
    print(
        f"{n:,} events, {len(held.episodes):,} episodes, {len(held.days())} days, "
        f"{len(held.periods_within(None, None)):,} parts of days"
    )
    print("\n| measure | value |")
    print("|---|---:|")
    print(f"| derive from scratch | {derive:.2f} s ({derive / n * 1e6:.1f} µs/event) |")
    print(
        f"| fold an appended event (levels read after each of {args.append:,}) | "
        f"{per_event * 1e6:.1f} µs |"
    )
    print(f"| a year's totals from the periods | {from_periods * 1e3:.1f} ms |")
    print(f"| the same counted event by event | {by_events * 1e3:.0f} ms |")
    print(f"| native bytes/event without levels | {graph_bytes:,.0f} |")
    print(
        f"| levels extension bytes/event | {extension / n:,.1f} ({extension / (full - extension):.1%}) |"
    )
    print(f"| levels in memory bytes/event | {memory / n:,.0f} |")
    print(f"\ncommand: .venv/bin/python {' '.join(sys.argv)}")


if __name__ == "__main__":
    main()

"""The levels above the events (``eggraph.graph.levels``) as a JSON extension of a graph file.

Written into native files (version 2, key ``levels``, times in ns) and into the reference JSON
(key ``levels``, wall-clock times; the reference's loader reads only ``nodes`` and ``edges``, so
it ignores them), for readers other than eggraph: a viewer, a model given the file. eggraph
itself derives the levels from the events on load (deterministic, and lazily on first use),
so a file whose events were edited can never disagree with its levels. Layout::

    {"version": 1, "gap_s": 1800.0,
     "episodes": {"start": [...], "end": [...], "events": [event count per episode, in the
                  graph's start order], "summary": [...]},
     "periods":  {"day": ["2025-07-21", ...], "part": ["morning", ...], "start": [...],
                  "end": [...], "events": [...], "time_s": [...], "summary": [...],
                  "activities": [{activity: [count, time_s]}, ...],
                  "objects": [{object id: [count, time_s]}, ...]}}

Periods are every part of a day with events, then every day (``part`` "day").
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from eggraph.clock import NS_PER_S, format_wall
from eggraph.graph import EventGroundingGraph, Tally, levels_of

LEVELS_VERSION = 1


def _seconds(tally: Tally) -> float:
    return round(tally.time_ns / NS_PER_S, 3)


def levels_to_dict(graph: EventGroundingGraph, *, wall: bool = False) -> dict[str, Any]:
    """Return the levels of ``graph`` as the JSON extension; ``wall`` writes local wall times."""
    levels = levels_of(graph)
    tz = graph.timezone
    time: Callable[[int], Any] = (lambda ns: format_wall(ns, tz)) if wall else int
    episodes = levels.episodes
    periods = levels.periods_within(None, None) + levels.days()
    return {
        "version": LEVELS_VERSION,
        "gap_s": levels.gap_ns / NS_PER_S,
        "episodes": {
            "start": [time(e.start) for e in episodes],
            "end": [time(e.end) for e in episodes],
            "events": [len(e.events) for e in episodes],
            "summary": [levels.episode_summary(e) for e in episodes],
        },
        "periods": {
            "day": [p.day.isoformat() for p in periods],
            "part": [p.part for p in periods],
            "start": [time(p.start) for p in periods],
            "end": [time(p.end) for p in periods],
            "events": [p.totals.total.count for p in periods],
            "time_s": [_seconds(p.totals.total) for p in periods],
            "summary": [levels.summary(p.totals) for p in periods],
            "activities": [
                {k: [t.count, _seconds(t)] for k, t in sorted(p.totals.activities.items())}
                for p in periods
            ],
            "objects": [
                {str(k): [t.count, _seconds(t)] for k, t in sorted(p.totals.objects.items())}
                for p in periods
            ],
        },
    }

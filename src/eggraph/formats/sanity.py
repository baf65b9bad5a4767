"""Checks every loaded graph passes, so a bad value fails at load and never in a later command.

A file can hold values no record check rejects yet nothing downstream can use: a time of 10^30
ns (JSON integers are unbounded) loads, and ``egg ask`` then fails in ``timedelta`` with an
``OverflowError``; an ``Infinity`` position (Python's JSON reads it) turns distances into NaN.
Times must fit a signed 64-bit count of ns (years 1677–2262, what ROS and numpy's datetime64 use)
and every coordinate must be finite.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from pathlib import Path

from eggraph.clock import MAX_NS, MIN_NS
from eggraph.errors import FormatError
from eggraph.graph import EventGroundingGraph


def check_loaded(graph: EventGroundingGraph, file: str | Path | None = None) -> None:
    """Raise ``FormatError`` naming the record of the first out-of-range time or non-finite number.

    One pass over the records: a few hundred ms at 10^6 events, next to seconds of parsing.
    """
    for event in graph.events.values():
        _times(file, f"events[id={event.id}]", (event.start, event.end))
        _times(file, f"events[id={event.id}].poses", (p.t for p in event.poses))
        if event.position is not None:
            _finite(file, f"events[id={event.id}].position", event.position)
        for pose in event.poses:
            _finite(file, f"events[id={event.id}].poses", pose.camera.position)
    for obj in graph.objects.values():
        where = f"objects[{obj.name!r}]"
        _times(file, f"{where}.positions", (s.t for s in obj.positions))
        _times(file, f"{where}.states", (s.t for s in obj.states))
        for sample in obj.positions:
            _finite(file, f"{where}.positions", sample.position)
    for room in graph.rooms.values():
        _finite(file, f"rooms[{room.name!r}].position", room.position)
        if room.bounds is not None:
            _finite(file, f"rooms[{room.name!r}].bounds", (*room.bounds[0], *room.bounds[1]))
    for edge in graph.spatial_edges.values():
        ends = (edge.start,) if edge.end is None else (edge.start, edge.end)
        _times(file, f"spatial_edges[id={edge.id}]", ends)


def _times(file: str | Path | None, where: str, times: Iterable[int]) -> None:
    for t in times:
        if not MIN_NS <= t <= MAX_NS:
            raise FormatError(
                f"time {t} ns is outside the 64-bit range (years 1677-2262)", file=file, field=where
            )


def _finite(file: str | Path | None, where: str, values: Iterable[float]) -> None:
    for v in values:
        if not math.isfinite(v):
            raise FormatError(f"non-finite coordinate {v}", file=file, field=where)

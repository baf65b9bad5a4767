"""Checks a loaded graph passes, so a bad value fails at load and never in a later command.

The native reader checks its columns as it converts them (``native._check_range``); this
walks the records of a graph read otherwise (the reference format) or built by a caller.

A file can hold values no record check rejects yet nothing downstream can use: a time of 10^30
ns (JSON integers are unbounded) loads, and ``egg ask`` then fails in ``timedelta`` with an
``OverflowError``; an ``Infinity`` position (Python's JSON reads it) turns distances into NaN.
Times must fit a signed 64-bit count of ns (years 1677–2262, what ROS and numpy's datetime64 use)
and every coordinate must be finite.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from itertools import chain
from operator import attrgetter
from pathlib import Path

from eggraph.clock import MAX_NS, MIN_NS
from eggraph.errors import FormatError
from eggraph.graph import EventGroundingGraph


def check_loaded(graph: EventGroundingGraph, file: str | Path | None = None) -> None:
    """Raise ``FormatError`` naming the record of the first out-of-range time or non-finite number.

    A fast pass first: the extreme times and the sum of all coordinates (finite exactly when
    every coordinate is, short of sums past 10^308), through ``map`` and ``attrgetter`` rather
    than a Python loop; only a graph that fails it is walked record by record for the message.
    """
    if not _looks_bad(graph):
        return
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


_T = attrgetter("t")
_POSITION = attrgetter("position")


def _looks_bad(graph: EventGroundingGraph) -> bool:
    """Return whether some time is outside 64 bits or some coordinate is not finite (fast)."""
    events = graph.events.values()
    objects = graph.objects.values()
    edges = graph.spatial_edges.values()
    poses = list(chain.from_iterable(map(attrgetter("poses"), events)))
    samples = list(chain.from_iterable(map(attrgetter("positions"), objects)))
    states = chain.from_iterable(map(attrgetter("states"), objects))
    ends = [e for e in map(attrgetter("end"), edges) if e is not None]
    times = list(
        chain(
            map(attrgetter("start"), events),
            map(attrgetter("end"), events),
            map(_T, poses),
            map(_T, samples),
            map(_T, states),
            map(attrgetter("start"), edges),
            ends,
        )
    )
    if times and (min(times) < MIN_NS or max(times) > MAX_NS):
        return True
    positions = [p for p in map(_POSITION, events) if p is not None]
    coordinates = chain(
        chain.from_iterable(positions),
        chain.from_iterable(map(_POSITION, map(attrgetter("camera"), poses))),
        chain.from_iterable(map(_POSITION, samples)),
        chain.from_iterable(map(_POSITION, graph.rooms.values())),
        chain.from_iterable(
            (*r.bounds[0], *r.bounds[1]) for r in graph.rooms.values() if r.bounds is not None
        ),
    )
    return not math.isfinite(sum(coordinates))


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

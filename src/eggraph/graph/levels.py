"""Levels above the events: event links, episodes, and day and part-of-day periods.

The paper names the limitation (§VII): "the lack of connectivity between the recorded events",
so that the agent "has to infer from scattered events and form implicit links based on the
timestamps", and suggests "a hierarchical structure in the time domain, such as having summaries
of multiple events". Over a year (10^5 events) a question like "which mug did I use most
often?" otherwise either lists every event or misses most. This module derives three levels from the events, in the graph layer, so that
pruning (``eggraph.prune.levels``) and both reasoners can start from them and drill down:

- **event links**: the previous and next event of the same object (``Levels.next_event``,
  ``previous_event``) — the object's own timeline, "what happened to the mug after I made
  coffee". The graph already indexes each object's event edges; a link is a neighbour in that
  list sorted by start, sorted on first use per object, so links cost no memory per event;
- **episodes** (``Episode``): runs of events, in start order, in which each event starts within
  ``gap_s`` of the end of the run so far and shares an object or the room with it ("made coffee
  → drank it at the desk → washed the mug"). One episode is open at a time, so episodes are
  contiguous runs of the start order;
- **periods** (``Period``): each local calendar day of the scene timezone and its parts — night
  00–05, morning 05–12, afternoon 12–18, evening 18–24 — with an ``Aggregate``: how many events
  and how much time per activity, per object and per room. An event counts in the period its
  start falls in, with its whole duration.

An event's *activity* (``activity_key``) is the set of classes of the objects that played a
role in it ("coffee_machine+mug"), else its caption's first verb: captions of one activity are
worded many ways ("brews coffee into the mug", "fills the mug with coffee"), the objects it
needs are not. Summaries are composed deterministically from captions and aggregates
(``compose_summary``: "made coffee with the red mug (twice), sat at the desk working on the
laptop and washed the ceramic mug under the steel faucet").

Kept current: ``levels_of(graph)`` derives the levels once and registers a hook on the graph's
event-add path (``EventGroundingGraph.event_hooks``) that queues each new event; the next read
folds the queue — O(k) per event for its k edges (episode and part-of-day aggregates; a day's
aggregate is its parts' merged on read). An event that arrives out of start order costs an
O(log n) bisect and re-folds the episodes from the one it lands in (a suffix; aggregates only
add, so they need no re-fold). An event is folded at the first read after it was added, so its
edges are in place by then (the builder, the store and the readers add an event's edges right
after it). Deriving from scratch
and folding one event at a time give the same levels (tested).
"""

from __future__ import annotations

import re
from bisect import bisect_left, bisect_right
from collections.abc import Iterable
from dataclasses import dataclass, field
from datetime import date, datetime, timedelta
from functools import lru_cache
from typing import TYPE_CHECKING, TypeVar
from weakref import WeakKeyDictionary

from eggraph.clock import NS_PER_S, from_datetime, to_datetime, zone
from eggraph.errors import GraphError

if TYPE_CHECKING:
    from eggraph.graph.graph import EventGroundingGraph
    from eggraph.graph.model import EventNode

GAP_S = 1800.0
"""Default episode gap (s): a person's activities within half an hour, sharing an object or a
room, are one episode (coffee, then drinking it at the desk, then washing the mug)."""

PARTS: tuple[tuple[str, int, int], ...] = (
    ("night", 0, 5),
    ("morning", 5, 12),
    ("afternoon", 12, 18),
    ("evening", 18, 24),
)
"""The parts of a local day (name, first hour, end hour): a partition, so that each event counts
once. The question reader's ``PARTS_OF_DAY`` overlap ("night" runs from the evening on), which
suits reading windows, not counting."""

DAY = "day"
"""``Period.part`` of a whole day."""


@dataclass(slots=True)
class Tally:
    """How often and how long something happened: events, time (ns), first and last start.

    ``first_event`` is the id of the earliest event (start, then id) — the one whose caption a
    summary quotes, so that the choice depends on the events only, not on their arrival order.
    """

    count: int = 0
    time_ns: int = 0
    first: int = 0
    last: int = 0
    first_event: int = -1

    def add(self, event: EventNode) -> None:
        """Count ``event`` (a million calls a year of events: kept to plain comparisons)."""
        start = event.start
        if self.count == 0:
            self.first = self.last = start
            self.first_event = event.id
        else:
            if start < self.first or (start == self.first and event.id < self.first_event):
                self.first, self.first_event = start, event.id
            self.last = max(self.last, start)
        self.count += 1
        self.time_ns += event.end - start

    def merge(self, other: Tally) -> None:
        """Add ``other``'s events to this tally."""
        if other.count == 0:
            return
        if self.count == 0 or (other.first, other.first_event) < (self.first, self.first_event):
            self.first, self.first_event = other.first, other.first_event
        self.last = other.last if self.count == 0 else max(self.last, other.last)
        self.count += other.count
        self.time_ns += other.time_ns


@dataclass(slots=True)
class Aggregate:
    """Counts and time spent of a set of events: in total, per activity, object and room."""

    total: Tally = field(default_factory=Tally)
    activities: dict[str, Tally] = field(default_factory=dict)
    objects: dict[int, Tally] = field(default_factory=dict)
    rooms: dict[int, Tally] = field(default_factory=dict)
    used: dict[str, dict[int, int]] = field(default_factory=dict)
    """Per activity, how many of its events each object played a role in."""

    def add(self, event: EventNode, activity: str, objects: Iterable[int]) -> None:
        """Count ``event`` of ``activity`` with its role ``objects``."""
        self.total.add(event)
        _tally(self.activities, activity).add(event)
        used = self.used.get(activity)
        if used is None:
            used = self.used[activity] = {}
        for obj in objects:
            _tally(self.objects, obj).add(event)
            used[obj] = used.get(obj, 0) + 1
        if event.room is not None:
            _tally(self.rooms, event.room).add(event)

    def merge(self, other: Aggregate) -> None:
        """Add ``other``'s events (a disjoint set) to this aggregate."""
        self.total.merge(other.total)
        _merge_tallies(self.activities, other.activities)
        _merge_tallies(self.objects, other.objects)
        _merge_tallies(self.rooms, other.rooms)
        for activity, theirs in other.used.items():
            mine = self.used.setdefault(activity, {})
            for obj, n in theirs.items():
                mine[obj] = mine.get(obj, 0) + n


_K = TypeVar("_K")


def _tally(tallies: dict[_K, Tally], key: _K) -> Tally:
    found = tallies.get(key)
    if found is None:
        found = tallies[key] = Tally()
    return found


def _merge_tallies(mine: dict[_K, Tally], theirs: dict[_K, Tally]) -> None:
    for key, tally in theirs.items():
        _tally(mine, key).merge(tally)


@dataclass(slots=True)
class Episode:
    """A run of linked events: interval [start, end] (ns), its events in start order, their
    role objects and rooms."""

    id: int
    start: int
    end: int
    events: list[int]
    objects: set[int]
    rooms: set[int]


@dataclass(slots=True)
class Period:
    """A local day (``part == "day"``) or part of one: its interval [start, end) in ns and the
    aggregate of the events that start in it."""

    day: date
    part: str
    start: int
    end: int
    totals: Aggregate = field(default_factory=Aggregate)

    @property
    def label(self) -> str:
        """Return ``2025-07-21`` for a day, ``2025-07-21 morning`` for a part."""
        return self.day.isoformat() if self.part == DAY else f"{self.day.isoformat()} {self.part}"


def activity_key(graph: EventGroundingGraph, event: EventNode) -> str:
    """Return the activity of ``event``: its role objects' classes, sorted and joined by ``+``.

    Without role objects, the first verb of its caption (``"~answer"``), else ``"~"``.
    """
    objects = graph.objects
    classes = sorted({objects[o].object_class for o in role_objects(graph, event)})
    if classes:
        return "+".join(classes)
    phrase = activity_phrase(event.summary)
    return "~" + (phrase.split()[0] if phrase else "")


def role_objects(graph: EventGroundingGraph, event: EventNode) -> tuple[int, ...]:
    """Return the objects that play a role in ``event`` (a role edge may also reach a room)."""
    objects = graph.objects
    return tuple(e.node for e in event._edges if e.kind == "role" and e.node in objects)


class Levels:
    """Event links, episodes and periods of one graph, kept current as events are added.

    Make it with ``levels_of(graph)``, which keeps one per graph. ``gap_s`` is the episode gap.
    """

    def __init__(self, graph: EventGroundingGraph, *, gap_s: float = GAP_S) -> None:
        self.graph = graph
        self.gap_ns = int(gap_s * NS_PER_S)
        self._zone = zone(graph.timezone)
        self.episodes: list[Episode] = []
        self._episode_of: dict[int, int] = {}
        self._parts: dict[tuple[date, str], Period] = {}
        self._days: dict[date, Period] = {}
        self._last_part: Period | None = None  # the part the last counted event fell in
        self._keys: dict[tuple[int, ...], str] = {}  # role objects -> activity, computed once
        self._longest = 0  # the longest event's duration (ns), which ``totals`` needs
        self._timelines: dict[int, tuple[list[int], list[int]]] = {}  # object -> (ids, starts)
        self._frontier: tuple[int, int] | None = None  # (start, id) of the last folded event
        self._pending: list[int] = list(graph.events_in_order())
        graph.event_hooks.append(self._added)

    # -- keeping current ---------------------------------------------------------------------

    def _added(self, event: EventNode) -> None:
        """The graph's event hook: queue ``event`` for the next read (O(1))."""
        self._pending.append(event.id)

    def current(self) -> Levels:
        """Fold the queued events in; return self. Every read calls it."""
        if self._pending:
            pending, self._pending = self._pending, []
            events = self.graph.events
            pending.sort(key=lambda i: events[i].start)  # stable: ties keep the graph's order
            first = events[pending[0]]
            if self._frontier is not None and first.start < self._frontier[0]:
                self._refold_from(first.start, pending)
            else:
                for event_id in pending:
                    self._fold(events[event_id], count=True)
        return self

    def _refold_from(self, start: int, pending: list[int]) -> None:
        """Count ``pending`` and re-fold the episodes from the one an event at ``start`` joins.

        Episodes before it saw only earlier events, so they stand; from it on, every event is
        folded again in the graph's start order — what deriving from scratch would do.
        """
        events = self.graph.events
        for event_id in pending:
            self._count(events[event_id])
        starts = [e.start for e in self.episodes]
        k = max(0, bisect_right(starts, start) - 1)
        if k < len(self.episodes):
            dropped = self.episodes[k:]
            del self.episodes[k:]
            for episode in dropped:
                for event_id in episode.events:
                    del self._episode_of[event_id]
            since = min(dropped[0].start, start)  # before every episode: from the new one
        else:
            since = start
        self._frontier = None
        for event_id in self.graph.events_within(since, None):
            if event_id not in self._episode_of:
                self._fold(events[event_id], count=False)

    def _fold(self, event: EventNode, *, count: bool) -> None:
        """Add ``event`` (the latest in start order so far) to its episode, periods, timelines."""
        if count:
            self._count(event)
        objects = set(role_objects(self.graph, event))
        rooms = {event.room} if event.room is not None else set()
        last = self.episodes[-1] if self.episodes else None
        if (
            last is not None
            and event.start - last.end <= self.gap_ns
            and (not last.objects.isdisjoint(objects) or not last.rooms.isdisjoint(rooms))
        ):
            last.events.append(event.id)
            last.end = max(last.end, event.end)
            last.objects |= objects
            last.rooms |= rooms
        else:
            last = Episode(len(self.episodes), event.start, event.end, [event.id], objects, rooms)
            self.episodes.append(last)
        self._episode_of[event.id] = last.id
        self._frontier = (event.start, event.id)

    def _count(self, event: EventNode) -> None:
        """Add ``event`` to its part of day's aggregate and to its objects' timelines."""
        objects = role_objects(self.graph, event)
        activity = self._keys.get(objects)
        if activity is None or not objects:
            activity = activity_key(self.graph, event)
            self._keys[objects] = activity
        part = self._last_part
        if part is None or not part.start <= event.start < part.end:
            local = to_datetime(event.start, self.graph.timezone)
            part = self._part(local.date(), _part_of(local.hour))
            self._last_part = part
        part.totals.add(event, activity, objects)
        self._longest = max(self._longest, event.end - event.start)
        self._days.pop(part.day, None)

    def _part(self, day: date, part: str) -> Period:
        found = self._parts.get((day, part))
        if found is None:
            bounds = {name: (lo, hi) for name, lo, hi in PARTS}.get(part)
            if bounds is None:
                raise GraphError(f"unknown part of day {part!r}", field="part")
            found = Period(
                day, part, self._local_ns(day, bounds[0]), self._local_ns(day, bounds[1])
            )
            self._parts[(day, part)] = found
        return found

    # -- reading ------------------------------------------------------------------------------

    def period(self, day: date, part: str = DAY) -> Period:
        """Return the period of local ``day`` (or one ``part`` of it), empty if nothing happened.

        A day's aggregate is its parts' merged, made on first read after a change.
        """
        self.current()
        if part != DAY:
            return self._part(day, part)
        found = self._days.get(day)
        if found is None:
            found = Period(day, DAY, self._local_ns(day, 0), self._local_ns(day, 24))
            for name, _, _ in PARTS:
                piece = self._parts.get((day, name))
                if piece is not None:
                    found.totals.merge(piece.totals)
            self._days[day] = found
        return found

    def _local_ns(self, day: date, hour: int) -> int:
        # aware + timedelta is wall-clock arithmetic: hour 24 is the next day's midnight
        midnight = datetime(day.year, day.month, day.day, tzinfo=self._zone)
        return from_datetime(midnight + timedelta(hours=hour))

    def days(self) -> list[Period]:
        """Return every day with events, in date order."""
        self.current()
        dates = sorted({day for (day, _), p in self._parts.items() if p.totals.total.count})
        return [self.period(day) for day in dates]

    def periods_within(
        self, start: int | None, end: int | None, *, parts: bool = True
    ) -> list[Period]:
        """Return the periods with events that lie inside [start, end] (ns; None = unbounded).

        Parts when ``parts``, else whole days; in time order.
        """
        self.current()
        chosen = [p for p in self._parts.values() if p.totals.total.count] if parts else self.days()
        wanted = [
            p
            for p in chosen
            if (start is None or p.start >= start) and (end is None or p.end - 1 <= end)
        ]
        return sorted(wanted, key=lambda p: p.start)

    def totals(self, start: int | None, end: int | None) -> Aggregate:
        """Return the aggregate of the events with T ⊆ [start, end] (ns; None = unbounded) —
        F^T's rule (§IV-B), so it counts exactly the events of F^T(G, T_Q).

        The parts of days inside the window whose events cannot outlast it (a part ending at
        least the longest event's duration before ``end``) are read from their aggregates —
        O(periods); only the events around the window's two ends are counted one by one.
        """
        self.current()
        graph = self.graph
        longest = self._longest
        inside = [
            p for p in self.periods_within(start, end) if end is None or p.end - 1 + longest <= end
        ]
        result = Aggregate()
        for period in inside:
            result.merge(period.totals)
        # the events that start in [a, b] — before the first and after the last part read
        # whole — and lie inside the window
        starts = [(start, inside[0].start - 1), (inside[-1].end, end)] if inside else [(start, end)]
        for a, b in starts:
            if a is not None and b is not None and b < a:
                continue
            for event_id in graph.events_within(a, end):
                event = graph.events[event_id]
                if b is not None and event.start > b:
                    break
                result.add(event, activity_key(graph, event), role_objects(graph, event))
        return result

    def aggregate(self, event_ids: Iterable[int]) -> Aggregate:
        """Return the aggregate of any set of events (a pruned G_Q's), counted one by one."""
        graph = self.graph
        result = Aggregate()
        for event_id in event_ids:
            event = graph.events[event_id]
            result.add(event, activity_key(graph, event), role_objects(graph, event))
        return result

    def episode_of(self, event_id: int) -> Episode | None:
        """Return the episode ``event_id`` belongs to."""
        self.current()
        index = self._episode_of.get(event_id)
        return self.episodes[index] if index is not None else None

    def episodes_overlapping(self, start: int | None, end: int | None) -> list[Episode]:
        """Return the episodes whose interval meets [start, end] (ns; None = unbounded)."""
        self.current()
        episodes = self.episodes
        hi = len(episodes) if end is None else bisect_right([e.start for e in episodes], end)
        return [e for e in episodes[:hi] if start is None or e.end >= start]

    def timeline(self, object_id: int) -> list[int]:
        """Return the events of ``object_id`` (role edges) in start order: its chain of links.

        Sorted from the graph's node index on first use and again only when the object has had
        events added since (an object's edges are all role edges, so their count tells).
        """
        edges = self.graph.edges_of_node(object_id)
        cached = self._timelines.get(object_id)
        if cached is None or len(cached[0]) != len(edges):
            events = self.graph.events
            entries = sorted((events[e.event].start, e.event) for e in edges if e.kind == "role")
            cached = ([i for _, i in entries], [t for t, _ in entries])
            self._timelines[object_id] = cached
        return cached[0]

    def next_event(self, object_id: int, event_id: int) -> int | None:
        """Return the event of ``object_id`` right after ``event_id`` (the link forward)."""
        return self._neighbour(object_id, event_id, 1)

    def previous_event(self, object_id: int, event_id: int) -> int | None:
        """Return the event of ``object_id`` right before ``event_id`` (the link back)."""
        return self._neighbour(object_id, event_id, -1)

    def _neighbour(self, object_id: int, event_id: int, step: int) -> int | None:
        ids = self.timeline(object_id)
        starts = self._timelines[object_id][1]
        start = self.graph.events[event_id].start
        lo, hi = bisect_left(starts, start), bisect_right(starts, start)
        if event_id not in ids[lo:hi]:
            return None
        j = lo + ids[lo:hi].index(event_id) + step
        return ids[j] if 0 <= j < len(ids) else None

    def links(self, event_id: int) -> dict[int, tuple[int | None, int | None]]:
        """Return, per role object of ``event_id``, its (previous, next) event."""
        return {
            obj: (self.previous_event(obj, event_id), self.next_event(obj, event_id))
            for obj in role_objects(self.graph, self.graph.events[event_id])
        }

    # -- summaries ---------------------------------------------------------------------------

    def summary(self, aggregate: Aggregate, *, most: int = 6) -> str:
        """Return the summary of ``aggregate`` (``compose_summary`` over this graph)."""
        return compose_summary(self.graph, aggregate, most=most)

    def episode_summary(self, episode: Episode, *, most: int = 4) -> str:
        """Return what happened in ``episode``: ``compose_summary`` of its events."""
        return compose_summary(self.graph, self.aggregate(episode.events), most=most)


def compose_summary(graph: EventGroundingGraph, aggregate: Aggregate, *, most: int = 6) -> str:
    """Return a summary of what the aggregate's events did, deterministically.

    The ``most`` most frequent activities (ties: the earlier first), in the order they first
    happened, each as its earliest event's caption in the past tense with a count ("made coffee
    with the red mug (twice)"), then how many other activities there were:
    "made coffee with the red mug (twice), sat at the desk working on the laptop and washed the
    ceramic mug under the steel faucet". Empty aggregate: "nothing was observed".
    """
    if aggregate.total.count == 0:
        return "nothing was observed"
    ranked = sorted(aggregate.activities.values(), key=lambda t: (-t.count, t.first, t.first_event))
    chosen = sorted(ranked[:most], key=lambda t: (t.first, t.first_event))
    parts = [activity_phrase(graph.events[t.first_event].summary) + _times(t.count) for t in chosen]
    rest = len(ranked) - len(chosen)
    if rest:
        parts.append(f"{rest} other activit{'y' if rest == 1 else 'ies'}")
    return parts[0] if len(parts) == 1 else ", ".join(parts[:-1]) + " and " + parts[-1]


def _times(count: int) -> str:
    return "" if count == 1 else " (twice)" if count == 2 else f" ({count} times)"


_SUBJECT = re.compile(r"\b(?:the person|a person|someone|the user|somebody|he|she|they|i)\s+", re.I)
_PREPOSITIONS = frozenset(
    [
        "with",
        "at",
        "on",
        "in",
        "into",
        "onto",
        "under",
        "from",
        "to",
        "for",
        "using",
        "by",
        "near",
        "beside",
        "inside",
        "while",
    ]
)


@lru_cache(maxsize=4096)
def activity_phrase(caption: str) -> str:
    """Return the caption's activity as a short past-tense phrase, deterministically.

    "Someone opens the aluminium notebook computer on the desk and types for a while." →
    "opened the aluminium notebook computer on the desk". The phrase starts at the verb after
    the subject ("the person", "someone", ...; else the caption's start), its verbs in -s (the
    first, and one after "and") go to the past, and it ends before the second preposition or a
    comma: what was done and to what, without every place.
    """
    from lemminflect import getInflection, getLemma

    text = caption.strip().rstrip(".!").strip()
    found = _SUBJECT.search(text)
    words = text[found.end() :].split() if found else text.split()
    kept: list[str] = []
    prepositions = 0
    for i, word in enumerate(words):
        bare = word.strip(",;").lower()
        if bare in _PREPOSITIONS and i > 0:
            prepositions += 1
            if prepositions == 2:
                break
        if i == 0 or (kept and kept[-1] in ("and", "then") and bare.endswith("s")):
            lemma = getLemma(bare, upos="VERB")
            past = getInflection(lemma[0], tag="VBD") if lemma and lemma[0] != bare else ()
            bare = past[0] if past else bare
        kept.append(bare)
        if word.endswith((",", ";")):
            break
    while kept and kept[-1] in ("and", "then"):
        kept.pop()
    return " ".join(kept)


def _part_of(hour: int) -> str:
    return next(name for name, lo, hi in PARTS if lo <= hour < hi)


_LEVELS: WeakKeyDictionary[EventGroundingGraph, Levels] = WeakKeyDictionary()


def levels_of(graph: EventGroundingGraph) -> Levels:
    """Return the levels of ``graph``, derived on first use and kept current after that."""
    found = _LEVELS.get(graph)
    if found is None:
        found = _LEVELS[graph] = Levels(graph)
    return found.current()

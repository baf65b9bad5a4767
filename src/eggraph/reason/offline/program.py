"""Question programs: what the offline reasoner runs, as data a person can read.

A question is read once (``intent.Analysis``) and compiled here into a small typed program, in
the shape visual-reasoning benchmarks settled on (CLEVR's functional programs, CLEVRER's event
filters and orders, STAR's stored programs): a tree of modules, each a function of the graph
and its inputs —

- ``Scan``: the events of G_Q that satisfy a clause: an activity (concepts read from the
  question, matched against summaries s_T and roles d^i_T), objects, rooms, a time window or an
  instant (§IV-B's F^T, F^L, F^O, F^E inputs, as I_Q);
- ``Relate``: the events of one scan before, after or during those of another (the anchor),
  immediately or not, against every anchor occasion or only the first or last;
- ``Choose``: one occasion of a set: the n-th, the first, the last, the longest, the best match;
- ``Target``: the object the question is about (a mention grounded to object ids);
- ``Query``: what the answer projects out of its inputs — existence, a count, objects, a room,
  a place, a time, an interval, a duration, a state, an appearance, an activity, a history —
  with its modifiers (quantifier, negation, total, the role of a stranded preposition).

``str(program)`` prints the tree (``egg ask --explain``); the answerer evaluates it node by node
(``answerer._Solver``: ``solve`` runs the query's projection, which evaluates the event node
through ``events``, a ``Choose`` through ``pick_event`` and the target through ``one_object``)
and records each node's result ids in a trace, so an answer can be followed from the question
to the records it rests on.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from eggraph.clock import format_wall
from eggraph.reason.offline.intent import Analysis, Clause, Focus, Mention
from eggraph.reason.offline.selection import best_rooms, constraint_rooms, room_is_predicate


@dataclass(frozen=True)
class Scan:
    """The events satisfying a clause (activity, objects, rooms, window, instant)."""

    activity: tuple[str, ...] = ()
    objects: tuple[str, ...] = ()
    rooms: tuple[str, ...] = ()
    window: str | None = None
    at: str | None = None
    light: bool = False
    missing: tuple[str, ...] = ()
    ignored: tuple[str, ...] = ()
    span: tuple[int | None, int | None] | None = field(default=None, repr=False, compare=False)
    """The window in ns (either side None = open), as the planner's T_Q reads it."""
    point: int | None = field(default=None, repr=False, compare=False)
    """The instant asked about, in ns: T_Q is widened around it by the longest event."""
    room_ids: frozenset[int] = field(default=frozenset(), repr=False, compare=False)
    """The rooms that restrict the scan's events: the planner's L_Q."""

    @property
    def empty(self) -> bool:
        """Return whether the scan restricts nothing (every event of G_Q)."""
        return not (
            self.activity or self.objects or self.rooms or self.window or self.at or self.light
        )

    def __str__(self) -> str:
        args = []
        if self.activity:
            args.append("activity=" + "+".join(repr(c) for c in self.activity))
        elif self.light:
            args.append("activity=any")
        if self.objects:
            args.append("objects=" + "|".join(repr(o) for o in self.objects))
        if self.rooms:
            args.append("rooms=" + "|".join(repr(r) for r in self.rooms))
        if self.window:
            args.append(f"window={self.window}")
        if self.at:
            args.append(f"at={self.at}")
        if self.missing:
            args.append("missing=" + "|".join(repr(m) for m in self.missing))
        if self.ignored:
            args.append("ignored=" + "|".join(repr(w) for w in self.ignored))
        return f"scan({', '.join(args)})"


@dataclass(frozen=True)
class Relate:
    """The events of ``events`` before/after/during the occasions of ``anchor``, or between
    an occasion of ``anchor`` and the next of ``until`` (without ``until``: between the last two
    occasions of ``anchor``, "between my two phone calls")."""

    relation: str
    events: Scan
    anchor: Scan
    immediate: bool = False
    anchors: str = "last"  # which anchor occasions count: "all", "first", "last", "nth N"
    until: Scan | None = None  # "between <anchor> and <until>"

    def __str__(self) -> str:
        how = f"{'immediately ' if self.immediate else ''}{self.relation}"
        until = f", until={self.until}" if self.until is not None else ""
        return f"relate({how}, {self.events}, anchor={self.anchor}{until}, anchors={self.anchors})"


@dataclass(frozen=True)
class Choose:
    """One occasion of ``source``: "nth 2", "nth -1", "first", "last", "longest", ..."""

    how: str
    source: Scan | Relate

    def __str__(self) -> str:
        return f"choose({self.how}, {self.source})"


@dataclass(frozen=True)
class Target:
    """The object the question is about: a mention and how many objects it grounds to."""

    mention: str
    candidates: int
    generic: bool = False

    def __str__(self) -> str:
        if self.generic:
            return f"target(any {self.mention!r})"
        return (
            f"target({self.mention!r}, {self.candidates} candidate{'s' * (self.candidates != 1)})"
        )


@dataclass(frozen=True)
class Query:
    """The projection that makes the answer: ``kind`` (a ``Focus`` value) over its inputs."""

    kind: str
    modality: str
    events: Scan | Relate | Choose | None = None
    target: Target | None = None
    modifiers: tuple[str, ...] = ()

    def __str__(self) -> str:
        shown = [
            self.target,
            None if isinstance(self.events, Scan) and self.events.empty else self.events,
        ]
        args = [str(x) for x in shown if x is not None]
        args += list(self.modifiers)
        return f"{self.kind}({', '.join(args)}) -> {self.modality}"


@dataclass(frozen=True)
class Program:
    """A compiled question: its root ``Query`` (and, through it, every other node)."""

    root: Query

    def __str__(self) -> str:
        return str(self.root)

    @property
    def source(self) -> Scan | Relate | None:
        """Return the program's event node below any ``Choose``."""
        node = self.root.events
        return node.source if isinstance(node, Choose) else node

    @property
    def main(self) -> Scan | None:
        """Return the scan of the main clause (below any ``Relate`` and ``Choose``)."""
        node = self.source
        return node.events if isinstance(node, Relate) else node


def compile_program(a: Analysis, tz: str) -> Program:
    """Return the program of a read question ``a`` (times printed in zone ``tz``)."""
    main = _scan(a.main, a, tz)
    source: Scan | Relate = main
    if a.relation is not None and a.anchor is not None:
        anchors = (
            "all"
            if a.focus.value in ("yesno", "count") and not a.immediate
            else ("first" if a.order == "first" and not a.immediate else "last")
        )
        if a.focus.value == "yesno" and a.relation == "before" and not a.immediate:
            anchors = "first"  # "did I X before Y?": before Y first happened
        until = _scan(a.anchor2, a, tz, anchor=True) if a.anchor2 is not None else None
        if a.relation == "between":
            anchors = "pair"
        elif a.relation == "whenever":
            anchors = "all"
        elif a.anchor_nth is not None:
            anchors = f"nth {a.anchor_nth}"
        source = Relate(
            a.relation, main, _scan(a.anchor, a, tz, anchor=True), a.immediate, anchors, until
        )
    how = _choice(a)
    events: Scan | Relate | Choose = Choose(how, source) if how is not None else source
    target = None
    if a.target is not None:
        target = Target(a.target.text, len(a.target.candidates), a.target.generic)
    modifiers = _modifiers(a) + _moment_modifier(a, tz)
    return Program(Query(a.focus.value, a.modality.value, events, target, modifiers))


def _scan(clause: Clause, a: Analysis, tz: str, *, anchor: bool = False) -> Scan:
    time = a.anchor_time if anchor else a.time
    window = at = None
    span = None
    point = None
    if time is not None:
        if time.start is not None or time.end is not None:
            span = (time.start, time.end)
        point = time.point
        if time.start is not None or time.end is not None:
            lo = format_wall(time.start, tz) if time.start is not None else "start"
            hi = format_wall(time.end, tz) if time.end is not None else "now"
            window = f"{lo}..{hi}"
        elif time.ever:
            window = "ever"
        if time.point is not None and (anchor or (time.start is None and a.focus in _AT_EVENT)):
            at = format_wall(time.point, tz)
    rooms = (best_rooms(clause.rooms) if clause.rooms else set()) if anchor else constraint_rooms(a)
    return Scan(
        activity=tuple(c.text for c in clause.concepts),
        objects=tuple(m.text for m in clause.mentions if not m.generic and not _is_target(m, a)),
        rooms=tuple(clause.room_words) if rooms else (),
        window=window,
        at=at,
        light=clause.light,
        missing=tuple(clause.missing),
        ignored=tuple(clause.ignored),
        span=span,
        point=point,
        room_ids=frozenset(rooms),
    )


_AT_EVENT = frozenset(
    [Focus.ACTIVITY, Focus.OBJECT, Focus.ROOM, Focus.YESNO, Focus.INTERVAL, Focus.DURATION]
)
"""Foci whose instant picks the event in progress then; the others read the state at it."""


def _is_target(mention: Mention, a: Analysis) -> bool:
    return a.target is not None and mention is a.target


def _choice(a: Analysis) -> str | None:
    if a.rank is not None and a.rank_by == "duration":
        return "longest" if a.rank == "most" else "shortest"
    if a.nth is not None:
        return f"nth {a.nth}"
    return a.order


def _modifiers(a: Analysis) -> tuple[str, ...]:
    out = []
    if a.main.rooms and room_is_predicate(a):
        out.append("in_room=" + "|".join(repr(w) for w in a.main.room_words))
    if a.rank is not None and a.rank_by == "count":
        out.append(f"rank={a.rank} often")
    if a.every:
        out.append(f"every={a.every}")
    if a.negated:
        out.append("negated")
    if a.total:
        out.append("total")
    if a.seen:
        out.append("seen")
    if a.state:
        out.append(f"state={a.state!r}")
    if a.change:
        out.append(f"became={a.change!r}")
    if a.stranded:
        out.append(f"role={a.stranded!r}")
    if a.focus.value == "count" and a.count_of != "objects":
        out.append(f"count_of={a.count_of}")
    if a.focus.value in ("time", "interval") and a.endpoint != "start":
        out.append(f"endpoint={a.endpoint}")
    return tuple(out)


def _moment_modifier(a: Analysis, tz: str) -> tuple[str, ...]:
    """Return the instant a projection reads the state at ("where was X at 15:30"), if any."""
    if a.time.point is not None and a.focus not in _AT_EVENT:
        return (f"at={format_wall(a.time.point, tz)}",)
    return ()

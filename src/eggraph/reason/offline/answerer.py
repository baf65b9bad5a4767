"""``OfflineAnswerer``: answers a question by executing it as graph operations over G_Q (§V-B).

The paper's third phase serializes G_Q and asks an LLM; its failure analysis (§VI-D) finds most
errors there — misread questions and hallucinated nodes or edges. This answerer instead runs the
question's intent as queries: the events of G_Q that satisfy the question's clause (window, rooms,
activity, objects, anchor), then the operation the focus names — exists, count, which/list,
first/last, most/least frequent or longest, before/after/immediately after, duration, location at
a time, last seen, appearance (the object's caption I^i), state, what happened to an object.
Every value it returns is read from a node or edge that exists, and the answer lists their ids.

G_Q holds the events and the objects linked to them. Questions about where an object is, or
what a room contains, also read the spatial layer (rooms, spatial edges E^S, position histories
V^i) of the objects the question named: F^O and F^T keep only objects that took part in an
event (§IV-B), and an object that has not been touched is still in its room.
"""

from __future__ import annotations

import math
import re
from bisect import bisect_left, bisect_right
from collections import Counter
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field, replace
from typing import Any, TypeVar

from eggraph.clock import NS_PER_S, format_wall
from eggraph.graph import EventGroundingGraph, EventNode, ObjectNode, SpatialEdge, View
from eggraph.reason.base import Answer, Modality, unknown_value
from eggraph.reason.offline.engine import OfflineEngine
from eggraph.reason.offline.grounding import Concept, GraphIndex
from eggraph.reason.offline.intent import MOTION, Analysis, Focus
from eggraph.reason.offline.lexicon import (
    COLOURS,
    DEVICE_VERBS,
    MATERIALS,
    PARTICLES,
    PATTERNS,
    STATE_WORDS,
)
from eggraph.reason.offline.program import Choose, Program, Relate, Scan, compile_program
from eggraph.reason.offline.selection import (
    anchor_events,
    asked_rooms,
    best_candidates,
    clause_events,
    involves,
    process_only,
    role_objects,
    room_is_predicate,
)
from eggraph.reason.offline.summaries import period_summary


@dataclass
class _Result:
    """An answer under construction: a value per modality family plus its evidence."""

    text: str | None = None
    boolean: bool | None = None
    nodes: list[str] | None = None
    time: int | None = None
    interval: tuple[int, int] | None = None
    duration: float | None = None
    position: tuple[float, float, float] | None = None
    confidence: float = 1.0
    nodes_used: list[int] = field(default_factory=list)
    edges_used: list[int] = field(default_factory=list)
    because: str = ""


class _UnanswerableError(Exception):
    """Raised inside the answerer to return the modality's unknown value with a reason."""


class OfflineAnswerer:
    """An ``Answerer`` that executes the question over G_Q; zero LLM tokens.

    Args:
        engine: the shared engine; give the planner the same one to read each question once.
    """

    def __init__(self, engine: OfflineEngine | None = None) -> None:
        self.engine = engine or OfflineEngine()

    def answer(self, question: str, modality: Modality, view: View, now: int) -> Answer:
        """Return the answer to ``question`` in ``modality`` over G_Q = ``view`` at ``now`` (ns)."""
        graph = view.graph
        read = self.engine.analysis(graph, question, now)
        analysis = coerce_focus(read, modality)
        index = self.engine.index(graph)
        if analysis.vacuous:
            return Answer.unknown(modality, "the question names nothing the graph could answer")
        program = compile_program(analysis, graph.timezone)
        summary = period_summary(program, view, modality)  # "what did I do yesterday?"
        if summary is not None:
            return summary
        solver = _Solver(analysis, program, view, index, now, modality)
        try:
            result = solver.solve()
        except _UnanswerableError as reason:
            return replace(
                Answer.unknown(modality, str(reason)),
                program=str(program),
                trace=tuple(solver.trace),
            )
        result.confidence = min(result.confidence, solver.match_cap)
        if isinstance(program.source, Relate):
            # the answer rests on two matches, the anchor's and its own, and on their order
            result.confidence = min(result.confidence, _RELATED)
        if (
            modality is Modality.TEXT
            and analysis.focus is Focus.OBJECT
            and (analysis.target is None or analysis.target.generic)
        ):
            # "what was shown on the slides?", "which client?": object names are a guess at
            # what a free-text question wants
            result.confidence = min(result.confidence, _DESCRIBED)
        if analysis.focus is not read.focus:
            result.confidence *= _COERCED
        if _ASKS_WHO.match(question):
            # the graph has no person nodes: a "who" can only be guessed from caption text
            result.confidence = min(result.confidence, _WHO)
            result.because += "; the graph records no people, so who it was is a guess"
        if analysis.spelled:
            result.because += "; read " + ", ".join(f"'{a}' as '{b}'" for a, b in analysis.spelled)
        if analysis.ignored:
            # each word the graph could not ground is something the answer may have missed
            result.confidence = min(
                result.confidence * _IGNORED_COST ** len(analysis.ignored), _IGNORED_CAP
            )
            result.because += "; set aside, matching nothing: " + ", ".join(
                f"'{w}'" for w in analysis.ignored
            )
        return replace(
            _render(result, modality, analysis, graph),
            program=str(program),
            trace=tuple(solver.trace),
        )


_T = TypeVar("_T")

_BEING_SOMEWHERE = frozenset(
    [
        "be",
        "lie",
        "sit",
        "stand",
        "rest",
        "store",
        "keep",
        "stay",
        "remain",
        "leave",
        "place",
        "put",
        "hold",
        "contain",
        "find",
        "inside",
        "currently",
        "atop",
        "top",
    ]
)
"""Verbs (and words) that only say a thing is somewhere: "what is lying on the table?"."""

_STATE_ALIASES = {"running": "on", "shut": "closed", "lit": "on", "opened": "open"}
"""State words that name the same state as a device log's "on" / "closed"."""

_STEP_GAP_NS = 120 * NS_PER_S
"""Consecutive matching events at most this far apart are steps of one activity."""
_PROCESS_REACH_NS = 3600 * NS_PER_S
"""How far around an anchor the steps of a process over a thing are looked for."""

_FEW = 3
"""More objects than this answering a question about one role is a list, not an answer."""
_DESTINATIONS = frozenset(["in", "into", "inside", "on", "onto", "to"])
"""Stranded prepositions of where a thing went: "what did the tube end up in?"."""
_ABSENCE = 0.75
"""Confidence of a "no" that rests on no matching event having been observed."""
_LEAVING = frozenset(["leave", "exit", "out"])
"""Words of an object leaving a room: "has the mug ever left the coffee room?"."""
_PRESENT_FROM_EVENTS = 0.6
"""A present state ("is it closed now?") answered from past events, for want of a state log."""
_WORKING = frozenset(["running", "on", "working", "going"])
"""States asked about that any working state of a device log satisfies ("is it running?")."""
_ACTIVE = "<working>"
"""The wanted state of a device working: any state of its log but the idle ones."""
_IDLE_STATES = frozenset(
    [
        "off",
        "idle",
        "closed",
        "standby",
        "stopped",
        "done",
        "finished",
        "paused",
        "ready",
        "unplugged",
    ]
)
_ROOMS_LIST = re.compile(r"\b(?:which|what|all the|list the)\s+rooms\b")
"""A question for every room a thing has been in ("which rooms has the drill been in?")."""
_ROOM_FOR_PLACE = 0.6
"""A yes/no about a place answered only from the room it is in: the place was not checked."""
_COUNTED = 0.7
"""Confidence of a count of occasions: one differently worded caption changes it."""
_DESCRIBED = 0.6
"""Confidence of an object list read off descriptions alone, with no event behind it."""
_ONE_OF_MANY = 0.7
"""Confidence of one event's time or length when several match and the question picks none."""
_COERCED = 0.7
"""Confidence kept when the requested modality overrode what the wording asked for."""

_ASKS_WHO = re.compile(r"\W*(?:\w+\W+){0,4}?(?:who|whom|whose)\b", re.IGNORECASE)
_WHO = 0.4
"""Confidence cap of an answer to "who ...?": people are not nodes of the graph (§III)."""

FULL_MATCH = 0.85
"""Match score from which an event's description counts as matched in full (a synonym scores
0.85). Below it — a fuzzy match, a caption missing one of a long description's concepts
(``grounding.PARTIAL``) — the best score caps the answer's confidence."""

_RESTING = frozenset(["on", "in", "inside", "under"])
_RESTS_ON = re.compile(r"\b(?:on|in|inside|under)\s*(?:,|\band\b)")
"""A resting preposition left without its object before a second clause: "what is the book on,
and in which room?"."""

_IGNORED_COST = 0.85
"""Confidence kept per question word that matched nothing in the graph and was set aside."""
_IGNORED_CAP = 0.75
"""At most this with any word set aside: part of the question went unread (over the blind
audits, such answers at 0.85 were right 69 % of the time)."""
_RELATED = 0.75
"""At most this for an answer related to another event ("right after I made tea"): the
anchor's match, the clause's and their order must all hold (right 69 % of the time at ≥ 0.8
over the blind audits)."""

_SCORE_TIER = 0.3
"""Events matching this much worse than the best match are not the occasion asked about."""

_FOCI_OF: dict[Modality, tuple[Focus, ...]] = {
    Modality.BINARY: (Focus.YESNO,),
    Modality.NODE: (Focus.OBJECT, Focus.APPEARANCE),
    Modality.TIME_POINT: (Focus.TIME, Focus.INTERVAL),
    Modality.TIME_INTERVAL: (Focus.INTERVAL, Focus.TIME),
    Modality.DURATION: (Focus.DURATION, Focus.SINCE),
    Modality.POSITION: (Focus.LOCATION, Focus.ROOM),
}


def coerce_focus(a: Analysis, modality: Modality) -> Analysis:
    """Return the analysis with a focus that can produce ``modality``'s value.

    The requested modality is part of the question ("give the coordinates ..." asked for a
    position): when the wording suggested another focus, the modality decides.
    """
    allowed = _FOCI_OF.get(modality)
    if allowed is None or a.focus in allowed:
        return a
    focus = allowed[0]
    if modality is Modality.POSITION and (a.target is None or a.target.generic):
        focus = Focus.ROOM
    if modality is Modality.DURATION and a.focus is Focus.TIME and "ago" in a.question.lower():
        focus = Focus.SINCE
    return replace(a, focus=focus, modality=modality)


# -- solving -----------------------------------------------------------------------------------


class _Solver:
    """Evaluates a question ``Program`` over G_Q: each node's module is a method below.

    ``solve`` runs the root ``Query``'s projection (``yesno``, ``count``, ``objects``, ...);
    a projection that needs events evaluates the program's event node (``events``: a ``Scan``,
    or a ``Relate`` of two scans) and, for one occasion, its ``Choose`` (``pick_event``). Each
    evaluation appends a line with its result ids to ``trace``.
    """

    def __init__(
        self,
        a: Analysis,
        program: Program,
        view: View,
        index: GraphIndex,
        now: int,
        modality: Modality,
    ) -> None:
        self.a = a
        self.program = program
        self.trace: list[str] = []
        self.match_cap = 1.0
        self._events: list[EventNode] | None = None
        self.view = view
        self.index = index
        self.graph = index.graph
        self.tz = self.graph.timezone
        self.now = now
        self.modality = modality
        self.predicate_rooms = room_is_predicate(a)

    # The instant the question is about: an explicit one, the end of its window, or now.
    def moment(self) -> int:
        t = self.a.time
        if t.point is not None:
            return t.point
        if t.end is not None:
            return min(t.end, self.now)
        return self.now

    def _asked_moment(self) -> int:
        """Return now for a question in the present tense with no time of its own ("is it
        still on the desk?"), else its moment."""
        return self.now if self.a.present and self.a.time.point is None else self.moment()

    def _running_verb(self) -> bool:
        """Return whether the main clause's verb only says a device worked ("how long did the
        dishwasher run?", "how many times was the kettle boiled?"): its state log answers."""
        concepts = self.a.main.concepts
        return any(c.alternatives[0][0] & DEVICE_VERBS for c in concepts) and all(
            c.alternatives[0][0] <= DEVICE_VERBS | PARTICLES for c in concepts
        )

    def _wanted_state(self) -> str | None:
        """Return the state a question asks about: the one it names ("open", "on"), or any
        working state for a verb of a device working ("run"), or None."""
        if self.a.state is not None:
            return _STATE_ALIASES.get(self.a.state, self.a.state)
        return _ACTIVE if self._running_verb() else None

    def _motion_only(self) -> bool:
        """Return whether the main clause's words only say a thing moved or came ("come",
        "end up"): where from is then where it was before its last move."""
        return all(c.alternatives[0][0] <= MOTION | PARTICLES for c in self.a.main.concepts)

    def _only_the_state(self) -> bool:
        """Return whether the main clause's words only name the state asked about ("open",
        "left on"), so that the object's state log answers, not its events."""
        words = STATE_WORDS | _BEING_SOMEWHERE | DEVICE_VERBS | {"still", "switch", "turn"}
        return all(c.alternatives[0][0] <= words for c in self.a.main.concepts)

    def _only_being_somewhere(self) -> bool:
        """Return whether the main clause's words say only that something is somewhere ("lie",
        "sit", "store"): a question about the spatial layer, not about events."""
        return all(c.alternatives[0][0] <= _BEING_SOMEWHERE for c in self.a.main.concepts)

    def window(self) -> tuple[int | None, int | None] | None:
        t = self.a.time
        if t.start is None and t.end is None:
            return None
        return t.start, t.end

    # -- events satisfying the question --------------------------------------------------------

    def events(self) -> list[EventNode]:
        """Evaluate the program's event node: a ``Scan`` of the main clause, related to the
        anchor's scan when the program holds a ``Relate``. Evaluated once, then cached."""
        if self._events is None:
            node = self.program.root.events
            if isinstance(node, Choose):
                node = node.source
            if isinstance(node, Relate):
                events = self._relate(self.scan(node.events), node)
                self.trace.append(f"{node} -> events {_ids(events)}")
            else:
                events = self.scan(node) if node is not None else []
            self._events = events
        return self._events

    def scan(self, node: Scan | None) -> list[EventNode]:
        """Evaluate a ``Scan`` of the main clause: the matching events of G_Q up to now."""
        a = self.a
        scores = clause_events(
            a.main,
            self.view,
            self.index,
            rooms=not self.predicate_rooms,
            window=self.window(),
            target=a.target,
        )
        scores = {e: v for e, v in scores.items() if self.graph.events[e].start <= self.now}
        if a.main.concepts and scores:
            # a paraphrase that only repeats a named object is weak evidence beside an exact word
            floor = max(scores.values()) - _SCORE_TIER
            scores = {e: v for e, v in scores.items() if v >= floor}
        events = sorted((self.graph.events[e] for e in scores), key=lambda e: (e.start, e.id))
        if (
            a.time.point is not None
            and a.time.start is None
            and a.focus
            in (
                Focus.ACTIVITY,
                Focus.OBJECT,
                Focus.ROOM,
                Focus.YESNO,
                Focus.INTERVAL,
                Focus.DURATION,
            )
        ):
            at = [e for e in events if e.start <= a.time.point <= e.end]
            if not at and events:
                nearest = min(events, key=lambda e: _gap(e, a.time.point or 0))
                if _gap(nearest, a.time.point) <= 10 * 60 * NS_PER_S:
                    at = [nearest]
            events = at
        self.scores = scores
        self.trace.append(f"{node} -> events {_ids(events)}")
        if a.main.concepts and events:
            # a description matched only in part caps what can be promised about it
            best = max(scores.get(e.id, 0.0) for e in events)
            self.match_cap = 1.0 if best >= FULL_MATCH else best
        return events

    def _relate(self, events: list[EventNode], node: Relate) -> list[EventNode]:
        """Evaluate a ``Relate``: keep the events before/after/during the anchor occasions."""
        anchors = self._anchored()
        if not anchors:
            raise _UnanswerableError(
                "the event the question refers to (before/after/while) is not in the graph"
            )
        self.anchor_ids = [e.id for e in anchors]
        self.trace.append(f"{node.anchor} -> anchor events {_ids(anchors)}")
        if node.relation == "between":
            return self._between(events, anchors, node)
        if node.relation == "whenever":
            return self._whenever(events, anchors)
        if node.anchors.startswith("nth "):
            n = int(node.anchors.split()[1])
            occasions = _occasions(anchors)
            picked = _nth(occasions, n)
            if picked is None:
                raise _UnanswerableError(
                    f"the question refers to occasion {n} of the anchor, but {len(occasions)} were observed"
                )
            chosen = [picked]
        else:
            chosen = {"all": anchors, "first": anchors[:1], "last": anchors[-1:]}[node.anchors]
        anchor_set = {e.id for e in anchors}
        kept: dict[int, EventNode] = {}
        for anchor in chosen:
            if node.relation == "after":
                later = [
                    e
                    for e in events
                    if e.id not in anchor_set and e.start >= anchor.start and e.end >= anchor.end
                ]
                if node.immediate:
                    later = later[:1]
                kept.update((e.id, e) for e in later)
            elif node.relation == "before":
                earlier = [
                    e
                    for e in events
                    if e.id not in anchor_set and e.end <= anchor.end and e.start <= anchor.start
                ]
                if node.immediate:
                    earlier = earlier[-1:]
                kept.update((e.id, e) for e in earlier)
            else:
                # "while making the dough": the run of steps the anchor occasion belongs to —
                # of every step around it when the anchor names only a process over a thing
                steps = anchors
                if self.a.anchor is not None and process_only(self.a.anchor):
                    near = self.graph.events_overlapping(
                        anchor.start - _PROCESS_REACH_NS, anchor.end + _PROCESS_REACH_NS
                    )
                    steps = sorted(
                        {
                            e.id: e for e in [*anchors, *(self.graph.events[i] for i in near)]
                        }.values(),
                        key=lambda e: (e.start, e.id),
                    )
                lo, hi = _run_around(steps, anchor)
                kept.update((e.id, e) for e in events if e.start <= hi and e.end >= lo)
        self.chosen_anchor = chosen[-1]
        return sorted(kept.values(), key=lambda e: (e.start, e.id))

    def _anchored(self, *, second: bool = False) -> list[EventNode]:
        """Return the anchor clause's events up to now (or the closing clause's of "between X
        and Y"), time-sorted."""
        return sorted(
            (
                self.graph.events[e]
                for e in anchor_events(self.a, self.view, self.index, second=second)
                if self.graph.events[e].start <= self.now
            ),
            key=lambda e: (e.start, e.id),
        )

    def _whenever(self, events: list[EventNode], anchors: list[EventNode]) -> list[EventNode]:
        """ "Each time X, did I Y?": the events of the main clause that follow an anchor
        occasion before the next one — all of them when every occasion was followed, none
        when one was not (a universal over the anchor's occasions)."""
        occasions = _occasions(anchors)
        # "each time X, did I Y?" wants a Y after X; "was the box used every time I had
        # lunch?" (no activity of its own) is satisfied by the lunch itself
        fence = {e.id for e in anchors} if self.a.main.concepts else set()
        kept: list[EventNode] = []
        unmet: list[EventNode] = []
        # bisected, not scanned per occasion: a year has thousands of occasions and events
        ordered = sorted((e for e in events if e.id not in fence), key=lambda e: e.start)
        starts = [e.start for e in ordered]
        for i, anchor in enumerate(occasions):
            until = occasions[i + 1].start if i + 1 < len(occasions) else self.now
            after = ordered[bisect_left(starts, anchor.start) : bisect_right(starts, until)]
            if after:
                kept.extend(after)
            else:
                unmet.append(anchor)
        self.trace.append(
            f"each of {len(occasions)} anchor occasions followed? "
            + ("yes" if not unmet else f"no: after {_ids(unmet)} nothing matched")
        )
        self.chosen_anchor = occasions[-1]
        return [] if unmet else sorted(kept, key=lambda e: (e.start, e.id))

    def _between(
        self, events: list[EventNode], anchors: list[EventNode], node: Relate
    ) -> list[EventNode]:
        """Keep the events strictly between an anchor occasion and the next closing one: of
        ``node.until`` when the question names two clauses, else the next occasion of the same
        anchor ("between my two lunches"); the latest such pair when there are several."""
        opening = _occasions(anchors)
        if node.until is not None:
            closing = _occasions(self._anchored(second=True))
            self.trace.append(f"{node.until} -> closing events {_ids(closing)}")
        else:
            closing = opening[1:]
        pairs = [
            (a, next(b for b in closing if b.start >= a.end))
            for a in opening
            if any(b.start >= a.end for b in closing)
        ]
        if not pairs:
            raise _UnanswerableError("no pair of occasions to look between was observed")
        lo, hi = pairs[-1]
        self.chosen_anchor = lo
        fence = {e.id for e in anchors} | {hi.id}
        return [e for e in events if e.id not in fence and e.start >= lo.end and e.end <= hi.start]

    def pick_event(self, events: list[EventNode], r: _Result) -> EventNode:
        """Evaluate the ``Choose`` node (or, without one, the best-matching occasion): the one
        event a question about a single occasion means."""
        if not events:
            raise _UnanswerableError(self.why_no_events())
        chosen = self._pick(events, r)
        node = self.program.root.events
        how = node.how if isinstance(node, Choose) else "best match"
        self.trace.append(f"choose({how}) -> event {chosen.id}")
        return chosen

    def _pick(self, events: list[EventNode], r: _Result) -> EventNode:
        a = self.a
        if a.rank is not None and a.rank_by == "duration":
            longest = max(events, key=_length)
            return longest if a.rank == "most" else min(events, key=_length)
        if a.nth is not None:
            return self.nth_of(events)
        if a.order == "first":
            return events[0]
        if a.order == "last" or len(events) == 1:
            return events[-1]
        if a.relation == "before":
            return events[-1]
        if a.relation == "after":
            return events[0]
        scores = getattr(self, "scores", {})
        best = max(scores.get(e.id, 0.0) for e in events)
        closest = [e for e in events if scores.get(e.id, 0.0) >= best - 1e-9]
        if len(closest) == 1:
            return closest[0]
        r.confidence = min(r.confidence, 0.6)
        return closest[-1]

    def nth_of(self, events: list[EventNode]) -> EventNode:
        """Return the n-th occasion of ``events`` (time order; negative n counts from the end).

        Overlapping events are one occasion ("the second time I made coffee" is not the
        second of two captions of the same brewing).
        """
        n = self.a.nth or 1
        occasions = _occasions(events)
        chosen = _nth(occasions, n)
        if chosen is None:
            raise _UnanswerableError(
                f"the question asks for occasion {n} but only {len(occasions)} were observed"
            )
        return chosen

    def _run_around(self, event: EventNode, matching: list[EventNode]) -> list[EventNode]:
        """Return the run of matching events around ``event`` that follow one another with
        no other event of G_Q in between and gaps of at most ``_STEP_GAP_NS``: the steps of one
        activity, as action-step logs record it. Separate occasions are never consecutive."""
        graph = self.graph
        order = sorted(
            (graph.events[e] for e in self.view.events if graph.events[e].start <= self.now),
            key=lambda e: (e.start, e.id),
        )
        wanted = {e.id for e in matching}
        at = next((i for i, e in enumerate(order) if e.id == event.id), None)
        if at is None:
            return [event]
        lo = hi = at
        while (
            lo > 0
            and order[lo - 1].id in wanted
            and order[lo].start - order[lo - 1].end <= _STEP_GAP_NS
        ):
            lo -= 1
        while (
            hi + 1 < len(order)
            and order[hi + 1].id in wanted
            and order[hi + 1].start - order[hi].end <= _STEP_GAP_NS
        ):
            hi += 1
        return order[lo : hi + 1]

    def why_no_events(self) -> str:
        a = self.a
        parts = []
        if a.target is not None and not a.target.generic and not a.target.candidates:
            return f"no object in the graph matches '{a.target.text}'"
        if a.main.concepts:
            parts.append("'" + " ".join(c.text for c in a.main.concepts) + "'")
        if a.main.mentions:
            parts.append("involving " + ", ".join(m.text for m in a.main.mentions if not m.generic))
        if a.main.room_words:
            parts.append("in " + ", ".join(a.main.room_words))
        if a.time.bounded:
            parts.append("in the time asked about")
        what = " ".join(p for p in parts if p) or "matching the question"
        return f"no event {what} was observed"

    def state_changes(self, pool: set[int] | None = None) -> list[tuple[int, ObjectNode]]:
        """Return (time, object), oldest first, for each time an object the question names (or
        one of ``pool``) entered the state its verb says ("switched on", "opened"), in the
        window, up to now.

        States are the time-variant attributes V^i (§III): a device's switching is recorded
        there even when no event summary mentions it.
        """
        wanted = self.a.change or (_ACTIVE if self._running_verb() else None)
        if wanted is None:
            return []
        lo, hi = self.window() or (None, None)
        found: list[tuple[int, ObjectNode]] = []
        named = self.target_ids() | self.landmark_ids()
        for oid in sorted(named if pool is None else pool):
            obj = self.graph.objects[oid]
            before: str | None = None
            for sample in obj.states:
                state = sample.state.lower()
                if (
                    _in_state(state, wanted)
                    and (before is None or not _in_state(before, wanted))
                    and sample.t <= self.now
                    and (lo is None or sample.t >= lo)
                    and (hi is None or sample.t <= hi)
                ):
                    found.append((sample.t, obj))
                before = state
        if self.a.main.rooms and not self.predicate_rooms:
            # "did anybody run the vacuum in the breakfast room?": where it was when it changed
            rooms = asked_rooms(self.a)
            found = [(t, obj) for t, obj in found if self.room_at(obj, t, _Result()) in rooms]
        return sorted(found, key=lambda change: (change[0], change[1].id))

    def _cite_changes(self, changes: list[tuple[int, ObjectNode]], r: _Result) -> str:
        r.nodes_used += list(dict.fromkeys(obj.id for _, obj in changes))
        shown = ", ".join(f"{obj.name} at {self._wall(t)}" for t, obj in changes[-3:])
        state = self.a.change or "working"
        return f"'{state}' state recorded for {shown}"

    # -- objects ------------------------------------------------------------------------------

    def target_ids(self) -> set[int]:
        t = self.a.target
        return best_candidates(t) if t is not None and not t.generic else set()

    def landmark_ids(self) -> set[int]:
        out: set[int] = set()
        for m in self.a.landmarks:
            out |= best_candidates(m)
        return out

    def place_ids(self) -> set[int]:
        out: set[int] = set()
        for m in self.a.places:
            out |= best_candidates(m)
        return out

    def objects_of(self, events: Sequence[EventNode]) -> dict[int, list[int]]:
        """Return object id → events among ``events``, restricted to the target class.

        Objects named as places ("on the table") are constraints, not answers; objects named as
        participants ("what did I use to clean a mug") are part of what was used.
        """
        a = self.a
        exclude = self.place_ids()
        # A stranded preposition asks for one participant, the object of "in"/"into"/"with":
        # not the objects the question names ("what did I pour the milk into?" is not the
        # milk), and, with a real verb, the one whose role it describes ("what did I boil
        # water in?": the kettle that "boils the water", not the mug of the same event).
        stranded = a.stranded is not None and (a.target is None or a.target.generic)
        if stranded:
            exclude |= self.landmark_ids()
        by_role = stranded and bool(a.main.concepts) and not a.main.light
        found = role_objects(
            self.index,
            [e.id for e in events],
            a.main,
            exclude,
            by_role=by_role,
            preposition=a.stranded if stranded else None,
            places={
                o: m.preposition
                for m in a.places
                if m.preposition is not None
                for o in best_candidates(m)
            },
        )
        targets = self.target_ids()
        if a.target is not None and not a.target.generic:
            found = {o: evs for o, evs in found.items() if o in targets}
        return found

    def select_objects(self, r: _Result) -> list[int]:
        """Return the objects a which/what question asks for, best first."""
        a = self.a
        graph = self.graph
        targets = self.target_ids()
        if a.target is not None and not a.target.generic and not targets:
            raise _UnanswerableError(f"no object in the graph matches '{a.target.text}'")
        contents = self.contents(r)
        if contents is not None:
            return contents
        activity = bool(
            a.main.concepts
            or a.main.light
            or a.anchor is not None
            or a.time.bounded
            or (a.main.rooms and not self.predicate_rooms)
            or a.order
            or a.rank
        )
        if not activity:
            if self.predicate_rooms:
                rooms = asked_rooms(a)
                t = self.moment()
                inside = {o for room in rooms for o in graph.objects_in_room_at(room, t)}
                pool = inside & targets if targets else inside
                for room in rooms:
                    for edge in graph.children_edges(room):
                        if edge.child in pool and edge.valid_at(t):
                            r.edges_used.append(edge.id)
                r.nodes_used += sorted(rooms)
                r.because = f"objects contained in {self._room_names(rooms)} at {self._wall(t)}"
                return sorted(pool, key=lambda o: graph.objects[o].name)
            pool = targets if targets else set(self.view.object_ids)
            r.confidence = min(r.confidence, _DESCRIBED)
            r.because = "objects of the graph that match the description"
            return sorted(pool, key=lambda o: graph.objects[o].name)
        if a.change is not None and not a.negated and a.stranded in (None, "on", "off"):
            # ("what did I cut the box open with?" asks for the tool, not what opened)
            changes = self.state_changes(targets or set(graph.objects))
            if changes:
                r.because = self._cite_changes(changes, r)
                if a.rank is not None and a.rank_by == "count":
                    # "which lamp was turned on most often?": the changes per object decide
                    tally = Counter(obj.id for _, obj in changes)
                    best = max(tally.values()) if a.rank == "most" else min(tally.values())
                    chosen = [o for o, n in tally.items() if n == best]
                    if len(chosen) > 1:
                        r.confidence = min(r.confidence, 0.5)
                    r.because += f"; {'most' if a.rank == 'most' else 'fewest'}: {best} changes"
                    return sorted(chosen, key=lambda o: graph.objects[o].name)
                picked = (
                    _nth(changes, a.nth)
                    if a.nth is not None
                    else {"first": changes[0], "last": changes[-1]}.get(a.order or "")
                )
                if picked is not None:
                    # "the last device I turned off": the object of that change
                    return [picked[1].id]
                return sorted({obj.id for _, obj in changes}, key=lambda o: graph.objects[o].name)
        events = self.events()
        used = self.objects_of(events)
        if a.negated:
            pool = (targets or self._present_objects()) - set(used) - self.landmark_ids()
            r.because = "objects of the description that took part in none of the events " + _ids(
                events
            )
            return sorted(pool, key=lambda o: graph.objects[o].name)
        if not used:
            raise _UnanswerableError(self.why_no_events())
        r.nodes_used += [e.id for e in events]
        if a.rank is not None:
            if a.rank_by == "duration":
                score = {
                    o: sum(graph.events[ev].duration_ns for ev in evs) for o, evs in used.items()
                }
            else:
                score = {o: len(set(evs)) for o, evs in used.items()}
            if a.rank == "least" and targets:
                for o in targets:
                    score.setdefault(o, 0)
            best = max(score.values()) if a.rank == "most" else min(score.values())
            chosen = [o for o, s in score.items() if s == best]
            if len(chosen) > 1:
                r.confidence = min(r.confidence, 0.5)
            r.because = f"{'most' if a.rank == 'most' else 'least'} {'time' if a.rank_by == 'duration' else 'often'} in events {_ids(events)}"
            return sorted(chosen, key=lambda o: graph.objects[o].name)
        if a.nth is not None:
            firsts = sorted(
                (min(graph.events[ev].start for ev in evs), o) for o, evs in used.items()
            )
            n = a.nth
            nth = _nth(firsts, n)
            if nth is None:
                raise _UnanswerableError(
                    f"the question asks for object {n} in order of use but only {len(firsts)} were used"
                )
            chosen = [nth[1]]
            r.because = f"object {n} in order of first use in events {_ids(events)}"
            return chosen
        if a.order is not None:
            ordered = sorted(
                (
                    (
                        min(graph.events[ev].start for ev in evs),
                        max(graph.events[ev].start for ev in evs),
                        o,
                    )
                    for o, evs in used.items()
                ),
            )
            if a.order == "first":
                first_t = ordered[0][0]
                chosen = [o for t0, _, o in ordered if t0 == first_t]
            else:
                last_t = max(t1 for _, t1, _ in ordered)
                chosen = [o for _, t1, o in ordered if t1 == last_t]
            r.because = f"the {a.order} of events {_ids(events)}"
            return sorted(chosen, key=lambda o: graph.objects[o].name)
        r.because = f"objects taking part in events {_ids(events)}"
        return sorted(used, key=lambda o: graph.objects[o].name)

    def contents(self, r: _Result) -> list[int] | None:
        """Return what rests on or in the places the question names, at its moment, or None.

        "What is on the kitchen table now?", "what is stored in the cupboard?": the support and
        containment edges of the spatial layer answer it, not the events (the things may have
        been put there long ago). Only a question whose words say nothing but being somewhere
        ("lie", "store", "sit") asks this.
        """
        a = self.a
        places = self.place_ids()
        if not places or a.anchor is not None or a.rank or a.order or a.nth:
            return None
        if not self._only_being_somewhere():
            return None
        t = self.moment()
        graph = self.graph
        found: dict[int, int] = {}
        for place in places:
            for edge in graph.children_edges(place):
                if (
                    edge.relation in ("on", "in")
                    and edge.child in graph.objects
                    and edge.valid_at(t)
                ):
                    found[edge.child] = edge.id
        targets = self.target_ids()
        if targets:
            found = {o: e for o, e in found.items() if o in targets}
        if not found:
            return None
        r.edges_used += list(found.values())
        r.nodes_used += sorted(places)
        names = ", ".join(graph.objects[p].name for p in sorted(places))
        r.because = f"objects on or in {names} at {self._wall(t)} by the spatial layer"
        return sorted(found, key=lambda o: graph.objects[o].name)

    def _present_objects(self) -> set[int]:
        """Return the objects the spatial layer places somewhere in the window, up to now.

        "Which items were never used?" asks about every object there was, not only those of
        G_Q: G_Q holds the objects of the matching events, which the answer leaves out.
        """
        lo, hi = self.window() or (None, None)
        hi = self.now if hi is None else min(hi, self.now)
        return {
            oid
            for oid in self.graph.objects
            if any(
                e.start <= hi and (lo is None or e.end is None or e.end >= lo)
                for e in self.graph.parent_edges(oid)
            )
        }

    def one_object(self, r: _Result) -> ObjectNode:
        """Evaluate the ``Target``: the single object the question is about (merged with its
        activity if any)."""
        obj = self._one_object(r)
        self.trace.append(f"target -> {obj.name} (node {obj.id})")
        return obj

    def _one_object(self, r: _Result) -> ObjectNode:
        a = self.a
        targets = self.target_ids()
        if a.target is None or a.target.generic:
            if a.main.concepts or a.rank or a.order:
                chosen = self.select_objects(r)
                if chosen:
                    return self.graph.objects[chosen[0]]
            raise _UnanswerableError("the question names no object the graph holds")
        if not targets:
            raise _UnanswerableError(f"no object in the graph matches '{a.target.text}'")
        constrained = not self.predicate_rooms and bool(
            a.main.concepts or a.rank or a.order or a.anchor is not None or a.main.light
        )
        if len(targets) > 1 or constrained:
            if constrained:
                chosen = self.select_objects(r)  # no matching occasion: unknown, not a guess
                if chosen:
                    if len(chosen) > 1:
                        r.confidence = min(r.confidence, 0.6)
                    return self.graph.objects[chosen[0]]
            if len(targets) > 1:
                r.confidence = min(r.confidence, 0.5)
                latest = max(targets, key=lambda o: self._last_seen(self.graph.objects[o]))
                return self.graph.objects[latest]
        return self.graph.objects[next(iter(targets))]

    # -- the spatial layer ---------------------------------------------------------------------

    def room_at(self, obj: ObjectNode, t: int, r: _Result) -> int | None:
        graph = self.graph
        valid = [e for e in graph.parent_edges(obj.id) if e.valid_at(t) and e.parent in graph.rooms]
        if valid:
            edge = max(valid, key=lambda e: e.start)
            r.edges_used.append(edge.id)
            return edge.parent
        before = [e for e in graph.parent_edges(obj.id) if e.start <= t and e.parent in graph.rooms]
        if before:
            edge = max(before, key=lambda e: e.start)
            r.edges_used.append(edge.id)
            r.confidence = min(r.confidence, 0.7)
            return edge.parent
        events = [graph.events[ev] for ev in graph.events_of(obj.id) if graph.events[ev].start <= t]
        located = [e for e in events if e.room is not None]
        if located:
            last = max(located, key=lambda e: e.end)
            r.nodes_used.append(last.id)
            r.confidence = min(r.confidence, 0.7)
            return last.room
        sample = obj.position_at(t)
        if sample is not None:
            return _room_containing(graph, sample.position)
        return None

    def support_at(self, obj: ObjectNode, t: int) -> tuple[SpatialEdge, ObjectNode] | None:
        """Return the support or containment edge of ``obj`` valid at ``t`` and its holder
        ("on" the counter, "in" the fridge): the place part of "where is X" (where = place +
        room). The latest-starting edge wins when several are open."""
        valid = [e for e in self._supports(obj.id) if e.valid_at(t)]
        if not valid:
            return None
        edge = max(valid, key=lambda e: (e.start, e.id))
        return edge, self.graph.objects[edge.parent]

    def _supports(self, oid: int, until: int | None = None) -> list[SpatialEdge]:
        """Return the support and containment edges of an object (relation "on"/"in", from
        another object), those starting by ``until`` when given, oldest first."""
        graph = self.graph
        return sorted(
            (
                e
                for e in graph.parent_edges(oid)
                if e.parent in graph.objects
                and e.relation in ("on", "in")
                and (until is None or e.start <= until)
            ),
            key=lambda e: (e.start, e.id),
        )

    def _place_of(self, edge: SpatialEdge, holder: ObjectNode, t: int) -> str:
        """Return "in the pot on the dresser": the support, and what it rests on in turn (one
        level: a plant in a pot on a shelf)."""
        place = f"{'in' if edge.relation == 'in' else 'on'} the {_spoken_object(holder)}"
        outer = self.support_at(holder, t)
        if outer is not None and outer[1].id != holder.id:
            above, base = outer
            place += f" {'in' if above.relation == 'in' else 'on'} the {_spoken_object(base)}"
        return place

    def _last_seen(self, obj: ObjectNode, before: int | None = None) -> int:
        limit = self.now if before is None else before
        sample = obj.position_at(limit)
        best = sample.t if sample is not None else -1
        events = self.graph.events
        # event edges are appended as events are added, mostly in time order: read from the end
        for ev in reversed(self.graph.events_of(obj.id)):
            end = events[ev].end
            if end <= limit:
                best = max(best, end)
                if events[ev].start < best - self.index.longest_event:
                    break
        return best

    # -- the focus operations ----------------------------------------------------------------

    def solve(self) -> _Result:
        a = self.a
        r = _Result()
        handler = {
            Focus.YESNO: self.yesno,
            Focus.COUNT: self.count,
            Focus.OBJECT: self.objects,
            Focus.ROOM: self.room,
            Focus.LOCATION: self.location,
            Focus.TIME: self.time,
            Focus.INTERVAL: self.time,
            Focus.DURATION: self.duration,
            Focus.SINCE: self.since,
            Focus.APPEARANCE: self.appearance,
            Focus.ACTIVITY: self.activity,
            Focus.HISTORY: self.history,
            Focus.STATE: self.state,
        }[a.focus]
        handler(r)
        self.trace.append(
            f"{self.program.root.kind} -> {_shown(r, self.tz)} (nodes {_short(r.nodes_used)})"
        )
        return r

    def yesno(self, r: _Result) -> None:
        a = self.a
        graph = self.graph
        target = a.target
        if target is not None and not target.generic and not target.candidates:
            r.boolean = a.negated
            r.because = f"no object in the graph matches '{target.text}'"
            r.confidence = 0.8
            return
        # ("is it running now?" asks for the state now, not whether it ever started)
        changes = self.state_changes() if a.every is None and not a.present else []
        if changes:
            r.boolean = not a.negated
            r.because = self._cite_changes(changes, r)
            return
        if self.rests_where_asked(r):
            return
        if self.left_room(r):
            return
        if a.missing:
            r.boolean = a.negated
            r.because = "nothing the robot observed is " + " or ".join(f"'{m}'" for m in a.missing)
            r.confidence = 0.8
            return
        if a.every == "day":
            self.every_day(r)
            return
        if (
            a.every == "time"
            and ((target is not None and not target.generic) or a.main.rooms)
            and (a.main.concepts or a.main.light)
            and a.relation is None
        ):
            self.every_time(r)
            return
        if (
            a.state is not None
            and target is not None
            and (not a.main.concepts or (a.present and self._only_the_state()))
        ):
            # "is the window open right now?": the state log at that moment, not the event
            # that once opened it
            targets = self.target_ids()
            if len(targets) == 1 and a.main.concepts:
                obj = graph.objects[next(iter(targets))]  # its state words choose no occasion
                self.trace.append(f"target -> {obj.name} (node {obj.id})")
            else:
                obj = self.one_object(r)
            state = _state_at(obj, self.moment())
            if state is not None:
                wanted = _ACTIVE if a.state in _WORKING else a.state
                r.boolean = _in_state(state, wanted) != a.negated
                r.nodes_used.append(obj.id)
                r.because = (
                    f"{obj.name} (node {obj.id}) was '{state}' at {self._wall(self.moment())}"
                )
                return
        if self.predicate_rooms and target is not None:
            rooms = asked_rooms(a)
            hits: list[int] = []
            for oid in best_candidates(target):
                obj = graph.objects[oid]
                if a.every == "time":
                    # "has it always been in the office?": every room it was ever in
                    stays = [
                        e
                        for e in graph.parent_edges(oid)
                        if e.parent in graph.rooms and e.start <= self.now
                    ]
                    in_room = bool(stays) and all(e.parent in rooms for e in stays)
                    hits = [e.id for e in stays if e.parent not in rooms][:3]
                elif (
                    a.time.start is not None
                    or (a.time.end is not None and a.time.point is None)
                    or a.time.ever
                ):
                    lo, hi = a.time.start, a.time.end
                    for e in graph.parent_edges(oid):
                        if (
                            e.parent in rooms
                            and (hi is None or e.start <= hi)
                            and (lo is None or e.end is None or e.end >= lo)
                        ):
                            hits.append(e.id)
                    in_room = bool(hits)
                else:
                    found = self.room_at(obj, self.moment(), r)
                    in_room = found in rooms
                if in_room:
                    r.nodes_used.append(oid)
                    break
            r.boolean = bool(r.nodes_used) != a.negated
            r.edges_used += hits
            r.nodes_used += sorted(rooms)
            r.because = (
                f"{target.text} {'was' if r.boolean != a.negated else 'was not'} in "
                f"{self._room_names(rooms)} at the time asked about"
            )
            if self.place_ids() - self.target_ids():
                # "still on the wooden table in the office?" with no support edge to check the
                # table: the room alone does not answer for the place
                r.confidence = min(r.confidence, _ROOM_FOR_PLACE)
                r.because += ", but not on what it rested"
            return
        events = self.events()
        if a.focus is Focus.YESNO and a.rank is not None and target is not None:
            chosen = self.select_objects(r)
            r.boolean = bool(set(chosen) & best_candidates(target)) != a.negated
            r.because = "the most used object is " + ", ".join(
                graph.objects[o].name for o in chosen
            )
            return
        exists = bool(events)
        r.boolean = exists != a.negated
        if events:
            r.nodes_used += [e.id for e in events[-3:]]
            objs = self.target_ids() | self.landmark_ids()
            r.edges_used += [
                edge.id
                for e in events[-3:]
                for edge in graph.edges_of_event(e.id)
                if edge.node in objs
            ]
            r.confidence = min(1.0, max(self.scores.get(e.id, 1.0) for e in events))
            r.because = f"event {_cite(events[-1], self.tz)} matches"
            if a.present and a.state is not None:
                # "is the cabinet closed right now?" with no state log: an event says what
                # happened then, not the state now
                r.confidence = min(r.confidence, _PRESENT_FROM_EVENTS)
        else:
            # the robot sees only part of the day: never seeing something is weaker evidence
            # than seeing it
            r.confidence = min(r.confidence, _ABSENCE)
            r.because = self.why_no_events()

    def rests_where_asked(self, r: _Result) -> bool:
        """Answer "is the laptop (still) on the desk?" / "was the mug ever on the shelf?" from
        support edges: at the question's moment, or at any time for "ever". False (not
        answered) when the question names no place or the graph holds no support of the
        object."""
        a = self.a
        places = self.place_ids() - self.target_ids()
        if (
            not places
            or a.target is None
            or a.target.generic
            or a.anchor is not None
            or not self._only_being_somewhere()
        ):
            return False
        graph = self.graph
        for oid in sorted(self.target_ids()):
            edges = self._supports(oid, self.now)
            if not edges:
                continue
            t = self._asked_moment()
            if a.time.ever:
                hits = [e for e in edges if e.parent in places]
            else:
                hits = [e for e in edges if e.parent in places and e.valid_at(t)]
            r.boolean = bool(hits) != a.negated
            r.nodes_used += [oid, *sorted(places)]
            r.edges_used += [e.id for e in (hits or edges)[-3:]]
            where = ", ".join(graph.objects[p].name for p in sorted(places))
            when = "at any time" if a.time.ever else f"at {self._wall(t)}"
            r.because = f"{graph.objects[oid].name} {'was' if hits else 'was not'} on/in {where} {when} by its support edges"
            self.trace.append(
                f"support of {graph.objects[oid].name} {when} -> {'yes' if hits else 'no'}"
            )
            return True
        return False

    def left_room(self, r: _Result) -> bool:
        """Answer "has the mug ever left the coffee room?" from the object's room edges: was it
        in the room and later in another (up to the question's moment). False (not answered)
        when the question is not that or the object has no room history."""
        a = self.a
        target = a.target
        if (
            target is None
            or target.generic
            or not a.main.concepts
            or not all(c.alternatives[0][0] <= _LEAVING for c in a.main.concepts)
            or a.anchor is not None
        ):
            return False
        rooms = asked_rooms(a)
        if not rooms:
            return False
        graph = self.graph
        limit = self.moment()
        for oid in sorted(self.target_ids()):
            stays = self._room_stays(oid, limit)
            inside = [e for e in stays if e.parent in rooms]
            if not inside:
                continue
            gone = [e for e in stays if e.parent not in rooms and e.start > inside[0].start]
            r.boolean = bool(gone) != a.negated
            r.nodes_used += [oid, *sorted(rooms)]
            r.edges_used += [e.id for e in (gone or inside)[:3]]
            where = self._room_names(rooms)
            r.because = (
                f"{graph.objects[oid].name} was in {where}, then in "
                f"{self.graph.rooms[gone[0].parent].name} (spatial edge {gone[0].id})"
                if gone
                else f"{graph.objects[oid].name} was never in another room after {where}"
            )
            self.trace.append(
                f"room edges of {graph.objects[oid].name} -> {'left' if gone else 'stayed'}"
            )
            return True
        return False

    def every_day(self, r: _Result) -> None:
        """Answer "did I ... every day?": each day the robot observed anything (in the window,
        up to now) must hold a matching event."""
        a = self.a
        graph = self.graph
        lo, hi = self.window() or (None, None)
        hi = self.now if hi is None else min(hi, self.now)
        observed = {
            format_wall(graph.events[e].start, self.tz)[:10] for e in graph.events_within(lo, hi)
        }
        changes = self.state_changes()
        if changes:
            # "did someone shut the computer down every evening?": the days of its state log
            # on which it entered that state
            times = [t for t, _ in changes]
            r.nodes_used += list(dict.fromkeys(obj.id for _, obj in changes))
            events: list[EventNode] = []
        else:
            events = self.events()
            times = [e.start for e in events]
        if a.every_part is not None:
            # "every morning": only the matching events of that part of each day count
            first, last = a.every_part
            times = [t for t in times if first <= _local_hour(t, self.tz) < last]
            events = [e for e in events if first <= _local_hour(e.start, self.tz) < last]
        done = {format_wall(t, self.tz)[:10] for t in times}
        missed = sorted(observed - done)
        r.boolean = (not missed and bool(observed)) != a.negated
        r.nodes_used += [e.id for e in events]
        r.because = (
            f"matching events on every observed day ({', '.join(sorted(observed))}): {_ids(events)}"
            if not missed
            else f"no matching event on {', '.join(missed)}"
        )
        if not times:
            # not one day matched: likelier the words than the days (an activity captioned
            # otherwise), so the "no" rests on absence alone
            r.confidence = min(r.confidence, _ABSENCE)

    def every_time(self, r: _Result) -> None:
        """Answer "did I always use X when ...?" / "were all my calls in the office?": every
        occasion of the activity, found without requiring X (or the room), must involve X (or
        have happened in the room)."""
        a = self.a
        target = a.target if a.target is not None and not a.target.generic else None
        without = replace(a.main, mentions=[m for m in a.main.mentions if m is not target])
        in_rooms = asked_rooms(a) if a.main.rooms else set()
        scores = clause_events(without, self.view, self.index, rooms=False, window=self.window())
        occasions = sorted(
            (self.graph.events[e] for e in scores if self.graph.events[e].start <= self.now),
            key=lambda e: (e.start, e.id),
        )
        if not occasions:
            raise _UnanswerableError(self.why_no_events())
        objects = best_candidates(target) if target is not None else set()
        missed = [
            e
            for e in occasions
            if (objects and not involves(self.graph, e.id, objects))
            or (in_rooms and e.room not in in_rooms)
        ]
        what = target.text if target is not None else self._room_names(in_rooms)
        r.boolean = (not missed) != a.negated
        r.nodes_used += [e.id for e in (missed or occasions)[-3:]]
        self.trace.append(
            f"every occasion {_ids(occasions)} with {what}? "
            + ("yes" if not missed else f"no: {_ids(missed)}")
        )
        r.because = (
            f"all {len(occasions)} occasions with {what}"
            if not missed
            else f"{len(missed)} of {len(occasions)} occasions not with {what}: {_ids(missed)}"
        )

    def count(self, r: _Result) -> None:
        a = self.a
        graph = self.graph
        changes = self.state_changes() if a.count_of == "events" else []
        if changes:
            n = len(changes)
            r.because = f"{n} changes: " + self._cite_changes(changes, r)
        elif a.count_of == "events":
            events = self.events()
            n = len(events)
            r.nodes_used += [e.id for e in events]
            r.because = f"{n} matching events: {_ids(events)}"
        elif a.count_of == "rooms":
            events = self.events()
            rooms = {e.room for e in events if e.room is not None}
            n = len(rooms)
            r.nodes_used += sorted(rooms)
            r.because = f"rooms of events {_ids(events)}"
        else:
            try:
                chosen = self.select_objects(r)
            except _UnanswerableError as why:
                chosen = []
                r.because = str(why)
            n = len(chosen)
            r.nodes_used += chosen
            if chosen:
                r.because = f"{n} objects: " + ", ".join(
                    f"{graph.objects[o].name} ({o})" for o in chosen
                )
        r.text = str(n)
        r.duration = None
        if a.count_of == "events" or a.main.concepts:
            # a count over events is off by one as soon as one caption words it differently
            r.confidence = min(r.confidence, _COUNTED)

    def objects(self, r: _Result) -> None:
        rests = self.rests_on(r)
        if rests is not None:
            return
        chosen = self.came_from(r) or self.select_objects(r)
        if self.a.stranded is not None and len(chosen) > _FEW:
            # "what did I scrub it with?" asks for one thing: a long list means no role told
            r.confidence = min(r.confidence, _DESCRIBED)
        r.nodes = [self.graph.objects[o].name for o in chosen]
        r.nodes_used = chosen + [n for n in r.nodes_used if n not in chosen]
        r.text = ", ".join(r.nodes) if r.nodes else "none"
        if len(chosen) == 1:
            r.position = self._position(self.graph.objects[chosen[0]], self.moment())

    def room(self, r: _Result) -> None:
        a = self.a
        events = self.events()
        if not events:
            raise _UnanswerableError(self.why_no_events())
        located = [e for e in events if e.room is not None]
        if not located:
            # a graph without a room layer (a caption memory): the robot's place is the answer
            event = self.pick_event(events, r)
            if event.position is None:
                raise _UnanswerableError(f"events {_ids(events)} have no room and no position")
            r.position = event.position
            r.text = "at " + _fmt_position(event.position)
            r.nodes_used.append(event.id)
            r.because = f"event {_cite(event, self.tz)} was observed from {r.text}"
            return
        if a.rank is not None:
            tally: Counter[int] = Counter()
            for e in located:
                tally[e.room or 0] += (e.end - e.start) if a.rank_by == "duration" else 1
            ranked = tally.most_common()
            room = ranked[0][0] if a.rank == "most" else ranked[-1][0]
            event = next(e for e in reversed(located) if e.room == room)
        else:
            rooms_seen = {e.room for e in located}
            if len(rooms_seen) == 1 and a.order is None:
                event = located[-1]
            else:
                event = self.pick_event(located, r)
            room = event.room or 0
        r.text = _spoken(self.graph.rooms[room].name)
        r.nodes_used += [event.id, room]
        r.edges_used += [e.id for e in self.graph.edges_of_event(event.id) if e.kind == "location"]
        r.position = event.position or self.graph.rooms[room].position
        if a.target is not None and not a.target.generic:
            targets = self.target_ids()
            for oid in targets:
                if any(edge.node == oid for edge in self.graph.edges_of_event(event.id)):
                    sample = self.graph.objects[oid].position_at(event.end)
                    if sample is not None:
                        r.position = sample.position
        r.time = event.start
        r.interval = (event.start, event.end)
        r.because = f"event {_cite(event, self.tz)} happened in {r.text} (room {room})"

    def location(self, r: _Result) -> None:
        a = self.a
        obj = self.one_object(r)
        if _ROOMS_LIST.search(a.question.lower()):
            self.rooms_visited(obj, r)
            return
        if a.anchor is not None:
            self.events()
            anchor = getattr(self, "chosen_anchor", None)
            if anchor is None:
                raise _UnanswerableError("the event the question refers to is not in the graph")
            t = (
                anchor.start - 1
                if a.relation == "before"
                else (anchor.end if a.relation == "after" else (anchor.start + anchor.end) // 2)
            )
        elif (a.seen and a.order == "last") or (
            a.seen and a.time.point is None and not a.time.bounded
        ):
            t = self._last_seen(obj, self.moment())
            if t < 0:
                raise _UnanswerableError(f"{obj.name} was never observed")
        elif a.stranded == "from" and not a.main.rooms and self._motion_only():
            t = self._before_last_move(obj)  # "where did the book come from?"
        elif not a.copula and (a.main.concepts or a.main.light):
            # "where did I grab the mug from this morning?": where it was as that began;
            # "where did I leave it?": where it was as that ended
            events = [
                e
                for e in self.events()
                if any(edge.node == obj.id for edge in self.graph.edges_of_event(e.id))
            ]
            if events:
                event = self.pick_event(events, r)
                t = event.start - 1 if a.stranded == "from" else event.end
                r.nodes_used.append(event.id)
            else:
                t = self.moment()
        elif a.present and a.time.point is None:
            t = self.now
        else:
            t = self.moment()
        first = self._first_seen(obj)
        if first is None or t < first:
            raise _UnanswerableError(
                f"{obj.name} was not observed before {self._wall(first)}"
                if first is not None
                else f"{obj.name} was never observed"
            )
        room = self.room_at(obj, t, r)
        r.nodes_used.append(obj.id)
        r.position = self._position(obj, t)
        r.time = t
        if room is None:
            if r.position is None:
                raise _UnanswerableError(
                    f"where {obj.name} was at {self._wall(t)} was not observed"
                )
            r.text = "at " + _fmt_position(r.position)
            r.because = f"{obj.name} (node {obj.id}) was at {r.text} at {self._wall(t)}"
            return
        r.nodes_used.append(room)
        name = _spoken(self.graph.rooms[room].name)
        r.text = name
        r.because = f"{obj.name} (node {obj.id}) was in {name} (room {room}) at {self._wall(t)}"
        support = self.support_at(obj, t)
        if support is not None:
            edge, holder = support
            r.edges_used.append(edge.id)
            r.nodes_used.append(holder.id)
            place = self._place_of(edge, holder, t)
            r.text = f"{place} in the {name}"
            r.because += f", {place} (spatial edge {edge.id})"
        gone = self._carried_off(obj, t)
        if gone is not None:
            event, how = gone
            r.nodes_used.append(event.id)
            r.edges_used += [e.id for e in self.graph.edges_of_event(event.id) if e.node == obj.id]
            if a.seen or not a.present:
                r.text = f"in the {name}, as the person {how} the room"
            else:
                r.text = f"not in any room the robot has seen since: the person {how} the {name}"
            r.because = (
                f"event {_cite(event, self.tz)} is the last one of {obj.name} (node {obj.id})"
            )

    def rooms_visited(self, obj: ObjectNode, r: _Result) -> None:
        """Answer "which rooms has the drill been in?": the rooms of its room edges in the
        window, up to the question's moment, in the order it first entered each."""
        lo, hi = self.window() or (None, None)
        limit = self.moment() if hi is None else min(hi, self.moment())
        stays = self._room_stays(obj.id, limit, since=lo)
        if not stays:
            raise _UnanswerableError(f"no room of {obj.name} was observed in the time asked about")
        rooms = list(dict.fromkeys(e.parent for e in stays))
        names = [_spoken(self.graph.rooms[room].name) for room in rooms]
        r.text = ", ".join(names)
        r.nodes_used += [obj.id, *rooms]
        r.edges_used += [e.id for e in stays]
        r.because = f"{obj.name} (node {obj.id}) was in {r.text} by its room edges"
        self.trace.append(f"room edges of {obj.name} -> {_short([e.id for e in stays])}")

    def _first_seen(self, obj: ObjectNode) -> int | None:
        """Return when the memory first knew where ``obj`` was: its first position, room or
        support edge, or event; None if never. Before it, where it was is not known."""
        graph = self.graph
        times = [s.t for s in obj.positions[:1]]
        times += [e.start for e in graph.parent_edges(obj.id)]
        times += [graph.events[ev].start for ev in graph.events_of(obj.id)]
        return min(times) if times else None

    def rests_on(self, r: _Result) -> str | None:
        """Answer "what is X on?" / "what is X in, and in which room?": the support or container
        of the named object at the question's moment, as the holder (node) and the place with
        its room (text); None when the question is not that."""
        a = self.a
        if (
            not (a.stranded in _RESTING or _RESTS_ON.search(a.question.lower()))
            or not a.copula
            or not self._only_being_somewhere()
            or a.target is None
            or a.target.generic
        ):
            return None
        targets = self.target_ids()
        if len(targets) != 1:
            return None
        obj = self.graph.objects[next(iter(targets))]
        t = self._asked_moment()
        support = self.support_at(obj, t)
        if support is None:
            return None
        edge, holder = support
        room = self.room_at(obj, t, r)
        place = self._place_of(edge, holder, t)
        where = f" in the {_spoken(self.graph.rooms[room].name)}" if room is not None else ""
        r.nodes = [holder.name]
        r.text = place + where
        r.nodes_used += [holder.id, obj.id] + ([room] if room is not None else [])
        r.edges_used.append(edge.id)
        r.because = f"{obj.name} (node {obj.id}) was {place}{where} at {self._wall(t)} (spatial edge {edge.id})"
        self.trace.append(
            f"support of {obj.name} at {self._wall(t)} -> {holder.name} (edge {edge.id})"
        )
        return r.text

    def came_from(self, r: _Result) -> list[int]:
        """Return the support or container a named object came from ("where did the new tube
        come from?", "what did the charger come out of?" → the box) or ended up in ("what did
        the old tube end up in?" → the bin), when the question asks for an object in that
        sense; [] otherwise."""
        a = self.a
        motion = self._motion_only()
        into = a.stranded in _DESTINATIONS
        if (
            (a.stranded != "from" and not into)
            or not motion
            or a.target is None
            or a.target.generic
        ):
            return []
        targets = self.target_ids()
        if len(targets) != 1:
            return []
        obj = self.graph.objects[next(iter(targets))]
        t = self.moment() if into else self._before_last_move(obj)
        support = self.support_at(obj, t)
        if support is None:
            return []
        edge, holder = support
        r.edges_used.append(edge.id)
        r.nodes_used.append(obj.id)
        when = f"at {self._wall(t)}" if into else "before it last moved"
        r.because = f"{obj.name} was {edge.relation} {holder.name} {when} (spatial edge {edge.id})"
        return [holder.id]

    def _room_stays(self, oid: int, until: int, since: int | None = None) -> list[SpatialEdge]:
        """Return the object's room edges begun by ``until`` (and not ended before ``since``),
        by start: the rooms it was in, in order."""
        return sorted(
            (
                e
                for e in self.graph.parent_edges(oid)
                if e.parent in self.graph.rooms
                and e.start <= until
                and (since is None or e.end is None or e.end >= since)
            ),
            key=lambda e: e.start,
        )

    def _before_last_move(self, obj: ObjectNode) -> int:
        """Return an instant just before ``obj`` came to the last room or support it was in (up
        to the question's moment): where it came from — the fridge the milk was in before it
        stood on the counter, the room before it was carried. An object that never moved came
        from where it is."""
        limit = self.moment()
        rooms = [e.start for e in self._room_stays(obj.id, limit)]
        supports = [e.start for e in self._supports(obj.id, limit)]
        moves = [starts[-1] for starts in (rooms, supports) if len(starts) > 1]
        return max(moves) - 1 if moves else limit

    def _carried_off(self, obj: ObjectNode, t: int) -> tuple[EventNode, str] | None:
        """Return the object's last event before ``t`` if it took the object out of view.

        The role d^i_T says so ("taken out of the room", "carried away", "thrown away"); the
        spatial edge may still be open because nothing closed it — the robot did not see where
        the object went.
        """
        graph = self.graph
        past = [graph.events[ev] for ev in graph.events_of(obj.id) if graph.events[ev].start <= t]
        if not past:
            return None
        last = max(past, key=lambda e: (e.end, e.id))
        if any(s.t > last.end for s in obj.positions if s.t <= t):
            return None
        role = next(
            (e.role for e in graph.edges_of_event(last.id) if e.node == obj.id and e.role), ""
        )
        for concept, how in self._removals():
            if self.index.text_matches([concept], role) > 0 or (
                not role and self.index.text_matches([concept], last.summary) > 0
            ):
                return last, how
        return None

    def _removals(self) -> list[tuple[Concept, str]]:
        index = self.index
        return [
            (index.concept(["take", "away"], "take away"), "took it out of"),
            (index.concept(["throw", "away"], "throw away"), "threw it away in"),
        ]

    def time(self, r: _Result) -> None:
        a = self.a
        target = a.target
        if (
            a.seen
            and target is not None
            and not target.generic
            and not a.main.concepts
            and not a.main.light
            and a.anchor is None
        ):
            obj = self.one_object(r)
            if a.order == "first":
                times = [s.t for s in obj.positions] + [
                    self.graph.events[ev].start for ev in self.graph.events_of(obj.id)
                ]
                t = min(times) if times else -1
            else:
                t = self._last_seen(obj, self.moment())
            if t < 0:
                raise _UnanswerableError(f"{obj.name} was never observed")
            r.time = t
            r.interval = (t, t)
            r.nodes_used.append(obj.id)
            r.because = f"{obj.name} (node {obj.id}) was {'first' if a.order == 'first' else 'last'} observed at {self._wall(t)}"
            return
        # a place the question names ("on the white table in the corridor") is more specific
        # than its room
        held = self.support_spans() if a.focus is Focus.INTERVAL else None
        if held is not None:
            obj, edges = held
            edge = edges[0] if a.order == "first" else edges[-1]
            end = edge.end if edge.end is not None else self.now
            r.time, r.interval = edge.start, (edge.start, end)
            r.nodes_used += [obj.id, edge.parent]
            r.edges_used.append(edge.id)
            r.because = f"spatial edge {edge.id}: {obj.name} {edge.relation} {self.graph.objects[edge.parent].name} from {self._wall(edge.start)} to {self._wall(end)}"
            self.trace.append(
                f"support edges of {obj.name} -> {', '.join(str(e.id) for e in edges)}"
            )
            return
        if self.predicate_rooms and target is not None:
            obj = self.one_object(r)
            rooms = asked_rooms(a)
            lo, hi = self.window() or (None, None)
            edges = sorted(
                (
                    e
                    for e in self.graph.parent_edges(obj.id)
                    if e.parent in rooms
                    and (hi is None or e.start <= hi)
                    and (lo is None or e.end is None or e.end >= lo)
                ),
                key=lambda e: e.start,
            )  # "in exam room 1 on Tuesday": the stays that overlap the day
            if not edges:
                raise _UnanswerableError(f"{obj.name} was never in {self._room_names(rooms)}")
            edge = edges[-1] if a.order != "first" else edges[0]
            r.time = edge.start
            r.interval = (edge.start, edge.end if edge.end is not None else self.now)
            r.edges_used.append(edge.id)
            r.nodes_used += [obj.id, edge.parent]
            r.because = f"spatial edge {edge.id} puts {obj.name} in {self.graph.rooms[edge.parent].name} from {self._wall(edge.start)}"
            return
        found = self.state_spans() if a.focus is Focus.INTERVAL and a.relation is None else None
        if found is not None:
            obj, spans = found
            lo, hi = self.pick_span(spans)
            r.time, r.interval = lo, (lo, hi)
            r.duration = (hi - lo) / NS_PER_S
            r.nodes_used.append(obj.id)
            r.because = f"the state history of {obj.name} (node {obj.id}): '{a.state}' from {self._wall(lo)} to {self._wall(hi)}"
            return
        changes = self.state_changes()
        if changes:
            if a.nth is not None:
                # "the third time the kettle was put on": the n-th change, not the last
                nth = _nth(changes, a.nth)
                if nth is None:
                    raise _UnanswerableError(
                        f"the question asks for change {a.nth} but {len(changes)} were recorded"
                    )
                t, obj = nth
            else:
                t, obj = changes[0] if a.order == "first" else changes[-1]
            if len(changes) > 1 and a.order is None and a.nth is None:
                r.confidence = min(r.confidence, 0.6)
            r.time = t
            r.interval = (t, t)
            r.because = self._cite_changes([(t, obj)], r)
            return
        events = self.events()
        event = self.pick_event(events, r)
        if (
            a.focus is Focus.INTERVAL
            and len(events) > 1
            and a.nth is None
            and a.order is None
            and a.rank is None
        ):
            # a period asked about may span several of the matching events
            r.confidence = min(r.confidence, _ONE_OF_MANY)
        r.time = event.end if a.endpoint == "end" else event.start
        r.interval = (event.start, event.end)
        if a.focus is Focus.INTERVAL and a.relation is None:
            # "from when to when was I washing the car?": an activity logged as a run of steps
            # spans the run around the chosen step
            run = self._run_around(event, events)
            if len(run) > 1:
                r.interval = (run[0].start, max(e.end for e in run))
                r.nodes_used += [e.id for e in run if e.id != event.id]
                self.trace.append(f"run of consecutive matching steps -> events {_ids(run)}")
        r.duration = (event.end - event.start) / NS_PER_S
        r.nodes_used.append(event.id)
        r.edges_used += self._edges_to_targets(event)
        r.because = f"event {_cite(event, self.tz)}"

    def state_spans(self) -> tuple[ObjectNode, list[tuple[int, int]]] | None:
        """Return the object asked about and the spans (start, end ns) it spent in the state the
        question names ("open", "on", "running"), up to now, from its state history V^i.

        "During what period was the window open?", "how long was the TV on?": a device log
        answers these directly, whatever the events say. None when the question names no state,
        or the object has no history of it.
        """
        a = self.a
        if a.target is None or a.target.generic:
            return None
        wanted = self._wanted_state()
        if wanted is None:
            return None
        for oid in sorted(self.target_ids(), key=lambda o: -len(self.graph.objects[o].states)):
            obj = self.graph.objects[oid]
            spans: list[tuple[int, int]] = []
            samples = [x for x in obj.states if x.t <= self.now]
            for i, sample in enumerate(samples):
                if not _in_state(sample.state, wanted):
                    continue
                if spans and spans[-1][1] == sample.t:
                    continue
                end = samples[i + 1].t if i + 1 < len(samples) else self.now
                spans.append((sample.t, end))
            merged: list[tuple[int, int]] = []
            for lo, hi in spans:
                if merged and lo <= merged[-1][1]:
                    merged[-1] = (merged[-1][0], max(hi, merged[-1][1]))
                else:
                    merged.append((lo, hi))
            lo_w, hi_w = self.window() or (None, None)
            merged = [
                (lo, hi)
                for lo, hi in merged
                if (lo_w is None or hi >= lo_w) and (hi_w is None or lo <= hi_w)
            ]
            if merged:
                return obj, merged
        return None

    def pick_span(self, spans: list[tuple[int, int]]) -> tuple[int, int]:
        """Return the one span a question about a single period means (n-th, first, longest,
        else the last)."""
        a = self.a
        if a.rank is not None:
            best = max if a.rank == "most" else min
            return best(spans, key=lambda s: s[1] - s[0])
        nth = _nth(spans, a.nth) if a.nth is not None else None
        if nth is not None:
            return nth
        return spans[0] if a.order == "first" else spans[-1]

    def support_spans(self) -> tuple[ObjectNode, list[SpatialEdge]] | None:
        """Return the object asked about and its support/containment edges with the place the
        question names ("how long did the sweater hang on the drying rack?", "from when to when
        was the bike on the stand?"), up to now; None when the question names no such place or
        the graph holds no such edge."""
        a = self.a
        places = self.place_ids() - self.target_ids()
        if not places or a.target is None or a.target.generic or a.relation is not None:
            return None
        for oid in sorted(self.target_ids()):
            edges = [e for e in self._supports(oid, self.now) if e.parent in places]
            if edges:
                return self.graph.objects[oid], edges
        return None

    def duration(self, r: _Result) -> None:
        a = self.a
        target = a.target
        held = self.support_spans()
        if held is not None:
            obj, edges = held
            total = sum((e.end if e.end is not None else self.now) - e.start for e in edges)
            r.duration = total / NS_PER_S
            r.nodes_used += [obj.id, *{e.parent for e in edges}]
            r.edges_used += [e.id for e in edges]
            r.because = f"{obj.name} rested there {_fmt_duration(r.duration)} by spatial edges {', '.join(str(e.id) for e in edges)}"
            self.trace.append(
                f"support edges of {obj.name} -> {', '.join(str(e.id) for e in edges)}"
            )
            return
        found = self.state_spans() if a.relation is None else None
        if found is not None:
            obj, spans = found
            chosen = spans if (a.total or a.time.bounded) else [self.pick_span(spans)]
            lo_w, hi_w = self.window() or (None, None)
            total = sum(
                min(hi, hi_w if hi_w is not None else hi)
                - max(lo, lo_w if lo_w is not None else lo)
                for lo, hi in chosen
            )
            r.duration = max(0, total) / NS_PER_S
            r.interval = (chosen[0][0], chosen[-1][1])
            r.nodes_used.append(obj.id)
            r.because = f"the state history of {obj.name} (node {obj.id}): '{a.state}' for {_fmt_duration(r.duration)}"
            return
        if self.predicate_rooms and target is not None:
            obj = self.one_object(r)
            rooms = asked_rooms(a)
            lo = a.time.start
            hi = min(a.time.end, self.now) if a.time.end is not None else self.now
            total = 0
            for e in self.graph.parent_edges(obj.id):
                if e.parent not in rooms:
                    continue
                s, t = e.start, (e.end if e.end is not None else self.now)
                s, t = max(s, lo) if lo is not None else s, min(t, hi)
                if t > s:
                    total += t - s
                    r.edges_used.append(e.id)
            if not r.edges_used:
                raise _UnanswerableError(f"{obj.name} was never in {self._room_names(rooms)}")
            r.duration = total / NS_PER_S
            r.nodes_used += [obj.id, *sorted(rooms)]
            r.because = f"time {obj.name} spent in {self._room_names(rooms)} by its spatial edges"
            return
        events = self.events()
        if not events:
            raise _UnanswerableError(self.why_no_events())
        if a.total or (
            len(events) > 1
            and a.order is None
            and a.relation is None
            and a.rank is None
            and not a.definite
        ):
            total = sum(e.end - e.start for e in _merge_overlaps(events))
            r.duration = total / NS_PER_S
            r.nodes_used += [e.id for e in events]
            r.because = f"events {_ids(events)} last {_fmt_duration(r.duration)} in all"
            if not a.total:
                r.confidence = 0.7
            return
        event = self.pick_event(events, r)
        r.duration = (event.end - event.start) / NS_PER_S
        r.interval = (event.start, event.end)
        r.nodes_used.append(event.id)
        if len(events) > 1 and a.nth is None and a.order is None and a.rank is None:
            r.confidence = min(r.confidence, _ONE_OF_MANY)
        r.because = f"event {_cite(event, self.tz)} lasted {_fmt_duration(r.duration)}"

    def since(self, r: _Result) -> None:
        a = self.a
        target = a.target
        if a.seen and target is not None and not target.generic and not a.main.concepts:
            obj = self.one_object(r)
            t = self._last_seen(obj)
            if t < 0:
                raise _UnanswerableError(f"{obj.name} was never observed")
            r.nodes_used.append(obj.id)
        elif changes := self.state_changes():
            t = changes[0][0] if a.order == "first" else changes[-1][0]
            self._cite_changes([c for c in changes if c[0] == t], r)
        else:
            events = self.events()
            if a.order is None:
                a.order = "last"
            event = self.pick_event(events, r)
            t = event.end
            r.nodes_used.append(event.id)
        r.duration = max(0, self.now - t) / NS_PER_S
        r.time = t
        r.because = (
            f"the last occasion ended at {self._wall(t)}, {_fmt_duration(r.duration)} before now"
        )

    def appearance(self, r: _Result) -> None:
        obj = self.one_object(r)
        r.nodes_used.append(obj.id)
        text_words = {t.lower() for t in self.a.question.replace("?", " ").split()}
        caption = obj.caption.strip() or obj.object_class
        if {"colour", "color"} & text_words:
            colours = _words_in(obj, COLOURS)
            r.text = " and ".join(colours) if colours else caption
        elif "material" in text_words or "made" in text_words:
            materials = _words_in(obj, MATERIALS)
            r.text = " and ".join(materials) if materials else caption
        elif "pattern" in text_words:
            patterns = _words_in(obj, PATTERNS)
            r.text = " and ".join(patterns) if patterns else caption
        else:
            r.text = caption
        r.nodes = [obj.name]
        r.because = f"the caption of {obj.name} (node {obj.id})"

    def activity(self, r: _Result) -> None:
        a = self.a
        events = self.events()
        if not events:
            raise _UnanswerableError(self.why_no_events())
        if a.rank is not None and a.rank_by == "count":
            tally = Counter(_canonical(e.summary) for e in events)
            top = tally.most_common()
            pick = top[0][0] if a.rank == "most" else top[-1][0]
            chosen = [e for e in events if _canonical(e.summary) == pick]
            event = chosen[-1]
            r.text = self._told(event)
            r.nodes_used += [e.id for e in chosen]
            r.because = f"{len(chosen)} events {_ids(chosen)} share this summary"
            return
        single = (
            a.order is not None
            or a.nth is not None
            or a.rank is not None
            or a.time.point is not None
            or (a.relation is not None and a.relation not in ("during", "between"))
            or len(events) == 1
        )
        if single:
            event = self.pick_event(events, r)
            r.text = self._told(event)
            r.time = event.start
            r.interval = (event.start, event.end)
            r.nodes_used.append(event.id)
            r.edges_used += [e.id for e in self.graph.edges_of_event(event.id)]
            r.because = f"event {_cite(event, self.tz)}"
            return
        shown = events[-5:]
        r.text = "; ".join(f"{_clock(e.start, self.tz)} {e.summary.rstrip('.')}" for e in shown)
        r.nodes_used += [e.id for e in shown]
        r.time = shown[-1].start
        r.interval = (shown[0].start, shown[-1].end)
        r.because = f"events {_ids(shown)}"

    def _told(self, event: EventNode) -> str:
        """Return an event as an activity answer: its summary, then the objects it involved by
        name — a caption says "the silver notebook computer" where a person says "laptop"."""
        names = [
            _spoken_object(self.graph.objects[e.node])
            for e in self.graph.edges_of_event(event.id)
            if e.kind == "role" and e.node in self.graph.objects
        ]
        said = event.summary.strip()
        missing = [n for n in dict.fromkeys(names) if n.lower() not in said.lower()]
        return f"{said} ({', '.join(missing)})" if missing else said

    def history(self, r: _Result) -> None:
        obj = self.one_object(r)
        graph = self.graph
        window = self.window()
        events = [
            graph.events[ev]
            for ev in graph.events_of(obj.id)
            if ev in self.view.events
            and graph.events[ev].start <= self.now
            and (
                window is None
                or (
                    (window[0] is None or graph.events[ev].end >= window[0])
                    and (window[1] is None or graph.events[ev].start <= window[1])
                )
            )
        ]
        events.sort(key=lambda e: (e.start, e.id))
        if self.a.order == "last":
            events = events[-1:]
        elif self.a.order == "first":
            events = events[:1]
        if not events:
            raise _UnanswerableError(f"no event involving {obj.name} was observed")
        shown = events[-3:]
        parts = []
        for e in shown:
            role = next(
                (
                    edge.role
                    for edge in graph.edges_of_event(e.id)
                    if edge.node == obj.id and edge.role
                ),
                "",
            )
            room = graph.rooms[e.room].name if e.room is not None and e.room in graph.rooms else ""
            where = f" in the {_spoken(room)}" if room else ""
            said = f" ({_spoken(obj.name)}: {role})" if role else ""
            parts.append(f"{_clock(e.start, self.tz)}{where}: {e.summary.rstrip('.')}{said}")
            r.edges_used += [edge.id for edge in graph.edges_of_event(e.id) if edge.node == obj.id]
        r.text = "; ".join(parts)
        r.nodes_used += [obj.id, *(e.id for e in shown)]
        r.because = f"events {_ids(shown)} involve {obj.name} (node {obj.id})"

    def state(self, r: _Result) -> None:
        obj = self.one_object(r)
        t = self.moment()
        state = _state_at(obj, t)
        r.nodes_used.append(obj.id)
        if state is None:
            events = [
                self.graph.events[ev]
                for ev in self.graph.events_of(obj.id)
                if self.graph.events[ev].start <= t
            ]
            if not events:
                raise _UnanswerableError(f"no state of {obj.name} was observed")
            last = max(events, key=lambda e: e.end)
            role = next(
                (
                    edge.role
                    for edge in self.graph.edges_of_event(last.id)
                    if edge.node == obj.id and edge.role
                ),
                "",
            )
            if not role:
                raise _UnanswerableError(f"no state of {obj.name} was observed")
            r.text = role
            r.nodes_used.append(last.id)
            r.confidence = 0.6
            r.because = f"its role in event {_cite(last, self.tz)}"
            return
        r.text = state
        r.because = f"the state history of {obj.name} (node {obj.id}) at {self._wall(t)}"

    # -- helpers --------------------------------------------------------------------------------

    def _position(self, obj: ObjectNode, t: int) -> tuple[float, float, float] | None:
        sample = obj.position_at(t)
        if sample is None and obj.positions:
            sample = obj.positions[0]
        return sample.position if sample is not None else None

    def _edges_to_targets(self, event: EventNode) -> list[int]:
        objs = self.target_ids() | self.landmark_ids()
        return [
            e.id
            for e in self.graph.edges_of_event(event.id)
            if e.node in objs or e.kind == "location"
        ]

    def _room_names(self, rooms: Iterable[int]) -> str:
        return " or ".join(self.graph.rooms[r].name for r in sorted(rooms))

    def _wall(self, t: int) -> str:
        return format_wall(t, self.tz)


# -- rendering ---------------------------------------------------------------------------------


def _render(r: _Result, modality: Modality, a: Analysis, graph: EventGroundingGraph) -> Answer:
    tz = graph.timezone
    value: Any = unknown_value(modality)
    if modality is Modality.BINARY:
        if r.boolean is None:
            if r.nodes is not None:
                value = bool(r.nodes)
            elif r.text is not None and r.text.isdigit():
                value = int(r.text) > 0
            elif r.time is not None or r.text is not None:
                value = True
        else:
            value = r.boolean
    elif modality is Modality.TEXT:
        if r.text is not None:
            value = r.text
        elif r.boolean is not None:
            value = "yes" if r.boolean else "no"
        elif r.nodes is not None:
            value = ", ".join(r.nodes) or "none"
        elif r.time is not None:
            value = format_wall(r.time, tz)
        elif r.duration is not None:
            value = _fmt_duration(r.duration)
        elif r.position is not None:
            value = _fmt_position(r.position)
    elif modality is Modality.NODE:
        if r.nodes is not None:
            value = list(r.nodes)
        else:
            value = [graph.objects[n].name for n in r.nodes_used if n in graph.objects]
    elif modality is Modality.TIME_POINT:
        if r.time is not None:
            value = format_wall(r.time, tz)
    elif modality is Modality.TIME_INTERVAL:
        if r.interval is not None:
            value = [format_wall(r.interval[0], tz), format_wall(r.interval[1], tz)]
        elif r.time is not None:
            value = [format_wall(r.time, tz), format_wall(r.time, tz)]
    elif modality is Modality.DURATION:
        if r.duration is not None:
            value = float(r.duration)
        elif r.interval is not None:
            value = (r.interval[1] - r.interval[0]) / NS_PER_S
    elif modality is Modality.POSITION and r.position is not None:
        value = [float(v) for v in r.position]
    if value is None or (modality is Modality.NODE and not value and r.nodes is None):
        return Answer.unknown(
            modality,
            f"the question asks for {a.focus.value}, which has no {modality.value} form here",
        )
    nodes = tuple(dict.fromkeys(r.nodes_used))
    edges = tuple(dict.fromkeys(r.edges_used))
    explanation = _sentence(value, r, modality)
    return Answer(
        value,
        modality,
        round(max(0.05, min(1.0, r.confidence)), 3),
        tuple(dict.fromkeys([*nodes, *edges])),
        explanation,
        evidence_nodes=nodes,
        evidence_edges=edges,
    )


def _sentence(value: Any, r: _Result, modality: Modality) -> str:
    shown = value if not isinstance(value, list) else ", ".join(str(v) for v in value) or "none"
    if modality is Modality.BINARY:
        shown = "yes" if value else "no"
    elif modality is Modality.DURATION and isinstance(value, float):
        shown = _fmt_duration(value)
    # The citation goes in parentheses, not square brackets: a console that reads markup (rich,
    # as ``egg demo`` prints) takes "[nodes 3, 16]" for a style tag and drops it, leaving " .".
    cited = []
    if r.nodes_used:
        cited.append(f"nodes {', '.join(str(n) for n in dict.fromkeys(r.nodes_used))}")
    if r.edges_used:
        cited.append(f"edges {', '.join(str(e) for e in dict.fromkeys(r.edges_used))}")
    because = r.because.strip().rstrip(".:;, ")
    cite = f" ({'; '.join(cited)})" if cited else ""
    return f"{str(shown)[:300]}: {because}{cite}."


def _cite(event: EventNode, tz: str) -> str:
    return (
        f"{event.id} at {format_wall(event.start, tz)} ('{event.summary.strip().rstrip('.')[:80]}')"
    )


def _ids(events: Sequence[EventNode]) -> str:
    return _short([e.id for e in events])


def _shown(r: _Result, tz: str) -> str:
    """Return the value a projection produced, for the trace: the first form it filled."""
    if r.boolean is not None:
        return "yes" if r.boolean else "no"
    if r.nodes is not None:
        return ", ".join(r.nodes) or "none"
    if r.text is not None:
        return repr(r.text[:120])
    if r.interval is not None and r.interval[0] != r.interval[1] and r.duration is None:
        return f"{format_wall(r.interval[0], tz)}..{format_wall(r.interval[1], tz)}"
    if r.time is not None:
        return format_wall(r.time, tz)
    if r.duration is not None:
        return _fmt_duration(r.duration)
    return _fmt_position(r.position) if r.position is not None else "nothing"


def _local_hour(t: int, tz: str) -> float:
    """Return the wall-clock hour of ``t`` in the scene timezone (14.5 = 14:30)."""
    wall = format_wall(t, tz)
    return int(wall[11:13]) + int(wall[14:16]) / 60


def _short(ids: Sequence[int]) -> str:
    shown = [str(i) for i in dict.fromkeys(ids)]
    return ", ".join(shown[:8]) + (f" and {len(shown) - 8} more" if len(shown) > 8 else "")


def _clock(t: int, tz: str) -> str:
    return format_wall(t, tz)[11:16]


def _length(event: EventNode) -> int:
    return event.end - event.start


def _gap(event: EventNode, t: int) -> int:
    if event.start <= t <= event.end:
        return 0
    return min(abs(event.start - t), abs(event.end - t))


def _state_at(obj: ObjectNode, t: int) -> str | None:
    found = [s for s in obj.states if s.t <= t]
    return found[-1].state if found else None


def _room_containing(
    graph: EventGroundingGraph, position: tuple[float, float, float]
) -> int | None:
    for room in graph.rooms.values():
        if room.bounds is not None:
            lo, hi = room.bounds
            if all(lo[i] <= position[i] <= hi[i] for i in range(2)):
                return room.id
    if not graph.rooms:
        return None
    return min(graph.rooms.values(), key=lambda rm: math.dist(rm.position[:2], position[:2])).id


def _run_around(events: Sequence[EventNode], event: EventNode) -> tuple[int, int]:
    """Return the span of the run of time-sorted ``events`` (each within ``_STEP_GAP_NS`` of the
    last) that holds ``event``: one activity logged as steps."""
    k = next(i for i, e in enumerate(events) if e.id == event.id)
    lo_i, hi_i = k, k
    while lo_i > 0 and events[lo_i].start - events[lo_i - 1].end <= _STEP_GAP_NS:
        lo_i -= 1
    while hi_i + 1 < len(events) and events[hi_i + 1].start - events[hi_i].end <= _STEP_GAP_NS:
        hi_i += 1
    return events[lo_i].start, max(e.end for e in events[lo_i : hi_i + 1])


def _in_state(recorded: str, wanted: str) -> bool:
    """Return whether a state log's entry is the state wanted (``_ACTIVE``: any working one)."""
    state = _STATE_ALIASES.get(recorded.lower(), recorded.lower())
    return state not in _IDLE_STATES if wanted == _ACTIVE else state == wanted


def _nth(items: Sequence[_T], n: int) -> _T | None:
    """Return the n-th item (1-based; -1 the last, -2 the one before), or None past the ends."""
    if n == 0 or abs(n) > len(items):
        return None
    return items[n - 1] if n > 0 else items[n]


def _occasions(events: Sequence[EventNode]) -> list[EventNode]:
    """Return the time-sorted events with each run of overlapping ones kept once (its first):
    one occasion described by several captions."""
    out: list[EventNode] = []
    for e in events:
        if out and e.start <= out[-1].end:
            continue
        out.append(e)
    return out


def _merge_overlaps(events: Sequence[EventNode]) -> list[EventNode]:
    """Return the events with overlapping ones merged, so time is not counted twice."""
    merged: list[EventNode] = []
    for e in sorted(events, key=lambda ev: ev.start):
        if merged and e.start <= merged[-1].end:
            last = merged[-1]
            if e.end > last.end:
                merged[-1] = EventNode(last.id, last.start, e.end, last.summary)
        else:
            merged.append(e)
    return merged


def _words_in(obj: ObjectNode, vocabulary: dict[str, str]) -> list[str]:
    text = f"{obj.caption} {obj.name.replace('_', ' ')} " + " ".join(
        str(v) for v in obj.attributes.values() if isinstance(v, str)
    )
    seen: list[str] = []
    for word in text.lower().replace(",", " ").replace(".", " ").split():
        if word in vocabulary and word not in seen:
            seen.append(word)
    return seen


def _spoken_object(obj: ObjectNode) -> str:
    """Return an object as a person names it: its name without the index ("kitchen counter")."""
    words = [w for w in obj.name.split("_") if not w.isdigit()]
    return " ".join(words) or obj.object_class.replace("_", " ")


def _spoken(name: str) -> str:
    """Return a node name as words ("coffee_room" → "coffee room")."""
    return name.replace("_", " ")


def _canonical(summary: str) -> str:
    return " ".join(summary.lower().split()).rstrip(".")


def _fmt_duration(seconds: float) -> str:
    seconds = round(seconds)
    h, rest = divmod(seconds, 3600)
    m, s = divmod(rest, 60)
    parts = [f"{h} h"] if h else []
    if m:
        parts.append(f"{m} min")
    if s or not parts:
        parts.append(f"{s} s")
    return " ".join(parts)


def _fmt_position(p: Sequence[float]) -> str:
    return "(" + ", ".join(f"{v:.2f}" for v in p) + ")"

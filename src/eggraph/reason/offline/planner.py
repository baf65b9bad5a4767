"""``OfflinePlanner``: the paper's two selection stages (§V-B) without a language model.

Stage 1 returns T_Q (the question's time window, widened around an instant by the longest event
so that F^T's T ⊆ T_Q keeps the event in progress then, and narrowed to one side of an anchor
event for "before/after <event>") and L_Q (the rooms the question restricts events to; a room
that is the *predicate* of the question — "is the mug in the kitchen?" — restricts nothing).

Stage 2 returns O_Q (the objects the question names, among G^(1)'s) and E_Q (the events of G^(1)
whose summary or roles match the question's activity words and anchor). A question that names
neither objects nor activities ("what happened this morning?") keeps every event of G^(1), so
that G_Q is not the empty graph of the staged strategy's fourth case.
"""

from __future__ import annotations

from eggraph.graph import EventGroundingGraph, View
from eggraph.prune import TimeWindow
from eggraph.reason.offline.engine import OfflineEngine
from eggraph.reason.offline.grounding import GraphIndex
from eggraph.reason.offline.intent import Analysis, Focus
from eggraph.reason.offline.program import Relate, Scan
from eggraph.reason.offline.selection import (
    activity_scores,
    all_anchor_events,
    best_candidates,
    involves,
    is_static,
    mentions_word,
    needs_history,
)

_POINT_SLACK_NS = 60 * 1_000_000_000


class OfflinePlanner:
    """A ``Planner`` (``eggraph.prune.Planner``) that reads questions with ``OfflineEngine``.

    Args:
        engine: the shared engine; give the answerer the same one to read each question once.
    """

    def __init__(self, engine: OfflineEngine | None = None) -> None:
        self.engine = engine or OfflineEngine()

    def stage1(
        self, question: str, graph: EventGroundingGraph, now: int
    ) -> tuple[TimeWindow | None, frozenset[int] | None]:
        """Return (T_Q, L_Q) for ``question`` asked at ``now`` (ns), from its program: the main
        scan's window (narrowed to one side of the anchor's occasions under a ``Relate``) and
        the rooms that restrict its events."""
        analysis = self.engine.analysis(graph, question, now)
        program = self.engine.program(graph, question, now)
        index = self.engine.index(graph)
        main = program.main
        window = time_window(main, index.longest_event) if main is not None else None
        relate = program.source
        if isinstance(relate, Relate):
            anchors = all_anchor_events(analysis, graph.view(), index)
            if anchors:
                lo = min(graph.events[e].start for e in anchors)
                hi = max(graph.events[e].end for e in anchors)
                start = window.start if window else None
                end = window.end if window else None
                if relate.relation in ("after", "between"):
                    start = lo if start is None else max(start, lo)
                if relate.relation in ("before", "between"):
                    end = hi if end is None else min(end, hi)
                if start is not None and end is not None and end < start:
                    start, end = end, start
                window = TimeWindow(start, end)
        if index.latest_end > now and (window is None or window.end is None or window.end > now):
            # the memory as of ``now``: what happened later has not been observed yet
            start = window.start if window is not None else None
            window = TimeWindow(start if start is None or start <= now else now, now)
        rooms = main.room_ids if main is not None else frozenset()
        return window, (rooms if rooms else None)

    def stage2(
        self, question: str, graph: EventGroundingGraph, view: View, now: int
    ) -> tuple[frozenset[int], frozenset[int]]:
        """Return (O_Q, E_Q) chosen among the objects and events of G^(1) = ``view``.

        O_Q is given only when the answer needs the objects' histories (where an object is,
        what happened to it, its state): then F^H brings in its events at every location (§V-B).
        Otherwise the planner merges objects and events itself (the events of E_Q that involve
        the named objects, as O*_Q/E*_Q would) and passes only E_Q, so that G_Q holds the
        occasions the question is about and not every event the objects ever took part in.
        Questions about the first or last occasion keep only the few earliest or latest.
        """
        a = self.engine.analysis(graph, question, now)
        index = self.engine.index(graph)
        kept = view.spatial
        main = a.main
        objects: set[int] = set()
        for mention in main.mentions:
            objects |= {o for o in mention.candidates if o in kept}
        if is_static(a):
            return frozenset(), frozenset()  # answered from the spatial layer alone
        anchors: set[int] = set()
        if a.anchor is not None:
            anchors = all_anchor_events(a, view, index)
            if not anchors:
                # "after X" when X never happened: nothing qualifies
                return frozenset(), frozenset()
        targets = (
            best_candidates(a.target)
            if a.target is not None and not a.target.generic and a.every != "time"
            else set()  # "always X?" must see the occasions without X too
        )
        if main.concepts and _single(a) and not needs_history(a):
            return frozenset(), frozenset(self._occasions(a, view, targets, now) | anchors)
        scores: dict[int, float] | None = None
        if main.concepts:
            scores = activity_scores(main, set(view.events), index)
        elif not main.mentions:
            # the main clause names nothing: every event of G^(1) may hold the answer
            scores = dict.fromkeys(view.events, 1.0)
        if needs_history(a):
            events = set(scores) if scores is not None else set()
            return frozenset(objects), frozenset(events | anchors)
        if (
            a.rank is not None
            and a.rank_by == "count"
            and targets
            and main.concepts
            and view.is_whole_graph
            and a.anchor is None
        ):
            return frozenset(), frozenset(self._ranked(a, targets, index))
        if scores is None:
            scores = {
                ev: 1.0
                for o in (targets or objects)
                for ev in graph.events_of(o)
                if ev in view.events
            }
        elif targets:
            scores = _involving(graph, scores, targets)
        events = _extremes(graph, scores, a, now)
        return frozenset(), frozenset(events | anchors)

    def _occasions(self, a: Analysis, view: View, targets: set[int], now: int) -> set[int]:
        """Return the few earliest or latest events matching the main clause, found lazily."""
        graph = view.graph
        index = self.engine.index(graph)
        docs = index.match_docs(a.main.concepts)
        if not docs:
            return set()
        floor = max(docs.values()) - _TIER
        program = self.engine.program(graph, a.question, now)
        window = time_window(program.main, index.longest_event) if program.main else None
        lo = window.start if window is not None else None
        hi = now if window is None or window.end is None else min(window.end, now)
        landmarks = [m for m in a.landmarks if m.candidates]
        if lo is not None:
            lo -= index.longest_event  # an event may start before the window it ends in
        found: set[int] = set()
        for ev in index.events_in_order(
            (d for d, score in docs.items() if score >= floor),
            latest_first=a.order != "first",
            start=lo,
            end=hi,
        ):
            if ev not in view.events:
                continue
            if targets and not any(e.node in targets for e in graph.edges_of_event(ev)):
                continue
            if not all(
                involves(graph, ev, best_candidates(m)) or mentions_word(index, ev, m)
                for m in landmarks
            ):
                continue  # "the last thing I wiped with the rag": the rag's wipes, not any
            found.add(ev)
            if len(found) >= _KEEP_EXTREMES:
                break
        return found

    @staticmethod
    def _ranked(a: Analysis, targets: set[int], index: GraphIndex) -> set[int]:
        """Return the matching events of the most (least) often used targets, from doc tallies.

        "Which mug was used most often for coffee?" over a whole lifetime: the per-text tallies
        of the index give each mug's count in O(matching texts); E_Q is then the winners'
        matching events, not every coffee event ever.
        """
        docs = index.match_docs(a.main.concepts)
        if not docs:
            return set()
        floor = max(docs.values()) - _TIER
        chosen = {d for d, score in docs.items() if score >= floor}
        tally = dict.fromkeys(targets, 0)
        for doc in chosen:
            for obj, n in index.objects_of_doc.get(doc, {}).items():
                if obj in tally:
                    tally[obj] += n
        best = max(tally.values()) if a.rank == "most" else min(tally.values())
        winners = {o for o, n in tally.items() if n == best}
        return {
            ev
            for o in winners
            for ev in index.graph.events_of(o)
            if index.doc_of_event.get(ev) in chosen
        }


def _single(a: Analysis) -> bool:
    """Return whether the question is about one occasion: the first, the last, or any one."""
    return (
        a.rank is None
        and a.anchor is None
        and a.nth is None  # "the second time": every occasion must stay to count to two
        and a.every is None  # "every day", "always": so must every occasion to check them all
        and not a.negated
        and (a.order is not None or a.focus in (Focus.SINCE, Focus.YESNO))
        and a.focus not in (Focus.COUNT, Focus.DURATION)
    )


def time_window(scan: Scan, longest_event_ns: int) -> TimeWindow | None:
    """Return T_Q for a program's scan: its window, or its instant widened by the longest event
    (so that F^T's T ⊆ T_Q keeps the event in progress then)."""
    start, end = scan.span if scan.span is not None else (None, None)
    if scan.point is not None and start is None and end is None:
        pad = longest_event_ns + _POINT_SLACK_NS
        start, end = scan.point - pad, scan.point + pad
    if start is None and end is None:
        return None
    return TimeWindow(start, end)


_KEEP_EXTREMES = 3
_TIER = 0.3


def _involving(
    graph: EventGroundingGraph, scores: dict[int, float], objects: set[int]
) -> dict[int, float]:
    """Return the scored events that have an event edge to one of ``objects`` (the merge)."""
    linked = sum(len(graph.edges_of_node(o)) for o in objects)
    if linked < len(scores):
        return {ev: scores[ev] for o in objects for ev in graph.events_of(o) if ev in scores}
    return {
        ev: s
        for ev, s in scores.items()
        if any(e.node in objects for e in graph.edges_of_event(ev))
    }


def _extremes(
    graph: EventGroundingGraph, scores: dict[int, float], a: Analysis, now: int
) -> set[int]:
    """Return the events a question about one occasion needs: the earliest or latest few."""
    if not _single(a) or len(scores) <= _KEEP_EXTREMES:
        return set(scores)
    floor = max(scores.values()) - _TIER
    past = [ev for ev, s in scores.items() if s >= floor and graph.events[ev].start <= now]
    past.sort(key=lambda ev: (graph.events[ev].start, ev))
    chosen = past[:_KEEP_EXTREMES] if a.order == "first" else past[-_KEEP_EXTREMES:]
    return set(chosen)

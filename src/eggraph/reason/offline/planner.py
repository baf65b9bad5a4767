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
from eggraph.reason.offline.intent import Analysis
from eggraph.reason.offline.selection import anchor_events, constraint_rooms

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
        """Return (T_Q, L_Q) for ``question`` asked at ``now`` (ns)."""
        analysis = self.engine.analysis(graph, question, now)
        index = self.engine.index(graph)
        window = time_window(analysis, index.longest_event)
        if analysis.anchor is not None:
            anchors = anchor_events(analysis, graph.view(), index)
            if anchors:
                lo = min(graph.events[e].start for e in anchors)
                hi = max(graph.events[e].end for e in anchors)
                start = window.start if window else None
                end = window.end if window else None
                if analysis.relation == "after":
                    start = lo if start is None else max(start, lo)
                elif analysis.relation == "before":
                    end = hi if end is None else min(end, hi)
                if start is not None and end is not None and end < start:
                    start, end = end, start
                window = TimeWindow(start, end)
        if index.latest_end > now and (window is None or window.end is None or window.end > now):
            # the memory as of ``now``: what happened later has not been observed yet
            start = window.start if window is not None else None
            window = TimeWindow(start if start is None or start <= now else now, now)
        rooms = constraint_rooms(analysis)
        return window, (frozenset(rooms) if rooms else None)

    def stage2(
        self, question: str, graph: EventGroundingGraph, view: View, now: int
    ) -> tuple[frozenset[int], frozenset[int]]:
        """Return (O_Q, E_Q) chosen among the objects and events of G^(1) = ``view``."""
        analysis = self.engine.analysis(graph, question, now)
        index = self.engine.index(graph)
        kept = view.spatial
        main = analysis.main
        objects: set[int] = set()
        for mention in main.mentions:
            objects |= {o for o in mention.candidates if o in kept}
        events: set[int] = set()
        if main.concepts:
            events |= index.match_events(main.concepts, within=view.events).ids
        elif not main.mentions:
            # the main clause names nothing: every event of G^(1) may hold the answer
            events |= view.events
        if analysis.anchor is not None:
            events |= anchor_events(analysis, view, index)
        return frozenset(objects), frozenset(events)


def time_window(analysis: Analysis, longest_event_ns: int) -> TimeWindow | None:
    """Return T_Q for an analysis: its window, or an instant widened by the longest event."""
    time = analysis.time
    start, end = time.start, time.end
    if time.point is not None and start is None and end is None:
        pad = longest_event_ns + _POINT_SLACK_NS
        start, end = time.point - pad, time.point + pad
    if start is None and end is None:
        return None
    return TimeWindow(start, end)

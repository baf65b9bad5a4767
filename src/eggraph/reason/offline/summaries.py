"""Answers "what did I do this morning / yesterday / last week?" with a summary (issue 14).

The program of such a question is ``activity(scan(window=...))``: the activity of the events
in a window, nothing else asked. Listing their captions answers it for three events, not for a
day of thirty or a week of two hundred; a person says what they did and how often ("made
coffee twice, worked at the laptop and washed the red mug"). The levels above the events
(``eggraph.graph.levels``) compose that summary deterministically from G_Q's events in the
window: their aggregate's most frequent activities, in the order they first happened, with
their counts.
"""

from __future__ import annotations

from eggraph.clock import format_wall
from eggraph.graph import View, levels_of
from eggraph.reason.base import Answer, Modality
from eggraph.reason.offline.program import Program, Scan

MIN_EVENTS = 3
"""Fewer events in the window are answered by their captions, as before: a summary of one or
two events says less than the events do."""


def period_summary(program: Program, view: View, modality: Modality) -> Answer | None:
    """Return the summary answer of a "what did I do <when>?" ``program``, or None when the
    program asks anything else (an activity, an object, a room, an anchor, an ordinal)."""
    root = program.root
    scan = root.events
    if (
        modality is not Modality.TEXT
        or root.kind != "activity"
        or root.target is not None
        or root.modifiers
        or not isinstance(scan, Scan)
        or scan.span is None
        or scan.point is not None
        or scan.at
        or scan.light
        or scan.missing
        or scan.activity
        or scan.objects
        or scan.rooms
    ):
        return None
    start, end = scan.span
    graph = view.graph
    events = sorted(
        (
            ev
            for ev in view.events
            if (start is None or graph.events[ev].start >= start)
            and (end is None or graph.events[ev].end <= end)
        ),
        key=lambda ev: (graph.events[ev].start, ev),
    )
    if len(events) < MIN_EVENTS:
        return None
    levels = levels_of(graph)
    text = levels.summary(levels.aggregate(events))
    tz = graph.timezone
    first, last = graph.events[events[0]], graph.events[events[-1]]
    explanation = (
        f"{len(events)} events from {format_wall(first.start, tz)} to "
        f"{format_wall(last.end, tz)}, summarized by activity (events {events[0]}..{events[-1]})"
    )
    return Answer(
        text[0].upper() + text[1:], modality, 1.0, tuple(events), explanation, program=str(program)
    )

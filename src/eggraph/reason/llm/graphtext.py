"""G_Q as prompt text, in the reference implementation's JSON or eggraph's compact form.

The paper serializes G_Q to JSON for the answering prompt (§V-B) and its ablations count those
tokens (Table II). ``reference`` reproduces that JSON (``formats.reference``) for comparisons;
``compact`` (``formats.compact``) carries the same facts in fewer tokens and is the default.
Both are made inert for the prompt: in the JSON, ``<`` and ``>`` are written as ``\\u003c`` and
``\\u003e`` (the same JSON value), so no caption can close the ``<graph>`` block it sits in.

A G_Q of more events than a prompt should list (a year's "which mug did I use most often?"
keeps every coffee of every mug) is written by ``levelled_text`` instead: its aggregates —
exact counts and time spent per object and activity, over all its events — the latest days'
and episodes' summaries, and the events ``eggraph.prune.drill_down`` picks, in full.
"""

from __future__ import annotations

import json
from collections.abc import Callable

from eggraph.clock import format_wall
from eggraph.errors import ReasonerError
from eggraph.formats.compact import quote, token, view_to_compact
from eggraph.formats.reference import view_to_reference_dict
from eggraph.graph import View, levels_of
from eggraph.prune import drill_down
from eggraph.reason.llm.prompts import aggregate_lines, level_lines

GraphText = Callable[[View, bool], str]


def reference_text(view: View, histories: bool = True) -> str:
    """Return the reference JSON of ``view`` as one line, with ``<``/``>`` escaped."""
    text = json.dumps(view_to_reference_dict(view, histories=histories), ensure_ascii=False)
    return text.replace("<", "\\u003c").replace(">", "\\u003e")


def compact_text(view: View, histories: bool = True) -> str:
    """Return the compact text of ``view``."""
    return view_to_compact(view, histories=histories)


GRAPH_FORMATS: dict[str, GraphText] = {"compact": compact_text, "reference": reference_text}


def graph_text(view: View, format: str = "compact", *, histories: bool = True) -> str:
    """Return ``view`` serialized for a prompt in ``format`` (``compact`` or ``reference``)."""
    writer = GRAPH_FORMATS.get(format)
    if writer is None:
        names = ", ".join(GRAPH_FORMATS)
        raise ReasonerError(
            f"unknown graph format {format!r}; expected one of {names}", field="format"
        )
    return writer(view, histories)


LIST_SAMPLES = 400
"""The most history entries (position samples and room or support edges, over G_Q's objects)
written one by one; beyond them ``levelled_text`` gives each object's latest ones only."""


LATEST_OBJECTS = 10
"""The objects whose latest position, room and support a levelled answer prompt gives."""
ANSWER_ACTIVITIES = 20
"""The activities a levelled answer prompt lists (G_Q's, most frequent first)."""


def needs_levels(view: View, list_events: int) -> bool:
    """Return whether ``view`` is too large to write whole: more than ``list_events`` events,
    or its objects' histories more than ``LIST_SAMPLES`` entries (a year of a mug's moves)."""
    if len(view.events) > list_events:
        return True
    graph = view.graph
    entries = 0
    for obj in view.objects():
        entries += len(obj.positions) + len(graph.parent_edges(obj.id))
        if entries > LIST_SAMPLES:
            return True
    return False


def levelled_text(view: View, list_events: int) -> str:
    """Return the text of a G_Q too large to write whole: levels, then a few events.

    The rooms; TOTALS, OBJECTS and ACTIVITIES over every event of G_Q; each object's latest
    position, room and support and every room it was ever in (from its spatial edges); the
    latest days and episodes; then ``list_events`` events in full, with their roles — the first
    and last of each activity, then the latest (``drill_down``).
    """
    graph = view.graph
    tz = graph.timezone
    levels = levels_of(graph)
    drilled = drill_down(view, levels, list_events)
    lines = [
        f"Local time {tz}; x y z in m, map frame. This part of the memory holds "
        f"{len(view.events)} events and long histories, too many to list: TOTALS, OBJECTS and "
        f"ACTIVITIES count all of them; {len(drilled.shown.events)} events are listed in full "
        "under EVENTS (the first and last of each activity, then the latest)."
    ]
    rooms = view.rooms()
    if rooms:
        lines.append("ROOMS: id name")
        lines += [f"{r.id} {token(r.name)}" for r in rooms]
    totals, _ = aggregate_lines(view, drilled.totals, max_activities=ANSWER_ACTIVITIES)
    lines += totals
    # the objects G_Q is most about (F^H brings in every object that shared an event with them)
    objects = sorted(
        view.objects(), key=lambda o: (-getattr(drilled.totals.objects.get(o.id), "count", 0), o.id)
    )[:LATEST_OBJECTS]
    if objects:
        lines.append(
            "LATEST (the most involved objects): object id; at time x y z; in room since; "
            "on|in holder since; ever in room ids"
        )
    for obj in objects:
        parts = [str(obj.id)]
        if obj.positions:
            last = obj.positions[-1]
            xyz = " ".join(f"{c:.2f}" for c in last.position)
            parts.append(f"at {format_wall(last.t, tz)} {xyz}")
        edges = sorted(graph.parent_edges(obj.id), key=lambda e: (e.start, e.id))
        in_rooms = [e for e in edges if e.parent in graph.rooms]
        held = [e for e in edges if e.parent in graph.objects]
        if in_rooms:
            e = in_rooms[-1]
            parts.append(f"in {token(graph.rooms[e.parent].name)} since {format_wall(e.start, tz)}")
        if held and held[-1].end is None:
            e = held[-1]
            holder = token(graph.objects[e.parent].name)
            parts.append(f"{e.relation} {e.parent} {holder} since {format_wall(e.start, tz)}")
        ever = sorted({e.parent for e in in_rooms})
        if ever:
            parts.append("ever in " + " ".join(map(str, ever)))
        lines.append("; ".join(parts))
    more, _ = level_lines(view, levels) if view.events else ([], ())
    lines += more
    lines.append("EVENTS: id start..end room summary; roles: object id role")
    for event in drilled.shown.event_nodes():
        room = graph.rooms.get(event.room) if event.room is not None else None
        where = token(room.name) if room is not None else "-"
        line = (
            f"{event.id} {format_wall(event.start, tz)}..{format_wall(event.end, tz)[11:]} "
            f"{where} {quote(event.summary)}"
        )
        roles = [
            f"{e.node} {quote(e.role)}"
            for e in graph.edges_of_event(event.id)
            if e.kind == "role" and e.node in view.spatial
        ]
        lines.append(line + ("; roles: " + "; ".join(roles) if roles else ""))
    return "\n".join(lines) + "\n"

"""JSON of the graph's records as the API returns them, and the queries that select them.

Every function here reads the graph, so the routes call them on the memory's thread
(``MemoryHost.call``). Times go out twice: ``start``/``end`` in ns (what programs compute with)
and ``start_text``/``end_text`` as wall-clock text in the scene timezone (what people read);
times come in as either.
"""

from __future__ import annotations

import re
from collections.abc import Iterable
from typing import Any

from eggraph.clock import coerce_time, format_wall
from eggraph.errors import EggError
from eggraph.graph import ROBOT, EventGroundingGraph, EventNode, ObjectNode, View
from eggraph.reason.base import Answer

MAX_PAGE = 1000
"""The most events one ``GET /events`` page holds."""


def parse_time(graph: EventGroundingGraph, value: str | None, field: str) -> int | None:
    """Return ``value`` (ns digits or ``YYYY-MM-DD HH:MM:SS`` in the scene zone) in ns, or None."""
    if value is None or not value.strip():
        return None
    text = value.strip()
    if text.lstrip("-").isdigit():
        return int(text)
    return coerce_time(text, graph.timezone, field=field)


def event_json(graph: EventGroundingGraph, event: EventNode) -> dict[str, Any]:
    """Return one event: interval, summary, room, robot, position and its objects' roles."""
    tz = graph.timezone
    objects = []
    for edge in graph.edges_of_event(event.id):
        if edge.kind == "role" and edge.node in graph.objects:
            obj = graph.objects[edge.node]
            objects.append({"id": obj.id, "name": obj.name, "role": edge.role})
    room = graph.rooms.get(event.room) if event.room is not None else None
    return {
        "id": event.id,
        "start": event.start,
        "end": event.end,
        "start_text": format_wall(event.start, tz),
        "end_text": format_wall(event.end, tz),
        "summary": event.summary,
        "room": room.name if room is not None else None,
        "room_id": event.room,
        "robot": event.attributes.get(ROBOT) if event.has_attributes else None,
        "position": list(event.position) if event.position is not None else None,
        "objects": objects,
    }


def select_events(
    graph: EventGroundingGraph,
    *,
    start: int | None,
    end: int | None,
    room: str | None,
    obj: str | None,
    robot: str | None,
    offset: int,
    limit: int,
    spread: bool = False,
) -> dict[str, Any]:
    """Return one page of the events overlapping [start, end] in ``room``, with ``obj``, by ``robot``.

    Events are in start order (then id), so pages are stable while the memory grows at its
    end. The candidates start from the narrowest index — the room's or the object's events,
    else the time index — and the other filters test each. ``spread`` makes the page ``limit``
    events spread evenly over everything that matches (a zoomed-out timeline's sample)
    instead of the ``limit`` after ``offset``.
    """
    if limit < 1 or limit > MAX_PAGE:
        raise EggError(f"limit must be 1..{MAX_PAGE}, got {limit}", field="limit")
    if offset < 0:
        raise EggError(f"offset must be >= 0, got {offset}", field="offset")
    candidates: list[Iterable[int]] = []
    if room is not None:
        candidates.append(graph.events_in_room(graph.resolve_room(_ref(room)).id))
    if obj is not None:
        candidates.append(graph.events_of(graph.resolve_object(_ref(obj)).id))
    events = graph.events
    if candidates:
        ids = set(candidates[0]).intersection(*candidates[1:])
        chosen = [
            events[i]
            for i in ids
            if (start is None or events[i].end >= start) and (end is None or events[i].start <= end)
        ]
        chosen.sort(key=lambda e: (e.start, e.id))
    else:
        chosen = [events[i] for i in graph.events_overlapping(start, end)]
    if robot is not None:
        chosen = [e for e in chosen if e.has_attributes and e.attributes.get(ROBOT) == robot]
    if spread and len(chosen) > limit:
        step = len(chosen) / limit
        page = [chosen[int(k * step)] for k in range(limit)]
        offset, after = 0, len(chosen)
    else:
        page = chosen[offset : offset + limit]
        after = offset + len(page)
    return {
        "total": len(chosen),
        "offset": offset,
        "limit": limit,
        "next_offset": after if after < len(chosen) else None,
        "events": [event_json(graph, e) for e in page],
    }


def _ref(text: str) -> str | int:
    """Return a room or object reference: an id when it is digits, else a name."""
    return int(text) if text.isdigit() else text


def object_json(graph: EventGroundingGraph, ref: str) -> dict[str, Any]:
    """Return an object's attributes, position and state histories, and its events' ids."""
    obj = graph.resolve_object(_ref(ref))
    tz = graph.timezone
    last = obj.positions[-1].t if obj.positions else None
    room = graph.room_of_object_at(obj.id, last) if last is not None else None
    return {
        **object_brief(graph, obj, None),
        "caption": obj.caption,
        "attributes": obj.attributes,
        "room": graph.rooms[room].name if room is not None else None,
        "positions": [
            {"t": p.t, "time": format_wall(p.t, tz), "position": list(p.position)}
            for p in obj.positions
        ],
        "states": [{"t": s.t, "time": format_wall(s.t, tz), "state": s.state} for s in obj.states],
        "events": sorted(set(graph.events_of(obj.id)), key=lambda i: graph.events[i].start),
    }


def object_brief(graph: EventGroundingGraph, obj: ObjectNode, at: int | None) -> dict[str, Any]:
    """Return an object's name and class, and its position and room at ``at`` (None: last)."""
    sample = (
        obj.position_at(at) if at is not None else (obj.positions[-1] if obj.positions else None)
    )
    room = graph.room_of_object_at(obj.id, sample.t) if sample is not None else None
    return {
        "id": obj.id,
        "name": obj.name,
        "object_class": obj.object_class,
        "position": list(sample.position) if sample is not None else None,
        "position_t": sample.t if sample is not None else None,
        "room_id": room,
    }


def objects_at(
    graph: EventGroundingGraph, at: int | None, offset: int, limit: int
) -> dict[str, Any]:
    """Return one page of every object with where it was at ``at`` (None: its last position)."""
    if limit < 1 or limit > MAX_PAGE * 10:
        raise EggError(f"limit must be 1..{MAX_PAGE * 10}, got {limit}", field="limit")
    ids = sorted(graph.objects)
    page = ids[offset : offset + limit] if offset >= 0 else []
    after = offset + len(page)
    return {
        "total": len(ids),
        "offset": offset,
        "next_offset": after if after < len(ids) else None,
        "at": at,
        "objects": [object_brief(graph, graph.objects[i], at) for i in page],
    }


def summary_json(graph: EventGroundingGraph) -> dict[str, Any]:
    """Return counts, time span, timezone, robots and each room with its extent on the plan.

    A room's ``extent`` is its bounds when the graph has them, else the box around what was
    seen in it (its events' camera positions and its objects' positions) — what the explorer's
    floor plan draws; None when nothing placed it.
    """
    tz = graph.timezone
    span = graph.time_span()
    robots: dict[str, int] = {}
    for event in graph.events.values():
        if event.has_attributes and ROBOT in event.attributes:
            name = str(event.attributes[ROBOT])
            robots[name] = robots.get(name, 0) + 1
    rooms = []
    for room in sorted(graph.rooms.values(), key=lambda r: r.id):
        if room.layer != "room":
            continue
        events = graph.events_in_room(room.id)
        rooms.append(
            {
                "id": room.id,
                "name": room.name,
                "position": list(room.position),
                "events": len(events),
                "extent": _extent(graph, room.id, events),
            }
        )
    return {
        "timezone": tz,
        "events": len(graph.events),
        "objects": len(graph.objects),
        "rooms": rooms,
        "spatial_edges": len(graph.spatial_edges),
        "event_edges": len(graph.event_edges),
        "start": span[0] if span else None,
        "end": span[1] if span else None,
        "start_text": format_wall(span[0], tz) if span else None,
        "end_text": format_wall(span[1], tz) if span else None,
        "robots": robots,
    }


EXTENT_SAMPLE = 200
"""Events per room whose positions bound a room without bounds (a sample keeps /summary fast)."""


def _extent(graph: EventGroundingGraph, room_id: int, events: list[int]) -> list[float] | None:
    room = graph.rooms[room_id]
    if room.bounds is not None:
        lo, hi = room.bounds
        return [lo[0], lo[1], hi[0], hi[1]]
    points = []
    step = max(1, len(events) // EXTENT_SAMPLE)
    for event_id in events[::step]:
        event = graph.events[event_id]
        if event.position is not None:
            points.append(event.position)
        for node in graph.objects_of_event(event_id):
            sample = graph.objects[node].position_at(event.end)
            if sample is not None:
                points.append(sample.position)
    if not points:
        return None
    xs = [p[0] for p in points]
    ys = [p[1] for p in points]
    return [min(xs), min(ys), max(xs), max(ys)]


_CITATION = re.compile(r"\((nodes [\d, ]+)?(?:; )?(edges [\d, ]+)?\)\.?\s*$")


def evidence_kinds(graph: EventGroundingGraph, answer: Answer, now: int) -> dict[str, list[int]]:
    """Return an answer's evidence sorted into events, objects, rooms and edges, for highlighting.

    Node and edge ids are separate spaces that ``Answer.evidence`` holds together, so an id
    alone does not say which it is: ``Answer.evidence_nodes`` and ``evidence_edges`` do, where
    the reasoner gives them (the offline one does); else a citation at the end of the
    explanation — "(nodes 5, 0, 11; edges 13, 15)" — is read when present; else (a reasoner
    that cites none) every id is taken as a node's. When no event is cited,
    ``seen_in`` adds, for the first evidence objects, the latest event at or before ``now``
    that involved each: where an answer rests on a position, that is the observation behind it.
    """
    nodes, edges = list(answer.evidence), []
    cited = _CITATION.search(answer.explanation)
    if answer.evidence_nodes or answer.evidence_edges:
        nodes, edges = list(answer.evidence_nodes), list(answer.evidence_edges)
    elif cited and (cited.group(1) or cited.group(2)):
        nodes = _numbers(cited.group(1))
        edges = _numbers(cited.group(2))
    # dicts as ordered sets: an answer over a year can cite thousands of events
    found: dict[str, dict[int, None]] = {
        "events": dict.fromkeys(i for i in nodes if i in graph.events),
        "objects": dict.fromkeys(i for i in nodes if i in graph.objects),
        "rooms": dict.fromkeys(i for i in nodes if i in graph.rooms),
        "spatial_edges": dict.fromkeys(i for i in edges if i in graph.spatial_edges),
        "seen_in": {},
    }
    found["event_edges"] = dict.fromkeys(
        i for i in edges if i not in graph.spatial_edges and i in graph.event_edges
    )
    for i in found["event_edges"]:
        role = graph.event_edges[i]
        found["events"][role.event] = None
        if role.node in graph.objects:
            found["objects"][role.node] = None
    for i in found["spatial_edges"]:
        inclusion = graph.spatial_edges[i]
        for end in (inclusion.parent, inclusion.child):
            found["objects" if end in graph.objects else "rooms"][end] = None
    if not found["events"]:
        for obj in list(found["objects"])[:SEEN_IN]:
            last = _seen_in(graph, obj, now)
            if last is not None:
                found["seen_in"][last] = None
    return {kind: list(ids) for kind, ids in found.items()}


SEEN_IN = 5
"""Evidence objects whose last sighting is looked up."""


def _seen_in(graph: EventGroundingGraph, obj: int, now: int) -> int | None:
    """Return the event that recorded ``obj``'s last position at or before ``now``, if any.

    A position sample is taken at an event's first or last frame, so the event overlaps the
    sample's instant: the time index finds it in O(log n + k), where walking the object's
    events would cost thousands of steps for a mug used every day.
    """
    sample = graph.objects[obj].position_at(now)
    if sample is None:
        return None
    events = graph.events
    involved = [
        e for e in graph.events_overlapping(sample.t, sample.t) if obj in graph.objects_of_event(e)
    ]
    return max(involved, key=lambda e: (events[e].end, e), default=None)


EVIDENCE_EVENTS = 100
"""Evidence events an answer sends in full (``evidence_events``); ``evidence_span`` covers all."""


def evidence_events(graph: EventGroundingGraph, kinds: dict[str, list[int]]) -> dict[str, Any]:
    """Return the first ``EVIDENCE_EVENTS`` evidence events in full and the span of all of them.

    A client lighting up the evidence needs each shown event and the window that holds them
    all; rendering every one of a count over a year's events would cost more than the answer.
    """
    ids = [*kinds["events"], *kinds["seen_in"]]
    events = [graph.events[i] for i in ids]
    span = [min(e.start for e in events), max(e.end for e in events)] if events else None
    return {
        "evidence_events": [event_json(graph, e) for e in events[:EVIDENCE_EVENTS]],
        "evidence_span": span,
    }


def _numbers(text: str | None) -> list[int]:
    return [int(n) for n in re.findall(r"\d+", text)] if text else []


def subgraph(view: View) -> EventGroundingGraph:
    """Return G_Q as a graph of its own: copies of the view's nodes and edges, ids kept.

    The native format writes whole graphs; a view is id sets over the served graph, so its
    records are copied (``add_records`` takes records that belong to no other graph).
    """
    from dataclasses import replace

    graph = view.graph
    out = EventGroundingGraph(graph.timezone)
    out.attributes.update(graph.attributes)
    rooms = [replace(r, attributes=dict(r.attributes)) for r in view.rooms()]
    objects = [
        replace(
            o, attributes=dict(o.attributes), positions=list(o.positions), states=list(o.states)
        )
        for o in view.objects()
    ]
    kept_rooms = {r.id for r in rooms}
    events = [
        EventNode(
            e.id,
            e.start,
            e.end,
            e.summary,
            e.room if e.room in kept_rooms else None,
            e.poses,
            e.position,
            dict(e.attributes) if e.has_attributes else None,
        )
        for e in view.event_nodes()
    ]
    out.add_records(
        rooms=rooms,
        objects=objects,
        events=events,
        spatial_edges=view.spatial_edge_list(),
        event_edges=view.event_edge_list(),
    )
    return out

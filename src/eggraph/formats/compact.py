"""The compact prompt text of a subgraph G_Q: the reference JSON's facts in fewer tokens.

The paper puts the JSON serialisation of G_Q into the answering prompt (§V-B) and reports the
token cost (Table II); the reference implementation's JSON (``formats/reference.py``) spends most
of its tokens on repeated keys, brackets, full timestamps and trailing ``.0``s. This text says the
same things once:

- a header states the scene timezone, the units and the reading rule for rooms, once, and each
  section's legend names only the sub-lines it uses;
- rooms, objects and events are one line each, with their node id first (so an answer can cite
  it); an event's role edges follow on one line as ``object id "role"`` pairs;
- events are grouped under a day header (date and weekday), so their times are ``HH:MM:SS``;
  position and state histories group their samples by day the same way, and observation poses
  are stamped in seconds after the event's start (the reference's resolution is 1 s too);
- numbers are written in their shortest form (``0`` not ``0.0``) at the reference's rounding
  (3 decimals, i.e. mm);
- edge ids are left out: they number rows of the reference's edge table, they are not facts.

Beyond the reference it carries the room nodes, every object's class, its operational states,
the room memberships (spatial edges of G_Q) that the events shown do not already imply under
the rule "an object stays in the room of its last event" (§V-A), and what each object rests on
or in (support edges: where = place + room) — facts G_Q holds that the
reference shape has no place for. ``tests/llm/test_compact.py`` reads the text back and checks it
against the reference JSON, fact by fact.

Every free text that came from observation (names, classes, captions, summaries, roles) is data,
so it is written as a JSON string literal, with ``<`` and ``>`` escaped as well: a caption can
neither end its line, nor close a quote, nor close a tag the prompt wraps the graph in, and the
prompt tells the model that quoted text is never an instruction.
"""

from __future__ import annotations

import json
import re
from bisect import bisect_right
from collections.abc import Iterable, Sequence

from eggraph.clock import NS_PER_S, to_datetime, wall_formatter
from eggraph.graph import EventGroundingGraph, ObjectNode, ObservationPose, Pose, SpatialEdge, View

_BARE = re.compile(r"[A-Za-z0-9_.\-]+")


def quote(text: str) -> str:
    """Return ``text`` as an inert JSON string literal (``<`` and ``>`` escaped too)."""
    return json.dumps(text, ensure_ascii=False).replace("<", "\\u003c").replace(">", "\\u003e")


def token(text: str) -> str:
    """Return an identifier-like ``text`` as is, anything else quoted (names are data too)."""
    return text if _BARE.fullmatch(text) else quote(text)


def number(value: float) -> str:
    """Return ``value`` rounded to 3 decimals in its shortest form (``1.5``, ``0``, ``-2.125``)."""
    text = f"{round(value, 3):.3f}".rstrip("0").rstrip(".")
    return "0" if text in ("-0", "") else text


def _xyz(values: Sequence[float]) -> str:
    return " ".join(number(v) for v in values)


def _pose(pose: Pose) -> str:
    return f"{_xyz(pose.position)} {_xyz(pose.orientation)}"


class _Days:
    """Formats stamps (ns) in the scene timezone: day headers and ``HH:MM:SS`` times."""

    def __init__(self, timezone: str) -> None:
        self.timezone = timezone
        self._wall = wall_formatter(timezone)

    def day(self, t: int) -> str:
        return self._wall(t)[:10]

    def header(self, t: int) -> str:
        return to_datetime(t, self.timezone).strftime("%Y-%m-%d %A")

    def clock(self, t: int) -> str:
        return self._wall(t)[11:]

    def full(self, t: int) -> str:
        return self._wall(t)

    def grouped(self, samples: Iterable[tuple[int, str]]) -> str:
        """Return ``day: t value, t value; day: ...`` for time-sorted (t, value) samples."""
        groups: list[tuple[str, list[str]]] = []
        for t, value in samples:
            day = self.day(t)
            if not groups or groups[-1][0] != day:
                groups.append((day, []))
            groups[-1][1].append(f"{self.clock(t)} {value}")
        return "; ".join(f"{day}: {', '.join(items)}" for day, items in groups)


def _membership(edges: Sequence[SpatialEdge], obj: int, view: View, days: _Days) -> str | None:
    """Return ``day: time room, ...`` for the room memberships the events shown do not imply.

    The header's rule (§V-A): an object is in the room of its latest event until its next event
    elsewhere. An edge says nothing more when it starts at a shown event of ``obj`` in that room
    and ends when the next shown event of ``obj`` elsewhere starts (or is open when there is
    none); only the other edges are written, each valid from its time on — ``until t`` marks an
    end that the next written edge does not.
    """
    graph = view.graph
    shown = sorted(
        (graph.events[e].start, graph.events[e].room)
        for e in graph.events_of(obj)
        if e in view.events
    )
    # a year's object has 10^4 edges and events: find "the next shown event elsewhere" by
    # bisecting to the first later event and jumping over its run of events in one room
    times = [t for t, _ in shown]
    run_end = list(range(len(shown)))
    for i in range(len(shown) - 2, -1, -1):
        if shown[i + 1][1] == shown[i][1]:
            run_end[i] = run_end[i + 1]
    at_event = set(shown)
    written: list[SpatialEdge] = []
    for edge in sorted(edges, key=lambda e: (e.start, e.id)):
        j = bisect_right(times, edge.start)
        if j < len(shown) and shown[j][1] == edge.parent:
            j = run_end[j] + 1
        next_elsewhere = shown[j][0] if j < len(shown) else None
        if (edge.start, edge.parent) not in at_event or edge.end != next_elsewhere:
            written.append(edge)
    if not written:
        return None
    samples: list[tuple[int, str]] = []
    for i, edge in enumerate(written):
        parent = graph.rooms.get(edge.parent) or graph.objects.get(edge.parent)
        name = token(parent.name) if parent is not None else str(edge.parent)
        following = written[i + 1].start if i + 1 < len(written) else None
        if edge.end is not None and edge.end != following:
            name += f" until {days.full(edge.end)}"
        samples.append((edge.start, name))
    return days.grouped(samples)


def _object_lines(
    obj: ObjectNode, view: View, days: _Days, edges: Sequence[SpatialEdge], *, histories: bool
) -> list[str]:
    lines = [f"{obj.id} {token(obj.name)} [{token(obj.object_class)}] {quote(obj.caption)}"]
    graph = view.graph
    rooms = [e for e in edges if e.parent in graph.rooms]
    membership = _membership(rooms, obj.id, view, days) if rooms else None
    if membership is not None:
        lines.append(f"  in: {membership}")
    places = sorted((e for e in edges if e.parent in graph.objects), key=lambda e: (e.start, e.id))
    if places:
        lines.append("  rests: " + days.grouped(_rest(e, graph, days) for e in places))
    if histories and obj.positions:
        lines.append("  pos: " + days.grouped(_unchanged_marked(obj)))
    if obj.states:
        lines.append("  state: " + days.grouped((s.t, quote(s.state)) for s in obj.states))
    return lines


def _rest(edge: SpatialEdge, graph: EventGroundingGraph, days: _Days) -> tuple[int, str]:
    """Return (start, "on 12 white_desk_0 until ...") for a support or containment edge."""
    text = f"{edge.relation} {edge.parent} {token(graph.objects[edge.parent].name)}"
    if edge.end is not None:
        text += f" until {days.full(edge.end)}"
    return edge.start, text


def _unchanged_marked(obj: ObjectNode) -> list[tuple[int, str]]:
    """Return (t, "x y z") per position sample, with ``=`` where it repeats the previous one.

    Furniture and objects left alone are measured at the same place event after event; writing
    ``=`` keeps every sample's time (a fact of V^i) for one token instead of nine.
    """
    samples: list[tuple[int, str]] = []
    previous: str | None = None
    for p in obj.positions:
        xyz = _xyz(p.position)
        samples.append((p.t, "=" if xyz == previous else xyz))
        previous = xyz
    return samples


def _poses_line(poses: Sequence[ObservationPose], start: int) -> str:
    """Return the observation poses p_T, stamped in whole seconds after the event's start.

    The reference stamps them to the second too; ``-`` stands for a missing base pose.
    """

    def row(p: ObservationPose) -> str:
        base = _pose(p.base) if p.base is not None else "-"
        return f"{(p.t - start) // NS_PER_S:+d} {base} | {_pose(p.camera)}"

    return "  obs: " + ", ".join(row(p) for p in poses)


def view_to_compact(view: View, *, histories: bool = True) -> str:
    """Return the compact text of the subgraph ``view`` (see the module docstring).

    ``histories=False`` leaves out position and observation-pose histories, as
    ``view_to_reference_dict(view, histories=False)`` does.
    """
    graph = view.graph
    days = _Days(graph.timezone)
    lines = [
        f"Local time {graph.timezone}; x y z in m, map frame; objects stay in their last "
        "event's room unless in: says otherwise."
    ]
    rooms = view.rooms()
    if rooms:
        lines.append("ROOMS: id name (x y z)")
        lines += [f"{r.id} {token(r.name)} ({_xyz(r.position)})" for r in rooms]
    by_child: dict[int, list[SpatialEdge]] = {}
    for edge in view.spatial_edge_list():
        by_child.setdefault(edge.child, []).append(edge)
    body: list[str] = []
    for obj in view.objects():
        body += _object_lines(obj, view, days, by_child.get(obj.id, []), histories=histories)
    if body:
        lines.append("OBJECTS: id name [class] caption" + _legend(body, _OBJECT_LEGENDS))
        lines += body
    body = _event_lines(view, days, histories=histories)
    if body:
        lines.append("EVENTS by day: id start-end room summary" + _legend(body, _EVENT_LEGENDS))
        lines += body
    return "\n".join(lines) + "\n"


_OBJECT_LEGENDS = (
    ("  in: ", "; in: day: time room (from then on)"),
    ("  rests: ", "; rests: day: time on|in id holder (from then on)"),
    ("  pos: ", "; pos: day: time x y z (= unchanged)"),
    ("  state: ", "; state: day: time state"),
)
_EVENT_LEGENDS = (
    ("  roles: ", "; roles: object id role"),
    ("  obs: ", "; obs: +seconds base x y z qx qy qz qw | camera x y z qx qy qz qw"),
)


def _legend(body: Sequence[str], legends: Sequence[tuple[str, str]]) -> str:
    """Return the column legends of the sub-line kinds that ``body`` uses (none for the others)."""
    text = "\n".join(body)
    return "".join(legend for mark, legend in legends if mark in text)


def _event_lines(view: View, days: _Days, *, histories: bool) -> list[str]:
    graph = view.graph
    roles: dict[int, list[str]] = {}
    for role in view.event_edge_list():
        if role.kind == "role":
            roles.setdefault(role.event, []).append(f"{role.node} {quote(role.role)}")
    lines: list[str] = []
    day = ""
    for ev in view.event_nodes():
        if days.day(ev.start) != day:
            day = days.day(ev.start)
            lines.append(f"== {days.header(ev.start)}")
        end = days.clock(ev.end) if days.day(ev.end) == day else days.full(ev.end)
        room = graph.rooms.get(ev.room) if ev.room is not None else None
        where = token(room.name) if room is not None else "-"
        line = f"{ev.id} {days.clock(ev.start)}-{end} {where} {quote(ev.summary)}"
        lines.append(line)
        if ev.id in roles:
            lines.append("  roles: " + "; ".join(roles[ev.id]))
        if histories and ev.poses:
            lines.append(_poses_line(ev.poses, ev.start))
    return lines

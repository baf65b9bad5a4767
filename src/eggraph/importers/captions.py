"""Caption memories (ReMEmbR-style ``{id: {summary, time, position, theta}}``) → EGG events.

A caption memory is what a robot that only captions its video keeps: per clip a sentence, a
time (ns) and the robot's planar pose. Each caption becomes an event node (§IV-A) with that
pose as its observation pose, and the EGG's other layers are recovered from it:

- the room: the room-layer node of a given spatial layer (``--spatial``, e.g. a Hydra import)
  whose bounds hold the robot's position; without one, one room per cluster of positions
  (single linkage within ``cluster_radius``), named by the room word its captions use most
  ("kitchen", "office"), else ``area_<k>``;
- the objects: the nouns of the caption that name objects (``eggraph.importers.nouns``),
  grounded to an existing object of that class in the event's room (the nearest to the robot
  when several), else created with that class and contained in the room from then on; the
  person (``<object0>``, "he") is the actor, never an object; each gets its role in the event.

The memory says when a clip was captioned, not how long it was: every event lasts ``duration``.
"""

from __future__ import annotations

import math
from collections import Counter
from collections.abc import Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from eggraph.clock import NS_PER_S, zone
from eggraph.errors import SourceError
from eggraph.graph import EventGroundingGraph, ObjectNode, ObservationPose, Pose, RoomNode, Vec3
from eggraph.importers.common import (
    mapping,
    number,
    read_json,
    room_containing,
    room_layer,
    rooms_of_object,
    slug,
    unique_name,
)
from eggraph.importers.nouns import Mention, mentions, words

DEFAULT_DURATION_NS = 20 * NS_PER_S
"""Length given to each captioned clip (the memory does not record it)."""

DEFAULT_CLUSTER_RADIUS = 2.0
"""Metres within which two caption positions belong to the same room (single linkage)."""

MAX_NS = 2**63 - 1

ROOM_WORDS = (
    "living room",
    "dining room",
    "meeting room",
    "conference room",
    "coffee room",
    "break room",
    "kitchen",
    "office",
    "bedroom",
    "bathroom",
    "hallway",
    "corridor",
    "laboratory",
    "lab",
    "garage",
    "lobby",
    "lounge",
    "workshop",
    "classroom",
    "library",
)
"""Room words a caption may use for where it is, longest first."""


@dataclass(frozen=True, slots=True)
class Caption:
    """One caption of the memory: key, text, time (ns), robot position (m), heading (rad)."""

    key: str
    summary: str
    time: int
    position: Vec3
    theta: float


@dataclass
class CaptionReport:
    """What a caption import made."""

    source: Path
    events: int = 0
    rooms_added: list[str] = field(default_factory=list)
    objects_added: int = 0
    objects_grounded: int = 0
    outside_rooms: int = 0

    def summary(self) -> str:
        """Return one line a person reads after the import."""
        text = (
            f"{self.source}: {self.events} events, {len(self.rooms_added)} rooms added "
            f"({', '.join(self.rooms_added) or 'none'}), {self.objects_added} objects added, "
            f"{self.objects_grounded} mentions grounded to existing objects"
        )
        if self.outside_rooms:
            text += f"; {self.outside_rooms} captions outside every room"
        return text


def read_captions(path: str | Path) -> list[Caption]:
    """Return the captions of a memory file, sorted by time; a bad record → ``SourceError``.

    Accepts ``{id: record}`` (the reference's file) or a list of records with an optional
    ``id``. ``theta`` is optional (0); ``position`` may have two coordinates (z = 0).
    """
    source = Path(path)
    doc = read_json(source)
    if isinstance(doc, dict):
        items: Iterable[tuple[str, Any]] = ((str(k), v) for k, v in doc.items())
    elif isinstance(doc, list):
        items = (
            (str(v.get("id", i)) if isinstance(v, dict) else str(i), v) for i, v in enumerate(doc)
        )
    else:
        raise SourceError("expected an object of captions by id, or a list", file=source)
    captions = []
    for key, raw in items:
        record = mapping(raw, source, key)
        summary = record.get("summary")
        if not isinstance(summary, str):
            raise SourceError(
                f"expected a string, got {summary!r}"[:100], file=source, field=f"{key}.summary"
            )
        time = record.get("time")
        if isinstance(time, bool) or not isinstance(time, int) or not 0 <= time <= MAX_NS:
            raise SourceError(
                f"expected a time in ns since the epoch (64-bit), got {time!r}"[:120],
                file=source,
                field=f"{key}.time",
            )
        position = record.get("position")
        if not isinstance(position, list) or len(position) not in (2, 3):
            raise SourceError(
                f"expected [x, y] or [x, y, z], got {position!r}"[:120],
                file=source,
                field=f"{key}.position",
            )
        xyz = [number(v, source, f"{key}.position[{i}]") for i, v in enumerate(position)]
        theta = number(record.get("theta", 0.0), source, f"{key}.theta")
        captions.append(
            Caption(key, summary, time, (xyz[0], xyz[1], xyz[2] if len(xyz) == 3 else 0.0), theta)
        )
    captions.sort(key=lambda c: (c.time, c.key))
    return captions


def import_captions(
    path: str | Path,
    *,
    graph: EventGroundingGraph | None = None,
    timezone: str | None = None,
    duration_ns: int = DEFAULT_DURATION_NS,
    cluster_radius: float = DEFAULT_CLUSTER_RADIUS,
) -> tuple[EventGroundingGraph, CaptionReport]:
    """Return ``graph`` (or a new one) with one event per caption of ``path``, and a report.

    Args:
        path: the caption memory (JSON).
        graph: a spatial layer to attach the events to (its rooms' bounds locate them).
        timezone: the scene's IANA timezone (the stamps are UTC ns; it only changes how times
            are printed and parsed); default: the graph's, else UTC.
        duration_ns: each event's length.
        cluster_radius: metres of single-linkage clustering when the graph has no room bounds.
    """
    source = Path(path)
    if timezone is not None:
        zone(timezone)
    captions = read_captions(source)
    if graph is None:
        graph = EventGroundingGraph(timezone or "UTC")
    elif timezone is not None:
        graph.timezone = timezone
    report = CaptionReport(source)
    bounded = [r for r in room_layer(graph) if r.bounds is not None]
    if bounded:
        rooms: list[RoomNode | None] = []
        for caption in captions:
            room = room_containing(graph, caption.position)
            rooms.append(room)
            report.outside_rooms += room is None
    else:
        rooms = list(_cluster_rooms(graph, captions, cluster_radius, report))
    for caption, room in zip(captions, rooms, strict=True):
        roles: dict[int, str] = {}
        for mention in mentions(caption.summary):
            obj = _ground(graph, mention, room, caption, report)
            roles.setdefault(obj.id, _role_text(mention))
        heading = _yaw(caption.theta)
        pose = Pose(caption.position, heading)
        graph.add_event(
            caption.time,
            caption.time + duration_ns,
            caption.summary,
            room=room.id if room is not None else None,
            roles=roles,
            poses=(ObservationPose(caption.time, pose, pose),),
            attributes={"source": f"{source.name}#{caption.key}"},
        )
        report.events += 1
    return graph, report


def _role_text(mention: Mention) -> str:
    return f"{mention.role} ({mention.verb})" if mention.verb else mention.role


def _yaw(theta: float) -> tuple[float, float, float, float]:
    """Return the quaternion (x, y, z, w) of a heading ``theta`` (rad) about +z (REP-103)."""
    return (0.0, 0.0, math.sin(theta / 2), math.cos(theta / 2))


def _ground(
    graph: EventGroundingGraph,
    mention: Mention,
    room: RoomNode | None,
    caption: Caption,
    report: CaptionReport,
) -> ObjectNode:
    """Return the object a mention refers to: an existing one of its class in the event's room
    (nearest to the robot), else a new one contained in that room from the caption's time."""
    same_class = [o for o in graph.objects.values() if o.object_class == mention.object_class]
    if room is not None:
        candidates = [o for o in same_class if room.id in rooms_of_object(graph, o.id)]
    else:
        candidates = [o for o in same_class if not rooms_of_object(graph, o.id)]
    if candidates:
        chosen = min(candidates, key=lambda o: (_distance(o, caption.position), o.id))
        if chosen.attributes.get("source") != f"captions:{report.source.name}":
            report.objects_grounded += 1
        return chosen
    name = unique_name((o.name for o in graph.objects.values()), slug(mention.object_class))
    obj = graph.add_object(
        name,
        mention.object_class,
        f"A {mention.object_class.replace('_', ' ')} named in the robot's captions.",
        attributes={"source": f"captions:{report.source.name}"},
    )
    if room is not None:
        graph.add_spatial_edge(room.id, obj.id, caption.time)
    report.objects_added += 1
    return obj


def _distance(obj: ObjectNode, position: Vec3) -> float:
    if not obj.positions:
        return math.inf
    return math.dist(obj.positions[-1].position[:2], position[:2])


def _cluster_rooms(
    graph: EventGroundingGraph,
    captions: list[Caption],
    radius: float,
    report: CaptionReport,
) -> Iterable[RoomNode]:
    """Yield each caption's room: one per single-linkage cluster of positions within ``radius``.

    A grid of ``radius``-sized cells finds the neighbours, so it stays O(n) for a long memory.
    """
    parent = list(range(len(captions)))

    def find(i: int) -> int:
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    cells: dict[tuple[int, int], list[int]] = {}
    for i, c in enumerate(captions):
        key = (math.floor(c.position[0] / radius), math.floor(c.position[1] / radius))
        for dx in (-1, 0, 1):
            for dy in (-1, 0, 1):
                for j in cells.get((key[0] + dx, key[1] + dy), ()):
                    if math.dist(c.position[:2], captions[j].position[:2]) <= radius:
                        parent[find(i)] = find(j)
        cells.setdefault(key, []).append(i)
    clusters: dict[int, list[int]] = {}
    for i in range(len(captions)):
        clusters.setdefault(find(i), []).append(i)
    room_of: dict[int, RoomNode] = {}
    taken = {r.name for r in graph.rooms.values()}
    for members in sorted(clusters.values(), key=lambda m: m[0]):
        votes = Counter(w for i in members for w in _room_words(captions[i].summary))
        stem = slug(votes.most_common(1)[0][0]) if votes else "area"
        name = stem if stem not in taken and stem != "area" else unique_name(taken, stem)
        taken.add(name)
        xs = [captions[i].position for i in members]
        centre = tuple(sum(p[k] for p in xs) / len(xs) for k in range(3))
        pad = radius / 2
        lo = (min(p[0] for p in xs) - pad, min(p[1] for p in xs) - pad, 0.0)
        hi = (max(p[0] for p in xs) + pad, max(p[1] for p in xs) + pad, 3.0)
        room = graph.add_room(
            name,
            (centre[0], centre[1], centre[2]),
            bounds=(lo, hi),
            attributes={"source": f"captions:{report.source.name}", "captions": len(members)},
        )
        report.rooms_added.append(name)
        for i in members:
            room_of[i] = room
    return (room_of[i] for i in range(len(captions)))


def _room_words(text: str) -> list[str]:
    """Return the room words of ``text`` (``"in a coffee room"`` → ``["coffee room"]``)."""
    joined = " ".join(words(text))
    found = []
    for word in ROOM_WORDS:
        count = f" {joined} ".count(f" {word} ")
        found += [word] * count
        joined = joined.replace(word, " ")
    return found

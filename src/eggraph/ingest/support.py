"""Support and containment: what each object rests on or in (where = place + room, §III, §V-A).

The paper's spatial edges say which room holds an object; a person asking "where is the red mug?"
wants the place too — "on the white desk in the office". This module keeps, per object, a spatial
edge from the furniture it rests on (relation ``"on"``) or the container it is in (``"in"``),
valid from when it was seen there until it was seen elsewhere. Two sources decide it, at each
sighting's first and last frame:

- **roles**: the event edge's role text of the object names a place of the same event ("placed
  on the table", "put in the fridge"), or the place's role names the object ("the laptop sits on
  it"). A role describes how the event ends, so it decides the last frame only.
- **geometry**: the object's position lies within the footprint of a furniture object of the
  room and just above its top (a surface: "on"), or inside its box (a shelf's planks: "on"; a
  container: "in"). The furniture's box is its fused visible extent when the builder measured one
  (rendered datasets), else a footprint by class centred on its position, whose top is twice the
  position's height (furniture stands on the floor and its position is its box's centre).

Everything is incremental: the state is the graph itself (the open support edges, the furniture's
positions and placements), so ``--append`` continues where the last build stopped, and each
event costs O(furniture in its room).
"""

from __future__ import annotations

import re
from collections.abc import Callable, Mapping
from functools import cache
from typing import NamedTuple

from eggraph.graph import EventGroundingGraph, ObjectNode, SpatialEdge, Vec3
from eggraph.perception.geometry import Extent

SURFACES: dict[str, tuple[float, float]] = {
    "table": (1.2, 0.8),
    "desk": (1.5, 0.7),
    "counter": (3.4, 0.6),
    "bench": (1.5, 0.4),
    "sofa": (2.2, 0.9),
    "bed": (2.0, 1.6),
    "nightstand": (0.5, 0.4),
    "sideboard": (1.6, 0.5),
    "dresser": (1.2, 0.5),
    "island": (2.0, 1.0),
    "stool": (0.4, 0.4),
}
"""Classes objects rest *on* the top of, with a footprint (m, width × depth) for when no extent
was measured; the footprint is laid square (its longer side both ways), the orientation being
unknown."""

RACKS: dict[str, tuple[float, float]] = {
    "shelf": (1.4, 0.4),
    "bookcase": (1.0, 0.4),
    "bookshelf": (1.0, 0.4),
    "rack": (1.0, 0.4),
}
"""Classes objects rest *on* inside the box of (planks at several heights)."""

CONTAINERS: dict[str, tuple[float, float]] = {
    "fridge": (0.7, 0.7),
    "refrigerator": (0.7, 0.7),
    "cupboard": (1.0, 0.5),
    "cabinet": (1.0, 0.5),
    "drawer": (0.6, 0.5),
    "box": (0.5, 0.45),
    "cardboard_box": (0.5, 0.45),
    "bin": (0.4, 0.4),
    "trash_can": (0.4, 0.4),
    "basket": (0.5, 0.4),
    "sink": (0.5, 0.4),
    "microwave": (0.5, 0.4),
    "oven": (0.6, 0.6),
    "dishwasher": (0.6, 0.6),
}
"""Classes objects are *in* when inside their box."""

ALIASES: dict[str, str] = {
    "worktop": "counter",
    "countertop": "counter",
    "couch": "sofa",
    "shelves": "shelf",
    "shelving": "shelf",
    "cupboards": "cupboard",
    "closet": "cabinet",
    "wardrobe": "cabinet",
    "tables": "table",
    "desks": "desk",
}
"""Words a role may use for a place class."""

MARGIN = 0.1
"""How far (m) beyond a furniture box an object's centre may lie and still rest on it."""

ABOVE = 0.18
"""How far (m) above a surface's top an object's centre may lie: a kettle's or a bottle's is
0.1 m up, while a hand holds things 0.2–0.3 m above a table (held is on nothing)."""

BELOW = 0.1
"""How far (m) below a surface's top an object's centre may lie: a measured top can take in a
mug that stood on it when the furniture was seen (its mask box reaches above the top)."""

RELATIONS = ("on", "in")
"""The support and containment relations of ``SpatialEdge.relation``."""

_PREPOSITIONS = {"on": "on", "onto": "on", "upon": "on", "in": "in", "into": "in", "inside": "in"}
_WORD = re.compile(r"[a-z]+")


@cache
def place_kind(object_class: str) -> str | None:
    """Return ``"surface"``, ``"rack"``, ``"container"`` or None for an object class.

    Cached: every sighting asks it of each furniture object in the room, and a dataset has a
    few dozen classes.
    """
    key = object_class.lower().replace(" ", "_")
    if key in SURFACES:
        return "surface"
    if key in RACKS:
        return "rack"
    if key in CONTAINERS:
        return "container"
    return None


class _Box(NamedTuple):
    """A furniture box in the map frame: footprint corners and vertical range (m).

    A named tuple: every sighting makes one per furniture object of its room, and a frozen
    dataclass took three times as long to make.
    """

    lo: Vec3
    hi: Vec3


def _box(obj: ObjectNode, extent: Extent | None) -> _Box | None:
    """Return the box of furniture ``obj``: its measured extent, else its class footprint."""
    if extent is not None:
        return _Box(extent.lo, extent.hi)
    if not obj.positions:
        return None
    x, y, z = obj.positions[-1].position
    key = obj.object_class.lower().replace(" ", "_")
    width, depth = SURFACES.get(key) or RACKS.get(key) or CONTAINERS[key]
    half = max(width, depth) / 2
    return _Box((x - half, y - half, 0.0), (x + half, y + half, max(2 * z, 0.0)))


def resting_place(
    position: Vec3,
    furniture: list[tuple[ObjectNode, str, _Box]],
) -> tuple[ObjectNode, str] | None:
    """Return the furniture ``position`` rests on or in, with the relation, or None.

    Among the candidates whose footprint holds the position, the one whose footprint centre is
    nearest (relative to its size) wins: a mug at a table's edge belongs to that table, not to
    a shelf whose generous class footprint reaches it.
    """
    x, y, z = position
    best: tuple[float, ObjectNode, str] | None = None
    for obj, kind, box in furniture:
        (x0, y0, z0), (x1, y1, z1) = box.lo, box.hi
        if not (x0 - MARGIN <= x <= x1 + MARGIN and y0 - MARGIN <= y <= y1 + MARGIN):
            continue
        if kind == "surface":
            if not z1 - BELOW <= z <= z1 + ABOVE:
                continue
        elif not z0 - MARGIN <= z <= z1 + MARGIN:
            continue
        cx, cy = (x0 + x1) / 2, (y0 + y1) / 2
        score = max(abs(x - cx) / max(x1 - x0, 0.1), abs(y - cy) / max(y1 - y0, 0.1))
        if best is None or score < best[0]:
            best = (score, obj, "in" if kind == "container" else "on")
    return (best[1], best[2]) if best is not None else None


def _words(text: str) -> list[str]:
    return [ALIASES.get(w, w) for w in _WORD.findall(text.lower())]


def _names(obj: ObjectNode) -> set[str]:
    """Return the words that refer to ``obj`` in a role: its class's words."""
    return set(_words(obj.object_class.replace("_", " "))) | {obj.object_class.lower()}


def place_from_roles(
    obj: ObjectNode, roles: Mapping[int, str], graph: EventGroundingGraph
) -> tuple[ObjectNode, str] | None:
    """Return the place of the same event that the roles put ``obj`` on or in, or None.

    ``roles`` maps each object of the event to its role text. The object's own role counts when
    a support preposition is followed (within four words) by a word of a place of the event
    ("left on the table"); a place's role counts when it names the object's class and then
    "on it" / "in it" ("the laptop sits on it").
    """
    places = [
        graph.objects[o]
        for o in roles
        if o != obj.id and o in graph.objects and place_kind(graph.objects[o].object_class)
    ]
    if not places:
        return None
    words = _words(roles.get(obj.id, ""))
    for i, word in enumerate(words):
        relation = _PREPOSITIONS.get(word)
        if relation is None:
            continue
        following = set(words[i + 1 : i + 5])
        for place in places:
            if _names(place) & following:
                kind = place_kind(place.object_class)
                return place, "in" if kind == "container" and relation == "in" else relation
    mine = _names(obj)
    for place in places:
        words = _words(roles.get(place.id, ""))
        for i in range(len(words) - 1):
            if words[i] in _PREPOSITIONS and words[i + 1] == "it" and mine & set(words[:i]):
                return place, _PREPOSITIONS[words[i]]
    return None


class SupportTracker:
    """Keeps every object's support edge up to date as sightings arrive in time order.

    ``extent_of`` returns the measured box of a furniture object (None when only its position
    is known). The open edge of each object is looked up once and then kept here, so a long
    history costs nothing per sighting.
    """

    def __init__(
        self, graph: EventGroundingGraph, extent_of: Callable[[ObjectNode], Extent | None]
    ) -> None:
        self.graph = graph
        self.extent_of = extent_of
        self.rooms: dict[int, set[int]] = {}
        self.room_of: dict[int, int] = {}
        self.open: dict[int, SpatialEdge | None] = {}
        for obj in graph.objects.values():
            if place_kind(obj.object_class) is not None and obj.positions:
                room = graph.room_of_object_at(obj.id, obj.positions[-1].t)
                if room is not None:
                    self.furnish(obj, room)

    def furnish(self, obj: ObjectNode, room: int) -> None:
        """Record that furniture ``obj`` stands in ``room`` (furniture does not move)."""
        old = self.room_of.get(obj.id)
        if old is not None:
            self.rooms[old].discard(obj.id)
        self.room_of[obj.id] = room
        self.rooms.setdefault(room, set()).add(obj.id)

    def furniture_in(self, room: int) -> list[tuple[ObjectNode, str, _Box]]:
        """Return the furniture of ``room`` with its kind and box, for ``resting_place``."""
        furniture: list[tuple[ObjectNode, str, _Box]] = []
        for fid in sorted(self.rooms.get(room, ())):
            obj = self.graph.objects[fid]
            kind = place_kind(obj.object_class)
            box = _box(obj, self.extent_of(obj))
            if kind is not None and box is not None:
                furniture.append((obj, kind, box))
        return furniture

    def observe(self, obj: ObjectNode, t: int, place: tuple[ObjectNode, str] | None) -> None:
        """Make ``obj``'s support at ``t`` (ns) ``place``: keep, close or open its support edge.

        A sighting older than the open edge's start changes nothing (out of time order). An edge
        ends the nanosecond before the sighting that shows the object elsewhere, so at that
        sighting only the new place (or none) holds — edges are valid at both ends.
        """
        current = self._current(obj.id)
        if current is not None and t < current.start:
            return
        if (
            place is not None
            and current is not None
            and (current.parent, current.relation) == (place[0].id, place[1])
        ):
            return
        if current is not None:
            self.graph.close_spatial_edge(current.id, max(current.start, t - 1))
        self.open[obj.id] = (
            self.graph.add_spatial_edge(place[0].id, obj.id, t, relation=place[1])
            if place is not None
            else None
        )

    def _current(self, object_id: int) -> SpatialEdge | None:
        """Return the open support edge of ``object_id`` (read from the graph the first time)."""
        if object_id not in self.open:
            edges = [
                e
                for e in self.graph.parent_edges(object_id)
                if e.end is None and e.relation in RELATIONS and e.parent in self.graph.objects
            ]
            self.open[object_id] = max(edges, key=lambda e: (e.start, e.id), default=None)
        return self.open[object_id]

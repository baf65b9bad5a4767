"""The records of an Event-Grounding Graph (paper §III and §IV-A).

G = (N^S, N^E, E^S, E^E):

- spatial nodes N^S: ``RoomNode`` (the room layer, and any further layer named by ``layer``:
  places, buildings, as in Hydra) and ``ObjectNode`` — a spatial element S^i = (I^i, V^i) with
  time-invariant attributes I^i (name, semantic class, caption, free extra attributes) and
  time-variant attributes V^i (position and operational-state histories, stamped in ns);
- event nodes N^E: ``EventNode`` n^E_T = (p_T, s_T) with interval T = [start, end] (ns), the
  observation poses p_T during T and their mean camera position, the summary s_T, and the room
  the event happened in;
- spatial edges E^S: ``SpatialEdge`` e^S_il = (T_il, n_i, n_l), an inclusion (room contains object)
  valid over [start, end] (end ``None`` = still valid);
- event edges E^E: ``EventEdge`` e^E_Ti = (T, n^E_T, n^S_i, d^i_T), the role d^i_T of a spatial
  node in the event; it exists only during the event's T. The event's location is an event edge
  to its room with ``kind == "location"`` — this is the e^E_Tl that location pruning F^L reads
  (§IV-B), and it is how the paper's formulas reach rooms from events.

Node ids are integers unique across every node kind; edge ids are unique across both edge kinds.
Position and state samples are kept sorted by time.
"""

from __future__ import annotations

from bisect import bisect_right, insort
from dataclasses import dataclass, field
from typing import Any

from eggraph.graph.poses import ObservationPose, Vec3, pack_poses, unpack_poses

ROBOT = "robot"
"""``EventNode.attributes`` key of the id of the robot that observed the event (a fleet's)."""


def vec3(value: Any) -> Vec3:
    """Return ``value`` as a tuple of three floats, reusing it when it already is one.

    A graph keeps one position per event and per history sample; reusing the caller's tuple
    instead of copying it saves 64 B each (the issue's budget is 1 KB per event).
    """
    if (
        type(value) is tuple
        and len(value) == 3
        and type(value[0]) is float
        and type(value[1]) is float
        and type(value[2]) is float
    ):
        return value  # unrolled: a generator here was a tenth of a year's build
    x, y, z = value
    return (float(x), float(y), float(z))


@dataclass(frozen=True, slots=True)
class PositionSample:
    """One time-variant position sample of a spatial element: time (ns), position (m)."""

    t: int
    position: Vec3


@dataclass(frozen=True, slots=True)
class StateSample:
    """One time-variant operational-state sample (e.g. "on", "full"): time (ns), state."""

    t: int
    state: str


@dataclass(slots=True, eq=False)
class ObjectNode:
    """An object spatial node S^i = (I^i, V^i) (§III).

    I^i: ``name`` (unique, readable: ``red_mug_0``), ``object_class``, ``caption`` (appearance),
    ``attributes`` (free extra time-invariant attributes). V^i: ``positions`` and ``states``,
    time-sorted histories.
    """

    id: int
    name: str
    object_class: str
    caption: str = ""
    attributes: dict[str, Any] = field(default_factory=dict)
    positions: list[PositionSample] = field(default_factory=list)
    states: list[StateSample] = field(default_factory=list)

    kind = "object"

    def add_position(self, t: int, position: Vec3) -> None:
        """Insert a position sample, keeping the history time-sorted."""
        sample = PositionSample(t, vec3(position))
        if not self.positions or self.positions[-1].t <= t:
            self.positions.append(sample)
        else:
            insort(self.positions, sample, key=lambda s: s.t)

    def add_state(self, t: int, state: str) -> None:
        """Insert an operational-state sample, keeping the history time-sorted."""
        sample = StateSample(t, state)
        if not self.states or self.states[-1].t <= t:
            self.states.append(sample)
        else:
            insort(self.states, sample, key=lambda s: s.t)

    def position_at(self, t: int) -> PositionSample | None:
        """Return the latest position sample at or before ``t`` (ns), or None.

        O(1) when ``t`` is at or after one of the last few samples — the builder asks at
        every sighting, of the frames it has just added — else a bisection.
        """
        positions = self.positions
        for k in range(1, min(4, len(positions)) + 1):
            if positions[-k].t <= t:
                return positions[-k]
        i = bisect_right(positions, t, key=lambda s: s.t)
        return self.positions[i - 1] if i else None

    def positions_within(self, start: int, end: int) -> list[PositionSample]:
        """Return V^i_T for positions: the samples with ``start <= t <= end`` (§III)."""
        lo = bisect_right(self.positions, start - 1, key=lambda s: s.t)
        hi = bisect_right(self.positions, end, key=lambda s: s.t)
        return self.positions[lo:hi]


@dataclass(slots=True, eq=False)
class RoomNode:
    """A spatial node of the room layer (or of a further layer named by ``layer``).

    The paper's rooms have only time-invariant attributes: a labelled ``name`` and a
    ``position`` (m); ``bounds`` is an optional axis-aligned box (min xyz, max xyz).
    """

    id: int
    name: str
    position: Vec3 = (0.0, 0.0, 0.0)
    bounds: tuple[Vec3, Vec3] | None = None
    layer: str = "room"
    attributes: dict[str, Any] = field(default_factory=dict)

    kind = "room"


@dataclass(slots=True, eq=False)
class EventNode:
    """An event node n^E_T = (p_T, s_T) (§IV-A).

    ``start``/``end`` bound T (ns, start <= end); ``poses`` are the observation poses during T
    (given as a tuple, or packed bytes);
    ``position`` is their mean camera position (§V-A); ``summary`` is s_T; ``room`` is the id of
    the room it happened in (mirrored by a location event edge), or None. ``attributes`` holds
    free extra attributes; most events have none, so the dict is made on first use (an empty
    dict per event is 64 B of the issue's 1 KB budget) — to a reader it is always a dict. The
    graph keeps the event's edges on it (``EventGroundingGraph.edges_of_event`` reads them), so a
    record belongs to one graph.
    """

    id: int
    start: int
    end: int
    summary: str
    room: int | None = None
    _poses: tuple[ObservationPose, ...] | bytes = ()
    position: Vec3 | None = None
    _attributes: dict[str, Any] | None = None
    _edges: tuple[EventEdge, ...] = field(default=(), repr=False)

    kind = "event"

    @property
    def poses(self) -> tuple[ObservationPose, ...]:
        """Return the observation poses p_T, in time order.

        An event loaded from a store holds them packed (``eggraph.graph.poses``) and unpacks
        them at each read: a reader rarely wants them, and unpacked they were most of an
        event's memory.
        """
        poses = self._poses
        return unpack_poses(poses) if isinstance(poses, bytes) else poses

    @property
    def packed_poses(self) -> bytes:
        """Return the poses packed (as a store keeps them), without unpacking packed ones."""
        poses = self._poses
        return poses if isinstance(poses, bytes) else pack_poses(poses)

    @property
    def attributes(self) -> dict[str, Any]:
        """Return the event's free extra attributes (a mutable dict, made on first use)."""
        if self._attributes is None:
            self._attributes = {}
        return self._attributes

    @attributes.setter
    def attributes(self, value: dict[str, Any]) -> None:
        self._attributes = value

    @property
    def has_attributes(self) -> bool:
        """Return whether the event has any extra attribute, without making an empty dict."""
        return bool(self._attributes)

    @property
    def duration_ns(self) -> int:
        """Return |T| in ns."""
        return self.end - self.start


@dataclass(frozen=True, slots=True)
class SpatialEdge:
    """A spatial edge e^S_il = (T_il, n_i, n_l): ``parent`` contains ``child`` over [start, end].

    ``end`` None means the relation still holds. ``relation`` is "contains" for inclusion.
    """

    id: int
    parent: int
    child: int
    start: int
    end: int | None = None
    relation: str = "contains"

    def valid_at(self, t: int) -> bool:
        """Return whether the relation holds at ``t`` (ns): start <= t and (open or t <= end)."""
        return self.start <= t and (self.end is None or t <= self.end)


@dataclass(frozen=True, slots=True)
class EventEdge:
    """An event edge e^E_Ti = (T, n^E_T, n^S_i, d^i_T), valid during the event's T.

    ``kind`` is "role" for an involved object (``role`` = d^i_T) or "location" for the event's
    room.
    """

    id: int
    event: int
    node: int
    role: str = ""
    kind: str = "role"

"""``EventGroundingGraph``: the one graph, which owns its nodes, edges and indexes.

Pruning never copies it: operators return ``View``s (id sets) over it (§IV-B). The indexes make
the questions pruning and reasoning ask cheap at a robot's lifetime of events (10^6):

- events inside / overlapping a time window: events sorted by start, plus the longest event's
  duration, so a window query bisects to the candidates — O(log n + k) while durations are
  bounded (k counts the events starting in [start - longest, end]);
- event edges by event and by spatial node, spatial edges by parent and by child — O(k);
- adding an event: O(log n) to find its place, append in the common in-order case.

E^E is stored once, in edge tuples held by the events themselves, and indexed again only by
spatial node; ``event_edges`` is a read-only mapping over them (``EventEdgeTable``). A global
id → edge dict (~130-170 B per event at three edges an event) and an event id → list dict (~80 B
at 10^6 events, counting its resizes) would otherwise take most of the headroom under the
issue's 1 KB-per-event budget.
"""

from __future__ import annotations

from bisect import bisect_left, bisect_right
from collections.abc import (
    Callable,
    Container,
    ItemsView,
    Iterable,
    Iterator,
    Mapping,
    Sequence,
    ValuesView,
)
from itertools import chain
from operator import attrgetter
from typing import Any

from eggraph.clock import zone
from eggraph.errors import GraphError, LookupFailed
from eggraph.graph.model import (
    EventEdge,
    EventNode,
    ObjectNode,
    RoomNode,
    SpatialEdge,
    vec3,
)
from eggraph.graph.poses import ObservationPose, Vec3
from eggraph.graph.view import View

Node = ObjectNode | RoomNode | EventNode


class EventEdgeTable(Mapping[int, EventEdge]):
    """E^E as a read-only id → edge mapping over the edges the graph's events hold.

    ``len``, ``values()`` and ``items()`` walk the events' edges (event by event, each in
    insertion order). Looking an edge up by id is rare (files restoring ids out of order,
    tests), so the id index behind ``[id]`` and ``in`` is built on first use and then kept up
    to date.
    """

    def __init__(self, events: dict[int, EventNode]) -> None:
        self._events = events
        self._count = 0
        self._index: dict[int, EventEdge] | None = None

    def _added(self, edges: Sequence[EventEdge]) -> None:
        self._count += len(edges)
        if self._index is not None:
            self._index.update((e.id, e) for e in edges)

    def _ids(self) -> dict[int, EventEdge]:
        if self._index is None:
            self._index = {e.id: e for e in self._edges()}
        return self._index

    def _edges(self) -> Iterator[EventEdge]:
        return chain.from_iterable(e._edges for e in self._events.values())

    def __getitem__(self, edge_id: int) -> EventEdge:
        return self._ids()[edge_id]

    def __contains__(self, edge_id: object) -> bool:
        return edge_id in self._ids()

    def __iter__(self) -> Iterator[int]:
        return (e.id for e in self._edges())

    def __len__(self) -> int:
        return self._count

    def values(self) -> ValuesView[EventEdge]:
        """Return the edges, without building the id index."""
        return _EdgeValues(self)

    def items(self) -> ItemsView[int, EventEdge]:
        """Return (id, edge) pairs, without building the id index."""
        return _EdgeItems(self)

    def __repr__(self) -> str:
        return f"EventEdgeTable({len(self)} event edges)"


class _EdgeValues(ValuesView[EventEdge]):
    def __init__(self, table: EventEdgeTable) -> None:
        super().__init__(table)
        self._table = table

    def __iter__(self) -> Iterator[EventEdge]:
        return self._table._edges()

    def __contains__(self, edge: object) -> bool:
        return any(e == edge for e in self._table._edges())


class _EdgeItems(ItemsView[int, EventEdge]):
    def __init__(self, table: EventEdgeTable) -> None:
        super().__init__(table)
        self._table = table

    def __iter__(self) -> Iterator[tuple[int, EventEdge]]:
        return ((e.id, e) for e in self._table._edges())


class EventGroundingGraph:
    """G = (N^S, N^E, E^S, E^E) with the indexes pruning needs (§IV-A).

    Args:
        timezone: the scene's IANA timezone, used only to print and parse wall-clock times.
    """

    def __init__(self, timezone: str = "UTC") -> None:
        zone(timezone)
        self.timezone = timezone
        self.objects: dict[int, ObjectNode] = {}
        self.rooms: dict[int, RoomNode] = {}
        self.events: dict[int, EventNode] = {}
        self.spatial_edges: dict[int, SpatialEdge] = {}
        self.attributes: dict[str, Any] = {}
        self._object_names: dict[str, int] = {}
        self._room_names: dict[str, int] = {}
        self._starts: list[int] = []
        self._start_order: list[int] = []
        self._longest = 0
        self._latest_end: int | None = None
        self.event_edges = EventEdgeTable(self.events)
        self._edges_of_node: dict[int, list[EventEdge]] = {}
        self._children: dict[int, list[SpatialEdge]] = {}
        self._parents: dict[int, list[SpatialEdge]] = {}
        self._open_slots: dict[int, tuple[int, int]] = {}
        self._next_node_id = 0
        self._next_edge_id = 0
        self.event_hooks: list[Callable[[EventNode], None]] = []
        """Called with each event as it is added (``add_event``, ``add_records``), before its
        edges: derived levels (``eggraph.graph.levels``) queue it here and fold it on read."""

    # -- ids -------------------------------------------------------------------------------

    def _take_node_id(self, wanted: int | None) -> int:
        if wanted is None:
            wanted = self._next_node_id
        elif wanted in self.objects or wanted in self.rooms or wanted in self.events:
            raise GraphError(f"node id {wanted} is already used", field="id")
        self._next_node_id = max(self._next_node_id, wanted + 1)
        return wanted

    def _take_edge_id(self, wanted: int | None) -> int:
        # Every used id is below the next id, so an id at or above it (a file listing its edges
        # in id order) is new without consulting the event-edge id index.
        if wanted is None:
            wanted = self._next_edge_id
        elif wanted < self._next_edge_id and (
            wanted in self.spatial_edges or wanted in self.event_edges
        ):
            raise GraphError(f"edge id {wanted} is already used", field="edge_id")
        self._next_edge_id = max(self._next_edge_id, wanted + 1)
        return wanted

    # -- building --------------------------------------------------------------------------

    def add_room(
        self,
        name: str,
        position: Vec3 = (0.0, 0.0, 0.0),
        *,
        bounds: tuple[Vec3, Vec3] | None = None,
        layer: str = "room",
        attributes: dict[str, Any] | None = None,
        id: int | None = None,
    ) -> RoomNode:
        """Add a spatial node of the room layer (or ``layer``); its name must be new."""
        if name in self._room_names:
            raise GraphError(f"room {name!r} already exists", field="name")
        room = RoomNode(
            self._take_node_id(id), name, vec3(position), bounds, layer, attributes or {}
        )
        self.rooms[room.id] = room
        self._room_names[name] = room.id
        return room

    def add_object(
        self,
        name: str,
        object_class: str,
        caption: str = "",
        *,
        attributes: dict[str, Any] | None = None,
        id: int | None = None,
    ) -> ObjectNode:
        """Add an object node; ``name`` must be unique (e.g. ``red_mug_0``)."""
        if name in self._object_names:
            raise GraphError(f"object {name!r} already exists", field="name")
        node = ObjectNode(self._take_node_id(id), name, object_class, caption, attributes or {})
        self.objects[node.id] = node
        self._object_names[name] = node.id
        return node

    def add_event(
        self,
        start: int,
        end: int,
        summary: str,
        *,
        room: int | None = None,
        roles: Mapping[int, str] | None = None,
        poses: Iterable[ObservationPose] = (),
        position: Vec3 | None = None,
        attributes: dict[str, Any] | None = None,
        id: int | None = None,
        link_room: bool = True,
    ) -> EventNode:
        """Add an event node with its event edges: one per involved object, one to its room.

        ``roles`` maps object id → role description d^i_T. ``position`` defaults to the mean
        camera position of ``poses`` (§V-A). O(log n) to index; appending in time order is O(1).
        ``link_room=False`` leaves the location edge to the caller (a reader restoring edge ids).
        """
        if end < start:
            raise GraphError(f"event ends ({end}) before it starts ({start})", field="end")
        if room is not None and room not in self.rooms:
            raise GraphError(f"event room {room} is not a room node", field="room")
        for obj in roles or {}:
            if obj not in self.objects:
                raise GraphError(f"event object {obj} is not an object node", field="roles")
        pose_tuple = tuple(poses)
        if position is None and pose_tuple:
            position = _mean_camera_position(pose_tuple)
        event = EventNode(
            self._take_node_id(id),
            int(start),
            int(end),
            summary,
            room,
            pose_tuple,
            vec3(position) if position is not None else None,
            attributes or None,
        )
        self.events[event.id] = event
        self._index_event(event)
        # The endpoints were checked above: the edges are made and indexed here at once (one
        # tuple for the event, not one per edge), not through ``add_event_edge``.
        edges: list[EventEdge] = []
        if room is not None and link_room:
            edges.append(EventEdge(self._take_edge_id(None), event.id, room, "", "location"))
        for obj, role in (roles or {}).items():
            edges.append(EventEdge(self._take_edge_id(None), event.id, obj, role))
        event._edges = tuple(edges)
        by_node = self._edges_of_node
        for edge in edges:
            by_node.setdefault(edge.node, []).append(edge)
        self.event_edges._added(edges)
        for hook in self.event_hooks:
            hook(event)
        return event

    def add_records(
        self,
        *,
        rooms: Sequence[RoomNode] = (),
        objects: Sequence[ObjectNode] = (),
        events: Sequence[EventNode] = (),
        spatial_edges: Sequence[SpatialEdge] = (),
        event_edges: Sequence[EventEdge] = (),
    ) -> None:
        """Add whole tables of records that carry their ids: a reader restoring a file.

        Each check the ``add_*`` methods make (unique ids and names, known endpoints, end >=
        start) is made here over whole tables with set operations rather than per call, which
        is what lets a 10^5-event file load within the issue's 2 s. An event without a position
        gets its poses' mean camera position, as in ``add_event``; a location edge is not made
        for it (the tables list every event edge). A failed check raises ``GraphError`` naming
        the table row (``events[3].end``) and leaves the graph unchanged. The records become
        the graph's own, so they must be fresh, not another graph's.
        """
        node_tables = (("rooms", rooms), ("objects", objects), ("events", events))
        node_ids = [n.id for _, table in node_tables for n in table]
        unique = set(node_ids)
        if len(unique) != len(node_ids) or any(self.has_node(i) for i in unique):
            seen = {i for i in node_ids if self.has_node(i)}
            for name, table in node_tables:
                _check_new(table, "id", seen, name, "node id {} is already used")
        for name, table, names, what in (
            ("rooms", rooms, self._room_names, "room"),
            ("objects", objects, self._object_names, "object"),
        ):
            new_names = {n.name for n in table}
            if len(new_names) != len(table) or not new_names.isdisjoint(names):
                _check_new(table, "name", set(names), name, what + " {!r} already exists")
        # The known ids are the graph's tables and the new rows' ids, never a copy of a table:
        # a fleet's writer adds a few records to 10^6 events at every catch-up.
        room_ids = (self.rooms, {r.id for r in rooms})
        spatial_ids = (*room_ids, self.objects, {o.id for o in objects})
        event_ids = (self.events, {e.id for e in events})
        _check_rows(
            events,
            lambda e: bool(e._edges),
            "events",
            "id",
            lambda e: f"event {e.id} already has edges: a record of another graph",
        )
        _check_rows(
            events,
            lambda e: e.end < e.start,
            "events",
            "end",
            lambda e: f"event ends ({e.end}) before it starts ({e.start})",
        )
        _check_known(
            events, "room", (*room_ids, {None}), "events", "event room {} is not a room node"
        )
        for end in ("parent", "child"):
            _check_known(
                spatial_edges,
                end,
                spatial_ids,
                "spatial_edges",
                "spatial edge names unknown node {}",
            )
        _check_rows(
            spatial_edges,
            lambda s: s.end is not None and s.end < s.start,
            "spatial_edges",
            "end",
            lambda s: f"spatial edge ends ({s.end}) before it starts ({s.start})",
        )
        _check_known(
            event_edges, "event", event_ids, "event_edges", "event edge names unknown event {}"
        )
        _check_known(
            event_edges,
            "node",
            spatial_ids,
            "event_edges",
            "event edge names unknown spatial node {}",
        )
        edge_ids = [e.id for e in spatial_edges] + [e.id for e in event_edges]
        unique = set(edge_ids)
        # Every used edge id is below the next one, so ids at or above it (a store's new rows)
        # are new without consulting the event-edge id index (built on first use, O(n)).
        if len(unique) != len(edge_ids) or any(
            i < self._next_edge_id and (i in self.spatial_edges or i in self.event_edges)
            for i in unique
        ):
            seen = {i for i in edge_ids if i in self.spatial_edges or i in self.event_edges}
            for name, edges in (("spatial_edges", spatial_edges), ("event_edges", event_edges)):
                _check_new(edges, "id", seen, name, "edge id {} is already used")

        if node_ids:
            self._next_node_id = max(self._next_node_id, max(node_ids) + 1)
        if edge_ids:
            self._next_edge_id = max(self._next_edge_id, max(edge_ids) + 1)
        for room in rooms:
            self.rooms[room.id] = room
            self._room_names[room.name] = room.id
        for obj in objects:
            self.objects[obj.id] = obj
            self._object_names[obj.name] = obj.id
        for event in events:
            if event.position is None and event.poses:
                event.position = _mean_camera_position(event.poses)
            self.events[event.id] = event
        self._index_events(events)
        for inclusion in spatial_edges:
            self._store_spatial_edge(inclusion)
        by_event: dict[int, list[EventEdge]] = {}
        by_node = self._edges_of_node
        for edge in event_edges:
            by_event.setdefault(edge.event, []).append(edge)
            by_node.setdefault(edge.node, []).append(edge)
        for event_id, linked in by_event.items():
            event = self.events[event_id]
            event._edges = (*event._edges, *linked)
        self.event_edges._added(event_edges)
        for hook in self.event_hooks:
            for event in events:
                hook(event)

    def _index_events(self, events: Sequence[EventNode]) -> None:
        """Put new events into the start-time index, in place: O(k log n) for k of n events.

        The order is that of a stable sort by start of (old order, then ``events``): each new
        event, in its stable start order, goes after every indexed event that starts no later.
        The common case — new events start after the indexed ones — only appends. Many events
        into the middle (a fleet's writer catching up on another robot's older batch) are
        merged in one pass instead of one list insertion each.
        """
        new = sorted(events, key=_start)
        if not new:
            return
        starts, order = self._starts, self._start_order
        if starts and new[0].start < starts[-1] and len(new) > len(starts) // 16:
            merged = sorted([*map(self.events.__getitem__, order), *new], key=_start)
            starts[:] = map(_start, merged)
            order[:] = map(_id, merged)
        else:
            for event in new:
                self._index_one(event)
        self._longest = max(self._longest, *(e.end - e.start for e in new))
        self._note_end(max(e.end for e in new))

    def _index_event(self, event: EventNode) -> None:
        """Put one new event into the start-time index (``add_event``): O(log n)."""
        self._index_one(event)
        self._longest = max(self._longest, event.end - event.start)
        self._note_end(event.end)

    def _note_end(self, end: int) -> None:
        """Keep the latest event end (``time_span``, ``last_observation``): events only grow."""
        if self._latest_end is None or end > self._latest_end:
            self._latest_end = end

    def _index_one(self, event: EventNode) -> None:
        if not self._starts or self._starts[-1] <= event.start:
            self._starts.append(event.start)
            self._start_order.append(event.id)
        else:
            i = bisect_right(self._starts, event.start)
            self._starts.insert(i, event.start)
            self._start_order.insert(i, event.id)

    def add_event_edge(
        self,
        event: int,
        node: int,
        role: str = "",
        *,
        kind: str = "role",
        id: int | None = None,
    ) -> EventEdge:
        """Add an event edge e^E_Ti from ``event`` to spatial node ``node`` with ``role``."""
        if event not in self.events:
            raise GraphError(f"event edge names unknown event {event}", field="from_event")
        if node not in self.objects and node not in self.rooms:
            raise GraphError(f"event edge names unknown spatial node {node}", field="to_object")
        edge = EventEdge(self._take_edge_id(id), event, node, role, kind)
        self._link(edge)
        self._edges_of_node.setdefault(node, []).append(edge)
        self.event_edges._added((edge,))
        return edge

    def _link(self, edge: EventEdge) -> None:
        # A tuple, not a list: an event has a few edges, and a tuple of three takes 64 B where a
        # list takes 96 (its header and a separate, rounded-up array).
        event = self.events[edge.event]
        event._edges = (*event._edges, edge)

    def add_spatial_edge(
        self,
        parent: int,
        child: int,
        start: int,
        end: int | None = None,
        *,
        relation: str = "contains",
        id: int | None = None,
    ) -> SpatialEdge:
        """Add a spatial edge e^S: ``parent`` (e.g. a room) contains ``child`` over [start, end]."""
        for node, role in ((parent, "parent"), (child, "child")):
            if node not in self.objects and node not in self.rooms:
                raise GraphError(f"spatial edge names unknown node {node}", field=role)
        if end is not None and end < start:
            raise GraphError(f"spatial edge ends ({end}) before it starts ({start})", field="end")
        edge = SpatialEdge(self._take_edge_id(id), parent, child, int(start), end, relation)
        self._store_spatial_edge(edge)
        return edge

    def _store_spatial_edge(self, edge: SpatialEdge) -> None:
        self.spatial_edges[edge.id] = edge
        children = self._children.setdefault(edge.parent, [])
        parents = self._parents.setdefault(edge.child, [])
        if edge.end is None:
            self._open_slots[edge.id] = (len(children), len(parents))
        children.append(edge)
        parents.append(edge)

    def close_spatial_edge(self, edge_id: int, end: int) -> SpatialEdge:
        """End an open spatial edge at ``end`` (ns), e.g. when the object is seen elsewhere.

        O(1): the places of every open edge in its parent's and its child's lists are kept
        (``_open_slots``, one entry per open edge — about one per object), because searching a
        room's list of every object it ever held made a year's build quadratic.
        """
        old = self.spatial_edges[edge_id]
        if end < old.start:
            raise GraphError(
                f"spatial edge ends ({end}) before it starts ({old.start})", field="end"
            )
        new = SpatialEdge(old.id, old.parent, old.child, old.start, end, old.relation)
        self.spatial_edges[edge_id] = new
        slots = self._open_slots.pop(edge_id, None)
        children, parents = self._children[old.parent], self._parents[old.child]
        if slots is None:  # closing an edge again: rare, so a scan (by identity, not equality)
            slots = (_slot(children, old), _slot(parents, old))
        children[slots[0]] = new
        parents[slots[1]] = new
        return new

    # -- lookup ----------------------------------------------------------------------------

    def node(self, node_id: int) -> Node:
        """Return the node with ``node_id`` of any kind, or raise ``LookupFailed``."""
        for table in (self.objects, self.events, self.rooms):
            found = table.get(node_id)
            if found is not None:
                return found
        raise LookupFailed(f"no node with id {node_id}", field="id")

    def has_node(self, node_id: int) -> bool:
        """Return whether any node has ``node_id``."""
        return node_id in self.objects or node_id in self.events or node_id in self.rooms

    def object_named(self, name: str) -> ObjectNode:
        """Return the object called ``name``, or raise ``LookupFailed``."""
        try:
            return self.objects[self._object_names[name]]
        except KeyError:
            raise LookupFailed(f"no object named {name!r}", field="objects") from None

    def room_named(self, name: str) -> RoomNode:
        """Return the room called ``name``, or raise ``LookupFailed``."""
        try:
            return self.rooms[self._room_names[name]]
        except KeyError:
            raise LookupFailed(f"no room named {name!r}", field="rooms") from None

    def resolve_object(self, ref: str | int) -> ObjectNode:
        """Return the object for an id or a name (as a CLI user types either)."""
        if isinstance(ref, int) or (isinstance(ref, str) and ref.isdigit()):
            node = self.objects.get(int(ref))
            if node is None:
                raise LookupFailed(f"no object with id {ref}", field="objects")
            return node
        return self.object_named(ref)

    def resolve_room(self, ref: str | int) -> RoomNode:
        """Return the room for an id or a name."""
        if isinstance(ref, int) or (isinstance(ref, str) and ref.isdigit()):
            node = self.rooms.get(int(ref))
            if node is None:
                raise LookupFailed(f"no room with id {ref}", field="rooms")
            return node
        return self.room_named(ref)

    # -- indexed queries -------------------------------------------------------------------

    def events_within(self, start: int | None, end: int | None) -> Iterator[int]:
        """Yield ids of events with T ⊆ [start, end] (None = unbounded), in start order."""
        lo = 0 if start is None else bisect_left(self._starts, start)
        hi = len(self._starts) if end is None else bisect_right(self._starts, end)
        for i in range(lo, hi):
            event_id = self._start_order[i]
            if end is None or self.events[event_id].end <= end:
                yield event_id

    def count_starting_within(self, start: int | None, end: int | None) -> int:
        """Return how many events start in [start, end] — the cost of ``events_within``, O(log n)."""
        lo = 0 if start is None else bisect_left(self._starts, start)
        hi = len(self._starts) if end is None else bisect_right(self._starts, end)
        return max(0, hi - lo)

    def events_overlapping(self, start: int | None, end: int | None) -> Iterator[int]:
        """Yield ids of events whose T intersects [start, end] (None = unbounded)."""
        lo = 0 if start is None else bisect_left(self._starts, start - self._longest)
        hi = len(self._starts) if end is None else bisect_right(self._starts, end)
        for i in range(lo, hi):
            event_id = self._start_order[i]
            if start is None or self.events[event_id].end >= start:
                yield event_id

    def events_in_order(self) -> list[int]:
        """Return all event ids sorted by start time."""
        return list(self._start_order)

    def edges_of_event(self, event_id: int) -> tuple[EventEdge, ...]:
        """Return the event edges of ``event_id`` (its objects' roles and its location).

        The event's own tuple, not a copy: pruning reads it for every kept event (§IV-B).
        """
        event = self.events.get(event_id)
        return event._edges if event is not None else ()

    def edges_of_node(self, node_id: int) -> list[EventEdge]:
        """Return the event edges that reach spatial node ``node_id``."""
        return self._edges_of_node.get(node_id, [])

    def objects_of_event(self, event_id: int) -> list[int]:
        """Return the ids of the objects involved in ``event_id`` (role edges), O(k)."""
        return [e.node for e in self.edges_of_event(event_id) if e.kind == "role"]

    def events_of(self, node_id: int) -> list[int]:
        """Return the ids of the events linked to spatial node ``node_id``, O(k)."""
        return [e.event for e in self.edges_of_node(node_id)]

    def events_in_room(self, room_id: int) -> list[int]:
        """Return the ids of the events located in ``room_id``, O(k)."""
        return [e.event for e in self.edges_of_node(room_id) if e.kind == "location"]

    def children_edges(self, parent: int) -> list[SpatialEdge]:
        """Return the spatial edges whose parent is ``parent``."""
        return self._children.get(parent, [])

    def parent_edges(self, child: int) -> list[SpatialEdge]:
        """Return the spatial edges whose child is ``child``."""
        return self._parents.get(child, [])

    def objects_in_room_at(self, room_id: int, t: int) -> list[int]:
        """Return the ids of objects that room ``room_id`` contains at ``t`` (ns), O(k).

        Only objects: in a layered scene graph (Hydra) a room also contains places.
        """
        objects = self.objects
        return [
            e.child for e in self.children_edges(room_id) if e.child in objects and e.valid_at(t)
        ]

    def room_of_object_at(self, object_id: int, t: int) -> int | None:
        """Return the room containing ``object_id`` at ``t`` (latest-starting valid edge).

        Only room parents count: a support edge's parent (the table under a mug) is an object.
        """
        valid = [
            e for e in self.parent_edges(object_id) if e.parent in self.rooms and e.valid_at(t)
        ]
        return max(valid, key=lambda e: e.start).parent if valid else None

    def time_span(self) -> tuple[int, int] | None:
        """Return (earliest event start, latest event end) in ns, or None without events."""
        if not self.events or self._latest_end is None:
            return None
        return self._starts[0], self._latest_end

    def last_observation(self) -> int | None:
        """Return the time of the latest observation (event end or position sample), in ns.

        O(objects): the latest event end is kept as events are added; position histories
        belong to their objects, which the graph does not watch.
        """
        times = [o.positions[-1].t for o in self.objects.values() if o.positions]
        if self._latest_end is not None:
            times.append(self._latest_end)
        return max(times) if times else None

    def view(self) -> View:
        """Return the view of the whole graph (every node)."""
        return View.of_graph(self)

    def __repr__(self) -> str:
        return (
            f"EventGroundingGraph({len(self.rooms)} rooms, {len(self.objects)} objects, "
            f"{len(self.events)} events, {len(self.spatial_edges)} spatial edges, "
            f"{len(self.event_edges)} event edges, timezone={self.timezone!r})"
        )


def _mean_camera_position(poses: Sequence[ObservationPose]) -> Vec3:
    """Return the mean camera position of ``poses``: an event's position (§V-A), as floats.

    An event seen from one pose is at that pose's camera position: reusing its tuple saves a
    tuple and three floats (136 B). A zero is left to the sum, which turns -0.0 into 0.0, so the
    result is the very value the mean gives.
    """
    n = len(poses)
    if n == 1 and 0.0 not in poses[0].camera.position:
        return vec3(poses[0].camera.position)
    return (
        sum(p.camera.position[0] for p in poses) / n,
        sum(p.camera.position[1] for p in poses) / n,
        sum(p.camera.position[2] for p in poses) / n,
    )


def _slot(edges: list[SpatialEdge], edge: SpatialEdge) -> int:
    """Return the index of ``edge`` itself in ``edges``, searching from the newest."""
    for i in range(len(edges) - 1, -1, -1):
        if edges[i] is edge:
            return i
    raise GraphError(f"spatial edge {edge.id} is not indexed", field="edge_id")


_start = attrgetter("start")
_id = attrgetter("id")


def _check_new(rows: Sequence[Any], field: str, seen: set[Any], table: str, message: str) -> None:
    """Raise ``GraphError`` at the first row whose ``field`` is in ``seen`` or repeats a row."""
    for i, row in enumerate(rows):
        value = getattr(row, field)
        if value in seen:
            raise GraphError(message.format(value), field=f"{table}[{i}].{field}")
        seen.add(value)


def _check_known(
    rows: Sequence[Any],
    field: str,
    known: Sequence[Container[Any]],
    table: str,
    message: str,
) -> None:
    """Raise ``GraphError`` at the first row whose ``field`` is in none of ``known``.

    The distinct values are looked up once each in the containers (the graph's own tables
    and the new rows' ids), so the cost is O(new rows) however large the graph is.
    """
    values = set(map(attrgetter(field), rows))
    if all(any(v in c for c in known) for v in values):
        return
    for i, row in enumerate(rows):
        value = getattr(row, field)
        if not any(value in c for c in known):
            where = f"{table}[{i}].{field}"
            raise GraphError(message.format(value), field=where)


def _check_rows(
    rows: Sequence[Any],
    bad: Callable[[Any], bool],
    table: str,
    field: str,
    message: Callable[[Any], str],
) -> None:
    """Raise ``GraphError`` at the first row that is ``bad``."""
    for i, row in enumerate(rows):
        if bad(row):
            raise GraphError(message(row), field=f"{table}[{i}].{field}")

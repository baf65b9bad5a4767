"""``Store``: an Event-Grounding Graph kept durably in SQLite or PostgreSQL, appended to in place.

The graph in memory stays the one the rest of eggraph reads (it knows no store). A store loads
it once (``load``) and from then on persists what changed (``write``) in the same transaction
as the sources that caused it — so a killed process leaves the store at the last append that
returned, and re-running the ingest adds exactly what is missing. ``write`` finds the changes
without a journal and without scanning the graph:

- new nodes and edges are the newest entries of the graph's dicts (insertion order; a closed
  edge keeps its place), read from the end: O(new);
- spatial edges that were open at the last write are checked for an end: O(open) ≈ O(objects);
- an object's histories change only in a suffix (appends, an out-of-order insert, the builder's
  fusion of views of an unmoved object), found by comparing, from the end, the samples with the
  ones last written (the same sample objects, compared by identity): O(changed), among the
  objects the ingestor names, or among all objects when nobody names them (a change by hand);
- rooms and objects whose attributes may have changed are the new ones, those that new
  events involve and those whose histories changed (an object's attributes changed by hand,
  with nothing else, are not noticed).

A fleet shares one PostgreSQL store: appends take turns (``transaction`` holds the store's
lock), and a writer first catches up with what the others appended (``catch_up``: the rows whose
``rev`` is newer than its own) so that ids stay unique and object histories stay whole.
"""

from __future__ import annotations

import json
from collections.abc import Iterable, Iterator, Sequence
from collections.abc import Set as AbstractSet
from contextlib import contextmanager
from dataclasses import dataclass
from itertools import islice
from pathlib import Path
from typing import Any, TypeVar

from eggraph.errors import StoreError
from eggraph.graph import (
    ROBOT,
    EventEdge,
    EventGroundingGraph,
    EventNode,
    ObjectNode,
    PositionSample,
    RoomNode,
    SpatialEdge,
    StateSample,
    Vec3,
)
from eggraph.graph.poses import checked_packed
from eggraph.store.collection import fewer_collections
from eggraph.store.engines import Engine, open_engine
from eggraph.store.schema import SCHEMA_VERSION, statements

T = TypeVar("T")


@dataclass(frozen=True, slots=True)
class Source:
    """Where an event came from: (robot, dataset, source key) is unique in a store."""

    robot: str
    dataset: str
    key: str
    digest: str = ""


class Store:
    """A durable memory in one SQLite file or one PostgreSQL database.

    Open with ``Store.open(path_or_url)``; the schema is created or migrated on open, and a
    store of a newer schema is refused.
    """

    def __init__(self, engine: Engine) -> None:
        self.engine = engine
        self.revision = 0
        self._graph: EventGroundingGraph | None = None
        self._counts = (0, 0, 0, 0)  # rooms, objects, events, spatial edges written
        self._edge_count = 0  # event edges written
        self._open: set[int] = set()
        self._positions: dict[int, list[PositionSample]] = {}
        self._states: dict[int, list[StateSample]] = {}
        self._meta = ""

    @classmethod
    def open(cls, location: str | Path, *, create: bool = True) -> Store:
        """Open (creating or migrating) the store at a SQLite path or a ``postgresql://`` URL."""
        store = cls(open_engine(location, create=create))
        try:
            store._migrate()
        except BaseException:
            store.close()
            raise
        return store

    @property
    def location(self) -> str:
        """Return the store's file or (password-free) URL."""
        return self.engine.location

    def close(self) -> None:
        """Close the connection."""
        self.engine.close()

    def __enter__(self) -> Store:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    # -- schema ------------------------------------------------------------------------------

    def version(self) -> int:
        """Return the store's schema version (0: an empty database)."""
        if not self.engine.has_table("meta"):
            return 0
        rows = self.engine.query("SELECT value FROM meta WHERE key = 'schema_version'")
        return int(rows[0][0]) if rows else 0

    def _migrate(self) -> None:
        with self.engine.transaction():
            found = self.version()
            if found > SCHEMA_VERSION:
                raise StoreError(
                    f"schema version {found} is newer than this eggraph's {SCHEMA_VERSION}; "
                    "upgrade eggraph to open it",
                    file=self.location,
                )
            for version in range(found + 1, SCHEMA_VERSION + 1):
                for sql in statements(version, self.engine.kind):
                    self.engine.execute(sql)
                self._set_meta("schema_version", str(version))
            if found == 0:
                self._set_meta("revision", "0")

    def _set_meta(self, key: str, value: str) -> None:
        self.engine.execute(
            "INSERT INTO meta (key, value) VALUES (?, ?) "
            "ON CONFLICT (key) DO UPDATE SET value = excluded.value",
            (key, value),
        )

    def _get_meta(self, key: str) -> str | None:
        rows = self.engine.query("SELECT value FROM meta WHERE key = ?", (key,))
        return str(rows[0][0]) if rows else None

    def _db_revision(self) -> int:
        return int(self._get_meta("revision") or 0)

    # -- reading -----------------------------------------------------------------------------

    def load(self) -> EventGroundingGraph:
        """Return the stored graph (an empty one, UTC, for a new store) and track it for writes."""
        timezone = self._get_meta("timezone") or "UTC"
        graph = EventGroundingGraph(timezone)
        attributes = self._get_meta("attributes")
        if attributes:
            graph.attributes.update(json.loads(attributes))
        self._graph = graph
        self._meta = _meta_text(graph)
        self.revision = -1
        with fewer_collections():
            self._read_newer(graph, -1)
        return graph

    def put(self, graph: EventGroundingGraph) -> None:
        """Write a whole graph into this empty store, in one transaction, and track it."""
        with self.engine.transaction():
            if self.count("events") or self.count("objects") or self.count("rooms"):
                raise StoreError("the store is not empty; open it and append", file=self.location)
            self._graph = graph
            self._counts, self._edge_count = (0, 0, 0, 0), 0
            self._open.clear()
            self._positions.clear()
            self._states.clear()
            self._meta = ""
            self.revision = self._db_revision()
            self.write()

    def catch_up(self) -> int:
        """Read into the tracked graph what other writers appended; return how many events."""
        graph = self._tracked()
        now = self._db_revision()
        if now == self.revision:
            return 0
        before = len(graph.events)
        self._read_newer(graph, self.revision)
        return len(graph.events) - before

    def _read_newer(self, graph: EventGroundingGraph, rev: int) -> None:
        """Add or refresh the rows written after revision ``rev`` (−1: everything).

        Rows are read one at a time, and the values that repeat across rows are made once and
        shared (``_Shared``): a summary, a role, an event's or an object's id in each of its
        edges, a position an unmoved object keeps. An event's poses stay packed (``EventNode``
        unpacks them when read). Together this is what keeps an opened store near 10^2 bytes
        per event instead of 10^3, and its load about three times faster.
        """
        q = self.engine.query
        rows = self.engine.rows
        share = _Shared()
        self.revision = self._db_revision()
        rooms: list[RoomNode] = []
        changed_rooms: list[RoomNode] = []
        for r in q(
            "SELECT id, name, x, y, z, bounds, layer, attributes FROM rooms WHERE rev > ? "
            "ORDER BY id",
            (rev,),
        ):
            bounds = json.loads(r[5]) if r[5] else None
            room = RoomNode(
                r[0],
                r[1],
                (r[2], r[3], r[4]),
                (tuple(bounds[0]), tuple(bounds[1])) if bounds else None,
                r[6],
                json.loads(r[7]),
            )
            (changed_rooms if room.id in graph.rooms else rooms).append(room)
        for room in changed_rooms:
            old = graph.rooms[room.id]
            old.position, old.bounds, old.attributes = room.position, room.bounds, room.attributes
        object_rows = q(
            "SELECT id, name, object_class, caption, attributes FROM objects WHERE rev > ? "
            "ORDER BY id",
            (rev,),
        )
        positions = _grouped(
            rows(
                "SELECT p.object_id, p.t, p.x, p.y, p.z FROM positions p JOIN objects o "
                "ON o.id = p.object_id WHERE o.rev > ? ORDER BY p.object_id, p.seq",
                (rev,),
            ),
            lambda r: PositionSample(r[1], share.position((r[2], r[3], r[4]))),
        )
        states = _grouped(
            rows(
                "SELECT s.object_id, s.t, s.state FROM states s JOIN objects o "
                "ON o.id = s.object_id WHERE o.rev > ? ORDER BY s.object_id, s.seq",
                (rev,),
            ),
            lambda r: StateSample(r[1], share.value(r[2])),
        )
        objects = []
        for oid, name, cls, caption, attrs in object_rows:
            pos, sts = positions.get(oid, []), states.get(oid, [])
            known = graph.objects.get(oid)
            if known is None:
                objects.append(ObjectNode(oid, name, cls, caption, json.loads(attrs), pos, sts))
            else:
                known.caption, known.attributes = caption, json.loads(attrs)
                known.positions, known.states = pos, sts
            self._positions[oid], self._states[oid] = list(pos), list(sts)
        share.ids(graph.rooms, graph.objects, (r.id for r in rooms), (o.id for o in objects))
        events = [
            EventNode(
                share.id(r[0]),
                r[1],
                r[2],
                share.value(r[3]),
                share.id(r[4]),
                checked_packed(bytes(r[8])),
                share.position((r[5], r[6], r[7])) if r[5] is not None else None,
                json.loads(r[9]) if r[9] else None,
            )
            for r in rows(
                "SELECT id, t_start, t_end, summary, room, x, y, z, poses, attributes FROM events "
                "WHERE rev > ? ORDER BY id",
                (rev,),
            )
        ]
        edges = [
            EventEdge(r[0], share.id(r[1]), share.id(r[2]), share.value(r[3]), share.value(r[4]))
            for r in rows(
                "SELECT d.id, d.event, d.node, d.role, d.kind FROM event_edges d JOIN events e "
                "ON e.id = d.event WHERE e.rev > ? ORDER BY d.id",
                (rev,),
            )
        ]
        new_spatial: list[SpatialEdge] = []
        closed: list[SpatialEdge] = []
        for r in rows(
            "SELECT id, parent, child, t_start, t_end, relation FROM spatial_edges WHERE rev > ? "
            "ORDER BY id",
            (rev,),
        ):
            edge = SpatialEdge(r[0], share.id(r[1]), share.id(r[2]), r[3], r[4], share.value(r[5]))
            (closed if edge.id in graph.spatial_edges else new_spatial).append(edge)
        graph.add_records(
            rooms=rooms,
            objects=objects,
            events=events,
            spatial_edges=new_spatial,
            event_edges=edges,
        )
        for edge in closed:
            if edge.end is not None and graph.spatial_edges[edge.id].end != edge.end:
                graph.close_spatial_edge(edge.id, edge.end)
        self._open.update(e.id for e in new_spatial if e.end is None)
        self._open.difference_update(e.id for e in closed if e.end is not None)
        self._remember_sizes(graph)

    def _remember_sizes(self, graph: EventGroundingGraph) -> None:
        """Keep the table sizes the next append compares against to find what is new."""
        self._counts = (
            len(graph.rooms),
            len(graph.objects),
            len(graph.events),
            len(graph.spatial_edges),
        )
        self._edge_count = len(graph.event_edges)

    def _tracked(self) -> EventGroundingGraph:
        if self._graph is None:
            raise StoreError("no graph loaded from this store yet", file=self.location)
        return self._graph

    def known_sources(self, robot: str, dataset: str) -> set[str]:
        """Return the source keys of ``robot``'s events from ``dataset`` already stored."""
        rows = self.engine.query(
            "SELECT source_key FROM sources WHERE robot = ? AND dataset = ?", (robot, dataset)
        )
        return {r[0] for r in rows}

    def known_sources_among(self, robot: str, dataset: str, keys: Sequence[str]) -> set[str]:
        """Return which of ``keys`` are stored sources of ``robot`` and ``dataset``."""
        found: set[str] = set()
        for i in range(0, len(keys), 500):
            chunk = keys[i : i + 500]
            marks = ", ".join("?" * len(chunk))
            rows = self.engine.query(
                "SELECT source_key FROM sources WHERE robot = ? AND dataset = ? "
                f"AND source_key IN ({marks})",
                (robot, dataset, *chunk),
            )
            found.update(r[0] for r in rows)
        return found

    def count(self, table: str) -> int:
        """Return the number of rows of one of the store's tables."""
        if table not in {"events", "objects", "rooms", "spatial_edges", "event_edges", "sources"}:
            raise StoreError(f"no table {table!r}", field="table")
        return int(self.engine.query(f"SELECT count(*) FROM {table}")[0][0])

    def integrity_problems(self) -> list[str]:
        """Return what is wrong with the store (empty: the engine's check and ours pass)."""
        found = self.engine.integrity_problems()
        rows = self.engine.query(
            "SELECT n.id FROM nodes n WHERE NOT EXISTS (SELECT 1 FROM rooms r WHERE r.id = n.id)"
            " AND NOT EXISTS (SELECT 1 FROM objects o WHERE o.id = n.id)"
            " AND NOT EXISTS (SELECT 1 FROM events e WHERE e.id = n.id) LIMIT 10"
        )
        found += [f"node {r[0]} has no record" for r in rows]
        rows = self.engine.query(
            "SELECT e.id FROM events e WHERE NOT EXISTS "
            "(SELECT 1 FROM event_edges d WHERE d.event = e.id) AND e.room IS NOT NULL LIMIT 10"
        )
        found += [f"event {r[0]} lost its edges" for r in rows]
        return found

    # -- writing -----------------------------------------------------------------------------

    @contextmanager
    def transaction(self) -> Iterator[None]:
        """Hold the append lock for one transaction: catch up, change the graph, ``write``.

        If anything fails inside, the database rolls back and the tracked graph is reloaded
        from it, so memory and store never disagree.
        """
        try:
            with self.engine.transaction():
                self.catch_up()
                yield
        except BaseException:
            if self._graph is not None:
                self._reload_in_place()
            raise

    def _reload_in_place(self) -> None:
        graph = self._tracked()
        fresh = self.load()
        graph.__dict__.update(fresh.__dict__)
        self._graph = graph

    def write(
        self,
        sources: Sequence[tuple[Source, int]] = (),
        *,
        changed_objects: AbstractSet[int] | None = None,
    ) -> int:
        """Persist what changed in the tracked graph since it was loaded or last written.

        ``sources`` pairs each new event's source with its id. ``changed_objects`` are the ids
        of the objects whose records may have changed besides the new events' objects (what
        an ingestor changed); None finds them by comparing every object's histories with what
        was written — O(objects), which at 10^5 objects was most of an append's cost, so an
        ingest names them. Call inside ``transaction()``. Returns the number of events written.
        """
        graph = self._tracked()
        rev = self.revision + 1
        n_rooms, n_objects, n_events, n_spatial = self._counts
        rooms = _newest(graph.rooms.values(), len(graph.rooms) - n_rooms)
        objects = _newest(graph.objects.values(), len(graph.objects) - n_objects)
        events = _newest(graph.events.values(), len(graph.events) - n_events)
        spatial = _newest(graph.spatial_edges.values(), len(graph.spatial_edges) - n_spatial)
        db = self.engine
        db.executemany(
            "INSERT INTO nodes (id, kind) VALUES (?, ?)",
            [(r.id, r.kind) for r in rooms]
            + [(o.id, o.kind) for o in objects]
            + [(e.id, e.kind) for e in events],
        )
        touched_rooms = {r.id for r in rooms} | {e.room for e in events if e.room is not None}
        db.executemany(
            "INSERT INTO rooms (id, name, x, y, z, bounds, layer, attributes, rev) "
            "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?) ON CONFLICT (id) DO UPDATE SET "
            "x = excluded.x, y = excluded.y, z = excluded.z, bounds = excluded.bounds, "
            "attributes = excluded.attributes, rev = excluded.rev",
            [_room_row(graph.rooms[i], rev) for i in sorted(touched_rooms)],
        )
        touched = {o.id for o in objects}
        for event in events:
            touched.update(e.node for e in event._edges if e.kind == "role")
        if changed_objects is not None:
            touched.update(changed_objects)
        else:
            touched.update(
                o.id
                for o in graph.objects.values()
                if _moved(o.positions, self._positions.get(o.id))
                or _moved(o.states, self._states.get(o.id))
            )
        db.executemany(
            "INSERT INTO objects (id, name, object_class, caption, attributes, rev) "
            "VALUES (?, ?, ?, ?, ?, ?) ON CONFLICT (id) DO UPDATE SET "
            "caption = excluded.caption, attributes = excluded.attributes, rev = excluded.rev",
            [
                (o.id, o.name, o.object_class, o.caption, _json(o.attributes), rev)
                for o in map(graph.objects.__getitem__, sorted(touched))
            ],
        )
        for oid in sorted(touched):
            obj = graph.objects[oid]
            self._write_history(
                "positions",
                oid,
                obj.positions,
                self._positions.setdefault(oid, []),
                lambda s: (s.t, *s.position),
                "t, x, y, z",
            )
            self._write_history(
                "states",
                oid,
                obj.states,
                self._states.setdefault(oid, []),
                lambda s: (s.t, s.state),
                "t, state",
            )
        db.executemany(
            "INSERT INTO events (id, t_start, t_end, summary, room, x, y, z, poses, attributes, "
            "robot, rev) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
            [_event_row(e, rev) for e in events],
        )
        closed = [
            graph.spatial_edges[i] for i in self._open if graph.spatial_edges[i].end is not None
        ]
        db.executemany(
            "UPDATE spatial_edges SET t_end = ?, rev = ? WHERE id = ?",
            [(e.end, rev, e.id) for e in closed],
        )
        db.executemany(
            "INSERT INTO spatial_edges (id, parent, child, t_start, t_end, relation, rev) "
            "VALUES (?, ?, ?, ?, ?, ?, ?)",
            [(e.id, e.parent, e.child, e.start, e.end, e.relation, rev) for e in spatial],
        )
        new_edges = [d for e in events for d in e._edges]
        if self._edge_count + len(new_edges) != len(graph.event_edges):
            # Edges added to events written before (rare): find them by what the store lacks.
            stored = {r[0] for r in db.query("SELECT id FROM event_edges")}
            new_ids = {d.id for d in new_edges}
            new_edges += [
                d for d in graph.event_edges.values() if d.id not in stored and d.id not in new_ids
            ]
        db.executemany(
            "INSERT INTO event_edges (id, event, node, role, kind) VALUES (?, ?, ?, ?, ?)",
            [(d.id, d.event, d.node, d.role, d.kind) for d in new_edges],
        )
        db.executemany(
            "INSERT INTO sources (robot, dataset, source_key, event, digest) "
            "VALUES (?, ?, ?, ?, ?)",
            [(s.robot, s.dataset, s.key, event, s.digest) for s, event in sources],
        )
        meta = _meta_text(graph)
        if meta != self._meta:
            self._set_meta("timezone", graph.timezone)
            self._set_meta("attributes", json.dumps(graph.attributes, ensure_ascii=False))
        self._set_meta("revision", str(rev))
        self._meta = meta
        self.revision = rev
        self._open.difference_update(e.id for e in closed)
        self._open.update(e.id for e in spatial if e.end is None)
        self._remember_sizes(graph)
        return len(events)

    def _write_history(
        self,
        table: str,
        oid: int,
        samples: list[T],
        written: list[T],
        row: Any,
        columns: str,
    ) -> None:
        """Rewrite the suffix of one object's history that differs from what was written."""
        k = min(len(samples), len(written))
        while k and samples[k - 1] is not written[k - 1]:
            k -= 1
        if k == len(samples) == len(written):
            return
        db = self.engine
        if k < len(written):
            db.execute(f"DELETE FROM {table} WHERE object_id = ? AND seq >= ?", (oid, k))
        marks = ", ".join("?" * (2 + columns.count(",") + 1))
        db.executemany(
            f"INSERT INTO {table} (object_id, seq, {columns}) VALUES ({marks})",
            [(oid, k + i, *row(s)) for i, s in enumerate(samples[k:])],
        )
        written[k:] = samples[k:]


def _moved(samples: list[Any], written: list[Any] | None) -> bool:
    """Return whether a history differs from what was written: O(1), as changes are suffixes."""
    if not written:
        return bool(samples)
    return len(samples) != len(written) or samples[-1] is not written[-1]


def _newest(values: Iterable[T], count: int) -> list[T]:
    """Return the last ``count`` items of a dict view, in insertion order, reading from the end."""
    if count <= 0:
        return []
    newest = list(islice(reversed(values), count))  # type: ignore[call-overload]
    newest.reverse()
    return newest


class _Shared:
    """One object per distinct value read, for values that repeat across a load's rows.

    The database hands back a new object for every cell; a graph of 10^6 events would hold 10^6
    copies of "person makes coffee" and of each object's id. Node ids are shared with the
    node's own id object (``ids`` names them, ``id`` looks one up); texts and positions with
    the first equal one read (``value``, ``position``). The tables live for one load.
    """

    def __init__(self) -> None:
        self._ids: dict[int, int] = {}
        self._values: dict[Any, Any] = {}

    def ids(self, *tables: Iterable[int]) -> None:
        """Make the ids in ``tables`` the ones ``id`` returns."""
        for table in tables:
            self._ids.update((i, i) for i in table)

    def id(self, value: T) -> T:
        """Return the node id object equal to ``value`` (an event's is its first use)."""
        if value is None:
            return value
        return self._ids.setdefault(value, value)  # type: ignore[arg-type, return-value]

    def value(self, value: T) -> T:
        """Return the first value read that equals ``value`` (a text)."""
        return self._values.setdefault(value, value)

    def position(self, value: Vec3) -> Vec3:
        """Return the first position read that equals ``value``, unless it holds a zero.

        -0.0 equals 0.0: a position with a zero keeps its own tuple, so the sign survives.
        """
        return value if 0.0 in value else self._values.setdefault(value, value)


def _grouped(rows: Iterable[tuple[Any, ...]], make: Any) -> dict[int, list[Any]]:
    out: dict[int, list[Any]] = {}
    for r in rows:
        out.setdefault(r[0], []).append(make(r))
    return out


def _json(value: Any) -> str:
    return json.dumps(value, ensure_ascii=False, separators=(",", ":"))


def _meta_text(graph: EventGroundingGraph) -> str:
    return graph.timezone + "\n" + _json(graph.attributes)


def _room_row(room: RoomNode, rev: int) -> tuple[Any, ...]:
    bounds = _json([list(room.bounds[0]), list(room.bounds[1])]) if room.bounds else None
    return (room.id, room.name, *room.position, bounds, room.layer, _json(room.attributes), rev)


def _event_row(event: EventNode, rev: int) -> tuple[Any, ...]:
    position = event.position or (None, None, None)
    attributes = event._attributes
    robot = str(attributes.get(ROBOT, "")) if attributes else ""
    return (
        event.id,
        event.start,
        event.end,
        event.summary,
        event.room,
        *position,
        event.packed_poses,
        _json(attributes) if attributes else None,
        robot,
        rev,
    )

"""eggraph's native graph format: versioned JSON, lossless, one column per field.

Layout (version 2: version 1 plus ``levels``)::

    {"format": "eggraph", "version": 2, "timezone": "Europe/Helsinki", "attributes": {...},
     "rooms":   {"id": [...], "name": [...], "position": [x, y, z, ...], "layer": [...],
                 "bounds": {"row": [min xyz, max xyz as 6 numbers]}, "attributes": {"row": {...}}},
     "objects": {"id": [...], "name": [...], "object_class": [...], "caption": [...],
                 "attributes": {"row": {...}},
                 "positions": [samples per object], "position_t": [...], "position_xyz": [...],
                 "states": [samples per object], "state_t": [...], "state": [...]},
     "events":  {"id": [...], "start": [...], "end": [...], "summary": [...], "room": [...],
                 "position": [x, y, z, ...], "attributes": {"row": {...}},
                 "poses": [poses per event], "pose_t": [...],
                 "pose_camera": [cx, cy, cz, qx, qy, qz, qw, ...], "pose_base": {"pose": [7]}},
     "spatial_edges": {"id": [...], "parent": [...], "child": [...], "start": [...],
                       "end": [...], "relation": [...]},
     "event_edges":   {"id": [...], "event": [...], "node": [...], "role": [...], "kind": [...]},
     "levels": {...}}

Each table is a set of equally long columns (row i of a table is entry i of each column):
parsing a few long arrays is several times faster than parsing a JSON object per record, which is
what lets 10^5 events load within the issue's 2 s. Vectors are flattened (``position`` holds 3
numbers a row, ``pose_camera`` 7 a pose: position then quaternion). Histories are flattened too:
``positions`` gives each object's sample count, and its samples follow one another, in order, in
``position_t``/``position_xyz``; the same for states and for events' poses. Sparse fields are
objects keyed by row (or pose) number as a string, holding only the rows that have a value.
``null`` means none: an event without room (``room``) or position (three nulls; one with
poses then gets their mean camera position, as ``add_event`` gives it), a spatial edge still
open (``end``). Only ``id`` and the fields a record cannot do without (names,
classes, times, endpoints) are required; a missing optional column reads as its default
(position (0, 0, 0), layer "room", caption, summary and role "", relation "contains", kind
"role", no room, no position, no bounds, attributes, histories or poses).

Event edges are written in id order, so their ids arrive ascending and each is new at a glance.
A bad file fails with one line naming the file and the column or row (``events[3].end``).
Times are int ns (UTC); positions metres. Readers of later versions keep reading version 1:
``READERS`` maps each known version to its reader.

``levels`` (version 2) holds the episodes and day and part-of-day summaries and aggregates of
``eggraph.formats.levels``, for readers other than eggraph; eggraph derives them from the events
on load, the same for a version-1 file, which has none.
"""

from __future__ import annotations

import gc
import json
import math
from collections.abc import Callable, Iterable, Iterator
from operator import attrgetter
from pathlib import Path
from typing import Any

from eggraph.clock import MAX_NS, MIN_NS
from eggraph.errors import EggError, FormatError, GraphError
from eggraph.formats.levels import levels_to_dict
from eggraph.graph import (
    EventEdge,
    EventGroundingGraph,
    EventNode,
    ObjectNode,
    ObservationPose,
    Pose,
    PositionSample,
    RoomNode,
    SpatialEdge,
    StateSample,
    Vec3,
)

FORMAT_NAME = "eggraph"
VERSION = 2


def _flat(vectors: Iterable[Iterable[Any]]) -> list[Any]:
    return [c for v in vectors for c in v]


def _sparse(values: list[dict[str, Any]]) -> dict[str, dict[str, Any]]:
    return {str(i): v for i, v in enumerate(values) if v}


def graph_to_native(graph: EventGroundingGraph) -> dict[str, Any]:
    """Return the version-2 document of ``graph``: every node, edge and history sample, and
    the levels derived from them."""
    rooms = list(graph.rooms.values())
    objects = list(graph.objects.values())
    events = list(graph.events.values())
    spatial = list(graph.spatial_edges.values())
    edges = sorted(graph.event_edges.values(), key=attrgetter("id"))
    poses = [p for e in events for p in e.poses]
    return {
        "format": FORMAT_NAME,
        "version": VERSION,
        "timezone": graph.timezone,
        "attributes": graph.attributes,
        "rooms": {
            "id": [r.id for r in rooms],
            "name": [r.name for r in rooms],
            "position": _flat(r.position for r in rooms),
            "layer": [r.layer for r in rooms],
            "bounds": {
                str(i): [*r.bounds[0], *r.bounds[1]] for i, r in enumerate(rooms) if r.bounds
            },
            "attributes": _sparse([r.attributes for r in rooms]),
        },
        "objects": {
            "id": [o.id for o in objects],
            "name": [o.name for o in objects],
            "object_class": [o.object_class for o in objects],
            "caption": [o.caption for o in objects],
            "attributes": _sparse([o.attributes for o in objects]),
            "positions": [len(o.positions) for o in objects],
            "position_t": [p.t for o in objects for p in o.positions],
            "position_xyz": [c for o in objects for p in o.positions for c in p.position],
            "states": [len(o.states) for o in objects],
            "state_t": [s.t for o in objects for s in o.states],
            "state": [s.state for o in objects for s in o.states],
        },
        "events": {
            "id": [e.id for e in events],
            "start": [e.start for e in events],
            "end": [e.end for e in events],
            "summary": [e.summary for e in events],
            "room": [e.room for e in events],
            "position": _flat(e.position or (None, None, None) for e in events),
            "attributes": {str(i): e.attributes for i, e in enumerate(events) if e.has_attributes},
            "poses": [len(e.poses) for e in events],
            "pose_t": [p.t for p in poses],
            "pose_camera": _flat((*p.camera.position, *p.camera.orientation) for p in poses),
            "pose_base": {
                str(i): [*p.base.position, *p.base.orientation]
                for i, p in enumerate(poses)
                if p.base is not None
            },
        },
        "spatial_edges": {
            "id": [s.id for s in spatial],
            "parent": [s.parent for s in spatial],
            "child": [s.child for s in spatial],
            "start": [s.start for s in spatial],
            "end": [s.end for s in spatial],
            "relation": [s.relation for s in spatial],
        },
        "event_edges": {
            "id": [e.id for e in edges],
            "event": [e.event for e in edges],
            "node": [e.node for e in edges],
            "role": [e.role for e in edges],
            "kind": [e.kind for e in edges],
        },
        "levels": levels_to_dict(graph),
    }


def dumps_native(graph: EventGroundingGraph) -> str:
    """Return the native JSON text of ``graph``."""
    return json.dumps(graph_to_native(graph), ensure_ascii=False, separators=(",", ":"))


_REQUIRED = object()


def _optional_int(value: Any) -> int | None:
    return None if value is None else int(value)


def _optional_float(value: Any) -> float | None:
    return None if value is None else float(value)


class _Table:
    """One table of a version-1 document: equally long columns, read with one-line errors.

    Its node ids and texts come out as one object per distinct value across the document
    (``shared``): JSON parsing makes a new object for every occurrence, so a loaded graph
    would otherwise hold its own copy of each node id an edge names and of each repeated
    summary, role or kind — ~450 B more per event than the graph that was saved. (Times and
    edge ids are left as parsed: they seldom repeat, and sharing them costs load time.)
    """

    def __init__(self, doc: dict[str, Any], name: str, shared: dict[Any, Any]) -> None:
        columns = doc.get(name, {})
        if not isinstance(columns, dict):
            raise FormatError("expected an object of columns", field=name)
        self.name = name
        self.columns = columns
        self.shared = shared
        self.rows = len(self._list("id", columns.get("id", [])))

    def _list(self, key: str, values: Any) -> list[Any]:
        if not isinstance(values, list):
            raise FormatError("expected a list", field=f"{self.name}.{key}")
        return values

    def column(
        self,
        key: str,
        convert: Callable[[Any], Any] | None,
        default: Any = _REQUIRED,
        *,
        width: int = 1,
        rows: int | None = None,
    ) -> list[Any]:
        """Return column ``key`` converted value by value; ``width`` numbers a row when flat.

        A required column may be absent only where it would be empty (no rows, no samples).
        """
        rows = self.rows if rows is None else rows
        if key not in self.columns:
            if default is _REQUIRED and rows:
                raise FormatError(f"missing column {key!r}", field=self.name)
            return [default] * (rows * width)
        values = self._list(key, self.columns[key])
        if len(values) != rows * width:
            each = f" of {width} numbers" if width > 1 else ""
            raise FormatError(
                f"{len(values)} values for {rows} rows{each}", field=f"{self.name}.{key}"
            )
        if convert is None:
            return values
        try:
            converted = list(map(convert, values))
        except (TypeError, ValueError, OverflowError):
            for i, value in enumerate(values):
                try:
                    convert(value)
                except (TypeError, ValueError, OverflowError) as err:
                    raise FormatError(
                        f"bad value: {err}", field=f"{self.name}[{i // width}].{key}"
                    ) from None
            raise
        _check_range(converted, self.name, key, width)
        return converted

    def node_ids(self, key: str, default: Any = _REQUIRED) -> list[Any]:
        """Return column ``key`` of node ids, shared; null is allowed where the default is None."""
        values = self.column(key, _optional_int if default is None else int, default)
        return list(map(self.shared.setdefault, values, values))

    def texts(self, key: str, default: Any = _REQUIRED, *, rows: int | None = None) -> list[str]:
        """Return text column ``key``, shared, after one pass checking each value is a string."""
        values = self.column(key, None, default, rows=rows)
        if not set(map(type, values)) <= {str}:
            for i, value in enumerate(values):
                if not isinstance(value, str):
                    raise FormatError(
                        f"expected a string, got {value!r}", field=f"{self.name}[{i}].{key}"
                    )
        return list(map(self.shared.setdefault, values, values))

    def sparse(self, key: str, rows: int | None = None) -> dict[int, Any]:
        """Return the sparse column ``key`` as row number → value (absent = empty)."""
        rows = self.rows if rows is None else rows
        values = self.columns.get(key, {})
        if not isinstance(values, dict):
            raise FormatError("expected an object keyed by row", field=f"{self.name}.{key}")
        found: dict[int, Any] = {}
        for row, value in values.items():
            if not row.isdigit() or int(row) >= rows:
                raise FormatError(f"no row {row!r}", field=f"{self.name}.{key}")
            found[int(row)] = value
        return found

    def attributes(self) -> dict[int, dict[str, Any]]:
        """Return the sparse ``attributes`` column, checking each entry is an object."""
        found = self.sparse("attributes")
        for row, value in found.items():
            if not isinstance(value, dict):
                raise FormatError("expected an object", field=f"{self.name}[{row}].attributes")
        return found

    def vectors(self, key: str, width: int, rows: int | None = None) -> dict[int, list[float]]:
        """Return a sparse column of ``width`` numbers per entry, as floats."""
        found = self.sparse(key, rows)
        for row, value in found.items():
            if not isinstance(value, list) or len(value) != width:
                raise FormatError(f"expected {width} numbers", field=f"{self.name}[{row}].{key}")
            try:
                found[row] = [float(c) for c in value]
            except (TypeError, ValueError, OverflowError) as err:
                raise FormatError(f"bad value: {err}", field=f"{self.name}[{row}].{key}") from None
            if not all(map(math.isfinite, found[row])):
                raise FormatError("non-finite coordinate", field=f"{self.name}[{row}].{key}")
        return found

    def counts(self, key: str) -> list[int]:
        """Return a per-row sample count column, checking no count is negative."""
        counts = self.column(key, int, 0)
        for i, count in enumerate(counts):
            if count < 0:
                raise FormatError(f"negative count {count}", field=f"{self.name}[{i}].{key}")
        return counts


def _check_range(values: list[Any], table: str, key: str, width: int) -> None:
    """Raise ``FormatError`` at the first integer outside 64 bits or non-finite float.

    Times beyond 64-bit ns load but fail when printed (``timedelta`` overflows), and a NaN or
    infinite coordinate poisons every mean and distance: both must fail at load. Checked per
    column with C-level ``min``/``max``/``sum`` (the common all-good case), per value only to
    name the bad row.
    """
    present = [v for v in values if v is not None] if None in values else values
    if not present:
        return
    if isinstance(present[0], float):
        if math.isfinite(sum(present)):
            return
        bad = next(
            (i for i, v in enumerate(values) if v is not None and not math.isfinite(v)), None
        )
        if bad is None:
            return  # the sum overflowed, every value is finite
        raise FormatError(
            f"non-finite coordinate {values[bad]}", field=f"{table}[{bad // width}].{key}"
        )
    if min(present) >= MIN_NS and max(present) <= MAX_NS:
        return
    bad = next(i for i, v in enumerate(values) if v is not None and not MIN_NS <= v <= MAX_NS)
    raise FormatError(
        f"{values[bad]} is outside the 64-bit range (times: years 1677-2262)",
        field=f"{table}[{bad // width}].{key}",
    )


def _vectors(values: list[float]) -> list[Vec3]:
    """Group a flat column of numbers into (x, y, z) per row."""
    it = iter(values)
    return list(zip(it, it, it, strict=True))


def _optional_vectors(values: list[float | None], table: str, key: str) -> list[Vec3 | None]:
    """Group a flat column into (x, y, z) per row; three nulls are None, a partial null an error."""
    it = iter(values)
    grouped: list[Vec3 | None] = []
    for i, (x, y, z) in enumerate(zip(it, it, it, strict=True)):
        if x is not None and y is not None and z is not None:
            grouped.append((x, y, z))
        elif x is None and y is None and z is None:
            grouped.append(None)
        else:
            raise FormatError("expected [x, y, z] or three nulls", field=f"{table}[{i}].{key}")
    return grouped


def _runs(counts: list[int], values: list[Any], table: _Table, key: str) -> Iterator[list[Any]]:
    """Split ``values`` into consecutive runs of ``counts`` (one run per row)."""
    if sum(counts) != len(values):
        raise FormatError(
            f"counts add up to {sum(counts)} but there are {len(values)} samples",
            field=f"{table.name}.{key}",
        )
    at = 0
    for count in counts:
        yield values[at : at + count]
        at += count


def _rooms(doc: dict[str, Any], shared: dict[Any, Any]) -> list[RoomNode]:
    t = _Table(doc, "rooms", shared)
    bounds = t.vectors("bounds", 6)
    attributes = t.attributes()
    positions = _vectors(t.column("position", float, 0.0, width=3))
    return [
        RoomNode(
            room_id,
            name,
            position,
            ((b[0], b[1], b[2]), (b[3], b[4], b[5])) if (b := bounds.get(i)) else None,
            layer,
            attributes.get(i, {}),
        )
        for i, (room_id, name, position, layer) in enumerate(
            zip(
                t.node_ids("id"),
                t.texts("name"),
                positions,
                t.texts("layer", "room"),
                strict=True,
            )
        )
    ]


def _objects(doc: dict[str, Any], shared: dict[Any, Any]) -> list[ObjectNode]:
    t = _Table(doc, "objects", shared)
    attributes = t.attributes()
    counts = t.counts("positions")
    samples = [
        PositionSample(time, xyz)
        for time, xyz in zip(
            t.column("position_t", int, rows=sum(counts)),
            _vectors(t.column("position_xyz", float, width=3, rows=sum(counts))),
            strict=True,
        )
    ]
    state_counts = t.counts("states")
    states = [
        StateSample(time, state)
        for time, state in zip(
            t.column("state_t", int, rows=sum(state_counts)),
            t.texts("state", rows=sum(state_counts)),
            strict=True,
        )
    ]
    by_t = attrgetter("t")
    return [
        ObjectNode(
            object_id,
            name,
            object_class,
            caption,
            attributes.get(i, {}),
            sorted(positions, key=by_t),
            sorted(history, key=by_t),
        )
        for i, (object_id, name, object_class, caption, positions, history) in enumerate(
            zip(
                t.node_ids("id"),
                t.texts("name"),
                t.texts("object_class"),
                t.texts("caption", ""),
                _runs(counts, samples, t, "position_t"),
                _runs(state_counts, states, t, "state_t"),
                strict=True,
            )
        )
    ]


def _events(doc: dict[str, Any], shared: dict[Any, Any]) -> list[EventNode]:
    t = _Table(doc, "events", shared)
    attributes = t.attributes()
    counts = t.counts("poses")
    n_poses = sum(counts)
    times = t.column("pose_t", int, rows=n_poses)
    bases = t.vectors("pose_base", 7, rows=n_poses)
    it = iter(t.column("pose_camera", float, width=7, rows=n_poses))
    poses = [
        ObservationPose(
            time,
            Pose((c[0], c[1], c[2]), (c[3], c[4], c[5], c[6])),
            Pose((b[0], b[1], b[2]), (b[3], b[4], b[5], b[6])) if (b := bases.get(i)) else None,
        )
        for i, (time, c) in enumerate(zip(times, zip(*[it] * 7, strict=True), strict=True))
    ]
    positions = _optional_vectors(
        t.column("position", _optional_float, None, width=3), "events", "position"
    )
    return [
        EventNode(
            event_id,
            start,
            end,
            summary,
            room,
            tuple(run),
            position,
            attributes.get(i),
        )
        for i, (event_id, start, end, summary, room, run, position) in enumerate(
            zip(
                t.node_ids("id"),
                t.column("start", int),
                t.column("end", int),
                t.texts("summary", ""),
                t.node_ids("room", None),
                _runs(counts, poses, t, "pose_t"),
                positions,
                strict=True,
            )
        )
    ]


def _spatial_edges(doc: dict[str, Any], shared: dict[Any, Any]) -> list[SpatialEdge]:
    t = _Table(doc, "spatial_edges", shared)
    return list(
        map(
            SpatialEdge,
            t.column("id", int),
            t.node_ids("parent"),
            t.node_ids("child"),
            t.column("start", int),
            t.column("end", _optional_int, None),
            t.texts("relation", "contains"),
        )
    )


def _event_edges(doc: dict[str, Any], shared: dict[Any, Any]) -> list[EventEdge]:
    t = _Table(doc, "event_edges", shared)
    return list(
        map(
            EventEdge,
            t.column("id", int),
            t.node_ids("event"),
            t.node_ids("node"),
            t.texts("role", ""),
            t.texts("kind", "role"),
        )
    )


def _read_v1(doc: dict[str, Any]) -> EventGroundingGraph:
    """Return the graph of a version-1 document, with the cyclic garbage collector paused.

    Reading makes a few records per event and none of them form cycles, yet every 700 of them
    the collector walks the young objects and now and then the whole growing heap: ~40% of the
    time of a 10^5-event load. Pausing it for the read changes nothing but when it runs next.
    """
    attributes = doc.get("attributes") or {}
    if not isinstance(attributes, dict):
        raise FormatError("expected an object", field="attributes")
    try:
        graph = EventGroundingGraph(str(doc.get("timezone", "UTC")))
    except EggError as err:
        raise FormatError(err.message, field="timezone") from None
    graph.attributes.update(attributes)
    shared: dict[Any, Any] = {}
    collecting = gc.isenabled()
    gc.disable()
    try:
        graph.add_records(
            rooms=_rooms(doc, shared),
            objects=_objects(doc, shared),
            events=_events(doc, shared),
            spatial_edges=_spatial_edges(doc, shared),
            event_edges=_event_edges(doc, shared),
        )
    except GraphError as err:
        raise FormatError(err.message, field=err.field) from None
    finally:
        if collecting:
            gc.enable()
    return graph


def _read_v2(doc: dict[str, Any]) -> EventGroundingGraph:
    """Return the graph of a version-2 document: version 1's tables, and ``levels``, which is
    checked for its shape only — the levels are derived from the events (``levels_of``)."""
    if not isinstance(doc.get("levels", {}), dict):
        raise FormatError("expected an object", field="levels")
    return _read_v1(doc)


READERS: dict[int, Callable[[dict[str, Any]], EventGroundingGraph]] = {1: _read_v1, 2: _read_v2}


def is_native(doc: Any) -> bool:
    """Return whether a parsed JSON document carries the native header."""
    return isinstance(doc, dict) and doc.get("format") == FORMAT_NAME


def native_to_graph(doc: dict[str, Any], *, file: str | Path | None = None) -> EventGroundingGraph:
    """Return the graph of a native document, dispatching on its version."""
    version = doc.get("version")
    reader = READERS.get(version) if isinstance(version, int) else None
    if reader is None:
        known = ", ".join(str(v) for v in READERS)
        raise FormatError(
            f"unknown format version {version!r} (known: {known})", file=file, field="version"
        )
    try:
        return reader(doc)
    except FormatError as err:
        raise FormatError(err.message, file=file, field=err.field) from None

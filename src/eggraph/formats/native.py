"""eggraph's native graph format: versioned JSON, lossless.

Layout (version 1)::

    {"format": "eggraph", "version": 1, "timezone": "Europe/Helsinki", "attributes": {...},
     "rooms":   [{"id", "name", "position", "bounds", "layer", "attributes"}],
     "objects": [{"id", "name", "object_class", "caption", "attributes",
                  "positions": [[t_ns, x, y, z], ...], "states": [[t_ns, state], ...]}],
     "events":  [{"id", "start", "end", "summary", "room", "position", "attributes",
                  "poses": [[t_ns, [cx, cy, cz], [qx, qy, qz, qw], base_or_null], ...]}],
     "spatial_edges": [{"id", "parent", "child", "start", "end", "relation"}],
     "event_edges":   [{"id", "event", "node", "role", "kind"}]}

Times are int ns (UTC); positions metres. Readers of later versions keep reading version 1:
``READERS`` maps each known version to its reader.
"""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path
from typing import Any

from eggraph.errors import EggError, FormatError
from eggraph.graph import EventGroundingGraph, ObservationPose, Pose
from eggraph.graph.model import Quat, Vec3

FORMAT_NAME = "eggraph"
VERSION = 1


def _pose_json(pose: Pose) -> list[list[float]]:
    return [list(pose.position), list(pose.orientation)]


def graph_to_native(graph: EventGroundingGraph) -> dict[str, Any]:
    """Return the version-1 document of ``graph`` (every node, edge and history sample)."""
    return {
        "format": FORMAT_NAME,
        "version": VERSION,
        "timezone": graph.timezone,
        "attributes": graph.attributes,
        "rooms": [
            {
                "id": r.id,
                "name": r.name,
                "position": list(r.position),
                "bounds": [list(r.bounds[0]), list(r.bounds[1])] if r.bounds else None,
                "layer": r.layer,
                "attributes": r.attributes,
            }
            for r in graph.rooms.values()
        ],
        "objects": [
            {
                "id": o.id,
                "name": o.name,
                "object_class": o.object_class,
                "caption": o.caption,
                "attributes": o.attributes,
                "positions": [[p.t, *p.position] for p in o.positions],
                "states": [[s.t, s.state] for s in o.states],
            }
            for o in graph.objects.values()
        ],
        "events": [
            {
                "id": e.id,
                "start": e.start,
                "end": e.end,
                "summary": e.summary,
                "room": e.room,
                "position": list(e.position) if e.position is not None else None,
                "attributes": e.attributes,
                "poses": [
                    [p.t, *_pose_json(p.camera), _pose_json(p.base) if p.base else None]
                    for p in e.poses
                ],
            }
            for e in graph.events.values()
        ],
        "spatial_edges": [
            {
                "id": s.id,
                "parent": s.parent,
                "child": s.child,
                "start": s.start,
                "end": s.end,
                "relation": s.relation,
            }
            for s in graph.spatial_edges.values()
        ],
        "event_edges": [
            {"id": e.id, "event": e.event, "node": e.node, "role": e.role, "kind": e.kind}
            for e in graph.event_edges.values()
        ],
    }


def dumps_native(graph: EventGroundingGraph) -> str:
    """Return the native JSON text of ``graph``."""
    return json.dumps(graph_to_native(graph), ensure_ascii=False, separators=(",", ":"))


def _vec3(value: Any, field: str) -> Vec3:
    if not isinstance(value, list | tuple) or len(value) != 3:
        raise FormatError(f"expected [x, y, z], got {value!r}", field=field)
    return (float(value[0]), float(value[1]), float(value[2]))


def _quat(value: Any, field: str) -> Quat:
    if not isinstance(value, list | tuple) or len(value) != 4:
        raise FormatError(f"expected [qx, qy, qz, qw], got {value!r}", field=field)
    return (float(value[0]), float(value[1]), float(value[2]), float(value[3]))


def _read_v1(doc: dict[str, Any]) -> EventGroundingGraph:
    graph = EventGroundingGraph(str(doc.get("timezone", "UTC")))
    graph.attributes.update(doc.get("attributes") or {})
    where = "rooms"
    try:
        for i, r in enumerate(doc.get("rooms", [])):
            where = f"rooms[{i}]"
            bounds = r.get("bounds")
            graph.add_room(
                r["name"],
                _vec3(r.get("position", (0, 0, 0)), f"{where}.position"),
                bounds=(_vec3(bounds[0], where), _vec3(bounds[1], where)) if bounds else None,
                layer=r.get("layer", "room"),
                attributes=r.get("attributes") or {},
                id=int(r["id"]),
            )
        for i, o in enumerate(doc.get("objects", [])):
            where = f"objects[{i}]"
            node = graph.add_object(
                o["name"],
                o["object_class"],
                o.get("caption", ""),
                attributes=o.get("attributes") or {},
                id=int(o["id"]),
            )
            for t, x, y, z in o.get("positions", []):
                node.add_position(int(t), (x, y, z))
            for t, state in o.get("states", []):
                node.add_state(int(t), str(state))
        for i, e in enumerate(doc.get("events", [])):
            where = f"events[{i}]"
            poses = [
                ObservationPose(
                    int(p[0]),
                    Pose(_vec3(p[1], where), _quat(p[2], where)),
                    Pose(_vec3(p[3][0], where), _quat(p[3][1], where)) if p[3] else None,
                )
                for p in e.get("poses", [])
            ]
            pos = e.get("position")
            graph.add_event(
                int(e["start"]),
                int(e["end"]),
                str(e.get("summary", "")),
                room=e.get("room"),
                poses=poses,
                position=_vec3(pos, f"{where}.position") if pos is not None else None,
                attributes=e.get("attributes") or {},
                id=int(e["id"]),
                link_room=False,
            )
        for i, s in enumerate(doc.get("spatial_edges", [])):
            where = f"spatial_edges[{i}]"
            graph.add_spatial_edge(
                int(s["parent"]),
                int(s["child"]),
                int(s["start"]),
                None if s.get("end") is None else int(s["end"]),
                relation=s.get("relation", "contains"),
                id=int(s["id"]),
            )
        for i, ee in enumerate(doc.get("event_edges", [])):
            where = f"event_edges[{i}]"
            graph.add_event_edge(
                int(ee["event"]),
                int(ee["node"]),
                str(ee.get("role", "")),
                kind=ee.get("kind", "role"),
                id=int(ee["id"]),
            )
    except KeyError as err:
        raise FormatError(f"missing key {err.args[0]!r}", field=where) from None
    except EggError as err:
        raise FormatError(
            err.message, field=f"{where}.{err.field}" if err.field else where
        ) from None
    except (TypeError, ValueError, IndexError) as err:
        raise FormatError(f"bad value: {err}", field=where) from None
    return graph


READERS: dict[int, Callable[[dict[str, Any]], EventGroundingGraph]] = {1: _read_v1}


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

"""The EGG reference implementation's graph JSON, read and written.

Shape (keys as the reference writes them; ids are JSON object keys)::

    {"nodes": {"object_nodes": {"<id>": {"attributes": {"node_id", "object_class", "name",
                                   "timestamped_position": {"YYYY-MM-DD HH:MM:SS": [x, y, z]},
                                   "caption"}}},
               "event_nodes":  {"<id>": {"event_description", "start", "end",
                                   "involved_object_ids": [ids],
                                   "timestamped_observation_odom": {"YYYY-MM-DD HH:MM:SS":
                                        {"base_odom": [[x,y,z],[qx,qy,qz,qw]],
                                         "camera_odom": [[x,y,z],[qx,qy,qz,qw]]}},
                                   "location": "<room name>"}}},
     "edges": {"event_object_edges": {"<id>": {"edge_id", "from_event", "to_object",
                                                "object_role"}},
               "support_edges": {"<id>": {"edge_id", "parent", "child", "relation",
                                           "start", "end"}}}}

``support_edges`` is ours, not the reference's: what each object rests on or in (an object
parent, relation "on" or "in", ``end`` null while it holds). It is written only when the graph
has such edges, so a graph without them writes exactly the reference's shape, and a reader that
knows only that shape skips the key.

Its times are wall-clock strings at one-second resolution in the scene's local time (we print
and parse them with the graph's IANA timezone, never the machine's). It has no room nodes and
no spatial edges: on read, rooms are made from the event locations (ids after the largest node
id) and inclusion edges are derived from the events (``derive_room_inclusion``). Node ids are
kept, so an id means the same node in both formats.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from eggraph.clock import parse_wall, wall_formatter
from eggraph.errors import EggError, FormatError
from eggraph.formats.levels import levels_to_dict
from eggraph.graph import EventGroundingGraph, ObservationPose, Pose, View
from eggraph.graph.derive import derive_room_inclusion


def _odom(pose: Pose) -> list[list[float]]:
    return [[round(v, 3) for v in pose.position], [round(v, 3) for v in pose.orientation]]


def view_to_reference_dict(view: View, *, histories: bool = True) -> dict[str, Any]:
    """Return the reference JSON of the subgraph ``view`` (the shape its prompts serialize).

    Only event→object edges are written (the reference has no room nodes: the event's room is
    its ``location`` string). ``histories=False`` drops position and odometry histories, as the
    reference's evaluation does to save tokens.
    """
    graph = view.graph
    wall = wall_formatter(graph.timezone)
    objects: dict[str, Any] = {}
    for obj in view.objects():
        attrs: dict[str, Any] = {
            "node_id": obj.id,
            "object_class": obj.object_class,
            "name": obj.name,
        }
        if histories:
            attrs["timestamped_position"] = {
                wall(p.t): [round(v, 3) for v in p.position] for p in obj.positions
            }
        attrs["caption"] = obj.caption
        objects[str(obj.id)] = {"attributes": attrs}
    role_edges = [e for e in view.event_edge_list() if e.kind == "role"]
    involved: dict[int, list[int]] = {}
    for edge in role_edges:
        involved.setdefault(edge.event, []).append(edge.node)
    events: dict[str, Any] = {}
    for ev in view.event_nodes():
        record: dict[str, Any] = {
            "event_description": ev.summary,
            "start": wall(ev.start),
            "end": wall(ev.end),
            "involved_object_ids": involved.get(ev.id, []),
        }
        if histories:
            record["timestamped_observation_odom"] = {
                wall(p.t): {
                    "base_odom": _odom(p.base if p.base is not None else p.camera),
                    "camera_odom": _odom(p.camera),
                }
                for p in ev.poses
            }
        record["location"] = graph.rooms[ev.room].name if ev.room is not None else ""
        events[str(ev.id)] = record
    edges = {
        str(e.id): {
            "edge_id": e.id,
            "from_event": e.event,
            "to_object": e.node,
            "object_role": e.role,
        }
        for e in role_edges
    }
    out: dict[str, Any] = {
        "nodes": {"object_nodes": objects, "event_nodes": events},
        "edges": {"event_object_edges": edges},
    }
    supports = {
        str(e.id): {
            "edge_id": e.id,
            "parent": e.parent,
            "child": e.child,
            "relation": e.relation,
            "start": wall(e.start),
            "end": wall(e.end) if e.end is not None else None,
        }
        for e in view.spatial_edge_list()
        if e.parent in graph.objects
    }
    if supports:
        out["edges"]["support_edges"] = supports
    return out


def graph_to_reference(graph: EventGroundingGraph) -> dict[str, Any]:
    """Return the reference JSON of the whole graph, with its levels under the extra key
    ``levels`` (wall-clock times; ``eggraph.formats.levels``), which the reference ignores."""
    return {**view_to_reference_dict(graph.view()), "levels": levels_to_dict(graph, wall=True)}


def is_reference(doc: Any) -> bool:
    """Return whether a parsed JSON document has the reference's top-level shape."""
    return (
        isinstance(doc, dict)
        and isinstance(doc.get("nodes"), dict)
        and "event_nodes" in doc["nodes"]
        and "object_nodes" in doc["nodes"]
    )


def _pose(value: Any) -> Pose:
    position, orientation = value
    return Pose(
        (float(position[0]), float(position[1]), float(position[2])),
        (
            float(orientation[0]),
            float(orientation[1]),
            float(orientation[2]),
            float(orientation[3]),
        ),
    )


def reference_to_graph(
    doc: dict[str, Any], *, timezone: str = "UTC", file: str | Path | None = None
) -> EventGroundingGraph:
    """Return the graph of a reference document; wall-clock times are read in ``timezone``."""
    graph = EventGroundingGraph(timezone)
    where = "nodes"
    try:
        nodes, edges = doc["nodes"], doc.get("edges", {})
        object_nodes, event_nodes = nodes["object_nodes"], nodes["event_nodes"]
        edge_table = edges.get("event_object_edges", {})
        all_ids = [int(k) for k in object_nodes] + [int(k) for k in event_nodes]
        next_room_id = max(all_ids, default=-1) + 1
        for key, obj in object_nodes.items():
            where = f"nodes.object_nodes.{key}"
            attrs = obj["attributes"]
            node = graph.add_object(
                str(attrs["name"]),
                str(attrs["object_class"]),
                str(attrs.get("caption", "")),
                id=int(key),
            )
            for stamp, xyz in (attrs.get("timestamped_position") or {}).items():
                node.add_position(
                    parse_wall(stamp, timezone, field=f"{where}.timestamped_position"), xyz
                )
        for key, ev in event_nodes.items():
            where = f"nodes.event_nodes.{key}"
            location = ev.get("location") or ""
            room_id = None
            if location:
                try:
                    room_id = graph.room_named(location).id
                except EggError:
                    room_id = graph.add_room(location, id=next_room_id).id
                    next_room_id += 1
            poses = [
                ObservationPose(
                    parse_wall(stamp, timezone, field=f"{where}.timestamped_observation_odom"),
                    _pose(odom["camera_odom"]),
                    _pose(odom["base_odom"]),
                )
                for stamp, odom in (ev.get("timestamped_observation_odom") or {}).items()
            ]
            graph.add_event(
                parse_wall(str(ev["start"]), timezone, field=f"{where}.start"),
                parse_wall(str(ev["end"]), timezone, field=f"{where}.end"),
                str(ev.get("event_description", "")),
                room=room_id,
                poses=poses,
                id=int(key),
                link_room=False,
            )
        for key, edge in edge_table.items():
            where = f"edges.event_object_edges.{key}"
            graph.add_event_edge(
                int(edge["from_event"]),
                int(edge["to_object"]),
                str(edge.get("object_role", "")),
                id=int(edge.get("edge_id", key)),
            )
        for key, edge in (edges.get("support_edges") or {}).items():
            where = f"edges.support_edges.{key}"
            end = edge.get("end")
            graph.add_spatial_edge(
                int(edge["parent"]),
                int(edge["child"]),
                parse_wall(str(edge["start"]), timezone, field=f"{where}.start"),
                parse_wall(str(end), timezone, field=f"{where}.end") if end is not None else None,
                relation=str(edge.get("relation", "on")),
                id=int(edge.get("edge_id", key)),
            )
    except KeyError as err:
        raise FormatError(f"missing key {err.args[0]!r}", file=file, field=where) from None
    except EggError as err:
        field = (
            f"{where}.{err.field}"
            if err.field and not err.field.startswith(where)
            else (err.field or where)
        )
        raise FormatError(err.message, file=file, field=field) from None
    except (TypeError, ValueError, AttributeError, IndexError, OverflowError) as err:
        raise FormatError(f"bad value: {err}", file=file, field=where) from None
    for event in list(graph.events.values()):
        if event.room is not None:
            graph.add_event_edge(event.id, event.room, kind="location")
    _place_rooms(graph)
    derive_room_inclusion(graph)
    return graph


def _place_rooms(graph: EventGroundingGraph) -> None:
    """Give each derived room the mean observation position of its events (§V-A)."""
    for room in graph.rooms.values():
        points = [graph.events[e].position for e in graph.events_in_room(room.id)]
        known = [p for p in points if p is not None]
        if known:
            n = len(known)
            room.position = (
                sum(p[0] for p in known) / n,
                sum(p[1] for p in known) / n,
                sum(p[2] for p in known) / n,
            )

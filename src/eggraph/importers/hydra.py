"""Hydra / Spark-DSG 3D scene graphs → the EGG's spatial layer (paper §III: N^S and E^S).

A Hydra scene graph holds layers of nodes: objects (layer 2), places (3), rooms (4), buildings
(5), and the agent's poses (layer 2, partition 97). Each becomes what the EGG keeps of it:

- objects → ``ObjectNode``: class from the integer ``semantic_label`` through a label map (the
  file has none; ``LABEL_MAPS`` holds the uHumans2 one), name ``<class>_<k>``, one position
  sample, the bounding box and the Hydra id in ``attributes``;
- rooms, places and buildings → ``RoomNode`` with ``layer`` "room", "place" and "building" (any
  other named layer of the current format keeps its own name); a room whose bounding box Hydra
  left invalid gets the box of the places and objects under it, so a position can be located;
- edges between layers → spatial "contains" edges (building → room → place); an object hangs
  off its place (relation ``at``) and, derived, off its room ("contains") — the room is what
  location pruning F^L and "where is" questions read; edges inside a layer → ``adjacent``;
- agent poses are not part of the spatial layer and are counted, not imported.

Everything holds from ``MAP_TIME`` (a map made once), unless a ``stamp`` is given.

Two readers give the same records: ``spark_dsg`` (the optional extra ``hydra``) and a pure-JSON
reader of the same file facts, for installations without it. Both formats are read: the legacy
v1.0.0 JSON (no header; ``bounding_box`` as ``min``/``max``; agents' ``prefix``) and the current
one (``SPARK_DSG_header``, ``layer_names``, per-node ``partition``, boxes as ``dimensions``
around ``world_P_center``).
"""

from __future__ import annotations

import os
import sys
import warnings
from collections import Counter
from collections.abc import Callable, Iterator, Mapping
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from eggraph.errors import EggError, SourceError
from eggraph.graph import EventGroundingGraph, ObjectNode, RoomNode, Vec3
from eggraph.importers.common import (
    MAP_TIME,
    mapping,
    number,
    read_json,
    room_containing,
    slug,
    unique_name,
    vec3,
)

LABEL_MAPS: dict[str, dict[int, str]] = {
    "uhumans2": {0: "unknown", 5: "chair", 11: "lamp", 16: "table", 20: "human"},
}
"""Built-in label maps: semantic label → class (Hydra's uHumans2 apartment label space)."""

LEGACY_LAYERS = {2: "object", 3: "place", 4: "room", 5: "building"}
"""Layer ids of the legacy format, which names no layers (Hydra's fixed numbering)."""

AGENT_PARTITION = 97
"""The partition of layer 2 that holds agent poses (``ord("a")``)."""

EXTRA = "hydra"


@dataclass(frozen=True, slots=True)
class DsgNode:
    """One scene-graph node as both readers see it: ids, layer kind, geometry, label."""

    id: int
    kind: str
    position: Vec3
    bounds: tuple[Vec3, Vec3] | None = None
    semantic_label: int | None = None
    name: str = ""
    distance: float | None = None

    @property
    def symbol(self) -> str:
        """Return the NodeSymbol text: category character and index (``O(0)``, ``p(12)``)."""
        category = self.id >> 56
        index = self.id & ((1 << 56) - 1)
        return f"{chr(category)}({index})" if 32 < category < 127 else str(self.id)


@dataclass(frozen=True, slots=True)
class DsgGraph:
    """The nodes (by id, in file order) and undirected edges (source, target) of a scene graph."""

    nodes: dict[int, DsgNode]
    edges: list[tuple[int, int]]
    agents: int = 0
    version: str = "1.0.0"


@dataclass
class HydraReport:
    """What an import made: counts per layer, what was left out and why."""

    source: Path
    reader: str
    version: str
    layers: Counter[str] = field(default_factory=Counter)
    spatial_edges: int = 0
    agents_skipped: int = 0
    edges_skipped: int = 0
    unmapped_labels: Counter[int] = field(default_factory=Counter)

    def summary(self) -> str:
        """Return one line a person reads after the import."""
        counts = ", ".join(f"{n} {kind}s" for kind, n in sorted(self.layers.items()))
        text = (
            f"{self.source}: Spark-DSG {self.version} via {self.reader}: {counts}, "
            f"{self.spatial_edges} spatial edges"
        )
        if self.agents_skipped:
            text += f"; {self.agents_skipped} agent poses not imported"
        if self.unmapped_labels:
            labels = ", ".join(str(k) for k in sorted(self.unmapped_labels))
            text += f"; labels without a class: {labels}"
        return text


# -- readers ---------------------------------------------------------------------------------


def read_dsg_json(path: Path) -> DsgGraph:
    """Read a Spark-DSG JSON file (legacy or current) without spark_dsg."""
    doc = mapping(read_json(path), path, "(top level)")
    header = doc.get("SPARK_DSG_header")
    version = "1.0.0"
    layer_kinds: dict[tuple[int, int], str] = {}
    if header is not None:
        version = _version(mapping(header, path, "SPARK_DSG_header"), path)
        names = mapping(doc.get("layer_names", {}), path, "layer_names")
        for name, key in names.items():
            where = f"layer_names.{name}"
            if isinstance(key, dict):
                layer = _int(key.get("layer"), path, f"{where}.layer")
                partition = _int(key.get("partition", 0), path, f"{where}.partition")
            else:
                layer, partition = _int(key, path, where), 0
            layer_kinds[(layer, partition)] = _kind_of_name(name)
    nodes_doc = doc.get("nodes")
    if not isinstance(nodes_doc, list):
        raise SourceError("expected a list of nodes", file=path, field="nodes")
    nodes: dict[int, DsgNode] = {}
    agents = 0
    for i, raw in enumerate(nodes_doc):
        where = f"nodes[{i}]"
        node = mapping(raw, path, where)
        node_id = _int(node.get("id"), path, f"{where}.id")
        layer = _int(node.get("layer"), path, f"{where}.layer")
        partition = _int(node.get("partition", node.get("prefix", 0)), path, f"{where}.partition")
        attributes = mapping(node.get("attributes"), path, f"{where}.attributes")
        kind = _kind(layer, partition, attributes, layer_kinds)
        if kind == "agent":
            agents += 1
            continue
        if node_id in nodes:
            raise SourceError(f"node id {node_id} appears twice", file=path, field=f"{where}.id")
        nodes[node_id] = _node(node_id, kind, attributes, path, f"{where}.attributes")
    edges_doc = doc.get("edges", [])
    if not isinstance(edges_doc, list):
        raise SourceError("expected a list of edges", file=path, field="edges")
    edges = []
    for i, raw in enumerate(edges_doc):
        edge = mapping(raw, path, f"edges[{i}]")
        edges.append(
            (
                _int(edge.get("source"), path, f"edges[{i}].source"),
                _int(edge.get("target"), path, f"edges[{i}].target"),
            )
        )
    return DsgGraph(nodes, edges, agents, version)


def read_dsg_spark(path: Path) -> DsgGraph:
    """Read a Spark-DSG file through ``spark_dsg`` (the optional extra ``hydra``).

    The file is first checked by the JSON reader (same one-line errors). spark_dsg's warning
    about the outdated encoding is silenced: the report says which version was read.
    """
    try:
        import spark_dsg
    except ImportError:
        raise SourceError(
            f"reading scene graphs through spark-dsg needs the optional extra: "
            f"pip install 'eggraph[{EXTRA}]' (or use --reader json)",
            file=path,
        ) from None
    # The pure-JSON reader checks the file first: spark_dsg's C++ parser may abort the process
    # on a malformed file, and every defect must end in one line naming the field.
    version = read_dsg_json(path).version
    try:
        with warnings.catch_warnings(), _quiet_native_output():
            warnings.simplefilter("ignore")
            graph = spark_dsg.DynamicSceneGraph.load(str(path))
    except Exception as err:  # a C++ reader raises anything on a bad file
        message = str(err).splitlines()[0] if str(err) else type(err).__name__
        raise SourceError(f"spark-dsg cannot read it: {message}", file=path) from None
    kinds = {}
    for name, layer in graph.layer_names.items():
        kinds[int(getattr(layer, "layer", layer))] = _kind_of_name(name)
    nodes: dict[int, DsgNode] = {}
    agents = 0
    for node in graph.nodes:
        key = node.layer
        layer = int(key.layer)
        partition = int(key.partition)
        attributes = node.attributes
        kind = "agent" if partition == AGENT_PARTITION else kinds.get(layer, "")
        kind = kind or LEGACY_LAYERS.get(layer, f"layer_{layer}")
        if kind == "agent" or type(attributes).__name__ == "AgentNodeAttributes":
            agents += 1
            continue
        box = attributes.bounding_box
        bounds = None
        if box.is_valid():
            lo, hi = box.min, box.max
            bounds = (_vec(lo), _vec(hi))
        label = int(attributes.semantic_label)
        nodes[int(node.id.value)] = DsgNode(
            int(node.id.value),
            kind,
            _vec(attributes.position),
            bounds,
            None if label == attributes.NO_SEMANTIC_LABEL else label,
            str(attributes.name),
            float(attributes.distance) if hasattr(attributes, "distance") else None,
        )
    edges = [(int(e.source), int(e.target)) for e in graph.edges]
    return DsgGraph(nodes, edges, agents, version)


READERS: dict[str, Callable[[Path], DsgGraph]] = {
    "json": read_dsg_json,
    "spark-dsg": read_dsg_spark,
}


@contextmanager
def _quiet_native_output() -> Iterator[None]:
    """Silence what C++ code writes to file descriptors 1 and 2 (spark_dsg's encoding warning).

    Python's ``redirect_stderr`` does not reach it: the warning is written to the descriptor.
    """
    for stream in (sys.stdout, sys.stderr):
        stream.flush()
    saved = []
    try:
        with Path(os.devnull).open("wb") as null:
            for fd in (1, 2):
                saved.append((fd, os.dup(fd)))
                os.dup2(null.fileno(), fd)
            yield
    finally:
        for fd, copy in saved:
            os.dup2(copy, fd)
            os.close(copy)


def spark_dsg_available() -> bool:
    """Return whether the optional ``spark_dsg`` package can be imported."""
    try:
        import spark_dsg  # noqa: F401
    except ImportError:
        return False
    return True


def _version(header: Mapping[str, Any], path: Path) -> str:
    version = header.get("version")
    if not isinstance(version, dict):
        raise SourceError("expected a version object", file=path, field="SPARK_DSG_header.version")
    parts = [
        _int(version.get(k, 0), path, f"SPARK_DSG_header.version.{k}")
        for k in ("major", "minor", "patch")
    ]
    return ".".join(map(str, parts))


def _kind_of_name(name: str) -> str:
    """Return the layer kind of a layer name (``OBJECTS`` → object, ``MESH_PLACES`` → mesh_place)."""
    known = {"OBJECTS": "object", "PLACES": "place", "ROOMS": "room", "BUILDINGS": "building"}
    if name in known:
        return known[name]
    if name == "AGENTS":
        return "agent"
    return slug(name).removesuffix("s")


def _kind(
    layer: int,
    partition: int,
    attributes: Mapping[str, Any],
    named: Mapping[tuple[int, int], str],
) -> str:
    if partition == AGENT_PARTITION or attributes.get("type") == "AgentNodeAttributes":
        return "agent"
    if (layer, partition) in named:
        return named[(layer, partition)]
    return LEGACY_LAYERS.get(layer, f"layer_{layer}")


def _int(value: Any, path: Path, where: str) -> int:
    if isinstance(value, bool) or not isinstance(value, int):
        raise SourceError(f"expected an integer, got {value!r}"[:120], file=path, field=where)
    return value


def _vec(values: Any) -> Vec3:
    return (float(values[0]), float(values[1]), float(values[2]))


def _node(
    node_id: int, kind: str, attributes: Mapping[str, Any], path: Path, where: str
) -> DsgNode:
    position = vec3(attributes.get("position"), path, f"{where}.position")
    label = attributes.get("semantic_label")
    if label is not None:
        label = _int(label, path, f"{where}.semantic_label")
    name = attributes.get("name", "")
    distance = attributes.get("distance")
    return DsgNode(
        node_id,
        kind,
        position,
        _bounds(attributes.get("bounding_box"), path, f"{where}.bounding_box"),
        label,
        name if isinstance(name, str) else "",
        number(distance, path, f"{where}.distance") if distance is not None else None,
    )


def _bounds(box: Any, path: Path, where: str) -> tuple[Vec3, Vec3] | None:
    """Return (min, max) of a bounding box: legacy ``min``/``max`` or current ``dimensions``."""
    if box is None:
        return None
    box = mapping(box, path, where)
    if box.get("type") == "INVALID":
        return None
    if "min" in box and "max" in box:
        return vec3(box["min"], path, f"{where}.min"), vec3(box["max"], path, f"{where}.max")
    centre = vec3(box.get("world_P_center"), path, f"{where}.world_P_center")
    size = vec3(box.get("dimensions"), path, f"{where}.dimensions")
    lo = (centre[0] - size[0] / 2, centre[1] - size[1] / 2, centre[2] - size[2] / 2)
    hi = (centre[0] + size[0] / 2, centre[1] + size[1] / 2, centre[2] + size[2] / 2)
    return lo, hi


# -- into the graph --------------------------------------------------------------------------


def import_hydra(
    path: str | Path,
    *,
    labels: Mapping[int, str] | str | None = None,
    graph: EventGroundingGraph | None = None,
    reader: str = "auto",
    stamp: int = MAP_TIME,
    timezone: str = "UTC",
    skip_layers: frozenset[str] = frozenset(),
) -> tuple[EventGroundingGraph, HydraReport]:
    """Return a graph with the scene graph at ``path`` as its spatial layer, and a report.

    Args:
        path: a Spark-DSG JSON file (legacy v1.0.0 or the current headered format).
        labels: semantic label → class, or the name of a built-in map (``"uhumans2"``); a label
            the map lacks becomes the class ``label_<n>``.
        graph: a graph to add the spatial layer to (default: a new one in ``timezone``).
        reader: ``"spark-dsg"``, ``"json"``, or ``"auto"`` (spark-dsg when installed).
        stamp: the time (ns) the map's positions and relations hold from.
        timezone: the new graph's IANA timezone.
        skip_layers: layer kinds not to import (``{"place"}`` keeps only rooms and objects).
    """
    source = Path(path)
    label_map = _label_map(labels)
    name = ("spark-dsg" if spark_dsg_available() else "json") if reader == "auto" else reader
    if name not in READERS:
        raise EggError(
            f"unknown reader {reader!r}; expected auto, {', '.join(READERS)}", field="--reader"
        )
    dsg = READERS[name](source)
    graph = graph if graph is not None else EventGroundingGraph(timezone)
    report = HydraReport(source, name, dsg.version, agents_skipped=dsg.agents)
    made: dict[int, ObjectNode | RoomNode] = {}
    taken_objects = {o.name for o in graph.objects.values()}
    taken_rooms = {r.name for r in graph.rooms.values()}
    for node in sorted(dsg.nodes.values(), key=_order):
        if node.kind in skip_layers:
            continue
        attributes: dict[str, Any] = {"source": "hydra", "dsg_id": node.symbol}
        if node.kind == "object":
            label = node.semantic_label
            object_class = label_map.get(label, f"label_{label}") if label is not None else "object"
            if label is not None and label not in label_map:
                report.unmapped_labels[label] += 1
            if node.bounds is not None:
                attributes["bounding_box"] = {
                    "min": list(node.bounds[0]),
                    "max": list(node.bounds[1]),
                }
            if label is not None:
                attributes["semantic_label"] = label
            name_ = unique_name(taken_objects, slug(object_class))
            taken_objects.add(name_)
            obj = graph.add_object(
                name_, object_class, _caption(object_class, node), attributes=attributes
            )
            obj.add_position(stamp, node.position)
            made[node.id] = obj
        else:
            if node.distance is not None:
                attributes["distance"] = node.distance
            index = node.id & ((1 << 56) - 1)
            wanted = f"{slug(node.kind)}_{index}"
            name_ = wanted if wanted not in taken_rooms else unique_name(taken_rooms, wanted)
            taken_rooms.add(name_)
            made[node.id] = graph.add_room(
                name_, node.position, bounds=node.bounds, layer=node.kind, attributes=attributes
            )
        report.layers[node.kind] += 1
    parent_of = _parents(dsg)
    _bound_rooms(dsg, parent_of, made)
    unplaced = _link(graph, dsg, parent_of, made, stamp, report)
    for obj_id in unplaced:
        room = room_containing(graph, graph.objects[obj_id].positions[-1].position)
        if room is not None:
            # Before its place edge, so a reader taking the first of equally old parents
            # finds the room.
            _add_first(graph, room.id, obj_id, stamp)
            report.spatial_edges += 1
    return graph, report


def _add_first(graph: EventGroundingGraph, parent: int, child: int, stamp: int) -> None:
    """Add parent → child and move it ahead of the child's other parent edges."""
    edge = graph.add_spatial_edge(parent, child, stamp)
    parents = graph.parent_edges(child)
    parents.remove(edge)
    parents.insert(0, edge)


def _order(node: DsgNode) -> tuple[int, int]:
    """Import order: buildings, rooms, places, objects, then by id (names follow Hydra's)."""
    rank = {"building": 0, "room": 1, "place": 2, "object": 4}
    return rank.get(node.kind, 3), node.id


def _label_map(labels: Mapping[int, str] | str | None) -> dict[int, str]:
    if labels is None:
        return {}
    if isinstance(labels, str):
        if labels not in LABEL_MAPS:
            raise EggError(
                f"unknown label map {labels!r}; built in: {', '.join(LABEL_MAPS)} (or a YAML/JSON "
                "file of label: class)",
                field="--labels",
            )
        return dict(LABEL_MAPS[labels])
    return dict(labels)


def _caption(object_class: str, node: DsgNode) -> str:
    if node.bounds is None:
        return f"A {object_class.replace('_', ' ')} mapped by Hydra."
    lo, hi = node.bounds
    size = " × ".join(f"{hi[i] - lo[i]:.2f}" for i in range(3))
    return f"A {object_class.replace('_', ' ')} of {size} m, mapped by Hydra."


_RANK = {"building": 4, "room": 3, "place": 2, "object": 1}


def _rank(kind: str) -> int:
    return _RANK.get(kind, 2)


def _parents(dsg: DsgGraph) -> dict[int, int]:
    """Return each node's parent in the scene graph (the first edge to a higher layer)."""
    parent_of: dict[int, int] = {}
    for source, target in dsg.edges:
        a, b = dsg.nodes.get(source), dsg.nodes.get(target)
        if a is None or b is None or _rank(a.kind) == _rank(b.kind):
            continue
        parent, child = (a, b) if _rank(a.kind) > _rank(b.kind) else (b, a)
        parent_of.setdefault(child.id, parent.id)
    return parent_of


def _ancestor_room(dsg: DsgGraph, parent_of: Mapping[int, int], node: int) -> int | None:
    """Return the scene graph's room above ``node`` along its parents, or None."""
    seen = set()
    current = parent_of.get(node)
    while current is not None and current not in seen:
        seen.add(current)
        if dsg.nodes[current].kind == "room":
            return current
        current = parent_of.get(current)
    return None


def _link(
    graph: EventGroundingGraph,
    dsg: DsgGraph,
    parent_of: Mapping[int, int],
    made: Mapping[int, ObjectNode | RoomNode],
    stamp: int,
    report: HydraReport,
) -> list[int]:
    """Add the scene graph's edges: between layers the higher contains the lower; inside one
    layer, ``adjacent``. An object gets a derived edge from its room (through its place, even a
    place not imported) first, so a reader asking for the object's room finds the room before
    the place. Return the objects no room is above (their place is in no room): the caller
    locates them by position."""
    unplaced = []
    for dsg_id, node in made.items():
        if not isinstance(node, ObjectNode):
            continue
        room = made.get(_ancestor_room(dsg, parent_of, dsg_id) or -1)
        if room is not None:
            graph.add_spatial_edge(room.id, node.id, stamp)
            report.spatial_edges += 1
        else:
            unplaced.append(node.id)
    seen: set[tuple[int, int]] = set()
    for source, target in dsg.edges:
        a, b = made.get(source), made.get(target)
        if a is None or b is None:
            report.edges_skipped += 1
            continue
        ka, kb = dsg.nodes[source].kind, dsg.nodes[target].kind
        if _rank(ka) == _rank(kb):
            relation, parent, child = "adjacent", a, b
        else:
            parent, child = (a, b) if _rank(ka) > _rank(kb) else (b, a)
            relation = "at" if isinstance(child, ObjectNode) else "contains"
        if (parent.id, child.id) in seen:
            continue
        seen.add((parent.id, child.id))
        graph.add_spatial_edge(parent.id, child.id, stamp, relation=relation)
        report.spatial_edges += 1
    return unplaced


def _bound_rooms(
    dsg: DsgGraph, parent_of: Mapping[int, int], made: Mapping[int, ObjectNode | RoomNode]
) -> None:
    """Give each imported room without a valid box the box of the places and objects beneath it.

    Places are points (their free-space radius reaches into walls), so the box is that of the
    place positions and object boxes: where the robot could stand and what it could see.
    """
    points: dict[int, list[Vec3]] = {}
    for node in dsg.nodes.values():
        if node.kind not in ("place", "object"):
            continue
        room = _ancestor_room(dsg, parent_of, node.id)
        if room is None:
            continue
        if node.kind == "object" and node.bounds is not None:
            points.setdefault(room, []).extend(node.bounds)
        else:
            points.setdefault(room, []).append(node.position)
    for dsg_id, found in points.items():
        room_node = made.get(dsg_id)
        if not isinstance(room_node, RoomNode) or room_node.bounds is not None:
            continue
        lo = (min(p[0] for p in found), min(p[1] for p in found), min(p[2] for p in found))
        hi = (max(p[0] for p in found), max(p[1] for p in found), max(p[2] for p in found))
        room_node.bounds = (lo, hi)

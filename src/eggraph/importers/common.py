"""What the importers share: reading their inputs with one-line errors, and the spatial layer.

Every importer reads a file made by someone else's system; whatever is wrong with it must end in a
``SourceError`` naming the file and the field while the file is read, never in a traceback later.
"""

from __future__ import annotations

import json
import math
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import Any

import yaml

from eggraph.errors import SourceError
from eggraph.graph import EventGroundingGraph, RoomNode, Vec3

MAP_TIME = 0
"""The time (ns) a static map's relations and positions hold from: the epoch, i.e. "always"."""


def read_text(path: Path) -> str:
    """Return the UTF-8 text of ``path``; missing, unreadable or not UTF-8 → ``SourceError``."""
    try:
        return path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise SourceError("no such file", file=path) from None
    except IsADirectoryError:
        raise SourceError("is a folder, not a file", file=path) from None
    except UnicodeDecodeError as err:
        raise SourceError(f"not UTF-8 text: {err}", file=path) from None
    except OSError as err:
        raise SourceError(f"cannot read: {err.strerror or err}", file=path) from None


def parse_json(text: str, path: Path, *, line: int | None = None) -> Any:
    """Return the parsed JSON ``text`` of ``path`` (``line`` of a JSONL file) or a ``SourceError``.

    Deep nesting (``[[[[...``) exhausts the parser's recursion: that is a bad file too.
    """
    where = f"{path}:{line}" if line is not None else path
    try:
        return json.loads(text)
    except json.JSONDecodeError as err:
        raise SourceError(
            f"malformed JSON at line {err.lineno} column {err.colno}: {err.msg}", file=where
        ) from None
    except RecursionError:
        raise SourceError("JSON nested too deeply", file=where) from None


def parse_yaml(text: str, path: Path) -> Any:
    """Return the parsed YAML ``text`` of ``path`` or a ``SourceError`` (deep nesting too)."""
    try:
        return yaml.safe_load(text)
    except yaml.YAMLError as err:
        raise SourceError(f"not valid YAML: {err}".replace("\n", " "), file=path) from None
    except RecursionError:
        raise SourceError("YAML nested too deeply", file=path) from None


def read_json(path: Path) -> Any:
    """Return the parsed JSON file ``path`` or raise a one-line ``SourceError``."""
    return parse_json(read_text(path), path)


def number(value: Any, path: Path, where: str) -> float:
    """Return ``value`` as a finite float, else a ``SourceError`` naming ``where``."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise SourceError(f"expected a number, got {_short(value)}", file=path, field=where)
    try:
        result = float(value)
    except OverflowError:
        raise SourceError(f"number {_short(value)} is too large", file=path, field=where) from None
    if not math.isfinite(result):
        raise SourceError(f"expected a finite number, got {value}", file=path, field=where)
    return result


def vector(value: Any, path: Path, where: str, width: int = 3) -> tuple[float, ...]:
    """Return ``value`` as ``width`` finite floats, else a ``SourceError`` naming ``where``."""
    if not isinstance(value, (list, tuple)) or len(value) != width:
        raise SourceError(f"expected {width} numbers, got {_short(value)}", file=path, field=where)
    return tuple(number(v, path, f"{where}[{i}]") for i, v in enumerate(value))


def vec3(value: Any, path: Path, where: str) -> Vec3:
    """Return ``value`` as a position (x, y, z), else a ``SourceError``."""
    x, y, z = vector(value, path, where)
    return (x, y, z)


def mapping(value: Any, path: Path, where: str) -> dict[str, Any]:
    """Return ``value`` if it is a JSON object, else a ``SourceError``."""
    if not isinstance(value, dict):
        raise SourceError(f"expected an object, got {_short(value)}", file=path, field=where)
    return value


def _short(value: Any) -> str:
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def slug(text: str) -> str:
    """Return ``text`` as a lower-case identifier (``"Dish soap"`` → ``dish_soap``)."""
    return "_".join("".join(c if c.isalnum() else " " for c in text.lower()).split()) or "object"


def unique_name(taken: Iterable[str], stem: str) -> str:
    """Return ``stem_<k>`` with the smallest k not in ``taken`` (``mug_0``, ``mug_1``, ...)."""
    used = set(taken)
    k = 0
    while f"{stem}_{k}" in used:
        k += 1
    return f"{stem}_{k}"


def room_layer(graph: EventGroundingGraph) -> list[RoomNode]:
    """Return the graph's nodes of the room layer (not places or buildings), by id."""
    return sorted((r for r in graph.rooms.values() if r.layer == "room"), key=lambda r: r.id)


def room_containing(graph: EventGroundingGraph, position: Sequence[float]) -> RoomNode | None:
    """Return the room whose bounds hold ``position`` in x and y (the smallest, if they nest).

    Heights are ignored: a robot's odometry is often on the floor (z = 0) while a scene graph's
    room bounds start at its lowest mapped surface.
    """
    holding = [
        r
        for r in room_layer(graph)
        if r.bounds is not None
        and all(r.bounds[0][i] <= position[i] <= r.bounds[1][i] for i in range(2))
    ]
    if not holding:
        return None
    return min(holding, key=lambda r: _area(r.bounds))


def _area(bounds: tuple[Vec3, Vec3] | None) -> float:
    assert bounds is not None
    return (bounds[1][0] - bounds[0][0]) * (bounds[1][1] - bounds[0][1])


def rooms_of_object(graph: EventGroundingGraph, object_id: int) -> set[int]:
    """Return the room-layer nodes that have ever contained ``object_id``."""
    return {
        e.parent
        for e in graph.parent_edges(object_id)
        if e.parent in graph.rooms and graph.rooms[e.parent].layer == "room"
    }

"""Graph files: the native versioned JSON and the reference implementation's JSON.

``load`` detects the format from the file's header (native) or shape (reference); ``save``
writes either, atomically. Readers and writers are looked up by name in ``FORMATS``.
"""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path
from typing import Any

from eggraph.errors import FormatError
from eggraph.fileio import write_atomic
from eggraph.formats.io import read_json
from eggraph.formats.native import dumps_native, is_native, native_to_graph
from eggraph.formats.reference import graph_to_reference, is_reference, reference_to_graph
from eggraph.formats.sanity import check_loaded
from eggraph.graph import EventGroundingGraph

Writer = Callable[[EventGroundingGraph], str]

FORMATS: dict[str, Writer] = {
    "native": dumps_native,
    "reference": lambda graph: json.dumps(graph_to_reference(graph), indent=2, ensure_ascii=False),
}


def detect_format(doc: Any) -> str | None:
    """Return "native", "reference" or None for a parsed JSON document."""
    if is_native(doc):
        return "native"
    if is_reference(doc):
        return "reference"
    return None


def load(path: str | Path, *, timezone: str = "UTC") -> EventGroundingGraph:
    """Load a graph file of either format.

    ``timezone`` is used only for reference files, whose wall-clock times carry no zone; native
    files name their own.
    """
    doc = read_json(path)
    kind = detect_format(doc)
    if kind == "native":
        return native_to_graph(doc, file=path)  # checks times and coordinates column by column
    if kind == "reference":
        graph = reference_to_graph(doc, timezone=timezone, file=path)
        check_loaded(graph, path)
        return graph
    raise FormatError(
        "not a graph file: expected a native header {'format': 'eggraph'} or the "
        "reference's 'nodes.object_nodes'/'nodes.event_nodes'",
        file=path,
    )


def save(graph: EventGroundingGraph, path: str | Path, format: str = "native") -> None:
    """Write ``graph`` to ``path`` in ``format`` ("native" or "reference"), atomically."""
    writer = FORMATS.get(format)
    if writer is None:
        raise FormatError(
            f"unknown format {format!r}; expected one of {', '.join(FORMATS)}", field="format"
        )
    write_atomic(path, writer(graph))


__all__ = ["FORMATS", "detect_format", "load", "save"]

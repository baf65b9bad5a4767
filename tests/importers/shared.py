"""The real files of ``shared/data`` (other people's, see that folder's README) and helpers."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest

DATA = Path(__file__).resolve().parents[3] / "shared" / "data"
HYDRA = DATA / "hydra_apartment_dsg.json"
CAPTIONS = DATA / "egg_remembr_captions.json"


def need(path: Path) -> Path:
    """Return ``path``, or skip the test when the shared data is not there."""
    if not path.is_file():
        pytest.skip(f"{path} is not there")
    return path


def current_format(legacy: dict[str, Any]) -> dict[str, Any]:
    """Return a legacy (v1.0.0) Spark-DSG document in the current headered encoding.

    The facts of the current format as spark-dsg 1.1.3 writes it: a ``SPARK_DSG_header`` with
    the version, ``layer_names`` mapping names to ``{layer, partition}``, a ``partition`` per
    node (agents' partition is 97), boxes as ``dimensions`` around ``world_P_center``, colours
    as ``{r, g, b, a}``.
    """
    doc = json.loads(json.dumps(legacy))  # no shared sub-objects: each node is edited alone
    out: dict[str, Any] = {
        "SPARK_DSG_header": {
            "project_name": "main",
            "version": {"major": 1, "minor": 1, "patch": 3},
        },
        "directed": doc["directed"],
        "multigraph": doc["multigraph"],
        "metadata": {},
        "layer_keys": [
            {"layer": 2, "partition": 0},
            {"layer": 2, "partition": 97},
            {"layer": 3, "partition": 0},
            {"layer": 4, "partition": 0},
            {"layer": 5, "partition": 0},
        ],
        "layer_names": {
            "AGENTS": {"layer": 2, "partition": 97},
            "OBJECTS": {"layer": 2, "partition": 0},
            "PLACES": {"layer": 3, "partition": 0},
            "ROOMS": {"layer": 4, "partition": 0},
            "BUILDINGS": {"layer": 5, "partition": 0},
        },
        "edges": doc["edges"],
        "nodes": [],
    }
    for node in doc["nodes"]:
        attributes = node["attributes"]
        box = attributes.get("bounding_box")
        if box is not None:
            lo, hi = box.pop("min"), box.pop("max")
            box["dimensions"] = [h - lo_ for lo_, h in zip(lo, hi, strict=True)]
        colour = attributes.get("color")
        if isinstance(colour, list):
            attributes["color"] = dict(zip("rgb", colour, strict=True)) | {"a": 255}
        partition = node.pop("prefix", 0)
        if "timestamp" in node:
            attributes["timestamp"] = node.pop("timestamp")
        out["nodes"].append(node | {"partition": partition})
    return out

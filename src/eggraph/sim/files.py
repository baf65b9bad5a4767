"""Byte-stable file writing for the simulator: atomic writes, sorted JSON, compact YAML.

Same seed and options must give byte-identical files, so nothing here writes a time stamp, dict
keys are sorted, and floats keep Python's shortest round-trip repr of already-rounded values.
"""

from __future__ import annotations

import io
import json
from pathlib import Path
from typing import Any

import cv2
import numpy as np
import numpy.typing as npt
import yaml

from eggraph.errors import EggError


def write_bytes(path: Path, data: bytes) -> int:
    """Write ``data`` to ``path`` through a temp file and a rename; return the byte count."""
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.tmp")
    try:
        tmp.write_bytes(data)
        tmp.replace(path)
    except OSError as err:
        tmp.unlink(missing_ok=True)
        raise EggError(f"cannot write: {err.strerror}", file=path) from err
    return len(data)


def write_text(path: Path, text: str) -> int:
    """Write UTF-8 ``text`` atomically; return the byte count."""
    return write_bytes(path, text.encode("utf-8"))


def json_text(data: Any, sort_keys: bool = True) -> str:
    """Return compact JSON on one line, keys sorted unless the caller fixed their order."""
    return json.dumps(data, sort_keys=sort_keys, separators=(",", ":"), ensure_ascii=False)


def write_json(path: Path, data: Any) -> int:
    """Write ``data`` as key-sorted JSON with a final newline."""
    return write_text(path, json_text(data) + "\n")


_BaseDumper: type[yaml.SafeDumper] = getattr(yaml, "CSafeDumper", yaml.SafeDumper)


class _Dumper(_BaseDumper):  # type: ignore[valid-type,misc]
    """Block style for mappings, flow style for points and point lists (mask polygons)."""


def _represent_list(dumper: yaml.SafeDumper, data: list[Any]) -> yaml.Node:
    flat = all(isinstance(x, int | float) for x in data)
    points = all(isinstance(x, list) and all(isinstance(y, int | float) for y in x) for x in data)
    return dumper.represent_sequence(
        "tag:yaml.org,2002:seq", data, flow_style=bool(data) and (flat or points)
    )


_Dumper.add_representer(list, _represent_list)


def yaml_text(data: Any) -> str:
    """Return YAML with sorted keys; lists of numbers stay on few lines."""
    return yaml.dump(data, Dumper=_Dumper, sort_keys=True, allow_unicode=True, width=1_000_000)


def write_yaml(path: Path, data: Any) -> int:
    """Write ``data`` as YAML atomically."""
    return write_text(path, yaml_text(data))


def write_png(path: Path, image_bgr: npt.NDArray[np.uint8]) -> int:
    """Write a BGR image as PNG atomically."""
    ok, encoded = cv2.imencode(".png", image_bgr, [cv2.IMWRITE_PNG_COMPRESSION, 3])
    if not ok:
        raise EggError("PNG encoding failed", file=path)
    return write_bytes(path, encoded.tobytes())


def write_npy(path: Path, array: npt.NDArray[Any]) -> int:
    """Write ``array`` in NumPy's ``.npy`` format atomically."""
    buffer = io.BytesIO()
    np.save(buffer, array, allow_pickle=False)
    return write_bytes(path, buffer.getvalue())

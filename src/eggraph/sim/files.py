"""Byte-stable file writing for the simulator: atomic writes, sorted JSON, compact YAML.

Same seed and options must give byte-identical files, so nothing here writes a time stamp, dict
keys are sorted, and floats keep Python's shortest round-trip repr of already-rounded values.
"""

from __future__ import annotations

import io
import json
import re
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import cv2
import numpy as np
import numpy.typing as npt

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


_PLAIN_KEY = re.compile(r"[A-Za-z_][A-Za-z0-9_.-]*")
_RESERVED = {"null", "true", "false", "yes", "no", "on", "off", "y", "n", "~"}


def yaml_text(data: Mapping[str, Any]) -> str:
    """Return block-style YAML for a mapping, keys sorted, lists and scalars in flow style.

    Flow values are written as JSON, which is YAML's flow syntax; floats always carry a dot so
    a YAML 1.1 reader (PyYAML) reads ``1.0e-06`` as a float, not a string. Writing this small
    subset directly keeps event files with long mask polygons fast to produce.
    """
    lines: list[str] = []
    _emit(data, 0, lines)
    return "\n".join(lines) + "\n"


def _emit(mapping: Mapping[str, Any], indent: int, lines: list[str]) -> None:
    pad = " " * indent
    for key in sorted(mapping):
        value = mapping[key]
        name = (
            key if _PLAIN_KEY.fullmatch(key) and key.lower() not in _RESERVED else json.dumps(key)
        )
        if isinstance(value, Mapping) and value:
            lines.append(f"{pad}{name}:")
            _emit(value, indent + 2, lines)
        else:
            lines.append(f"{pad}{name}: {_flow(value)}")


def _flow(value: Any) -> str:
    if value is None:
        return "null"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        text = repr(value)
        if "e" in text and "." not in text:
            text = text.replace("e", ".0e")
        return text
    if isinstance(value, str):
        return json.dumps(value, ensure_ascii=False)
    if isinstance(value, Mapping):
        return (
            "{" + ", ".join(f"{json.dumps(k)}: {_flow(v)}" for k, v in sorted(value.items())) + "}"
        )
    if isinstance(value, list | tuple):
        return "[" + ", ".join(_flow(v) for v in value) + "]"
    raise EggError(f"cannot write {type(value).__name__} to YAML", field="yaml")


def write_yaml(path: Path, data: Any) -> int:
    """Write ``data`` as YAML atomically."""
    return write_text(path, yaml_text(data))


def write_png(path: Path, image_bgr: npt.NDArray[np.uint8]) -> int:
    """Write a BGR image as PNG atomically."""
    ok, encoded = cv2.imencode(".png", image_bgr, [cv2.IMWRITE_PNG_COMPRESSION, 1])
    if not ok:
        raise EggError("PNG encoding failed", file=path)
    return write_bytes(path, encoded.tobytes())


def write_npy(path: Path, array: npt.NDArray[Any]) -> int:
    """Write ``array`` in NumPy's ``.npy`` format atomically."""
    buffer = io.BytesIO()
    np.save(buffer, array, allow_pickle=False)
    return write_bytes(path, buffer.getvalue())

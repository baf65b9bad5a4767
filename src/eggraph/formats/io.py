"""Reading and writing files safely: atomic writes and JSON parsing with one-line errors."""

from __future__ import annotations

import json
import os
import tempfile
from pathlib import Path
from typing import Any

from eggraph.errors import FormatError


def write_atomic(path: str | Path, content: str | bytes) -> None:
    """Write ``content`` (text as UTF-8, or bytes) to ``path`` through a temp file and a rename.

    An interrupted write leaves the old file intact; readers never see half a file.
    """
    target = Path(path)
    target.parent.mkdir(parents=True, exist_ok=True)
    data = content.encode("utf-8") if isinstance(content, str) else content
    fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".tmp", dir=target.parent)
    try:
        with os.fdopen(fd, "wb") as handle:
            handle.write(data)
            handle.flush()
            os.fsync(handle.fileno())
        Path(tmp).replace(target)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def read_json(path: str | Path) -> Any:
    """Return the parsed JSON of ``path``; a missing, truncated or malformed file → ``FormatError``."""
    source = Path(path)
    try:
        text = source.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise FormatError("no such file", file=source) from None
    except (OSError, UnicodeDecodeError) as err:
        raise FormatError(f"cannot read: {err}", file=source) from err
    try:
        return json.loads(text)
    except json.JSONDecodeError as err:
        raise FormatError(
            f"malformed or truncated JSON at line {err.lineno} column {err.colno}: {err.msg}",
            file=source,
        ) from err

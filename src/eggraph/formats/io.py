"""Reading graph files: JSON parsing with one-line errors (writes: ``eggraph.fileio``)."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from eggraph.errors import FormatError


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

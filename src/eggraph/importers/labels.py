"""Label maps: a scene graph's integer semantic labels → object classes, read from a file."""

from __future__ import annotations

from pathlib import Path

from eggraph.errors import SourceError
from eggraph.importers.common import parse_yaml


def read_label_map(path: Path) -> dict[int, str]:
    """Return the label map in the YAML or JSON file ``path``."""
    from eggraph.importers.common import read_text

    return parse_label_map(read_text(path), path)


def parse_label_map(text: str, path: Path) -> dict[int, str]:
    """Return ``{label: class}`` from YAML or JSON text (``5: chair``); bad entries → ``SourceError``."""
    data = parse_yaml(text, path)
    if not isinstance(data, dict):
        raise SourceError("expected a mapping of label: class", file=path)
    found: dict[int, str] = {}
    for key, value in data.items():
        try:
            label = int(str(key))
        except ValueError:
            raise SourceError(f"label {key!r} is not an integer", file=path) from None
        if not isinstance(value, str) or not value.strip():
            raise SourceError(f"expected a class name, got {value!r}", file=path, field=str(key))
        found[label] = value.strip()
    return found

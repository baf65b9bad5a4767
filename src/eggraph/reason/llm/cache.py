"""A persistent response cache keyed by the request, for reproducible evaluation at no double cost.

The paper's results are averages over 5 trials of a remote model (§VI); rerunning an evaluation
should neither pay again for answers already received nor drift when the provider changes its
sampling. A response is stored under the SHA-256 of the canonical JSON of everything that
determines it — the endpoint and the full request body (model, messages, response format, tools,
temperature, seed) — one JSON file per key, written atomically, so concurrent runs can share a
directory. A corrupt entry is treated as a miss and rewritten.
"""

from __future__ import annotations

import hashlib
import json
from pathlib import Path
from typing import Any

from eggraph.fileio import write_atomic


def request_key(endpoint: str, body: dict[str, Any]) -> str:
    """Return the hex SHA-256 of ``endpoint`` and ``body`` as canonical (sorted, compact) JSON."""
    canonical = json.dumps(
        {"endpoint": endpoint, "body": body},
        sort_keys=True,
        separators=(",", ":"),
        ensure_ascii=False,
    )
    return hashlib.sha256(canonical.encode("utf-8")).hexdigest()


class ResponseCache:
    """Chat-completion responses on disk under ``directory/ab/abcdef....json``."""

    def __init__(self, directory: Path) -> None:
        self.directory = directory

    def _path(self, key: str) -> Path:
        return self.directory / key[:2] / f"{key}.json"

    def get(self, key: str) -> dict[str, Any] | None:
        """Return the stored response for ``key``, or None (missing or unreadable)."""
        try:
            entry = json.loads(self._path(key).read_text(encoding="utf-8"))
        except (OSError, ValueError):
            return None
        response = entry.get("response") if isinstance(entry, dict) else None
        return response if isinstance(response, dict) else None

    def put(self, key: str, body: dict[str, Any], response: dict[str, Any]) -> None:
        """Store ``response`` (with the request ``body`` it answers) under ``key``, atomically."""
        path = self._path(key)
        text = json.dumps({"request": body, "response": response}, ensure_ascii=False)
        write_atomic(path, text)

    def __len__(self) -> int:
        return sum(1 for _ in self.directory.glob("??/*.json")) if self.directory.exists() else 0

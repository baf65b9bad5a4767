"""One exception root for everything eggraph raises on bad input or bad state.

The CLI turns any ``EggError`` into a single line (``egg: <file>: <field>: <message>``) and exit
status 2, so every subclass carries the file and the field it is about when it knows them.
"""

from __future__ import annotations

from pathlib import Path


class EggError(Exception):
    """Root of eggraph's errors: a message, and optionally the file and field it concerns."""

    def __init__(self, message: str, *, file: str | Path | None = None, field: str | None = None):
        self.message = message
        self.file = str(file) if file is not None else None
        self.field = field
        super().__init__(self.one_line())

    def one_line(self) -> str:
        """Return ``file: field: message`` with the parts that are known."""
        parts = [p for p in (self.file, self.field) if p]
        return ": ".join([*parts, self.message])


class FormatError(EggError):
    """A graph file that is malformed, truncated, of an unknown version, or inconsistent."""


class GraphError(EggError):
    """An operation that would make the graph inconsistent (dangling ids, end < start, ...)."""


class LookupFailed(EggError):  # noqa: N818 - reads as a sentence: raise LookupFailed
    """A room, object or event named by the user that the graph does not hold."""


class DatasetError(EggError):
    """An observation dataset (EGG layout or simulator records) that cannot be read."""


class ReasonerError(EggError):
    """A planner or answerer that cannot work (bad configuration, unreachable model)."""


class SourceError(EggError):
    """An importer's input (scene graph, caption memory, bag, action log) that cannot be read."""


class StoreError(EggError):
    """A memory store that cannot be opened, is of a newer schema, or refused a write."""

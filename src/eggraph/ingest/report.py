"""What a build did: counts, time span, skipped items and why, and every sighting's assignment."""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path

from rich.console import Group
from rich.table import Table

from eggraph.clock import NS_PER_S, format_wall
from eggraph.graph import EventGroundingGraph, Vec3

SHOWN_PROBLEMS = 8
"""Skipped items and warnings listed one by one in the summary; the rest are counted."""


@dataclass(frozen=True, slots=True)
class Skipped:
    """An event that was not added, and the one-line reason (file, key, message)."""

    item: str
    reason: str


@dataclass(frozen=True, slots=True)
class SightingRecord:
    """Which graph object one sighting was assigned to, and what was measured of it.

    ``event`` is the event's dataset key (``batch_1/event_0003.yaml``), ``label`` the dataset's
    name for the object; times in ns, positions in m (None when not recovered).
    """

    event: str
    label: str
    object_id: int
    object_name: str
    first_t: int
    first: Vec3 | None
    last_t: int
    last: Vec3 | None


@dataclass
class BuildReport:
    """The graph a build produced or extended, and what happened on the way."""

    graph: EventGroundingGraph
    source: Path
    reid: str
    events_added: int = 0
    events_already: int = 0
    objects_added: int = 0
    rooms_added: int = 0
    frames_read: int = 0
    seconds: float = 0.0
    skipped: list[Skipped] = field(default_factory=list)
    warnings: list[str] = field(default_factory=list)
    sightings: list[SightingRecord] = field(default_factory=list)

    @property
    def events_per_second(self) -> float:
        """Return the events added per second of build time."""
        return self.events_added / self.seconds if self.seconds > 0 else 0.0

    def summary(self) -> Group:
        """Return the summary table (and the first problems) as a rich renderable."""
        g = self.graph
        table = Table(title=f"egg build {self.source}", show_header=False, title_justify="left")
        table.add_column("what", style="bold")
        table.add_column("value")
        added = f"{self.events_added} added"
        if self.events_already:
            added += f", {self.events_already} already in the graph"
        if self.skipped:
            added += f", {len(self.skipped)} skipped"
        table.add_row("events", f"{added} (graph: {len(g.events)})")
        table.add_row(
            "objects", f"{self.objects_added} new (graph: {len(g.objects)}); re-id: {self.reid}"
        )
        table.add_row("rooms", f"{self.rooms_added} new (graph: {len(g.rooms)})")
        span = g.time_span()
        if span is not None:
            hours = (span[1] - span[0]) / NS_PER_S / 3600
            table.add_row(
                "time span",
                f"{format_wall(span[0], g.timezone)} → {format_wall(span[1], g.timezone)} "
                f"({hours:.1f} h)",
            )
        table.add_row("timezone", g.timezone)
        table.add_row(
            "work",
            f"{self.frames_read} frames read in {self.seconds:.2f} s ({self.events_per_second:.1f} events/s)",
        )
        if self.warnings:
            table.add_row("warnings", str(len(self.warnings)))
        parts: list[Table] = [table]
        if self.skipped:
            why = Table(title="skipped events", title_justify="left")
            why.add_column("event")
            why.add_column("reason")
            for item in self.skipped[:SHOWN_PROBLEMS]:
                why.add_row(item.item, item.reason)
            if len(self.skipped) > SHOWN_PROBLEMS:
                why.add_row("…", f"{len(self.skipped) - SHOWN_PROBLEMS} more")
            parts.append(why)
        if self.warnings:
            kinds = Counter(_kind(w) for w in self.warnings)
            warn = Table(
                title="warnings (positions or appearance lost, event kept)", title_justify="left"
            )
            warn.add_column("count", justify="right")
            warn.add_column("kind")
            warn.add_column("first")
            for kind, count in kinds.most_common(SHOWN_PROBLEMS):
                first = next(w for w in self.warnings if _kind(w) == kind)
                warn.add_row(str(count), kind, first)
            parts.append(warn)
        return Group(*parts)


def _kind(warning: str) -> str:
    """Return a warning's kind: its message with file names and numbers taken out."""
    message = warning.rsplit(": ", 1)[-1]
    return "".join("#" if c.isdigit() else c for c in message).split(" (")[0]

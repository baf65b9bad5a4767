"""``egg info``, ``egg prune`` and ``egg convert``: inspect, prune and convert graph files."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import typer
from rich.console import Console
from rich.table import Table

from eggraph.clock import format_wall, parse_wall
from eggraph.errors import EggError
from eggraph.formats import save
from eggraph.graph import EventGroundingGraph, View
from eggraph.prune import (
    Selection,
    TimeWindow,
    event_prune,
    history_expand,
    location_prune,
    object_prune,
    robot_prune,
    staged_prune,
    time_prune,
)

PRUNE_STEPS = ("time", "rooms", "objects", "events", "history", "robots")


def parse_time_range(text: str, timezone: str) -> TimeWindow:
    """Parse ``START..END`` (wall-clock ``YYYY-MM-DD HH:MM:SS`` in ``timezone``; a side may be empty)."""
    if ".." not in text:
        raise EggError(f"expected START..END, got {text!r}", field="--time")
    start_text, end_text = text.split("..", 1)
    start = parse_wall(start_text, timezone, field="--time") if start_text.strip() else None
    end = parse_wall(end_text, timezone, field="--time") if end_text.strip() else None
    return TimeWindow(start, end)


def _split(text: str) -> list[str]:
    return [part.strip() for part in text.split(",") if part.strip()]


def _event_ids(graph: EventGroundingGraph, text: str) -> frozenset[int]:
    ids: set[int] = set()
    for part in _split(text):
        if not part.isdigit() or int(part) not in graph.events:
            raise EggError(f"no event with id {part!r}", field="--events")
        ids.add(int(part))
    return frozenset(ids)


def _object_ids(graph: EventGroundingGraph, text: str, flag: str) -> frozenset[int]:
    try:
        return frozenset(graph.resolve_object(part).id for part in _split(text))
    except EggError as err:
        raise EggError(err.message, field=flag) from None


def _room_ids(graph: EventGroundingGraph, text: str) -> frozenset[int]:
    try:
        return frozenset(graph.resolve_room(part).id for part in _split(text))
    except EggError as err:
        raise EggError(err.message, field="--rooms") from None


def register(app: typer.Typer) -> None:
    """Add ``info``, ``prune``, ``convert`` and ``export`` to the ``egg`` app."""
    register_export(app)

    @app.command()
    def info(
        graph_file: str = typer.Argument(
            ..., help="Graph file (native or reference JSON) or store (SQLite file, URL)."
        ),
        timezone: str = typer.Option(
            "UTC", help="Timezone of a reference file's wall-clock times."
        ),
        as_json: bool = typer.Option(False, "--json", help="Print JSON."),
    ) -> None:
        """Print counts, time span, rooms and timezone of a graph."""
        from eggraph.cli.common import fail_on_egg_error, load_graph

        with fail_on_egg_error():
            graph = load_graph(graph_file, timezone=timezone)
        span = graph.time_span()
        facts: dict[str, Any] = {
            "timezone": graph.timezone,
            "rooms": sorted(r.name for r in graph.rooms.values()),
            "objects": len(graph.objects),
            "events": len(graph.events),
            "spatial_edges": len(graph.spatial_edges),
            "event_edges": len(graph.event_edges),
            "start": format_wall(span[0], graph.timezone) if span else None,
            "end": format_wall(span[1], graph.timezone) if span else None,
        }
        if as_json:
            typer.echo(json.dumps(facts, indent=2))
            return
        table = Table(title=str(graph_file), show_header=False)
        for key, value in facts.items():
            table.add_row(key, ", ".join(value) if isinstance(value, list) else str(value))
        Console().print(table)

    @app.command()
    def prune(
        ctx: typer.Context,
        graph_file: str = typer.Argument(..., help="Graph file or store (SQLite file, URL)."),
        time: str | None = typer.Option(
            None, "--time", help="START..END, 'YYYY-MM-DD HH:MM:SS' in the scene timezone."
        ),
        rooms: str | None = typer.Option(
            None, "--rooms", help="Comma-separated room names or ids."
        ),
        objects: str | None = typer.Option(
            None, "--objects", help="Comma-separated object names or ids."
        ),
        events: str | None = typer.Option(None, "--events", help="Comma-separated event ids."),
        history: str | None = typer.Option(
            None, "--history", help="Object names or ids whose history to expand."
        ),
        robots: str | None = typer.Option(
            None, "--robots", help="Robot ids: keep only the events they observed (a fleet's)."
        ),
        staged: bool = typer.Option(
            False, "--staged", help="Run the paper's three-stage strategy with these selections."
        ),
        timezone: str = typer.Option(
            "UTC", help="Timezone of a reference file's wall-clock times."
        ),
        as_json: bool = typer.Option(False, "--json", help="Print the kept ids as JSON."),
    ) -> None:
        """Apply the pruning operators in the order given (or the staged strategy) and print what stays."""
        from eggraph.cli.common import fail_on_egg_error, load_graph

        given = [k for k in ctx.params if k in PRUNE_STEPS]
        values = {
            "time": time,
            "rooms": rooms,
            "objects": objects,
            "events": events,
            "history": history,
            "robots": robots,
        }
        with fail_on_egg_error():
            graph = load_graph(graph_file, timezone=timezone)
            tz = graph.timezone
            if staged:
                for flag, value in (("--history", history), ("--robots", robots)):
                    if value is not None:
                        raise EggError(
                            f"{flag} is not a selection of the staged strategy", field=flag
                        )
                selection = Selection(
                    time=parse_time_range(time, tz) if time else None,
                    rooms=_room_ids(graph, rooms) if rooms is not None else None,
                    objects=_object_ids(graph, objects, "--objects") if objects else frozenset(),
                    events=_event_ids(graph, events) if events else frozenset(),
                )
                view = staged_prune(graph, selection).view
            else:
                view = graph.view()
                for step in given:
                    value = values[step]
                    if value is None:
                        continue
                    view = _apply(graph, view, step, value)
        kept = view.summary()
        if as_json:
            typer.echo(json.dumps(kept))
            return
        for kind, ids in kept.items():
            typer.echo(f"{kind} ({len(ids)}): {' '.join(map(str, ids))}")

    @app.command()
    def convert(
        source: str = typer.Argument(..., help="Input graph file or store."),
        target: Path = typer.Argument(..., help="Output graph file."),
        to: str = typer.Option("native", "--to", help="native | reference"),
        timezone: str = typer.Option(
            "UTC", help="Timezone of a reference input's wall-clock times."
        ),
    ) -> None:
        """Convert a graph between the native and the reference JSON formats."""
        from eggraph.cli.common import fail_on_egg_error, load_graph

        with fail_on_egg_error():
            graph = load_graph(source, timezone=timezone)
            save(graph, target, format=to)
        typer.echo(f"wrote {target} ({to}): {graph!r}")


def register_export(app: typer.Typer) -> None:
    """Add ``export`` to the ``egg`` app."""

    @app.command()
    def export(
        store: str = typer.Argument(..., help="Store: a SQLite file or a postgresql:// URL."),
        output: Path = typer.Option(..., "--output", "-o", help="Graph file to write."),
        format: str = typer.Option("native", "--format", help="native or reference."),
    ) -> None:
        """Write a store's graph to a graph file (lossless in the native format)."""
        from eggraph.cli.common import fail_on_egg_error
        from eggraph.errors import StoreError
        from eggraph.store import Store

        with fail_on_egg_error():
            if not store.startswith(("postgres://", "postgresql://")) and not Path(store).exists():
                raise StoreError("no such store", file=store)
            with Store.open(store, create=False) as opened:
                graph = opened.load()
            save(graph, output, format=format)
        typer.echo(f"wrote {output}")


def _apply(graph: EventGroundingGraph, view: View, step: str, value: str) -> View:
    if step == "time":
        return time_prune(view, parse_time_range(value, graph.timezone))
    if step == "rooms":
        return location_prune(view, _room_ids(graph, value))
    if step == "objects":
        return object_prune(view, _object_ids(graph, value, "--objects"))
    if step == "events":
        return event_prune(view, _event_ids(graph, value))
    if step == "robots":
        return robot_prune(view, _split(value))
    return history_expand(graph, view, _object_ids(graph, value, "--history"))

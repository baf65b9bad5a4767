"""``egg import``: what robots already produce — Hydra scene graphs, caption memories, ROS bags,
action-step logs — into graph files (or, for bags, EGG-layout datasets)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import typer

IMPORT_HELP = "Import scene graphs, caption memories, ROS bags and action-step logs."


def _spatial(path: Path | None) -> Any:
    """Return the graph at ``path`` (a spatial layer to attach to), or None."""
    if path is None:
        return None
    from eggraph.formats import load

    return load(path)


def _save(graph: Any, output: Path, format: str) -> None:
    from eggraph.formats import save

    save(graph, output, format=format)
    typer.echo(f"wrote {output}")


def _labels(text: str | None) -> Any:
    """Return a label map: a built-in name, or a YAML/JSON file of ``label: class``."""
    if text is None:
        return None
    from eggraph.importers.hydra import LABEL_MAPS

    if text in LABEL_MAPS or not Path(text).exists():
        return text
    from eggraph.importers.labels import read_label_map

    return read_label_map(Path(text))


def register(app: typer.Typer) -> None:
    """Add the ``import`` group to the ``egg`` app."""
    group = typer.Typer(help=IMPORT_HELP, no_args_is_help=True)
    app.add_typer(group, name="import")

    @group.command()
    def hydra(
        dsg: Path = typer.Argument(..., help="Spark-DSG JSON (legacy v1.0.0 or headered)."),
        output: Path = typer.Option(..., "--output", "-o", help="Graph file to write."),
        labels: str | None = typer.Option(
            None,
            "--labels",
            help="Semantic label → class: a built-in map (uhumans2) or a YAML/JSON file.",
        ),
        reader: str = typer.Option(
            "auto", "--reader", help="auto (spark-dsg when installed), spark-dsg or json."
        ),
        skip_layer: list[str] = typer.Option(
            [], "--skip-layer", help="A layer not to import (place, building); repeatable."
        ),
        timezone: str = typer.Option("UTC", "--timezone", help="The graph's IANA timezone."),
        format: str = typer.Option("native", "--format", help="native or reference."),
    ) -> None:
        """A Hydra / Spark-DSG scene graph → the spatial layer (rooms, objects, places, buildings)."""
        from eggraph.cli.common import fail_on_egg_error
        from eggraph.importers.hydra import import_hydra

        with fail_on_egg_error():
            graph, report = import_hydra(
                dsg,
                labels=_labels(labels),
                reader=reader,
                timezone=timezone,
                skip_layers=frozenset(skip_layer),
            )
            typer.echo(report.summary())
            _save(graph, output, format)

    @group.command()
    def captions(
        memory: Path = typer.Argument(
            ..., help="Caption memory {id: {summary, time, position, theta}}."
        ),
        output: Path = typer.Option(..., "--output", "-o", help="Graph file to write."),
        timezone: str | None = typer.Option(
            None, "--timezone", help="Scene IANA timezone (the stamps are UTC ns)."
        ),
        spatial: Path | None = typer.Option(
            None, "--spatial", help="A graph whose rooms and objects the events attach to."
        ),
        duration: float = typer.Option(
            20.0, "--duration", min=0.0, help="Seconds each captioned clip lasts."
        ),
        cluster_radius: float = typer.Option(
            2.0, "--cluster-radius", min=0.01, help="Metres: positions this close share a room."
        ),
        format: str = typer.Option("native", "--format", help="native or reference."),
    ) -> None:
        """A caption memory → one event per caption, grounded in rooms and objects."""
        from eggraph.cli.common import fail_on_egg_error
        from eggraph.clock import NS_PER_S
        from eggraph.importers.captions import import_captions

        with fail_on_egg_error():
            graph, report = import_captions(
                memory,
                graph=_spatial(spatial),
                timezone=timezone,
                duration_ns=round(duration * NS_PER_S),
                cluster_radius=cluster_radius,
            )
            typer.echo(report.summary())
            _save(graph, output, format)

    @group.command()
    def actions(
        log: Path = typer.Argument(..., help="Action-step log: one JSON object per line."),
        output: Path = typer.Option(..., "--output", "-o", help="Graph file to write."),
        timezone: str | None = typer.Option(
            None, "--timezone", help="Scene IANA timezone (also of wall-clock times in the log)."
        ),
        spatial: Path | None = typer.Option(
            None, "--spatial", help="A graph whose rooms and objects the steps attach to."
        ),
        format: str = typer.Option("native", "--format", help="native or reference."),
    ) -> None:
        """An action-step log (verb–object–preposition triplets) → one event per step, with roles."""
        from eggraph.cli.common import fail_on_egg_error
        from eggraph.importers.actions import import_actions

        with fail_on_egg_error():
            graph, report = import_actions(log, graph=_spatial(spatial), timezone=timezone)
            typer.echo(report.summary())
            _save(graph, output, format)

    @group.command()
    def bag(
        bag_path: Path = typer.Argument(
            ..., metavar="BAG", help="ROS 1 .bag file or ROS 2 bag folder."
        ),
        output: Path = typer.Option(..., "--output", "-o", help="Dataset folder to write."),
        color: str = typer.Option(
            ..., "--color", help="Colour image topic (Image or CompressedImage)."
        ),
        depth: str = typer.Option(..., "--depth", help="Depth image topic (16UC1 mm or 32FC1 m)."),
        camera_info: str = typer.Option(..., "--camera-info", help="CameraInfo topic."),
        odom: str | None = typer.Option(
            None, "--odom", help="Odometry topic: the camera optical frame's pose in the map."
        ),
        tf: str | None = typer.Option(
            None, "--tf", help="MAP:CAMERA_FRAME, looked up in /tf and /tf_static."
        ),
        events: Path | None = typer.Option(
            None, "--events", help="Events YAML: start, end, location, objects_of_interest."
        ),
        captioner: str | None = typer.Option(
            None, "--captioner", help="vlm: cut windows for egg build --captioner vlm."
        ),
        window: float = typer.Option(10.0, "--window", min=0.1, help="Seconds per window (vlm)."),
        timezone: str = typer.Option("UTC", "--timezone", help="Scene IANA timezone."),
        max_frames: int = typer.Option(8, "--max-frames", min=2, help="Frames kept per event."),
        progress: bool = typer.Option(
            True, "--progress/--no-progress", help="Show a progress bar."
        ),
    ) -> None:
        """A ROS bag (ROS 1 or 2) → an EGG-layout dataset; then egg build DATASET."""
        from eggraph.cli.common import fail_on_egg_error
        from eggraph.clock import NS_PER_S
        from eggraph.errors import EggError
        from eggraph.importers.bag import import_bag

        with fail_on_egg_error():
            frames = None
            if tf is not None:
                if tf.count(":") != 1 or not all(tf.split(":")):
                    raise EggError(f"expected MAP:CAMERA_FRAME, got {tf!r}", field="--tf")
                map_frame, camera_frame = tf.split(":")
                frames = (map_frame, camera_frame)
            report = import_bag(
                bag_path,
                output,
                color=color,
                depth=depth,
                camera_info=camera_info,
                odom=odom,
                tf=frames,
                events=events,
                captioner=captioner,
                window_ns=round(window * NS_PER_S),
                timezone=timezone,
                max_frames=max_frames,
                progress=progress,
            )
        typer.echo(report.summary())
        build = "egg build " + str(output) + " -o graph.json"
        typer.echo(f"next: {build}" + (" --captioner vlm" if captioner else ""))

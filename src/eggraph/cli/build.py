"""``egg build``: an EGG from an EGG-layout dataset (or the simulator's output), §V-A."""

from __future__ import annotations

import sys
from pathlib import Path

import typer
from rich.console import Console

from eggraph.errors import DatasetError


def register(app: typer.Typer) -> None:
    """Add ``build`` to the ``egg`` app."""

    @app.command()
    def build(
        dataset: Path = typer.Argument(
            ..., help="Dataset folder (batch_<n>/ event YAMLs, odometry, frames)."
        ),
        output: Path | None = typer.Option(
            None, "--output", "-o", help="Graph file to write (atomically)."
        ),
        store: str | None = typer.Option(
            None,
            "--store",
            help="Append to a memory store instead: a SQLite file (made if new) or a "
            "postgresql:// URL; what it already holds is skipped.",
        ),
        robot: str = typer.Option(
            "robot", "--robot", help="With --store: the robot id of the events (a fleet's)."
        ),
        dataset_name: str | None = typer.Option(
            None,
            "--dataset-name",
            help="With --store: the dataset name of the events' sources (default: the folder's).",
        ),
        camera: Path | None = typer.Option(
            None, "--camera", help="Camera intrinsics YAML (default: DATASET/camera.yaml)."
        ),
        timezone: str | None = typer.Option(
            None,
            "--timezone",
            help="Scene IANA timezone (default: DATASET/scene.yaml's, else UTC).",
        ),
        reid: str = typer.Option(
            "name",
            "--reid",
            help="Re-identification: 'name' (names are identities) or 'appearance'.",
        ),
        captioner: str = typer.Option(
            "offline", "--captioner", help="Captioners for objects and events: offline or vlm."
        ),
        model: str | None = typer.Option(None, "--model", help="The VLM for --captioner vlm."),
        base_url: str | None = typer.Option(
            None, "--base-url", help="OpenAI-compatible endpoint for --captioner vlm."
        ),
        no_cache: bool = typer.Option(False, "--no-cache", help="Do not cache VLM replies."),
        append: bool = typer.Option(
            False,
            "--append",
            help="Add new batches to the graph in OUTPUT instead of rebuilding it.",
        ),
        format: str = typer.Option(
            "native", "--format", help="Output format: native or reference."
        ),
        workers: int | None = typer.Option(
            None, "--workers", min=1, help="Threads measuring events."
        ),
        progress: bool = typer.Option(
            True, "--progress/--no-progress", help="Show a progress bar."
        ),
        verbose: bool = typer.Option(False, "--verbose", "-v", help="Print every warning."),
        truth: Path | None = typer.Option(
            None,
            "--truth",
            help="After building, compare with a simulator truth log (measuring only).",
        ),
    ) -> None:
        """Build (or with --append, extend) an Event-Grounding Graph from robot observations."""
        from eggraph.cli.common import configure_llm, fail_on_egg_error
        from eggraph.formats import load, save
        from eggraph.ingest import build_graph

        with fail_on_egg_error():
            configure_llm(
                "offline", model=model, base_url=base_url, no_cache=no_cache, captioner=captioner
            )
            if (output is None) == (store is None):
                raise DatasetError("give exactly one of --output and --store", field="--output")
            if store is not None:
                _build_into_store(
                    dataset, store, robot, dataset_name, reid, captioner, camera, progress, workers
                )
                return
            assert output is not None
            graph = load(output) if append and output.exists() else None
            report = build_graph(
                dataset,
                camera=camera,
                timezone=timezone,
                reid=reid,
                captioner=captioner,
                graph=graph,
                progress=progress,
                workers=workers,
            )
            for skipped in report.skipped:
                print(f"egg: skipped {skipped.item}: {skipped.reason}", file=sys.stderr)
            if verbose:
                for warning in report.warnings:
                    print(f"egg: warning: {warning}", file=sys.stderr)
            if report.events_added == 0 and report.skipped and not report.graph.events:
                raise DatasetError(
                    f"no event could be built ({len(report.skipped)} skipped); {output} not written",
                    file=dataset,
                )
            save(report.graph, output, format=format)
        Console().print(report.summary())
        typer.echo(f"wrote {output}")
        if truth is not None:
            from eggraph.ingest.scoring import score_build

            with fail_on_egg_error():
                score = score_build(report, truth)
            typer.echo(
                f"against {truth}: position error median {score.percentile(50) * 100:.1f} cm, "
                f"p95 {score.percentile(95) * 100:.1f} cm over {len(score.errors)} samples; "
                f"re-id pairwise precision {score.precision:.3f}, recall {score.recall:.3f}, "
                f"F1 {score.f1:.3f}"
            )
            typer.echo(
                f"support edges at event ends: precision {score.support_precision:.3f} "
                f"({score.support_stated} stated), recall {score.support_recall:.3f} "
                f"({score.support_true} true, {score.support_unseen} on furniture never seen)"
            )


def _build_into_store(
    dataset: Path,
    location: str,
    robot: str,
    name: str | None,
    reid: str,
    captioner: str,
    camera: Path | None,
    progress: bool,
    workers: int | None,
) -> None:
    """Append the dataset's new events to the store, a batch per transaction, and summarize."""
    from eggraph.store import open_memory

    with open_memory(location, robot=robot, reid=reid, captioner=captioner) as memory:
        report = memory.ingest_dataset(
            dataset, name=name, camera=camera, progress=progress, workers=workers
        )
        for skipped in report.skipped:
            print(f"egg: skipped {skipped.item}: {skipped.reason}", file=sys.stderr)
        Console().print(report.summary())
        typer.echo(f"stored in {memory.store.location}")

"""``egg eval``: answer a QA set with every strategy and write the paper's tables (§VI)."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import typer

from eggraph.graph import EventGroundingGraph

if TYPE_CHECKING:
    from rich.console import Console

    from eggraph.eval.qa import QARecord
    from eggraph.eval.report import StrategySummary


def register(app: typer.Typer) -> None:
    """Add ``eval`` to the ``egg`` app."""

    @app.command("eval")
    def eval_command(
        source_text: str = typer.Argument(
            ...,
            metavar="SOURCE",
            help="A graph file (native or reference JSON), a store (SQLite file or URL) or a "
            "dataset folder to build.",
        ),
        qa: Path | None = typer.Option(
            None,
            "--qa",
            help="QA set: query|modality|answer CSV or the simulator's JSONL "
            "(default: SOURCE/questions.jsonl, else SOURCE/questions.csv).",
        ),
        strategy: list[str] | None = typer.Option(
            None,
            "--strategy",
            "-s",
            help="Strategy to run, repeatable: egg, egg-no-edges, egg-full, spatial-only, "
            "event-only, caption-memory (default: all).",
        ),
        reasoner: str = typer.Option(
            "offline", "--reasoner", help="Reasoner: offline | llm | agent."
        ),
        judge: str = typer.Option("lexical", "--judge", help="S^text judge."),
        trials: int = typer.Option(1, "--trials", min=1, help="Repetitions of every question."),
        now: str | None = typer.Option(
            None,
            "--now",
            help="When questions without their own 'now' are asked: 'YYYY-MM-DD HH:MM:SS' in "
            "the scene timezone (default: the last observation).",
        ),
        timezone: str = typer.Option("UTC", help="Timezone of a reference file's wall times."),
        model: str | None = typer.Option(None, "--model", help="LLM model (llm/agent, judge)."),
        base_url: str | None = typer.Option(
            None, "--base-url", help="OpenAI-compatible endpoint of the LLM."
        ),
        no_cache: bool = typer.Option(False, "--no-cache", help="Send every LLM request anew."),
        out: Path = typer.Option(Path("results"), "--out", "-o", help="Output folder."),
    ) -> None:
        """Evaluate strategies on a QA set: per-question JSONL, summary, plots, failure analysis."""
        from rich.console import Console

        from eggraph.cli.common import configure_llm, fail_on_egg_error
        from eggraph.clock import coerce_time
        from eggraph.eval.qa import load_qa

        console = Console()
        with fail_on_egg_error():
            configure_llm(reasoner, model=model, base_url=base_url, no_cache=no_cache, judge=judge)
            source = Path(source_text)
            qa_file = qa if qa is not None else _default_qa(source)
            records = load_qa(qa_file)
            graph = _graph_of(source_text, timezone)
            asked_at = coerce_time(now, graph.timezone, field="--now") if now else None
            evaluate_and_report(
                graph,
                records,
                qa_file,
                source=source,
                strategies=strategy,
                reasoner=reasoner,
                judge=judge,
                trials=trials,
                now=asked_at,
                out=out,
                console=console,
            )


def evaluate_and_report(
    graph: EventGroundingGraph,
    records: list[QARecord],
    qa_file: Path,
    *,
    source: Path,
    strategies: list[str] | None,
    reasoner: str,
    judge: str,
    trials: int,
    now: int | None,
    out: Path,
    console: Console,
) -> list[StrategySummary]:
    """Answer ``records`` (read from ``qa_file``) over ``graph`` by each strategy; write, print reports."""
    from rich.progress import Progress

    from eggraph.eval.metrics import get_judge
    from eggraph.eval.qa import activity_spans
    from eggraph.eval.report import print_summary, write_reports
    from eggraph.eval.runner import DEFAULT_STRATEGIES, evaluate
    from eggraph.eval.strategies import get_strategy
    from eggraph.reason.registry import get_reasoner

    chosen = [get_strategy(name) for name in (strategies or DEFAULT_STRATEGIES)]
    text_judge = get_judge(judge)
    truth = _truth_of(source, qa_file)
    spans = activity_spans(truth) if truth is not None else None
    brain = get_reasoner(reasoner, graph)
    total = len(chosen) * trials * len(records)
    with Progress(console=console, transient=True) as progress:
        task = progress.add_task("answering", total=total)
        evaluation = evaluate(
            graph,
            records,
            brain,
            strategies=chosen,
            trials=trials,
            now=now,
            judge=text_judge,
            header={
                "source": str(source),
                "qa": str(qa_file),
                "truth": str(truth) if truth is not None else None,
            },
            activity_spans=spans,
            on_question=lambda: progress.advance(task),
        )
    summaries = write_reports(evaluation, out)
    print_summary(summaries, console)
    console.print(f"wrote {out}/: questions.jsonl, summary.md/.csv/.json, failures.md, *.png")
    return summaries


def _default_qa(source: Path) -> Path:
    """Return the QA set a dataset folder holds: questions.jsonl, else questions.csv."""
    from eggraph.errors import EggError

    for name in ("questions.jsonl", "questions.csv"):
        if source.is_dir() and (source / name).is_file():
            return source / name
    raise EggError("no QA set given and none found in the source folder", field="--qa")


def _truth_of(source: Path, qa_file: Path) -> Path | None:
    """Return the simulator's truth log beside the dataset or the QA set, if there is one."""
    for folder in (source, qa_file.parent):
        if folder.is_dir() and (folder / "truth.json").is_file():
            return folder / "truth.json"
    return None


def _graph_of(location: str, timezone: str) -> EventGroundingGraph:
    """Load a graph file or store, or build the graph of a dataset folder (``eggraph.ingest``)."""
    from eggraph.cli.common import is_store, load_graph
    from eggraph.errors import EggError

    source = Path(location)
    if source.is_dir():
        from eggraph.ingest.builder import build_graph

        return build_graph(source).graph
    if source.is_file() or is_store(location):
        return load_graph(location, timezone=timezone)
    raise EggError("no such graph file or dataset folder", file=source)

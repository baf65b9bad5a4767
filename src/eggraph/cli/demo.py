"""``egg demo``: the main job on a fresh machine with no key — simulate, build, evaluate, ask.

It simulates the default scenario (a person's three office days, seen now and then by a robot
with an RGB-D camera — the Astra 2 at half resolution, 400×300, and the first and last frame of
each event, which is all the builder reads: 34 MB instead of 196 MB, the same position accuracy),
builds the Event-Grounding Graph from the rendered frames (§V-A), answers
the generated questions with every strategy of the paper's Tables I–II (§VI), prints the table,
and asks the memory a few questions of its own.
"""

from __future__ import annotations

import time
from pathlib import Path

import typer

DEMO_QUESTIONS = (
    "Which mug was used most often for coffee?",
    "Where was the phone last seen?",
    "When did the person last make coffee?",
)


def register(app: typer.Typer) -> None:
    """Add ``demo`` to the ``egg`` app."""

    @app.command("demo")
    def demo(
        out: Path = typer.Option(
            Path("egg-demo"), "--out", "-o", help="Folder for the dataset, graph and results."
        ),
        seed: int = typer.Option(1, "--seed", help="Simulator seed."),
        days: int = typer.Option(3, "--days", help="Simulated days."),
        width: int = typer.Option(
            400, "--width", help="Image width; the Astra 2's 800×600 intrinsics are scaled to it."
        ),
        reasoner: str = typer.Option("offline", "--reasoner", help="offline | llm | agent."),
        model: str | None = typer.Option(None, "--model", help="LLM model (llm, agent)."),
        base_url: str | None = typer.Option(None, "--base-url", help="OpenAI-compatible endpoint."),
        no_cache: bool = typer.Option(False, "--no-cache", help="Send every LLM request anew."),
    ) -> None:
        """Simulate → build → evaluate every strategy → ask: the whole pipeline, offline by default."""
        from rich.console import Console
        from rich.rule import Rule

        from eggraph.cli.common import configure_llm, fail_on_egg_error
        from eggraph.cli.eval import evaluate_and_report
        from eggraph.eval.qa import load_qa
        from eggraph.formats import save
        from eggraph.ingest import build_graph
        from eggraph.ingest.scoring import score_build
        from eggraph.reason.memory import Memory
        from eggraph.reason.registry import require_reasoner
        from eggraph.sim import CameraSpec, simulate

        console = Console()
        dataset, graph_file, results = out / "dataset", out / "graph.json", out / "results"
        began = time.perf_counter()
        with fail_on_egg_error():
            require_reasoner(reasoner)
            configure_llm(reasoner, model=model, base_url=base_url, no_cache=no_cache)
            camera = CameraSpec()
            camera = camera.scaled(width, round(width * camera.height / camera.width))
            size = f"{camera.width}×{camera.height}"
            console.print(Rule(f"1/4 simulate: seed {seed}, {days} days, {size} → {dataset}"))
            sim = simulate(dataset, seed=seed, days=days, camera=camera, frames_per_event=2)
            console.print(
                f"{sim.activities} activities, {sim.observed_events} observed, {sim.frames} RGB-D frames, "
                f"{sim.questions} questions ({sim.bytes_written / 1e6:.0f} MB)"
            )
            console.print(Rule(f"2/4 build the graph from the frames → {graph_file}"))
            report = build_graph(dataset)
            save(report.graph, graph_file)
            console.print(report.summary())
            score = score_build(report, dataset / "truth.json")
            console.print(
                f"object positions vs truth: median {score.percentile(50) * 100:.1f} cm, "
                f"p95 {score.percentile(95) * 100:.1f} cm"
            )
            console.print(Rule(f"3/4 evaluate every strategy ({reasoner} reasoner) → {results}"))
            qa_file = dataset / "questions.jsonl"
            evaluate_and_report(
                report.graph,
                load_qa(qa_file),
                qa_file,
                source=dataset,
                strategies=None,
                reasoner=reasoner,
                judge="lexical",
                trials=1,
                now=None,
                out=results,
                console=console,
            )
            console.print(Rule("4/4 ask the memory"))
            memory = Memory(report.graph, reasoner=reasoner)
            asked_at = load_qa(qa_file)[0].now
            for question in DEMO_QUESTIONS:
                answer = memory.ask(question, now=asked_at)
                console.print(
                    f"[bold]Q:[/] {question}\n[bold]A:[/] {answer.value}  [dim]({answer.explanation})[/]"
                )
        console.print(
            f'done in {time.perf_counter() - began:.0f} s; try: egg ask {graph_file} "Where is the red mug?"'
        )

"""``egg ask``: answer one question about a graph, offline by default (§V-B)."""

from __future__ import annotations

import json

import typer


def register(app: typer.Typer) -> None:
    """Add ``ask`` to the ``egg`` app."""

    @app.command("ask")
    def ask_command(
        graph_file: str = typer.Argument(
            ..., help="Graph file (native or reference JSON) or store (SQLite file, URL)."
        ),
        question: str = typer.Argument(..., help="The question, in quotes."),
        modality: str | None = typer.Option(
            None,
            "--modality",
            "-m",
            help="text | binary | node | time_point | time_interval | duration | position "
            "(default: detected from the question).",
        ),
        now: str | None = typer.Option(
            None,
            "--now",
            help="When the question is asked: 'YYYY-MM-DD HH:MM:SS' in the scene timezone "
            "(default: the graph's last observation).",
        ),
        reasoner: str = typer.Option("offline", "--reasoner", help="offline | llm | agent."),
        model: str | None = typer.Option(None, "--model", help="LLM model (llm, agent)."),
        base_url: str | None = typer.Option(
            None, "--base-url", help="OpenAI-compatible endpoint, e.g. http://localhost:11434/v1."
        ),
        no_cache: bool = typer.Option(False, "--no-cache", help="Send every LLM request anew."),
        timezone: str = typer.Option("UTC", help="Timezone of a reference file's wall times."),
        as_json: bool = typer.Option(False, "--json", help="Print the whole answer as JSON."),
        explain: bool = typer.Option(
            False,
            "--explain",
            help="Also print the question program the offline reasoner ran, and each step's "
            "result with its ids.",
        ),
    ) -> None:
        """Answer QUESTION from GRAPH_FILE: the value, then its explanation and evidence ids."""
        from eggraph.cli.common import configure_llm, fail_on_egg_error, load_graph
        from eggraph.reason.base import Modality
        from eggraph.reason.memory import Memory

        with fail_on_egg_error():
            graph = load_graph(graph_file, timezone=timezone)
            wanted = Modality.parse(modality) if modality is not None else None
            if now is not None:
                from eggraph.clock import parse_wall

                parse_wall(now, graph.timezone, field="--now")
            configure_llm(reasoner, model=model, base_url=base_url, no_cache=no_cache)
            memory = Memory(graph, reasoner=reasoner)
        answer = memory.ask(question, modality=wanted, now=now)
        if as_json:
            print(json.dumps(answer.to_json(), ensure_ascii=False))
            return
        value = answer.value
        shown = json.dumps(value, ensure_ascii=False) if not isinstance(value, str) else value
        print(shown)
        print(f"({answer.modality.value}, confidence {answer.confidence:.2f}) {answer.explanation}")
        if explain:
            if not answer.program:
                print(f"program: none (the {reasoner} reasoner runs no question program)")
                return
            print(f"program: {answer.program}")
            for step, line in enumerate(answer.trace, 1):
                print(f"  {step}. {line}")

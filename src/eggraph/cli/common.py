"""What every ``egg`` command shares: one-line errors with exit status 2, and graph loading."""

from __future__ import annotations

import sys
from collections.abc import Iterator
from contextlib import contextmanager

import typer

from eggraph.errors import EggError


@contextmanager
def fail_on_egg_error() -> Iterator[None]:
    """Turn an ``EggError`` into ``egg: <file>: <field>: <message>`` on stderr and exit 2."""
    try:
        yield
    except EggError as err:
        print(f"egg: {err.one_line()}", file=sys.stderr)
        raise typer.Exit(2) from None


def configure_llm(
    reasoner: str,
    *,
    model: str | None,
    base_url: str | None,
    no_cache: bool,
    judge: str = "lexical",
) -> None:
    """Register the LLM reasoners (and judge) with the command line's settings, when one is asked for.

    Offline runs import nothing of the LLM package; ``--model``/``--base-url`` fill in what the
    environment (``EGG_MODEL``, ``EGG_BASE_URL``, ``OPENAI_API_KEY``) and config file leave open.
    """
    from eggraph.reason.registry import LLM_REASONERS

    if reasoner not in LLM_REASONERS and judge != "llm":
        return
    from eggraph.reason.llm.plugins import LLMSettings, register

    register(LLMSettings(model=model, base_url=base_url, no_cache=no_cache))

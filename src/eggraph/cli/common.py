"""What every ``egg`` command shares: one-line errors with exit status 2, and graph loading."""

from __future__ import annotations

import sys
from collections.abc import Iterator
from contextlib import contextmanager
from typing import TYPE_CHECKING

import typer

from eggraph.errors import EggError

if TYPE_CHECKING:
    from eggraph.graph import EventGroundingGraph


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
    captioner: str = "offline",
) -> None:
    """Register the LLM entries with the command line's settings when a reasoner, judge or captioner needs them.

    Offline runs import nothing of the LLM package; ``--model``/``--base-url`` fill in what the
    environment (``EGG_MODEL``, ``EGG_BASE_URL``, ``OPENAI_API_KEY``) and config file leave open.
    """
    from eggraph.reason.registry import LLM_REASONERS

    if reasoner not in LLM_REASONERS and judge != "llm" and not _unregistered(captioner):
        return
    from eggraph.reason.llm.plugins import LLMSettings, register

    register(LLMSettings(model=model, base_url=base_url, no_cache=no_cache))


def _unregistered(captioner: str) -> bool:
    """Return whether ``captioner`` is not among the captioners known without the LLM package."""
    if captioner == "offline":
        return False
    from eggraph.perception.captioning import captioner_names

    return captioner not in captioner_names()


def is_store(location: str) -> bool:
    """Return whether ``location`` is a memory store (``eggraph.store.is_store``)."""
    from eggraph.store import is_store as store_at

    return store_at(location)


def load_graph(location: str, *, timezone: str = "UTC") -> EventGroundingGraph:
    """Return the graph of a graph file (native or reference JSON) or of a store.

    Locations are text, not paths: a ``postgresql://`` URL would lose a slash as a ``Path``.
    """
    if is_store(location):
        from eggraph.store import Store

        with Store.open(location, create=False) as store:
            return store.load()
    from eggraph.formats import load

    return load(location, timezone=timezone)

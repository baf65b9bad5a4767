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

"""The ``egg`` command: each command group lives in its own module with a ``register(app)``."""

from __future__ import annotations

import importlib

import typer

app = typer.Typer(
    name="egg",
    help="Event-Grounding Graph: a robot's spatio-temporal memory.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
)

COMMAND_MODULES: tuple[str, ...] = (
    "core",
    "sim",
    "build",
    "importers",
    "ask",
    "eval",
    "demo",
    "serve",
)

for _module in COMMAND_MODULES:
    importlib.import_module(f"eggraph.cli.{_module}").register(app)


def main() -> None:
    """Run the ``egg`` command line."""
    app()

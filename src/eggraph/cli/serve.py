"""``egg serve``: answer and ingest over HTTP, with the browser explorer at ``/``."""

from __future__ import annotations

import os

import typer


def register(app: typer.Typer) -> None:
    """Add ``serve`` to the ``egg`` app."""

    @app.command("serve")
    def serve_command(
        location: str = typer.Argument(
            ...,
            help="Memory store (SQLite file, postgresql:// URL) to serve and grow, or a graph "
            "file to serve read-only.",
        ),
        host: str = typer.Option("127.0.0.1", "--host", help="Address to listen on."),
        port: int = typer.Option(8765, "--port", help="Port to listen on."),
        token_env: str = typer.Option(
            "EGG_TOKEN", "--token-env", help="Environment variable holding the bearer token."
        ),
        no_auth: bool = typer.Option(
            False, "--no-auth", help="Accept writes without a token (anyone who reaches it)."
        ),
        token_reads: bool = typer.Option(
            False, "--token-reads", help="Reads need the token too (the explorer asks for it)."
        ),
        max_body: int = typer.Option(
            8 * 1024 * 1024, "--max-body", help="Largest request body in bytes (413 above)."
        ),
        rate: float = typer.Option(
            50.0, "--rate", help="Requests a second per client address (429 above; 0: no limit)."
        ),
        burst: int = typer.Option(100, "--burst", help="Requests a client may send at once."),
        reasoner: str = typer.Option("offline", "--reasoner", help="offline | llm | agent."),
        also: str = typer.Option(
            "", "--also-reasoners", help="Comma-separated reasoners ?reasoner= may pick too."
        ),
        model: str | None = typer.Option(None, "--model", help="LLM model (llm, agent)."),
        base_url: str | None = typer.Option(
            None, "--base-url", help="OpenAI-compatible endpoint, e.g. http://localhost:11434/v1."
        ),
        timezone: str = typer.Option("UTC", help="Timezone of a reference file's wall times."),
        log_level: str = typer.Option("info", "--log-level", help="uvicorn's log level."),
        access_log: bool = typer.Option(False, "--access-log", help="Log every request."),
    ) -> None:
        """Serve LOCATION over HTTP: the /v1 API (OpenAPI at /docs) and the explorer at /."""
        from eggraph.cli.common import configure_llm, fail_on_egg_error

        try:
            from eggraph.serve import ServeSettings, serve
        except ImportError as err:
            typer.echo(
                f"egg: serve needs the serve extra ({err.name} is missing): "
                "pip install -e '.[serve]'",
                err=True,
            )
            raise typer.Exit(2) from None

        names = tuple(n.strip() for n in also.split(",") if n.strip())
        with fail_on_egg_error():
            settings = ServeSettings(
                host=host,
                port=port,
                token=os.environ.get(token_env),
                no_auth=no_auth,
                token_reads=token_reads,
                max_body=max_body,
                rate=rate,
                burst=burst,
                reasoner=reasoner,
                reasoners=names,
                timezone=timezone,
            )
            settings.check()
            for name in (reasoner, *names):
                configure_llm(name, model=model, base_url=base_url, no_cache=False)
            serve(location, settings, log_level=log_level, access_log=access_log)

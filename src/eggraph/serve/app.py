"""The server of ``egg serve``: settings, the ASGI app, and running it under uvicorn.

``create_app`` assembles the pieces — the memory host, the access policy, the stream, the
``/v1`` API and the explorer — and wraps the app in the rate limiter and the body limit, which
act before FastAPI parses anything. ``serve`` runs it until interrupted, then ends the open
streams (so shutdown does not wait on them) and closes the store.
"""

from __future__ import annotations

import asyncio
import sys
from collections.abc import AsyncIterator
from contextlib import asynccontextmanager
from dataclasses import dataclass, field
from typing import Any

import uvicorn
from fastapi import FastAPI
from starlette.types import ASGIApp

from eggraph.errors import EggError
from eggraph.serve.assets import assets_router
from eggraph.serve.host import MemoryHost
from eggraph.serve.payloads import event_json
from eggraph.serve.routes import api_router
from eggraph.serve.security import BodyLimit, Policy, RateLimit
from eggraph.serve.stream import Broadcaster

LOOPBACK = ("127.0.0.1", "localhost", "::1")
KEEP_ALIVE = 60
"""Seconds an idle keep-alive connection stays open."""


@dataclass(frozen=True)
class ServeSettings:
    """How ``egg serve`` runs; the defaults are the safe ones.

    Attributes:
        host, port: where to listen (loopback only by default).
        token: the bearer token writes (and with ``token_reads`` reads) need; None: none.
        no_auth: accept writes without a token (only when there is none).
        token_reads: reads need the token too.
        max_body: the largest request body, bytes (413 above).
        rate, burst: requests a second per client address and the burst allowed (429 above;
            rate 0: no limit).
        reasoner: the reasoner questions use; ``reasoners`` the others ``?reasoner=`` may pick.
        timezone: the timezone of a reference graph file's wall-clock times.
    """

    host: str = "127.0.0.1"
    port: int = 8765
    token: str | None = None
    no_auth: bool = False
    token_reads: bool = False
    max_body: int = 8 * 1024 * 1024
    rate: float = 50.0
    burst: int = 100
    reasoner: str = "offline"
    reasoners: tuple[str, ...] = field(default_factory=tuple)
    timezone: str = "UTC"

    def check(self) -> None:
        """Raise ``EggError`` for settings that contradict each other."""
        if self.token is not None and not self.token.strip():
            raise EggError("the token is empty", field="--token-env")
        if self.no_auth and self.token is not None:
            raise EggError("--no-auth with a token set: choose one", field="--no-auth")
        if self.token_reads and self.token is None:
            raise EggError("--token-reads needs a token (--token-env)", field="--token-reads")
        if self.max_body < 1024:
            raise EggError("--max-body must be at least 1024 bytes", field="--max-body")
        if self.rate < 0 or self.burst < 1:
            raise EggError("--rate must be >= 0 and --burst >= 1", field="--rate")

    @property
    def policy(self) -> Policy:
        """Return the access rules of these settings."""
        return Policy(self.token, no_auth=self.no_auth, token_reads=self.token_reads)


def open_host(location: str, settings: ServeSettings, broadcaster: Broadcaster) -> MemoryHost:
    """Open the memory at ``location``; each append is published to ``broadcaster``."""
    holder: list[MemoryHost] = []

    def published(ids: list[int]) -> None:
        graph = holder[0].graph
        broadcaster.publish([event_json(graph, graph.events[i]) for i in ids])

    host = MemoryHost(
        location,
        reasoner=settings.reasoner,
        reasoners=settings.reasoners,
        timezone=settings.timezone,
        on_events=published,
    )
    holder.append(host)
    return host


def create_app(host: MemoryHost, settings: ServeSettings, broadcaster: Broadcaster) -> ASGIApp:
    """Return the ASGI app serving ``host``: the API, the explorer, and the limits around them.

    The app owns ``host`` from here: its shutdown closes it.
    """
    settings.check()

    @asynccontextmanager
    async def lifespan(_app: FastAPI) -> AsyncIterator[None]:
        broadcaster.bind(asyncio.get_running_loop())
        yield
        broadcaster.close()
        # here, not after uvicorn returns: on SIGTERM it re-raises the signal once it has shut
        # down, and the process ends there
        host.close()

    app = FastAPI(
        title="eggraph",
        summary="A robot's spatio-temporal memory (Event-Grounding Graph): ingest, ask, prune, watch.",
        lifespan=lifespan,
    )
    app.include_router(api_router(host, settings.policy, broadcaster))
    app.include_router(assets_router())
    limited: ASGIApp = RateLimit(app, settings.rate, settings.burst)
    return BodyLimit(limited, settings.max_body)


def warn_open(settings: ServeSettings, *, read_only: bool) -> None:
    """Print, loudly, what an open server lets anyone who reaches it do."""
    url = f"http://{settings.host}:{settings.port}"
    lines = []
    # a graph file takes no writes, token or not: only reads can be open
    if settings.no_auth and not read_only:
        lines.append(f"--no-auth: ANYONE WHO CAN REACH {url} CAN WRITE TO THIS MEMORY.")
    elif settings.token is None and not read_only:
        lines.append(
            "no token set: writes are refused (set the --token-env variable, or --no-auth)."
        )
    if settings.host not in LOOPBACK and not settings.token_reads:
        lines.append(f"listening on {settings.host}: anyone on the network can READ this memory.")
    for line in lines:
        print(f"\033[1;31megg serve: WARNING: {line}\033[0m", file=sys.stderr)


class Server(uvicorn.Server):
    """uvicorn's server, ending the open event streams first when it shuts down.

    uvicorn waits for open connections before it stops; a stream never ends by itself.
    """

    def __init__(self, config: uvicorn.Config, broadcaster: Broadcaster) -> None:
        super().__init__(config)
        self.broadcaster = broadcaster

    async def shutdown(self, sockets: Any = None) -> None:
        """End the streams, then shut down as uvicorn does."""
        self.broadcaster.close()
        await super().shutdown(sockets)


def serve(
    location: str, settings: ServeSettings, *, log_level: str = "info", access_log: bool = False
) -> None:
    """Serve the memory at ``location`` until interrupted (Ctrl-C / SIGTERM)."""
    settings.check()
    broadcaster = Broadcaster()
    host = open_host(location, settings, broadcaster)
    try:
        app = create_app(host, settings, broadcaster)
        warn_open(settings, read_only=host.read_only)
        config = uvicorn.Config(
            app,
            host=settings.host,
            port=settings.port,
            log_level=log_level,
            timeout_graceful_shutdown=5,
            # a robot or planner asking every few seconds keeps its connection (uvicorn's 5 s
            # default closes it between questions, and a request sent as it closes fails)
            timeout_keep_alive=KEEP_ALIVE,
            access_log=access_log,
        )
        Server(config, broadcaster).run()
    finally:
        host.close()

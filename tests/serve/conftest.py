"""The real server for the API tests: uvicorn in a thread on 127.0.0.1 at an ephemeral port.

``running(location, settings)`` starts ``egg serve``'s own app and server class on a socket
bound to port 0 and stops it (streams ended, store closed) when the test is done. Memories are
small stores of made-up records (``tests.store.records``), built in ``tmp_path``.
"""

from __future__ import annotations

import socket
import threading
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass, replace
from pathlib import Path

import pytest
import uvicorn

from eggraph.reason.memory import Memory
from eggraph.serve import MemoryHost, Server, ServeSettings, create_app, open_host
from eggraph.serve.stream import Broadcaster
from tests.store.records import make_records

TOKEN = "test-token-0123456789"
OPEN = ServeSettings(token=TOKEN, rate=0)
"""Writes need ``TOKEN``; no rate limit (the tests send bursts on purpose only where they test it)."""


@dataclass
class Running:
    """A server under test: its base URL and the memory host it serves."""

    url: str
    host: MemoryHost


def make_store(folder: Path, events: int = 30) -> Path:
    """Return a SQLite store of ``events`` made-up events in ``folder``."""
    db = folder / "memory.db"
    with Memory.open(db) as memory:
        memory.observe_many(make_records(events), robot="r1")
    return db


@pytest.fixture
def running() -> Iterator[Callable[..., Running]]:
    """Yield a function starting a server over a location with settings; stop them all after."""
    servers: list[tuple[Server, threading.Thread, MemoryHost]] = []

    def start(location: Path | str, settings: ServeSettings = OPEN) -> Running:
        broadcaster = Broadcaster(heartbeat=1.0)
        host = open_host(str(location), settings, broadcaster)
        app = create_app(host, settings, broadcaster)
        sock = socket.socket()
        sock.bind(("127.0.0.1", 0))
        port = sock.getsockname()[1]
        config = uvicorn.Config(app, log_level="warning", timeout_graceful_shutdown=2)
        server = Server(config, broadcaster)
        thread = threading.Thread(target=server.run, kwargs={"sockets": [sock]}, daemon=True)
        thread.start()
        deadline = time.monotonic() + 20
        while not server.started:
            if time.monotonic() > deadline or not thread.is_alive():
                raise RuntimeError("the server did not start")
            time.sleep(0.02)
        servers.append((server, thread, host))
        return Running(f"http://127.0.0.1:{port}", host)

    yield start
    for server, thread, host in servers:
        server.should_exit = True
        thread.join(timeout=10)
        host.close()


@pytest.fixture
def store(tmp_path: Path) -> Path:
    """Return a fresh 30-event store."""
    return make_store(tmp_path)


def settings(**changes: object) -> ServeSettings:
    """Return the tests' default settings with ``changes``."""
    return replace(OPEN, **changes)  # type: ignore[arg-type]

"""``GET /v1/stream``: a posted event reaches every open stream as a server-sent event."""

from __future__ import annotations

import json
import threading
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import httpx

from tests.serve.conftest import TOKEN, Running
from tests.serve.test_api import new_records


def frames(lines: Iterator[str]) -> Iterator[tuple[str, dict[str, Any]]]:
    """Yield (event kind, data) of each SSE frame read from ``lines``."""
    kind, data = "message", ""
    for line in lines:
        if line.startswith("event:"):
            kind = line[6:].strip()
        elif line.startswith("data:"):
            data += line[5:].strip()
        elif line == "" and data:
            yield kind, json.loads(data)
            kind, data = "message", ""


def test_a_posted_event_reaches_two_open_streams(
    running: Callable[..., Running], store: Path
) -> None:
    server = running(store)
    received: list[list[tuple[str, dict[str, Any]]]] = [[], []]
    ready = [threading.Event(), threading.Event()]

    def listen(i: int) -> None:
        with (
            httpx.Client(timeout=20) as client,
            client.stream("GET", f"{server.url}/v1/stream") as response,
        ):
            assert response.headers["content-type"].startswith("text/event-stream")
            for kind, data in frames(response.iter_lines()):
                received[i].append((kind, data))
                if kind == "hello":
                    ready[i].set()
                if kind == "event":
                    return

    threads = [threading.Thread(target=listen, args=(i,)) for i in range(2)]
    for thread in threads:
        thread.start()
    for flag in ready:
        assert flag.wait(20)
    record = new_records(1)[0]
    posted = httpx.post(
        f"{server.url}/v1/events", json=record, headers={"Authorization": f"Bearer {TOKEN}"}
    ).json()
    for thread in threads:
        thread.join(20)
        assert not thread.is_alive()
    for got in received:
        assert got[0] == ("hello", {"events": 30})
        kind, event = got[-1]
        assert kind == "event"
        assert event["id"] == posted["added"][0]
        assert event["start"] == record["start"]
        assert {o["name"] for o in event["objects"]} == set(record["objects"])  # type: ignore[call-overload]


def test_a_quiet_stream_sends_heartbeats(running: Callable[..., Running], store: Path) -> None:
    server = running(store)
    with (
        httpx.Client(timeout=10) as client,
        client.stream("GET", f"{server.url}/v1/stream") as response,
    ):
        lines = response.iter_lines()
        seen = [next(lines) for _ in range(5)]
    assert ": keep-alive" in seen

"""Server-sent events: each event the memory takes in goes to every open ``GET /v1/stream``.

Appends happen on the memory's thread; subscribers live on the event loop. ``publish`` is
called from the memory's thread and hands the rendered events to the loop
(``call_soon_threadsafe``), which puts them in each subscriber's bounded queue. A subscriber
that falls ``QUEUE`` events behind is sent a ``reset`` telling it to reload, rather than
letting its queue grow without bound; at most ``SUBSCRIBERS`` streams are open at once, so idle
connections cannot exhaust the server. A comment line every ``HEARTBEAT`` seconds keeps
proxies from closing a quiet stream and lets the server notice a client that has gone.
"""

from __future__ import annotations

import asyncio
import json
from collections.abc import AsyncIterator
from typing import Any

QUEUE = 1000
SUBSCRIBERS = 100
HEARTBEAT = 15.0


class Full(Exception):  # noqa: N818 - reads as a sentence: raise Full
    """Every stream slot is taken."""


class Broadcaster:
    """The open streams and the loop they live on."""

    def __init__(self, heartbeat: float = HEARTBEAT) -> None:
        self.heartbeat = heartbeat
        self._loop: asyncio.AbstractEventLoop | None = None
        self._queues: set[asyncio.Queue[dict[str, Any] | None]] = set()
        self._closed = False

    def bind(self, loop: asyncio.AbstractEventLoop) -> None:
        """Remember the loop subscribers live on (at the server's start)."""
        self._loop = loop

    def publish(self, events: list[dict[str, Any]]) -> None:
        """Send ``events`` to every stream; callable from any thread."""
        loop = self._loop
        if loop is None or loop.is_closed() or not events:
            return
        loop.call_soon_threadsafe(self._deliver, events)

    def _deliver(self, events: list[dict[str, Any]]) -> None:
        for queue in list(self._queues):
            for event in events:
                if queue.full():
                    queue.get_nowait()
                    queue.put_nowait({"reset": True})
                    break
                queue.put_nowait(event)

    def close(self) -> None:
        """End every stream (at shutdown), so the server need not wait for them."""
        self._closed = True
        for queue in list(self._queues):
            if queue.full():
                queue.get_nowait()
            queue.put_nowait(None)

    def subscribe(self, hello: dict[str, Any]) -> AsyncIterator[str]:
        """Yield the SSE text of one subscriber: ``hello``, then each event, with heartbeats.

        Raises ``Full`` before yielding anything when every slot is taken.
        """
        if len(self._queues) >= SUBSCRIBERS or self._closed:
            raise Full
        queue: asyncio.Queue[dict[str, Any] | None] = asyncio.Queue(QUEUE)
        self._queues.add(queue)
        return self._frames(queue, hello)

    async def _frames(
        self, queue: asyncio.Queue[dict[str, Any] | None], hello: dict[str, Any]
    ) -> AsyncIterator[str]:
        try:
            yield "retry: 3000\n" + _frame("hello", hello)
            while True:
                try:
                    item = await asyncio.wait_for(queue.get(), self.heartbeat)
                except asyncio.TimeoutError:
                    yield ": keep-alive\n\n"
                    continue
                if item is None:
                    return
                if item.get("reset"):
                    yield _frame("reset", {"reason": "the stream fell behind; reload"})
                    continue
                yield f"id: {item['id']}\n" + _frame("event", item)
        finally:
            self._queues.discard(queue)


def _frame(kind: str, data: dict[str, Any]) -> str:
    return f"event: {kind}\ndata: {json.dumps(data, ensure_ascii=False, separators=(',', ':'))}\n\n"

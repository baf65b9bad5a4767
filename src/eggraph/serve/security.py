"""Who may do what, and how much: bearer tokens, a body size limit, a per-client rate limit.

A memory holds where things are in someone's home, so the defaults are closed: writes need
the token, a server started without one refuses writes (``--no-auth`` opens them, loudly), and
``--token-reads`` puts reads behind the token too. The body limit and the rate limiter are plain
ASGI middleware, so they act before a request reaches a route — a 20 GB body is refused from
its header or its first bytes over the limit, never read into memory.
"""

from __future__ import annotations

import hmac
import json
import math
import threading
import time
from collections import OrderedDict
from dataclasses import dataclass
from typing import Any

from fastapi import HTTPException, Request
from starlette.types import ASGIApp, Message, Receive, Scope, Send


@dataclass(frozen=True)
class Policy:
    """The server's access rules.

    Attributes:
        token: the bearer token (None: none was given).
        no_auth: writes need no token (only when ``token`` is None).
        token_reads: reads need the token too.
    """

    token: str | None
    no_auth: bool = False
    token_reads: bool = False

    def check(self, request: Request, *, write: bool) -> None:
        """Raise 401/403 unless ``request`` may read (``write=False``) or write."""
        if not write and not self.token_reads:
            return
        if self.token is None:
            if write and not self.no_auth:
                raise HTTPException(
                    403,
                    "writes are disabled: this server was started without a token; set one in "
                    "the variable named by --token-env (default EGG_TOKEN), or pass --no-auth",
                )
            return
        header = request.headers.get("authorization", "")
        scheme, _, given = header.partition(" ")
        if scheme.lower() != "bearer" or not hmac.compare_digest(
            given.strip().encode(), self.token.encode()
        ):
            raise HTTPException(
                401,
                "a bearer token is required (Authorization: Bearer <token>)",
                headers={"WWW-Authenticate": "Bearer"},
            )


async def _refuse(send: Send, status: int, detail: str, headers: dict[str, str]) -> None:
    body = json.dumps({"detail": detail}).encode()
    raw = [(b"content-type", b"application/json"), (b"content-length", str(len(body)).encode())]
    raw += [(k.encode(), v.encode()) for k, v in headers.items()]
    await send({"type": "http.response.start", "status": status, "headers": raw})
    await send({"type": "http.response.body", "body": body})


class BodyLimit:
    """Refuse a request body over ``limit`` bytes with 413, from its Content-Length or as it streams.

    The body is read here, up to the limit, before the app sees the request, and then handed
    to it whole: a route never starts on a body that will turn out too large, and a client
    that disconnects mid-body reaches no route at all.
    """

    def __init__(self, app: ASGIApp, limit: int) -> None:
        self.app = app
        self.limit = limit

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        detail = f"request body over the server's limit of {self.limit:,} bytes"
        for name, value in scope["headers"]:
            if name == b"content-length":
                try:
                    declared = int(value)
                except ValueError:
                    await _refuse(send, 400, "bad Content-Length", {"connection": "close"})
                    return
                if declared > self.limit:
                    await _refuse(send, 413, detail, {"connection": "close"})
                    return
        chunks: list[bytes] = []
        seen = 0
        while True:
            message = await receive()
            if message["type"] == "http.disconnect":
                return
            chunk = message.get("body", b"")
            seen += len(chunk)
            if seen > self.limit:
                await _refuse(send, 413, detail, {"connection": "close"})
                return
            chunks.append(chunk)
            if not message.get("more_body", False):
                break
        replayed = False

        async def replay() -> Message:
            nonlocal replayed
            if replayed:
                return await receive()
            replayed = True
            return {"type": "http.request", "body": b"".join(chunks), "more_body": False}

        await self.app(scope, replay, send)


class RateLimit:
    """A token bucket per client address: ``rate`` requests a second, bursts of ``burst``; 429 past it.

    The buckets of at most ``clients`` addresses are kept (least recently seen dropped), so a
    flood of spoofed sources cannot grow the table. ``rate`` 0 turns the limit off.
    """

    def __init__(self, app: ASGIApp, rate: float, burst: int, clients: int = 10_000) -> None:
        self.app = app
        self.rate = rate
        self.burst = max(1, burst)
        self.clients = clients
        self._buckets: OrderedDict[str, tuple[float, float]] = OrderedDict()
        self._lock = threading.Lock()

    def allow(self, client: str, now: float) -> float:
        """Take one request from ``client``'s bucket; return 0, or the seconds until one is free."""
        with self._lock:
            tokens, then = self._buckets.pop(client, (float(self.burst), now))
            tokens = min(float(self.burst), tokens + (now - then) * self.rate)
            wait = 0.0
            if tokens >= 1.0:
                tokens -= 1.0
            else:
                wait = (1.0 - tokens) / self.rate
            self._buckets[client] = (tokens, now)
            while len(self._buckets) > self.clients:
                self._buckets.popitem(last=False)
            return wait

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http" or self.rate <= 0:
            await self.app(scope, receive, send)
            return
        client: Any = scope.get("client")
        address = str(client[0]) if client else "unknown"
        wait = self.allow(address, time.monotonic())
        if wait > 0:
            await _refuse(
                send,
                429,
                f"rate limit: {self.rate:g} requests/s per client, bursts of {self.burst}",
                {"retry-after": str(max(1, math.ceil(wait)))},
            )
            return
        await self.app(scope, receive, send)

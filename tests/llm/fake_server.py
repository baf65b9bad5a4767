"""A scripted chat-completions server on 127.0.0.1 for the LLM tests (no test reaches the network).

It speaks the wire protocol the OpenAI API documents for ``POST /v1/chat/completions``: it reads
the JSON request (``messages``, ``response_format``, ``tools``, ...), records it, and answers with
the next scripted step — a ``chat.completion`` object with ``choices[0].message`` (``content`` and
``tool_calls``), ``finish_reason`` and ``usage``, or an HTTP error body, optionally after a delay
(to provoke the client's timeout). A step may also be a function of the request, for servers that
behave by what was asked (e.g. refuse ``json_schema``). When the script runs out the server answers
418 so a test that sends more requests than it planned fails loudly and fast.
"""

from __future__ import annotations

import itertools
import json
import threading
import time
from collections import deque
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass, field
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from typing import Any


@dataclass(frozen=True)
class Step:
    """One scripted HTTP answer: status, JSON body (or raw text), extra headers, delay (s)."""

    status: int = 200
    body: Any = None
    headers: Mapping[str, str] = field(default_factory=dict)
    delay: float = 0.0


Responder = Callable[[dict[str, Any]], Step]

_ids = itertools.count(1)


def reply(
    content: str | None = None,
    *,
    tool_calls: Iterable[tuple[str, Mapping[str, Any] | str]] = (),
    finish_reason: str | None = None,
    prompt_tokens: int = 100,
    completion_tokens: int = 20,
    reasoning_tokens: int | None = None,
    reasoning_content: str | None = None,
    model: str = "fake-model",
    delay: float = 0.0,
) -> Step:
    """Return a 200 ``chat.completion`` step; ``tool_calls`` are (function name, arguments)."""
    message: dict[str, Any] = {"role": "assistant", "content": content}
    calls = [
        {
            "id": f"call_{next(_ids)}",
            "type": "function",
            "function": {
                "name": name,
                "arguments": arguments if isinstance(arguments, str) else json.dumps(arguments),
            },
        }
        for name, arguments in tool_calls
    ]
    if calls:
        message["tool_calls"] = calls
    if reasoning_content is not None:
        message["reasoning_content"] = reasoning_content
    usage: dict[str, Any] = {
        "prompt_tokens": prompt_tokens,
        "completion_tokens": completion_tokens,
        "total_tokens": prompt_tokens + completion_tokens,
    }
    if reasoning_tokens is not None:
        usage["completion_tokens_details"] = {"reasoning_tokens": reasoning_tokens}
    body = {
        "id": f"chatcmpl-{next(_ids)}",
        "object": "chat.completion",
        "created": int(time.time()),
        "model": model,
        "choices": [
            {
                "index": 0,
                "message": message,
                "finish_reason": finish_reason or ("tool_calls" if calls else "stop"),
                "logprobs": None,
            }
        ],
        "usage": usage,
    }
    return Step(200, body, delay=delay)


def reply_json(value: Any, **kwargs: Any) -> Step:
    """Return a 200 step whose message content is ``value`` as JSON text."""
    return reply(json.dumps(value), **kwargs)


def error(
    status: int, message: str = "scripted error", headers: Mapping[str, str] | None = None
) -> Step:
    """Return an error step with the API's error body ``{"error": {"message", "type", ...}}``."""
    body = {
        "error": {"message": message, "type": "invalid_request_error", "param": None, "code": None}
    }
    return Step(status, body, headers or {})


@dataclass(frozen=True)
class Recorded:
    """One request the server received: path, headers (lower-case names) and JSON body."""

    path: str
    headers: dict[str, str]
    body: dict[str, Any]


class FakeChatServer:
    """A threaded HTTP server answering chat completions from a script; use it as a context.

    Attributes:
        requests: every request received, in order.
    """

    def __init__(self, script: Iterable[Step | Responder] = ()) -> None:
        self.requests: list[Recorded] = []
        self._script: deque[Step | Responder] = deque(script)
        self._lock = threading.Lock()
        self._httpd = ThreadingHTTPServer(("127.0.0.1", 0), self._handler_class())
        self._httpd.daemon_threads = True
        self._thread = threading.Thread(
            target=self._httpd.serve_forever, kwargs={"poll_interval": 0.02}, daemon=True
        )

    @property
    def base_url(self) -> str:
        """Return the OpenAI-style base URL (``http://127.0.0.1:PORT/v1``)."""
        host, port = self._httpd.server_address[:2]
        return f"http://{host!s}:{port}/v1"

    def push(self, *steps: Step | Responder) -> None:
        """Append steps to the script."""
        with self._lock:
            self._script.extend(steps)

    @property
    def remaining(self) -> int:
        """Return how many scripted steps are still unused."""
        with self._lock:
            return len(self._script)

    def bodies(self) -> list[dict[str, Any]]:
        """Return the JSON bodies of the chat-completion requests received."""
        return [r.body for r in self.requests if r.path.endswith("/chat/completions")]

    def __enter__(self) -> FakeChatServer:
        self._thread.start()
        return self

    def __exit__(self, *exc: object) -> None:
        self._httpd.shutdown()
        self._httpd.server_close()
        self._thread.join(timeout=5)

    def _next(self, body: dict[str, Any]) -> Step:
        with self._lock:
            if not self._script:
                return error(418, "fake server: script exhausted")
            step = self._script.popleft()
        return step if isinstance(step, Step) else step(body)

    def _handler_class(self) -> type[BaseHTTPRequestHandler]:
        server = self

        class Handler(BaseHTTPRequestHandler):
            protocol_version = "HTTP/1.1"

            def do_POST(self) -> None:
                length = int(self.headers.get("content-length", "0"))
                raw = self.rfile.read(length)
                try:
                    body = json.loads(raw or b"{}")
                except json.JSONDecodeError:
                    body = {"_unparsed": raw.decode("utf-8", "replace")}
                headers = {k.lower(): v for k, v in self.headers.items()}
                with server._lock:
                    server.requests.append(Recorded(self.path, headers, body))
                step = server._next(body)
                if step.delay:
                    time.sleep(step.delay)
                payload = (
                    step.body.encode()
                    if isinstance(step.body, str)
                    else json.dumps(step.body).encode()
                )
                try:
                    self.send_response(step.status)
                    self.send_header("content-type", "application/json")
                    self.send_header("content-length", str(len(payload)))
                    for name, value in step.headers.items():
                        self.send_header(name, value)
                    self.end_headers()
                    self.wfile.write(payload)
                except (BrokenPipeError, ConnectionResetError):
                    pass  # the client gave up (a timeout test); nothing to answer

            def log_message(self, format: str, *args: Any) -> None:
                """Keep the test output quiet."""

        return Handler


def by_schema(replies: Mapping[str, Any]) -> Responder:
    """Return a responder answering each request by its ``json_schema`` name (stage1, ...).

    A value is the reply object (sent as JSON) or a ``Step``.
    """

    def respond(body: dict[str, Any]) -> Step:
        name = ((body.get("response_format") or {}).get("json_schema") or {}).get("name", "")
        value = replies.get(name)
        if value is None:
            return error(418, f"fake server: no scripted reply for schema {name!r}")
        return value if isinstance(value, Step) else reply_json(value)

    return respond

"""One client for every OpenAI-compatible chat-completions server, through the official SDK.

The paper's pipeline makes up to three model calls per question (stage-1 and stage-2 selection,
then the answer, §V-B) and its evaluation repeats each question 5 times (§VI). This client is the
one place that talks to the server, so that every call gets the same treatment:

- settings from ``LLMConfig`` (flags, environment, config file);
- a per-request timeout, and bounded retries with exponential backoff on 429, 5xx, timeouts and
  dropped connections, honouring ``Retry-After`` (the SDK's own retries are off so the count is
  ours to report);
- token accounting from each response's ``usage`` (prompt, completion, reasoning tokens);
- the persistent response cache (``cache.py``), so reruns are reproducible and free;
- after a call that failed every retry, calls fail at once for ``cooldown_s`` (cached replies
  are still served), so an evaluation against a dead server does not wait out every timeout of
  every step of every question;
- local endpoints (127.0.0.1, localhost) are reached directly, never through ``HTTP_PROXY``
  (the SDK otherwise sends them to the proxy), and need no key.

Every failure becomes an ``LLMError`` (a ``ReasonerError``) carrying the attempt count, the usage
so far and the raw output, so the CLI prints one line instead of a traceback.
"""

from __future__ import annotations

import json
import random
import threading
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, fields
from typing import Any

from eggraph.errors import ReasonerError
from eggraph.reason.llm.cache import ResponseCache, request_key
from eggraph.reason.llm.config import LLMConfig

RETRY_STATUSES = frozenset({408, 409, 429, 500, 502, 503, 504})
MAX_BACKOFF_S = 30.0

Message = dict[str, Any]


@dataclass(frozen=True)
class Usage:
    """Token and call accounting; addable, so totals per question and per run are sums.

    Tokens are those each response reports, whether it came fresh or from the cache (so a cached
    rerun reports the same cost as the run that paid); ``cache_hits`` counts the free ones.
    """

    prompt_tokens: int = 0
    completion_tokens: int = 0
    reasoning_tokens: int = 0
    calls: int = 0
    cache_hits: int = 0
    retries: int = 0
    fallbacks: int = 0

    @property
    def total_tokens(self) -> int:
        """Return prompt plus completion tokens."""
        return self.prompt_tokens + self.completion_tokens

    def __add__(self, other: Usage) -> Usage:
        return Usage(*(getattr(self, f.name) + getattr(other, f.name) for f in fields(self)))

    def __sub__(self, other: Usage) -> Usage:
        return Usage(*(getattr(self, f.name) - getattr(other, f.name) for f in fields(self)))

    def as_dict(self) -> dict[str, int]:
        """Return the counts as a dict (the shape ``Answer.usage`` holds), with total_tokens."""
        counts = {f.name: getattr(self, f.name) for f in fields(self)}
        counts["total_tokens"] = self.total_tokens
        return counts

    @classmethod
    def from_response(cls, response: Mapping[str, Any], *, cached: bool) -> Usage:
        """Return the usage a chat-completion response reports (zeros where it reports none)."""
        usage = response.get("usage") or {}
        details = usage.get("completion_tokens_details") or {}
        return cls(
            prompt_tokens=int(usage.get("prompt_tokens") or 0),
            completion_tokens=int(usage.get("completion_tokens") or 0),
            reasoning_tokens=int(details.get("reasoning_tokens") or 0),
            calls=1,
            cache_hits=int(cached),
        )


class LLMError(ReasonerError):
    """A model call that failed, with what a user needs to see why.

    Attributes:
        attempts: requests sent for this call (first try plus retries).
        usage: tokens spent by the failed call (e.g. on unparseable replies).
        raw: the model's raw outputs, newest last (empty for HTTP failures).
    """

    def __init__(
        self,
        message: str,
        *,
        attempts: int = 1,
        usage: Usage | None = None,
        raw: Sequence[str] = (),
        field: str | None = None,
    ) -> None:
        super().__init__(message, field=field)
        self.attempts = attempts
        self.usage = usage or Usage()
        self.raw = tuple(raw)


class RequestRejectedError(LLMError):
    """The server refused the request itself (HTTP 4xx other than 408/409/429).

    ``status`` is the HTTP status; ``detail`` the server's error message, which the structured
    layer reads to decide whether the response format was the problem.
    """

    def __init__(self, message: str, *, status: int, detail: str, attempts: int = 1) -> None:
        super().__init__(message, attempts=attempts)
        self.status = status
        self.detail = detail


@dataclass(frozen=True)
class ToolCall:
    """A function call the model asked for: call id, function name, JSON arguments (text)."""

    id: str
    name: str
    arguments: str


@dataclass(frozen=True)
class ChatResult:
    """One chat completion, read from the wire format.

    Attributes:
        content: the assistant's text (None when it only called tools).
        reasoning: a separate reasoning trace (``reasoning_content``/``reasoning``), if any.
        tool_calls: the function calls it asked for.
        finish_reason: ``stop``, ``length``, ``tool_calls``, ...
        usage: this call's accounting.
        cached: whether it came from the response cache.
        message: the assistant message as sent, to append to a conversation.
    """

    content: str | None
    reasoning: str | None
    tool_calls: tuple[ToolCall, ...]
    finish_reason: str | None
    usage: Usage
    cached: bool
    message: Message = field(repr=False)


def _text_of(content: Any) -> str | None:
    """Return message content as text; some servers send a list of ``{"type": "text"}`` parts."""
    if content is None or isinstance(content, str):
        return content
    if isinstance(content, list):
        parts = [p.get("text", "") for p in content if isinstance(p, dict)]
        return "".join(str(p) for p in parts)
    return str(content)


def parse_response(response: Mapping[str, Any], *, cached: bool) -> ChatResult:
    """Return the ``ChatResult`` of a chat-completion object; raise ``LLMError`` if it is none."""
    if isinstance(response.get("error"), dict):
        raise LLMError(
            f"server reported an error: {response['error'].get('message', response['error'])}"
        )
    choices = response.get("choices")
    if not isinstance(choices, list) or not choices or not isinstance(choices[0], dict):
        raise LLMError("server reply has no choices; is the base URL an OpenAI-compatible /v1?")
    choice = choices[0]
    message = choice.get("message") or {}
    calls = []
    for call in message.get("tool_calls") or []:
        function = call.get("function") or {}
        arguments = function.get("arguments")
        calls.append(
            ToolCall(
                str(call.get("id", "")),
                str(function.get("name", "")),
                arguments if isinstance(arguments, str) else _dumps(arguments or {}),
            )
        )
    reasoning = message.get("reasoning_content") or message.get("reasoning")
    sent: Message = {"role": "assistant", "content": _text_of(message.get("content"))}
    if message.get("tool_calls"):
        sent["tool_calls"] = message["tool_calls"]
    return ChatResult(
        content=_text_of(message.get("content")),
        reasoning=reasoning if isinstance(reasoning, str) else None,
        tool_calls=tuple(calls),
        finish_reason=choice.get("finish_reason"),
        usage=Usage.from_response(response, cached=cached),
        cached=cached,
        message=sent,
    )


def _dumps(value: Any) -> str:
    return json.dumps(value, ensure_ascii=False)


def _retry_after(headers: Mapping[str, str] | None) -> float | None:
    """Return the delay (s) a ``retry-after-ms`` or ``retry-after`` header asks for, if numeric."""
    if not headers:
        return None
    for name, scale in (("retry-after-ms", 1e-3), ("retry-after", 1.0)):
        value = headers.get(name)
        if value is None:
            continue
        try:
            return max(0.0, float(value) * scale)
        except ValueError:
            continue
    return None


def _detail(err: Exception) -> str:
    body = getattr(err, "body", None)
    if isinstance(body, dict):
        inner = body.get("error", body)
        if isinstance(inner, dict) and inner.get("message"):
            return str(inner["message"])
        if isinstance(inner, str):
            return inner
    return str(getattr(err, "message", err))


class LLMClient:
    """Chat completions against one endpoint with timeouts, retries, accounting and a cache.

    Args:
        config: the resolved settings.
        sleep: the function that waits between retries (tests pass a recorder).

    Attributes:
        usage: the running total over every call made through this client.
        structured_mode: the best structured-output mode the server accepted so far (``AUTO``
            until a reply settles it); the structured layer lowers it when the server refuses.
    """

    def __init__(self, config: LLMConfig, *, sleep: Any = time.sleep) -> None:
        import openai

        self.config = config
        self._sleep = sleep
        self._lock = threading.Lock()
        self.usage = Usage()
        self.structured_mode = config.structured
        self._down_until = 0.0
        self._down_reason = ""
        self.cache = ResponseCache(config.cache_dir) if config.cache_dir is not None else None
        key = config.api_key
        if key is None:
            if config.base_url is None:
                raise ReasonerError(
                    "no API key for OpenAI: set OPENAI_API_KEY (or EGG_API_KEY), or point "
                    "--base-url at a local server such as Ollama or vLLM",
                    field="api_key",
                )
            key = "unused"  # OpenAI-compatible local servers ignore it; the SDK wants one
        http_client = openai.DefaultHttpxClient(trust_env=False) if config.is_local else None
        self._sdk = openai.OpenAI(
            api_key=key,
            base_url=config.base_url,
            timeout=config.timeout_s,
            max_retries=0,
            http_client=http_client,
        )

    @property
    def model(self) -> str:
        """Return the configured model name."""
        return self.config.model

    def describe(self) -> str:
        """Return ``model @ endpoint`` for messages and reports."""
        return f"{self.config.model} @ {self.config.endpoint}"

    def add_usage(self, usage: Usage) -> None:
        """Add ``usage`` to the running total (thread-safe)."""
        with self._lock:
            self.usage = self.usage + usage

    def chat(
        self,
        messages: Sequence[Message],
        *,
        response_format: dict[str, Any] | None = None,
        tools: Sequence[dict[str, Any]] | None = None,
        tool_choice: str | dict[str, Any] | None = None,
        use_cache: bool = True,
    ) -> ChatResult:
        """Send one chat-completion request and return its result; raise ``LLMError`` on failure.

        The request body is exactly what goes over the wire, and (with the endpoint) the cache
        key: ``model``, ``messages``, and when given ``response_format``, ``tools``,
        ``tool_choice``, ``temperature``, ``seed``.
        """
        body: dict[str, Any] = {"model": self.config.model, "messages": list(messages)}
        if response_format is not None:
            body["response_format"] = response_format
        if tools:
            body["tools"] = list(tools)
            if tool_choice is not None:
                body["tool_choice"] = tool_choice
        if self.config.temperature is not None:
            body["temperature"] = self.config.temperature
        if self.config.seed is not None:
            body["seed"] = self.config.seed
        key = request_key(self.config.endpoint, body)
        if use_cache and self.cache is not None:
            stored = self.cache.get(key)
            if stored is not None:
                try:
                    result = parse_response(stored, cached=True)
                except LLMError:
                    result = None  # a stored reply we can no longer read: ask again
                if result is not None:
                    self.add_usage(result.usage)
                    return result
        if time.monotonic() < self._down_until:
            msg = f"{self._down_reason}; not asking again for {self.config.cooldown_s:g} s"
            raise LLMError(msg, attempts=0)
        try:
            response, retries = self._send(body)
        except RequestRejectedError:
            raise
        except LLMError as err:
            # the endpoint failed every retry: later calls fail at once instead of waiting again
            self._down_until = time.monotonic() + self.config.cooldown_s
            self._down_reason = err.message
            raise
        result = parse_response(response, cached=False)
        usage = result.usage + Usage(retries=retries)
        result = ChatResult(
            result.content,
            result.reasoning,
            result.tool_calls,
            result.finish_reason,
            usage,
            False,
            result.message,
        )
        self.add_usage(usage)
        if self.cache is not None:
            self.cache.put(key, body, response)
        return result

    def _send(self, body: dict[str, Any]) -> tuple[dict[str, Any], int]:
        """POST ``body``; return (response JSON, retries taken). Retries per ``RETRY_STATUSES``."""
        import openai

        where = self.describe()
        attempts = self.config.retries + 1
        last = ""
        for attempt in range(attempts):
            wait: float | None = None
            try:
                raw = self._sdk.chat.completions.with_raw_response.create(**body)
                try:
                    data = raw.http_response.json()
                except ValueError as err:
                    msg = f"{where} sent a reply that is not JSON; is it an OpenAI-compatible /v1?"
                    raise LLMError(msg, attempts=attempt + 1) from err
                if not isinstance(data, dict):
                    raise LLMError(
                        f"{where} sent a reply that is not a JSON object", attempts=attempt + 1
                    )
                return data, attempt
            except openai.APIStatusError as err:
                status = err.status_code
                detail = _detail(err)
                if status not in RETRY_STATUSES:
                    raise self._rejected(status, detail, attempt + 1) from err
                last = f"HTTP {status}: {detail}"
                wait = _retry_after(err.response.headers)
            except openai.APITimeoutError as err:
                last = f"no reply within {self.config.timeout_s:g} s"
                if attempt + 1 == attempts:
                    raise LLMError(
                        f"{where}: {last} ({attempts} attempts)", attempts=attempts
                    ) from err
            except openai.APIConnectionError as err:
                last = f"cannot connect ({err.__cause__ or err})"
                if attempt + 1 == attempts:
                    raise LLMError(
                        f"{where}: {last} ({attempts} attempts)", attempts=attempts
                    ) from err
            if attempt + 1 < attempts:
                backoff = self.config.backoff_s * (2**attempt) * (0.5 + random.random() / 2)
                self._sleep(min(MAX_BACKOFF_S, wait if wait is not None else backoff))
        raise LLMError(f"{where}: {last} (gave up after {attempts} attempts)", attempts=attempts)

    def _rejected(self, status: int, detail: str, attempts: int) -> RequestRejectedError:
        where = self.describe()
        if status == 401:
            msg = f"{where} refused the API key (401): set OPENAI_API_KEY or EGG_API_KEY"
        elif status == 404:
            msg = f"{where}: model or route not found (404): {detail}"
        else:
            msg = f"{where} rejected the request (HTTP {status}): {detail}"
        return RequestRejectedError(msg, status=status, detail=detail, attempts=attempts)

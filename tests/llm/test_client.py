"""The chat client against a scripted server: wire format, retries, timeouts, cache, config."""

from __future__ import annotations

import time
from pathlib import Path

import pytest

from eggraph.errors import ReasonerError
from eggraph.reason.llm.client import LLMClient, LLMError, RequestRejectedError, Usage
from eggraph.reason.llm.config import LLMConfig, StructuredMode, resolve_config
from tests.llm.fake_server import FakeChatServer, Step, error, reply

HELLO = [{"role": "user", "content": "hello"}]


def client_for(server: FakeChatServer, **changes: object) -> tuple[LLMClient, list[float]]:
    """Return a client for ``server`` that records its retry delays instead of sleeping."""
    waits: list[float] = []
    settings: dict[str, object] = {"model": "fake-model", "base_url": server.base_url, "retries": 2}
    settings.update(changes)
    return LLMClient(LLMConfig(**settings), sleep=waits.append), waits  # type: ignore[arg-type]


def test_client_sends_the_documented_request_and_reads_usage() -> None:
    with FakeChatServer(
        [reply("hi there", prompt_tokens=12, completion_tokens=3, reasoning_tokens=2)]
    ) as server:
        client, _ = client_for(server, api_key="sk-test", temperature=0.0, seed=7)
        result = client.chat(HELLO, response_format={"type": "json_object"})
    (request,) = server.requests
    assert request.path == "/v1/chat/completions"
    assert request.headers["authorization"] == "Bearer sk-test"
    assert request.body == {
        "model": "fake-model",
        "messages": HELLO,
        "response_format": {"type": "json_object"},
        "temperature": 0.0,
        "seed": 7,
    }
    assert result.content == "hi there"
    assert result.finish_reason == "stop"
    assert result.usage == Usage(prompt_tokens=12, completion_tokens=3, reasoning_tokens=2, calls=1)
    assert client.usage.total_tokens == 15


def test_client_reads_tool_calls_and_a_separate_reasoning_field() -> None:
    script = [
        reply(None, tool_calls=[("where_was", {"object": "red_mug_0"})], reasoning_content="hmm")
    ]
    with FakeChatServer(script) as server:
        client, _ = client_for(server)
        tools = [{"type": "function", "function": {"name": "where_was", "parameters": {}}}]
        result = client.chat(HELLO, tools=tools, tool_choice="auto")
    assert server.requests[0].body["tools"] == tools
    assert server.requests[0].body["tool_choice"] == "auto"
    (call,) = result.tool_calls
    assert (call.name, call.arguments) == ("where_was", '{"object": "red_mug_0"}')
    assert result.reasoning == "hmm"
    assert result.message["tool_calls"][0]["id"] == call.id


def test_client_retries_429_honouring_retry_after_then_succeeds() -> None:
    script = [error(429, "slow down", {"retry-after": "1.5"}), error(503), reply("ok")]
    with FakeChatServer(script) as server:
        client, waits = client_for(server, backoff_s=0.01)
        result = client.chat(HELLO)
    assert result.content == "ok"
    assert len(server.requests) == 3
    assert waits[0] == 1.5  # the server's Retry-After
    assert 0.005 <= waits[1] <= 0.02  # exponential backoff with jitter: 0.01 * 2 * [0.5, 1)
    assert result.usage.retries == 2
    assert client.usage.retries == 2


def test_client_gives_up_after_the_bounded_retries_with_one_line_error() -> None:
    with FakeChatServer([error(500, "boom")] * 3) as server:
        client, waits = client_for(server, retries=2, backoff_s=0.01)
        with pytest.raises(LLMError) as caught:
            client.chat(HELLO)
    assert len(server.requests) == 3
    assert len(waits) == 2
    assert caught.value.attempts == 3
    assert "HTTP 500: boom" in str(caught.value)
    assert "gave up after 3 attempts" in str(caught.value)


def test_client_times_out_each_attempt_and_reports_it() -> None:
    slow = Step(200, reply("late").body, delay=1.0)
    with FakeChatServer([slow, slow]) as server:
        client, _ = client_for(server, retries=1, timeout_s=0.2, backoff_s=0.0)
        began = time.monotonic()
        with pytest.raises(LLMError, match=r"no reply within 0.2 s \(2 attempts\)"):
            client.chat(HELLO)
    assert time.monotonic() - began < 1.5
    assert len(server.requests) == 2


def test_client_does_not_retry_a_refused_key_and_says_what_to_set() -> None:
    with FakeChatServer([error(401, "invalid api key")]) as server:
        client, _ = client_for(server)
        with pytest.raises(RequestRejectedError, match="OPENAI_API_KEY") as caught:
            client.chat(HELLO)
    assert caught.value.status == 401
    assert len(server.requests) == 1


def test_client_reports_a_non_json_reply_as_a_wrong_base_url() -> None:
    with FakeChatServer([Step(200, "<html>not an API</html>")]) as server:
        client, _ = client_for(server)
        with pytest.raises(LLMError, match="not JSON"):
            client.chat(HELLO)


def test_cache_answers_a_repeated_request_without_the_server(tmp_path: Path) -> None:
    with FakeChatServer([reply("first"), reply("other")]) as server:
        client, _ = client_for(server, cache_dir=tmp_path)
        fresh = client.chat(HELLO)
        again = client.chat(HELLO)
        other = client.chat([{"role": "user", "content": "something else"}])
        # a new client (a rerun) shares the directory
        rerun, _ = client_for(server, cache_dir=tmp_path)
        third = rerun.chat(HELLO)
    assert len(server.requests) == 2
    assert (fresh.cached, again.cached, other.cached, third.cached) == (False, True, False, True)
    assert again.content == third.content == "first"
    assert other.content == "other"
    assert client.usage.cache_hits == 1
    assert client.usage.calls == 3
    assert client.usage.prompt_tokens == 300  # cached replies report their recorded cost
    assert rerun.usage.cache_hits == 1


def test_cache_off_sends_every_request(tmp_path: Path) -> None:
    config = resolve_config(
        base_url="http://127.0.0.1:1/v1", no_cache=True, env={"EGG_LLM_CACHE": str(tmp_path)}
    )
    assert config.cache_dir is None
    with FakeChatServer([reply("a"), reply("b")]) as server:
        client, _ = client_for(server, cache_dir=None)
        assert [client.chat(HELLO).content for _ in range(2)] == ["a", "b"]


def test_cache_keys_on_the_endpoint_and_every_request_field(tmp_path: Path) -> None:
    with FakeChatServer([reply("plain"), reply("json")]) as server:
        client, _ = client_for(server, cache_dir=tmp_path)
        client.chat(HELLO)
        assert client.chat(HELLO, response_format={"type": "json_object"}).content == "json"
    assert len(server.requests) == 2


def test_local_endpoint_bypasses_the_environment_proxy(monkeypatch: pytest.MonkeyPatch) -> None:
    for name in ("NO_PROXY", "no_proxy"):
        monkeypatch.delenv(name, raising=False)
    monkeypatch.setenv("HTTP_PROXY", "http://127.0.0.1:9")  # nothing listens there
    monkeypatch.setenv("http_proxy", "http://127.0.0.1:9")
    with FakeChatServer([reply("direct")]) as server:
        client, _ = client_for(server, retries=0)
        assert client.chat(HELLO).content == "direct"


def test_config_precedence_is_flags_then_environment_then_file(tmp_path: Path) -> None:
    file = tmp_path / "llm.yaml"
    file.write_text(
        "model: file-model\nbase_url: http://file:1/v1\napi_key_env: MY_KEY\ntimeout: 30\n"
        "structured: json_object\ntemperature: 0\nseed: 3\n",
        encoding="utf-8",
    )
    env = {"EGG_MODEL": "env-model", "MY_KEY": "sk-file", "XDG_CACHE_HOME": str(tmp_path)}
    config = resolve_config(base_url="http://flag:2/v1/", env=env, config_file=file)
    assert config.model == "env-model"
    assert config.base_url == "http://flag:2/v1"
    assert config.api_key == "sk-file"
    assert config.timeout_s == 30.0
    assert config.structured is StructuredMode.JSON_OBJECT
    assert (config.temperature, config.seed) == (0.0, 3)
    assert config.cache_dir == tmp_path / "eggraph" / "llm"
    assert resolve_config(model="flag-model", env=env, config_file=file).model == "flag-model"


def test_config_defaults_follow_the_paper_and_read_the_openai_key() -> None:
    config = resolve_config(env={"OPENAI_API_KEY": "sk-x", "XDG_CONFIG_HOME": "/nonexistent"})
    assert (config.model, config.base_url, config.api_key) == ("gpt-4o", None, "sk-x")
    assert config.endpoint == "https://api.openai.com/v1"
    assert not config.is_local
    assert LLMConfig(base_url="http://localhost:11434/v1").is_local


def test_config_errors_name_the_file_and_the_setting(tmp_path: Path) -> None:
    file = tmp_path / "llm.yaml"
    file.write_text("modle: x\n", encoding="utf-8")
    with pytest.raises(ReasonerError, match="unknown setting") as caught:
        resolve_config(env={}, config_file=file)
    assert caught.value.file == str(file)
    file.write_text("timeout: soon\n", encoding="utf-8")
    with pytest.raises(ReasonerError, match="expected a number") as caught:
        resolve_config(env={}, config_file=file)
    assert caught.value.field == "timeout"
    with pytest.raises(ReasonerError, match="structured-output mode"):
        resolve_config(env={"EGG_STRUCTURED": "xml", "XDG_CONFIG_HOME": str(tmp_path)})


def test_openai_without_a_key_is_a_clear_error() -> None:
    with pytest.raises(ReasonerError, match="OPENAI_API_KEY"):
        LLMClient(LLMConfig(api_key=None, base_url=None))


def test_a_dead_endpoint_fails_fast_after_one_exhausted_call(tmp_path: Path) -> None:
    with FakeChatServer([reply("cached")]) as server:
        client, _ = client_for(server, cache_dir=tmp_path, retries=1, backoff_s=0.0)
        client.chat(HELLO)
        server.push(error(503), error(503))
        with pytest.raises(LLMError, match="gave up after 2 attempts"):
            client.chat([{"role": "user", "content": "new"}])
        with pytest.raises(LLMError, match="not asking again for 60 s"):
            client.chat([{"role": "user", "content": "newer"}])
        assert client.chat(HELLO).content == "cached"  # the cache still answers
    assert len(server.requests) == 3

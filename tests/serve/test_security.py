"""Tokens, the body limit and the rate limit, against the real server."""

from __future__ import annotations

import socket
from collections.abc import Callable, Iterator
from pathlib import Path

import httpx
import pytest

from eggraph.errors import EggError
from eggraph.serve import ServeSettings
from tests.serve.conftest import TOKEN, Running, settings
from tests.serve.test_api import new_records


def post(server: Running, headers: dict[str, str] | None = None) -> httpx.Response:
    return httpx.post(f"{server.url}/v1/events", json=new_records(1), headers=headers or {})


def test_writes_need_the_token(running: Callable[..., Running], store: Path) -> None:
    server = running(store)
    missing = post(server)
    assert missing.status_code == 401
    assert missing.headers["www-authenticate"] == "Bearer"
    assert post(server, {"Authorization": "Bearer wrong"}).status_code == 401
    assert post(server, {"Authorization": TOKEN}).status_code == 401
    assert post(server, {"Authorization": f"Bearer {TOKEN}"}).status_code == 200
    # reads stay open unless --token-reads
    assert httpx.get(f"{server.url}/v1/summary").status_code == 200


def test_token_reads_puts_reads_behind_the_token(
    running: Callable[..., Running], store: Path
) -> None:
    server = running(store, settings(token_reads=True))
    for path in ("/v1/summary", "/v1/events", "/v1/ask?q=where", "/v1/stream", "/v1/objects"):
        assert httpx.get(f"{server.url}{path}").status_code == 401, path
    auth = {"Authorization": f"Bearer {TOKEN}"}
    assert httpx.get(f"{server.url}/v1/summary", headers=auth).status_code == 200
    assert httpx.post(f"{server.url}/v1/prune", json={}).status_code == 401
    # liveness and the page itself carry no memory
    assert httpx.get(f"{server.url}/v1/health").status_code == 200
    assert httpx.get(f"{server.url}/").status_code == 200


def test_a_server_without_a_token_refuses_writes(
    running: Callable[..., Running], store: Path
) -> None:
    server = running(store, settings(token=None))
    response = post(server)
    assert response.status_code == 403
    assert "--no-auth" in response.json()["detail"]


def test_no_auth_opens_writes(running: Callable[..., Running], store: Path) -> None:
    server = running(store, settings(token=None, no_auth=True))
    assert post(server).status_code == 200


@pytest.mark.parametrize(
    ("changes", "field"),
    [
        ({"token": None, "token_reads": True}, "--token-reads"),
        ({"no_auth": True}, "--no-auth"),
        ({"token": "  "}, "--token-env"),
        ({"max_body": 10}, "--max-body"),
    ],
)
def test_contradicting_settings_are_refused(changes: dict[str, object], field: str) -> None:
    with pytest.raises(EggError) as caught:
        ServeSettings(**{"token": TOKEN, **changes}).check()  # type: ignore[arg-type]
    assert caught.value.field == field


def test_a_declared_body_over_the_limit_is_413(
    running: Callable[..., Running], store: Path
) -> None:
    server = running(store, settings(max_body=4096))
    response = httpx.post(
        f"{server.url}/v1/events",
        content=b"[" + b" " * 5000 + b"]",
        headers={"Authorization": f"Bearer {TOKEN}"},
    )
    assert response.status_code == 413


def test_a_streamed_body_over_the_limit_is_413(
    running: Callable[..., Running], store: Path
) -> None:
    server = running(store, settings(max_body=4096))

    def chunks() -> Iterator[bytes]:
        for _ in range(100):
            yield b" " * 1000

    response = httpx.post(
        f"{server.url}/v1/events",
        content=chunks(),
        headers={"Authorization": f"Bearer {TOKEN}"},
    )
    assert response.status_code == 413
    assert httpx.get(f"{server.url}/v1/health").status_code == 200


def test_a_client_that_leaves_mid_body_does_not_hurt_the_server(
    running: Callable[..., Running], store: Path
) -> None:
    server = running(store)
    port = int(server.url.rsplit(":", 1)[1])
    for _ in range(20):
        with socket.create_connection(("127.0.0.1", port)) as sock:
            sock.sendall(
                b"POST /v1/events HTTP/1.1\r\nHost: x\r\nContent-Length: 100000\r\n"
                b"Authorization: Bearer " + TOKEN.encode() + b'\r\n\r\n[{"batch": '
            )
    assert httpx.get(f"{server.url}/v1/summary").json()["events"] == 30


def test_a_client_over_the_rate_gets_429_with_retry_after(
    running: Callable[..., Running], store: Path
) -> None:
    server = running(store, settings(rate=0.1, burst=5))
    with httpx.Client() as client:
        codes = [client.get(f"{server.url}/v1/health").status_code for _ in range(8)]
        assert codes[:5] == [200] * 5
        assert 429 in codes[5:]
        refused = client.get(f"{server.url}/v1/health")
        assert refused.status_code == 429
        assert int(refused.headers["retry-after"]) >= 1

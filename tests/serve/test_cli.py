"""``egg serve`` as a user runs it: a subprocess that listens, answers, and stops on SIGTERM."""

from __future__ import annotations

import os
import re
import signal
import subprocess
import sys
from pathlib import Path

import httpx

from eggraph.store import Store

EGG = str(Path(sys.executable).parent / "egg")


def test_egg_serve_refuses_contradicting_flags_in_one_line(store: Path) -> None:
    env = {k: v for k, v in os.environ.items() if k != "EGG_TOKEN"}
    result = subprocess.run(
        [EGG, "serve", str(store), "--token-reads"],
        capture_output=True,
        text=True,
        env=env,
        check=False,
    )
    assert result.returncode == 2
    assert result.stderr.strip() == "egg: --token-reads: --token-reads needs a token (--token-env)"


def test_egg_serve_serves_until_sigterm_and_closes_the_store(store: Path) -> None:
    env = {**os.environ, "MY_TOKEN": "s3cret"}
    server = subprocess.Popen(
        [EGG, "serve", str(store), "--port", "0", "--token-env", "MY_TOKEN"],
        stderr=subprocess.PIPE,
        text=True,
        env=env,
    )
    try:
        assert server.stderr is not None
        url = None
        for line in server.stderr:
            found = re.search(r"running on (http://127\.0\.0\.1:\d+)", line)
            if found:
                url = found.group(1)
                break
        assert url is not None
        assert httpx.get(f"{url}/v1/health").json()["engine"] == "sqlite"
        assert httpx.post(f"{url}/v1/events", json={}).status_code == 401
        authorized = httpx.post(
            f"{url}/v1/events", json={}, headers={"Authorization": "Bearer s3cret"}
        )
        assert authorized.status_code == 422
    finally:
        server.send_signal(signal.SIGTERM)
        server.communicate(timeout=30)
    # uvicorn shuts down, then ends the process with the signal it caught
    assert server.returncode in (0, -signal.SIGTERM)
    with Store.open(store, create=False) as opened:
        assert opened.integrity_problems() == []


def test_egg_serve_warns_loudly_without_auth(store: Path) -> None:
    server = subprocess.Popen(
        [EGG, "serve", str(store), "--port", "0", "--no-auth"], stderr=subprocess.PIPE, text=True
    )
    try:
        assert server.stderr is not None
        warned = False
        for line in server.stderr:
            warned = warned or "ANYONE WHO CAN REACH" in line
            if "running on" in line:
                break
        assert warned
    finally:
        server.send_signal(signal.SIGTERM)
        server.communicate(timeout=30)

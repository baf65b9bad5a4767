"""A throwaway PostgreSQL server for the store's tests, and small observation records.

The server is started once per session on 127.0.0.1 (initdb into a temp folder as the
``postgres`` user when run as root, trust authentication, a free port) and stopped at the end.
In CI (``CI=true``) a missing server fails the tests that need one; elsewhere they skip with the
reason.
"""

from __future__ import annotations

import os
import shutil
import socket
import subprocess
import tempfile
import uuid
from collections.abc import Iterator
from pathlib import Path

import pytest

PG_BIN = Path("/usr/lib/postgresql/15/bin")


def _tool(name: str) -> str | None:
    found = shutil.which(name)
    if found:
        return found
    candidates = sorted(Path("/usr/lib/postgresql").glob(f"*/bin/{name}"))
    return str(candidates[-1]) if candidates else None


def _free_port() -> int:
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return int(sock.getsockname()[1])


def _unavailable(reason: str) -> None:
    if os.environ.get("CI", "").lower() == "true":
        pytest.fail(f"PostgreSQL is required in CI: {reason}")
    pytest.skip(f"no PostgreSQL server: {reason}")


@pytest.fixture(scope="session")
def pg_server() -> Iterator[str]:
    """Yield the URL of a running throwaway server's ``postgres`` database."""
    try:
        import psycopg  # noqa: F401
    except ImportError:
        _unavailable("psycopg is not installed (pip install 'psycopg[binary]')")
    initdb, pg_ctl = _tool("initdb"), _tool("pg_ctl")
    if initdb is None or pg_ctl is None:
        _unavailable("initdb/pg_ctl not found (apt-get install postgresql)")
    assert initdb is not None and pg_ctl is not None
    root = Path(tempfile.mkdtemp(prefix="egg-pg-"))
    data = root / "data"
    as_root = os.geteuid() == 0

    def run(*argv: str) -> subprocess.CompletedProcess[str]:
        command = list(argv)
        if as_root:
            command = ["su", "postgres", "-c", " ".join(f"'{a}'" for a in argv)]
        return subprocess.run(command, capture_output=True, text=True, timeout=120, check=False)

    if as_root:
        shutil.chown(root, "postgres")
    made = run(initdb, "-D", str(data), "-A", "trust", "-U", "egg")
    if made.returncode != 0:
        shutil.rmtree(root, ignore_errors=True)
        _unavailable(f"initdb failed: {made.stderr.strip()[-300:]}")
    port = _free_port()
    options = f"-p {port} -k {root} -c listen_addresses=127.0.0.1 -c fsync=off"
    started = run(pg_ctl, "-D", str(data), "-o", options, "-l", str(root / "log"), "-w", "start")
    if started.returncode != 0:
        shutil.rmtree(root, ignore_errors=True)
        _unavailable(f"pg_ctl start failed: {started.stderr.strip()[-300:]}")
    try:
        yield f"postgresql://egg@127.0.0.1:{port}/postgres"
    finally:
        run(pg_ctl, "-D", str(data), "-m", "immediate", "stop")
        shutil.rmtree(root, ignore_errors=True)


@pytest.fixture
def pg_url(pg_server: str) -> str:
    """Return the URL of a fresh, empty database on the throwaway server."""
    import psycopg

    name = f"egg_{uuid.uuid4().hex[:12]}"
    with psycopg.connect(pg_server, autocommit=True) as conn:
        conn.execute(f'CREATE DATABASE "{name}"')
    return pg_server.rsplit("/", 1)[0] + "/" + name

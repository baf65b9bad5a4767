"""The two engines behind a store: SQLite (embedded, one file) and PostgreSQL (a fleet's server).

Both speak the same SQL, written with ``?`` placeholders (PostgreSQL's driver gets ``%s``);
what differs — connecting, locking appends, checking integrity — is each engine's method.
``open_engine`` picks one by the location: a ``postgresql://`` (or ``postgres://``) URL, else a
file path. psycopg is imported only when a PostgreSQL store is opened.
"""

from __future__ import annotations

import sqlite3
from collections.abc import Iterable, Iterator, Sequence
from contextlib import contextmanager
from pathlib import Path
from typing import Any, Protocol

from eggraph.errors import StoreError

Row = tuple[Any, ...]


class Engine(Protocol):
    """A connection to one store's database."""

    kind: str
    location: str

    def query(self, sql: str, params: Sequence[Any] = ()) -> list[Row]:
        """Return every row of ``sql``."""
        ...

    def rows(self, sql: str, params: Sequence[Any] = ()) -> Iterator[Row]:
        """Yield the rows of ``sql`` one by one (a load reads 10^6 without holding them all)."""
        ...

    def execute(self, sql: str, params: Sequence[Any] = ()) -> None:
        """Run one statement."""
        ...

    def executemany(self, sql: str, rows: Iterable[Sequence[Any]]) -> None:
        """Run one statement per row."""
        ...

    def transaction(self) -> Any:
        """Return a context manager: one transaction holding the store's append lock."""
        ...

    def integrity_problems(self) -> list[str]:
        """Return what the engine's own integrity check finds wrong (empty: clean)."""
        ...

    def has_table(self, name: str) -> bool:
        """Return whether the database has a table called ``name``."""
        ...

    def close(self) -> None:
        """Close the connection."""
        ...


def is_url(location: str | Path) -> bool:
    """Return whether ``location`` names a PostgreSQL server rather than a SQLite file."""
    return str(location).startswith(("postgresql://", "postgres://"))


SQLITE_HEADER = b"SQLite format 3\x00"


def is_store(location: str | Path) -> bool:
    """Return whether ``location`` is a memory store (a PostgreSQL URL or a SQLite file), not
    a graph file: what lets every command take either."""
    if is_url(location):
        return True
    try:
        with Path(location).open("rb") as handle:
            return handle.read(16) == SQLITE_HEADER
    except OSError:
        return False


def open_engine(location: str | Path, *, create: bool) -> Engine:
    """Connect to the store at ``location``; ``create`` allows making a new SQLite file."""
    if is_url(location):
        return PostgresEngine(str(location))
    path = Path(location)
    if not create and not path.exists():
        raise StoreError("no such store", file=path)
    return SQLiteEngine(path)


class SQLiteEngine:
    """An embedded store: one file, write-ahead log, foreign keys on, full sync on commit.

    ``synchronous=FULL`` makes a returned commit survive a power cut, not only a killed process;
    appends are batched in transactions, so it costs one sync per batch.
    """

    kind = "sqlite"

    def __init__(self, path: Path) -> None:
        self.location = str(path)
        try:
            path.parent.mkdir(parents=True, exist_ok=True)
            self._db = sqlite3.connect(path, isolation_level=None, timeout=30.0)
            self._db.execute("PRAGMA journal_mode=WAL")
            self._db.execute("PRAGMA foreign_keys=ON")
            self._db.execute("PRAGMA synchronous=FULL")
        except (sqlite3.Error, OSError) as err:
            raise StoreError(f"cannot open: {err}", file=path) from err

    def query(self, sql: str, params: Sequence[Any] = ()) -> list[Row]:
        with self._errors():
            return self._db.execute(sql, params).fetchall()

    def rows(self, sql: str, params: Sequence[Any] = ()) -> Iterator[Row]:
        with self._errors():
            yield from self._db.execute(sql, params)

    def execute(self, sql: str, params: Sequence[Any] = ()) -> None:
        with self._errors():
            self._db.execute(sql, params)

    def executemany(self, sql: str, rows: Iterable[Sequence[Any]]) -> None:
        with self._errors():
            self._db.executemany(sql, rows)

    @contextmanager
    def transaction(self) -> Iterator[None]:
        # IMMEDIATE takes the write lock at once: a second writer waits (busy timeout) instead
        # of failing at its first write after reading a state that is no longer the latest.
        self.execute("BEGIN IMMEDIATE")
        try:
            yield
        except BaseException:
            self._db.rollback()
            raise
        self.execute("COMMIT")

    def integrity_problems(self) -> list[str]:
        found = [str(r[0]) for r in self.query("PRAGMA integrity_check")]
        found = [f for f in found if f != "ok"]
        found += [f"foreign key: {r}" for r in self.query("PRAGMA foreign_key_check")]
        return found

    def has_table(self, name: str) -> bool:
        return bool(
            self.query("SELECT 1 FROM sqlite_master WHERE type = 'table' AND name = ?", (name,))
        )

    def close(self) -> None:
        self._db.close()

    @contextmanager
    def _errors(self) -> Iterator[None]:
        try:
            yield
        except sqlite3.Error as err:
            raise StoreError(f"SQLite: {err}", file=self.location) from err


APPEND_LOCK = 0x6567670
"""PostgreSQL advisory lock key that serializes appends (writers of a fleet take turns)."""


class PostgresEngine:
    """A store on a PostgreSQL server (psycopg 3); appends hold a transaction-level lock."""

    kind = "postgresql"

    def __init__(self, url: str) -> None:
        self.location = _redacted(url)
        try:
            import psycopg
        except ImportError as err:
            raise StoreError(
                "PostgreSQL stores need psycopg: pip install 'psycopg[binary]'", file=self.location
            ) from err
        self._psycopg = psycopg
        try:
            self._db = psycopg.connect(url, autocommit=True)
        except psycopg.Error as err:
            raise StoreError(f"cannot connect: {_first_line(err)}", file=self.location) from err

    def query(self, sql: str, params: Sequence[Any] = ()) -> list[Row]:
        with self._errors(), self._db.cursor() as cur:
            cur.execute(_pg(sql), params)
            return cur.fetchall()

    def rows(self, sql: str, params: Sequence[Any] = ()) -> Iterator[Row]:
        with self._errors(), self._db.cursor() as cur:
            cur.execute(_pg(sql), params)
            yield from cur

    def execute(self, sql: str, params: Sequence[Any] = ()) -> None:
        with self._errors():
            self._db.execute(_pg(sql), params)

    def executemany(self, sql: str, rows: Iterable[Sequence[Any]]) -> None:
        with self._errors(), self._db.cursor() as cur:
            cur.executemany(_pg(sql), list(rows))

    @contextmanager
    def transaction(self) -> Iterator[None]:
        with self._errors(), self._db.transaction():
            self._db.execute("SELECT pg_advisory_xact_lock(%s)", (APPEND_LOCK,))
            yield

    def integrity_problems(self) -> list[str]:
        # The server checks keys and constraints at every write and has no cheap page check
        # built in (amcheck is an extension); the store's own checks follow.
        return []

    def has_table(self, name: str) -> bool:
        return self.query("SELECT to_regclass(?)", (name,))[0][0] is not None

    def close(self) -> None:
        self._db.close()

    @contextmanager
    def _errors(self) -> Iterator[None]:
        try:
            yield
        except self._psycopg.Error as err:
            raise StoreError(f"PostgreSQL: {_first_line(err)}", file=self.location) from err


def _pg(sql: str) -> str:
    return sql.replace("?", "%s")


def _first_line(err: Exception) -> str:
    return str(err).strip().splitlines()[0] if str(err).strip() else type(err).__name__


def _redacted(url: str) -> str:
    """Return ``url`` without its password, for messages."""
    head, sep, tail = url.partition("@")
    if not sep or ":" not in head.split("//", 1)[-1]:
        return url
    scheme, _, user = head.partition("//")
    return f"{scheme}//{user.split(':', 1)[0]}:***@{tail}"

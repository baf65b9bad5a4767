"""``MemoryHost``: the one memory a server answers from, and the one thread that touches it.

Answering and ingest must not race: an append folds events into the graph's indexes in place
while a question walks them. Rather than a lock that every handler must remember to take, the
host owns a single worker thread and every read or write of the memory runs on it, one after
another, so they are serialized by construction. The thread also owns the store's connection
(SQLite's is bound to the thread that opened it). Python runs one thread of bytecode at a time
anyway, so more threads over one graph would add contention, not throughput.

A graph file is served read-only: it has no transaction log, so an acknowledged append could not
survive a restart; writes are refused with ``ReadOnlyError`` (the API's 405) and a store is named as
the way to accept them.
"""

from __future__ import annotations

import asyncio
from collections.abc import Callable, Mapping, Sequence
from concurrent.futures import ThreadPoolExecutor
from typing import Any, TypeVar

from eggraph.errors import DatasetError, EggError
from eggraph.graph import EventGroundingGraph
from eggraph.ingest.observe import EventObservation
from eggraph.ingest.records import parse_record
from eggraph.reason.memory import Memory
from eggraph.reason.registry import require_reasoner

T = TypeVar("T")


class ReadOnlyError(EggError):
    """A write to a memory served from a graph file."""


class BadRecordError(EggError):
    """An event record of a POST that does not match the schema.

    ``index`` is the record's place in the batch, ``field`` the dotted key path inside it.
    """

    def __init__(self, message: str, *, index: int, field: str | None = None) -> None:
        self.index = index
        super().__init__(message, field=field)


class MemoryHost:
    """The served memory: a ``StoredMemory`` (writable) or a ``Memory`` over a graph file.

    Args:
        location: a SQLite file, a ``postgresql://`` URL or a graph file (native or reference).
        reasoner: the reasoner questions use unless they name another of ``reasoners``.
        reasoners: the names a question may choose (``?reasoner=``); the default is added.
        timezone: the timezone of a reference graph file's wall-clock times.
        on_events: called on the worker thread with the ids of the events each append added.
    """

    def __init__(
        self,
        location: str,
        *,
        reasoner: str = "offline",
        reasoners: Sequence[str] = ("offline",),
        timezone: str = "UTC",
        on_events: Callable[[list[int]], None] | None = None,
    ) -> None:
        for name in (reasoner, *reasoners):
            require_reasoner(name)
        self.location = location
        self.reasoner = reasoner
        self.reasoners = tuple(dict.fromkeys((reasoner, *reasoners)))
        self.on_events = on_events
        self._executor = ThreadPoolExecutor(max_workers=1, thread_name_prefix="egg-memory")
        self._memories: dict[str, Memory] = {}
        self._closed = False
        self.memory: Memory = self._executor.submit(self._open, location, timezone).result()
        self.read_only = not hasattr(self.memory, "observe_many")

    def _open(self, location: str, timezone: str) -> Memory:
        from eggraph.cli.common import is_store

        if is_store(location):
            memory: Memory = Memory.open(location, create=False, reasoner=self.reasoner)
        else:
            from eggraph.formats import load

            memory = Memory(load(location, timezone=timezone), reasoner=self.reasoner)
        self._memories[self.reasoner] = memory
        return memory

    @property
    def graph(self) -> EventGroundingGraph:
        """Return the served graph (read it only on the worker thread, through ``call``)."""
        return self.memory.graph

    @property
    def engine(self) -> str:
        """Return what holds the memory: "sqlite", "postgresql" or "graph file"."""
        store = getattr(self.memory, "store", None)
        return str(store.engine.kind) if store is not None else "graph file"

    async def call(self, fn: Callable[..., T], *args: Any) -> T:
        """Run ``fn(*args)`` on the memory's thread and return its result, without blocking the loop."""
        loop = asyncio.get_running_loop()
        return await loop.run_in_executor(self._executor, fn, *args)

    def run(self, fn: Callable[..., T], *args: Any) -> T:
        """Run ``fn(*args)`` on the memory's thread from outside the event loop (startup, tests)."""
        return self._executor.submit(fn, *args).result()

    def memory_for(self, reasoner: str | None) -> Memory:
        """Return the memory answering with ``reasoner`` (one per name, sharing the one graph).

        Runs on the worker thread: a reasoner's engine is made on first use.
        """
        name = reasoner or self.reasoner
        if name not in self.reasoners:
            raise EggError(
                f"reasoner {name!r} is not served; expected one of {', '.join(self.reasoners)}",
                field="reasoner",
            )
        memory = self._memories.get(name)
        if memory is None:
            memory = Memory(self.graph, reasoner=name)
            self._memories[name] = memory
        return memory

    def observe(self, records: Sequence[Mapping[str, Any]], robot: str | None) -> list[int]:
        """Append ``records`` in one transaction (all or none); return the new events' ids.

        Every record is checked before anything is written, so a bad one rejects the batch
        with its index and key path (``objects.mug_0.first_position``). Runs on the worker thread.
        """
        if self.read_only:
            raise ReadOnlyError(
                "this server answers from a graph file, which is read-only; serve a memory "
                "store (egg build DATASET --store memory.db, then egg serve memory.db) to "
                "accept events"
            )
        observations = [_parse(i, record) for i, record in enumerate(records)]
        added = self.memory.observe_many(observations, robot=robot)  # type: ignore[attr-defined]
        if added and self.on_events is not None:
            self.on_events(added)
        return list(added)

    def close(self) -> None:
        """Close the store (on its own thread) and stop the worker; again, do nothing."""
        if self._closed:
            return
        self._closed = True
        closer = getattr(self.memory, "close", None)
        if closer is not None:
            self._executor.submit(closer).result()
        self._executor.shutdown(wait=True)


def _parse(index: int, record: Mapping[str, Any]) -> EventObservation:
    """Return the observation of the ``index``-th record; raise ``BadRecordError`` with its path."""
    if not isinstance(record, Mapping):
        kind = type(record).__name__
        raise BadRecordError(f"expected an event record (a JSON object), got {kind}", index=index)
    try:
        return parse_record(record)
    except DatasetError as err:
        raise BadRecordError(err.message, index=index, field=err.field) from None
    except UnicodeError:  # a lone surrogate ("\ud800") in a string: JSON allows it, UTF-8 not
        raise BadRecordError("a string that is not valid Unicode", index=index) from None
    except RecursionError:
        raise BadRecordError("nested too deeply", index=index) from None

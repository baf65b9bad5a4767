"""``MemoryHost``: the one memory a server answers from, and the one thread that touches it.

Answering and ingest must not race: an append folds events into the graph's indexes in place
while a question walks them. Rather than a lock that every handler must remember to take, the
host owns a single worker thread and every read or write of the memory runs on it, one after
another, so they are serialized by construction. The thread also owns the store's connection
(SQLite's is bound to the thread that opened it). Python runs one thread of bytecode at a time
anyway, so more threads over one graph would add contention, not throughput.

Queued writes go before queued reads. An append is cheap, but the first question after any
change pays for the reasoner's view of the new graph (the offline reasoner re-indexes the whole
vocabulary: about 1.5 s at 10^5 events), so appends that wait together should be applied
together and paid for once, not interleaved with questions and paid for each. A read still sees
every write acknowledged before it was asked; after ``WRITE_STREAK`` writes in a row one read
goes, so a flood of appends cannot starve questions.

A graph file is served read-only: it has no transaction log, so an acknowledged append could not
survive a restart; writes are refused with ``ReadOnlyError`` (the API's 405) and a store is named as
the way to accept them.
"""

from __future__ import annotations

import asyncio
import threading
from collections import deque
from collections.abc import Callable, Mapping, Sequence
from concurrent.futures import Future
from typing import Any, TypeVar

from eggraph.errors import DatasetError, EggError
from eggraph.graph import EventGroundingGraph
from eggraph.ingest.observe import EventObservation
from eggraph.ingest.records import parse_record
from eggraph.reason.memory import Memory
from eggraph.reason.registry import require_reasoner

T = TypeVar("T")

WRITE_STREAK = 64
"""Writes the memory's thread runs in a row while reads wait, before it lets one read go."""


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
        self.reasoner = reasoner
        self.reasoners = tuple(dict.fromkeys((reasoner, *reasoners)))
        self.on_events = on_events
        self._worker = _Worker()
        self._memories: dict[str, Memory] = {}
        self._closed = False
        self.memory: Memory = self._worker.submit(self._open, (location, timezone)).result()
        self.read_only = not hasattr(self.memory, "observe_many")

    def _open(self, location: str, timezone: str) -> Memory:
        from eggraph.store import is_store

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

    async def call(self, fn: Callable[..., T], *args: Any, write: bool = False) -> T:
        """Run ``fn(*args)`` on the memory's thread and return its result, without blocking the loop.

        ``write`` queues it with the writes, which go first (see the module docstring).
        """
        return await asyncio.wrap_future(self._worker.submit(fn, args, write=write))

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
            self._worker.submit(closer, ()).result()
        self._worker.stop()


class _Worker:
    """One thread running submitted calls in turn: queued writes first, then reads."""

    def __init__(self) -> None:
        self._ready = threading.Condition()
        self._writes: deque[tuple[Future[Any], Callable[..., Any], tuple[Any, ...]]] = deque()
        self._reads: deque[tuple[Future[Any], Callable[..., Any], tuple[Any, ...]]] = deque()
        self._stopping = False
        self._thread = threading.Thread(target=self._run, name="egg-memory", daemon=True)
        self._thread.start()

    def submit(
        self, fn: Callable[..., T], args: tuple[Any, ...], *, write: bool = False
    ) -> Future[T]:
        """Queue ``fn(*args)``; return the future of its result."""
        future: Future[T] = Future()
        with self._ready:
            if self._stopping:
                raise RuntimeError("the memory's thread has stopped")
            (self._writes if write else self._reads).append((future, fn, args))
            self._ready.notify()
        return future

    def stop(self) -> None:
        """Run what is queued, then end the thread."""
        with self._ready:
            self._stopping = True
            self._ready.notify()
        self._thread.join()

    def _run(self) -> None:
        streak = 0
        while True:
            with self._ready:
                while not self._writes and not self._reads and not self._stopping:
                    self._ready.wait()
                if self._writes and (streak < WRITE_STREAK or not self._reads):
                    future, fn, args = self._writes.popleft()
                    streak += 1
                elif self._reads:
                    future, fn, args = self._reads.popleft()
                    streak = 0
                else:
                    return
            if not future.set_running_or_notify_cancel():
                continue
            try:
                future.set_result(fn(*args))
            except BaseException as err:
                future.set_exception(err)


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

"""``StoredMemory``: a ``Memory`` over a store that keeps growing while it answers.

``Memory.open(path_or_url)`` loads the store's graph once; ``observe(record)`` appends one event
— its room, objects, positions, states and roles — in one transaction, through the same fold
the builder uses, and the graph's indexes take it in place (O(log n) for the event, no rebuild),
so the next answer sees it. ``observe_many`` does the same for a batch in one transaction, for
throughput. Each event's source (robot, dataset, key) is recorded with it: observing the same
source again adds nothing, which is what makes re-running an interrupted ingest safe.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

from eggraph.ingest.observe import EventObservation
from eggraph.ingest.online import Ingestor, batches, dataset_observations
from eggraph.ingest.records import parse_record
from eggraph.ingest.report import BuildReport
from eggraph.progress import counting_bar
from eggraph.reason.memory import Memory
from eggraph.store.collection import fewer_collections
from eggraph.store.store import Source, Store

Record = str | Mapping[str, Any] | EventObservation
"""One observation: a line of ``observations.jsonl``, its parsed object, or a measured event."""

DEFAULT_ROBOT = "robot"
DEFAULT_DATASET = "online"
BATCH = 2000
"""Events per transaction when ingesting a dataset: a commit (and sync) per batch."""


class StoredMemory(Memory):
    """A ``Memory`` whose graph lives in a store and grows with ``observe``.

    Args:
        store: the open store (closed with the memory).
        robot: the robot id given to events observed without one.
        dataset: the dataset name of their sources.
        reid, captioner: how observations become objects and captions (as ``egg build``).
        **kwargs: ``Memory``'s (reasoner, planner, answerer, options).
    """

    def __init__(
        self,
        store: Store,
        *,
        robot: str = DEFAULT_ROBOT,
        dataset: str = DEFAULT_DATASET,
        reid: str = "name",
        captioner: str = "offline",
        **kwargs: Any,
    ) -> None:
        graph = store.load()
        super().__init__(graph, **kwargs)
        self.store = store
        self.robot = robot
        self.dataset = dataset
        self._ingestor = Ingestor(graph, reid=reid, captioner=captioner)

    def close(self) -> None:
        """Close the store."""
        self.store.close()

    def __enter__(self) -> StoredMemory:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def observe(self, record: Record, *, robot: str | None = None) -> int | None:
        """Append one event in one transaction; return its id, or None if already stored."""
        added = self.observe_many([record], robot=robot)
        return added[0] if added else None

    def observe_many(
        self,
        records: Iterable[Record],
        *,
        robot: str | None = None,
        dataset: str | None = None,
        report: BuildReport | None = None,
    ) -> list[int]:
        """Append a batch of events in one transaction; return the ids of those that were new.

        A bad record raises ``DatasetError`` before anything is written.
        """
        observations = [r if isinstance(r, EventObservation) else parse_record(r) for r in records]
        robot = robot or self.robot
        dataset = dataset or self.dataset
        report = report or BuildReport(self.graph, Path(dataset), self._ingestor.reid_name)
        try:
            with self.store.transaction():
                keys = [o.key for o in observations]
                known = self.store.known_sources_among(robot, dataset, keys)
                fresh = _unique([o for o in observations if o.key not in known])
                report.events_already += len(observations) - len(fresh)
                added = self._ingestor.add(fresh, robot, report)
                sources = [(Source(robot, dataset, o.key, o.digest), e.id) for o, e in added]
                self.store.write(sources, changed_objects=self._ingestor.changed_objects)
        except BaseException:
            self._ingestor.forget()  # the graph was reloaded from the store
            raise
        return [e.id for _, e in added]

    @fewer_collections()
    def ingest_dataset(
        self,
        dataset: str | Path,
        *,
        robot: str | None = None,
        name: str | None = None,
        camera: Path | None = None,
        batch: int = BATCH,
        progress: bool = True,
        workers: int | None = None,
        on_batch: Callable[[int], None] | None = None,
    ) -> BuildReport:
        """Append the events of a dataset folder the store lacks, ``batch`` per transaction.

        The sources are (``robot``, ``name`` — default the folder's name —, the event's key).
        A new store takes the dataset's scene timezone.
        """
        import time

        began = time.perf_counter()
        root = Path(dataset)
        robot = robot or self.robot
        name = name or root.resolve().name
        report = BuildReport(self.graph, root, self._ingestor.reid_name)
        known = self.store.known_sources(robot, name)
        observations, layout = dataset_observations(
            root,
            report,
            known=known.__contains__,
            camera=camera,
            progress=progress,
            workers=workers,
        )
        zone = layout.timezone()
        if zone and not self.graph.events and self.graph.timezone != zone:
            self.graph.timezone = zone
        self._ingestor.captions = layout.captions()
        bar = counting_bar("storing events", progress)
        with bar:
            task = bar.add_task("events", total=len(observations))
            for chunk in batches(observations, batch):
                added = self.observe_many(chunk, robot=robot, dataset=name, report=report)
                bar.advance(task, len(chunk))
                if on_batch is not None:
                    on_batch(len(added))
        report.seconds = time.perf_counter() - began
        return report


def _unique(observations: Sequence[EventObservation]) -> list[EventObservation]:
    """Return ``observations`` without repeated keys (the first of each is kept)."""
    seen: set[str] = set()
    out = []
    for o in observations:
        if o.key not in seen:
            seen.add(o.key)
            out.append(o)
    return out


def open_memory(location: str | Path, *, create: bool = True, **kwargs: Any) -> StoredMemory:
    """Return the memory of the store at a SQLite path or a ``postgresql://`` URL."""
    store = Store.open(location, create=create)
    try:
        return StoredMemory(store, **kwargs)
    except BaseException:
        store.close()
        raise

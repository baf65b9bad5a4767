"""Ingesting into a live graph: measured events in, new event nodes out, a batch at a time.

``build_graph`` folds a whole dataset into a graph once; a memory that keeps growing while it
answers needs the same fold one event or one batch at a time, with the events' sources known so
that a store can refuse what it already holds. ``Ingestor`` is that fold (the builder's
assembler, §V-A, run per batch and finished per batch: rooms move to the mean of every pose
seen so far, new objects get their captions); ``dataset_observations`` reads what a dataset
holds that a store does not, measuring only those events.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from itertools import islice
from pathlib import Path

from eggraph.graph import ROBOT, EventGroundingGraph, EventNode
from eggraph.ingest.builder import (
    _Assembler,
    _camera,
    _observe_all,
    _pending,
    _relative,
    dataset_sources,
)
from eggraph.ingest.layout import Layout
from eggraph.ingest.observe import EventObservation
from eggraph.ingest.records import read_records
from eggraph.ingest.report import BuildReport, Skipped
from eggraph.perception.captioning import Captioners, get_captioners
from eggraph.perception.reid import ReIdentifier, get_reid


class Ingestor:
    """Folds batches of measured events into ``graph``, marking each event with its robot."""

    def __init__(
        self,
        graph: EventGroundingGraph,
        *,
        reid: str | ReIdentifier = "name",
        captioner: str | Captioners = "offline",
        captions: Mapping[str, str] | None = None,
    ) -> None:
        self.graph = graph
        self.reid_name = reid if isinstance(reid, str) else type(reid).__name__
        self.identifier = get_reid(reid) if isinstance(reid, str) else reid
        self.captioners = get_captioners(captioner) if isinstance(captioner, str) else captioner
        self.captions = dict(captions or {})
        self._assembler: _Assembler | None = None
        self.changed_objects: set[int] = set()
        self._sizes = self._graph_sizes()

    def add(
        self, observations: Sequence[EventObservation], robot: str, report: BuildReport
    ) -> list[tuple[EventObservation, EventNode]]:
        """Add ``observations`` in time order; return each with its event node, in that order.

        ``changed_objects`` then holds the ids of the objects whose records the batch changed.
        """
        assembler = self._assembler_for(report)
        added: list[tuple[EventObservation, EventNode]] = []
        for observation in sorted(observations, key=lambda o: (o.start, o.key)):
            assembler.add(observation)
            event = next(reversed(self.graph.events.values()))
            event.attributes[ROBOT] = robot
            added.append((observation, event))
        self.changed_objects = assembler.finish()
        self._sizes = self._graph_sizes()
        return added

    def forget(self) -> None:
        """Read the graph afresh at the next batch (after a failed batch was rolled back)."""
        self._assembler = None

    def _assembler_for(self, report: BuildReport) -> _Assembler:
        """Return the assembler of the last batch, or a new one if the graph changed meanwhile.

        An assembler reads every object once when made (re-identification tracks, open room
        and support edges, furniture): made per batch, that was O(objects) for each batch, ten
        times a 10^4-event store's append cost in a 10^6-event store with 10^5 objects. Records
        added by anyone else (a fleet writer's catch-up, a hand edit) change the graph's sizes,
        and then a new assembler reads them.
        """
        if self._assembler is None or self._sizes != self._graph_sizes():
            self._assembler = _Assembler(
                self.graph, self.identifier, self.captioners, self.captions, report
            )
        self._assembler.report = report
        self._assembler.captions = self.captions
        return self._assembler

    def _graph_sizes(self) -> tuple[int, ...]:
        graph = self.graph
        return (
            len(graph.rooms),
            len(graph.objects),
            len(graph.events),
            len(graph.spatial_edges),
            len(graph.event_edges),
        )


def dataset_observations(
    dataset: Path,
    report: BuildReport,
    *,
    known: Callable[[str], bool],
    camera: Path | None = None,
    progress: bool = True,
    workers: int | None = None,
) -> tuple[list[EventObservation], Layout]:
    """Return the dataset's events whose key is not ``known`` (time-sorted), and its layout.

    EGG-layout events are measured only when new; records are parsed and filtered. Skipped
    events and the count already known go into ``report``.
    """
    layout, records = dataset_sources(dataset)
    if layout.batches:
        intrinsics = _camera(camera, dataset)
        paths = _pending(layout.batches, {}, report)
        fresh = [p for p in paths if not known(_relative(p, dataset))]
        report.events_already += len(paths) - len(fresh)
        observations = _observe_all(fresh, dataset, intrinsics, report, progress, workers)
    else:
        observations, bad, _ = read_records(records, ())
        report.skipped.extend(Skipped(item, reason) for item, reason in bad)
        total = len(observations)
        observations = [o for o in observations if not known(o.key)]
        report.events_already += total - len(observations)
    observations.sort(key=lambda o: (o.start, o.key))
    return observations, layout


def batches(items: Sequence[EventObservation], size: int) -> list[list[EventObservation]]:
    """Return ``items`` cut into consecutive batches of at most ``size``."""
    it = iter(items)
    return list(iter(lambda: list(islice(it, size)), []))

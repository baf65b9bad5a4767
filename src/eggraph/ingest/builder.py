"""The EGG builder: measured events → rooms, objects, events and their edges (§III, §IV-A, §V-A).

``build_graph`` measures every event of a dataset (``observe``), sorts them by time and folds
them into a graph, new or given (``--append``):

- an event node n^E_T with T from its first and last frame timestamps, the observation poses
  p_T and their mean camera position, the summary s_T, and the location room (§IV-A);
- per involved object, chosen by re-identification, the position at the first and last frame
  appended to its history V^i — views of an object that has not moved are fused, so partial
  views (cut by the image border, seen from one side) are completed by the others — and an
  event edge carrying its role d^i_T;
- a room node per labelled location, at the mean camera position of the observations made there;
- room → object inclusion edges e^S with intervals: an object is in a room from when it is
  observed there until it is observed elsewhere (the open edge is closed then);
- after the last event, a caption for each new object from its views (the object captioner).

What was ingested is recorded in ``graph.attributes["ingested"]`` (event YAML digest → key), so
appending the same dataset again adds only what is new. Re-identification state (each object's
merged appearance) lives in ``object.attributes["appearance"]`` for the same reason.
"""

from __future__ import annotations

import hashlib
import math
import os
import threading
import time
from bisect import bisect_left
from collections.abc import Mapping
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import cv2
import numpy as np
import numpy.typing as npt

from eggraph.errors import DatasetError, EggError, LookupFailed
from eggraph.graph import (
    EventGroundingGraph,
    ObjectNode,
    PositionSample,
    RoomNode,
    SpatialEdge,
    Vec3,
)
from eggraph.ingest.layout import CAMERA_FILE, FrameOdometry, Layout, discover, parse_odometry
from eggraph.ingest.observe import EventObservation, Sighting, observe_event
from eggraph.ingest.records import RECORDS_FILE, read_records
from eggraph.ingest.report import BuildReport, SightingRecord, Skipped
from eggraph.ingest.support import SupportTracker, place_from_roles, place_kind, resting_place
from eggraph.perception.appearance import Appearance
from eggraph.perception.camera import CameraIntrinsics, load_camera
from eggraph.perception.captioning import (
    Captioners,
    EventCaptionRequest,
    EventObject,
    ObjectCaptionRequest,
    get_captioners,
)
from eggraph.perception.geometry import Extent
from eggraph.perception.reid import ReIdentifier, Track, get_reid
from eggraph.progress import counting_bar

MAX_VIEWS = 4
"""Views of an object (largest crops) kept for its caption (§V-A: multiple perspectives)."""

SAME_PLACE = 0.5
"""Overlap (``Extent.overlap``) from which a view shows an object where it already was."""

PLACEMENT = "placement"
"""``object.attributes`` key of the object's current placement (fused extent, since when)."""

INGESTED = "ingested"
"""``graph.attributes`` key of the build bookkeeping: ``{"events": {digest: key}}``."""


def dataset_sources(root: Path) -> tuple[Layout, Path]:
    """Return a dataset's layout and its records file's path; a ``DatasetError`` when it has
    neither event folders nor records."""
    layout = discover(root)
    records = root / RECORDS_FILE
    if not layout.batches and not records.is_file():
        raise DatasetError(
            f"no batch_<n>/ folders with event YAMLs and no {RECORDS_FILE} in the dataset",
            file=root,
        )
    return layout, records


def build_graph(
    dataset: str | Path,
    *,
    camera: str | Path | CameraIntrinsics | None = None,
    timezone: str | None = None,
    reid: str | ReIdentifier = "name",
    captioner: str | Captioners = "offline",
    graph: EventGroundingGraph | None = None,
    progress: bool = True,
    workers: int | None = None,
) -> BuildReport:
    """Build an EGG from the dataset at ``dataset`` (or extend ``graph`` with it).

    Args:
        dataset: the dataset folder: EGG layout (``batch_<n>/`` folders with event YAMLs,
            odometry and frames) or, without batches, observation records (``observations.jsonl``).
        camera: intrinsics, or a camera YAML; default ``<dataset>/camera.yaml``.
        timezone: the scene's IANA timezone; default: the graph's when appending, else
            ``scene.yaml``'s, else UTC. Appending with another timezone than the graph's fails.
        reid: ``"name"`` (names are identities) or ``"appearance"``, or a ``ReIdentifier``.
        captioner: a registered captioner name (``"offline"``) or a ``Captioners`` pair.
        graph: an existing graph to append to; events already ingested into it are skipped.
        progress: show a progress bar on stderr.
        workers: threads measuring events (default: the CPU count, at most 8).

    Returns:
        the ``BuildReport`` (the graph is ``report.graph``).

    Raises:
        DatasetError: the dataset folder, its camera or its scene file cannot be used. Defects of
        single events never raise: the event is skipped and the report says why.
    """
    began = time.perf_counter()
    root = Path(dataset)
    layout, records = dataset_sources(root)
    intrinsics = _camera(camera, root) if layout.batches else None
    scene_zone = layout.timezone()
    if graph is None:
        graph = EventGroundingGraph(timezone or scene_zone or "UTC")
    elif timezone is not None and timezone != graph.timezone:
        raise DatasetError(
            f"the graph's timezone is {graph.timezone}, not {timezone}", field="timezone"
        )
    reid_name = reid if isinstance(reid, str) else type(reid).__name__
    identifier = get_reid(reid) if isinstance(reid, str) else reid
    captioners = get_captioners(captioner) if isinstance(captioner, str) else captioner
    report = BuildReport(graph, root, reid_name)
    ingested = _ingested(graph)

    if intrinsics is not None:
        pending = _pending(layout.batches, ingested, report)
        observations = _observe_all(pending, root, intrinsics, report, progress, workers)
    else:
        observations, bad, report.events_already = read_records(records, ingested)
        report.skipped.extend(Skipped(item, reason) for item, reason in bad)
    observations.sort(key=lambda o: (o.start, o.key))
    assembler = _Assembler(graph, identifier, captioners, layout.captions(), report)
    for observation in observations:
        assembler.add(observation)
        ingested[observation.digest] = observation.key
    assembler.finish()
    report.seconds = time.perf_counter() - began
    return report


def _ingested(graph: EventGroundingGraph) -> dict[str, str]:
    """Return (creating it) the graph's record of ingested events: YAML digest → dataset key."""
    record = graph.attributes.setdefault(INGESTED, {})
    events = record.setdefault("events", {}) if isinstance(record, dict) else None
    if not isinstance(events, dict):
        raise DatasetError(
            "the graph's build record is not a mapping; cannot tell what was ingested",
            field=f"attributes.{INGESTED}",
        )
    return events


def _pending(
    batches: tuple[tuple[str, tuple[Path, ...]], ...],
    ingested: Mapping[str, str],
    report: BuildReport,
) -> list[Path]:
    """Return the event YAMLs whose content is not yet in the graph (counting the others)."""
    pending: list[Path] = []
    for _, files in batches:
        for path in files:
            try:
                digest = hashlib.sha256(path.read_bytes()).hexdigest()[:16]
            except OSError as err:
                report.skipped.append(Skipped(str(path), f"cannot read: {err.strerror or err}"))
                continue
            if digest in ingested:
                report.events_already += 1
            else:
                pending.append(path)
    return pending


def _camera(camera: str | Path | CameraIntrinsics | None, root: Path) -> CameraIntrinsics:
    if isinstance(camera, CameraIntrinsics):
        return camera
    path = Path(camera) if camera is not None else root / CAMERA_FILE
    if camera is None and not path.exists():
        raise DatasetError(f"no {CAMERA_FILE} in the dataset; give --camera", file=root)
    return load_camera(path)


class _OdometryCache:
    """Parses each image-odometry JSON once, whichever thread asks first; errors are cached too."""

    def __init__(self) -> None:
        self._lock = threading.Lock()
        self._done: dict[Path, dict[int, FrameOdometry] | EggError] = {}

    def __call__(self, path: Path) -> dict[int, FrameOdometry]:
        with self._lock:
            if path not in self._done:
                try:
                    self._done[path] = parse_odometry(path)
                except EggError as err:
                    self._done[path] = err
            found = self._done[path]
        if isinstance(found, EggError):
            raise found
        return found


def _observe_all(
    paths: list[Path],
    root: Path,
    camera: CameraIntrinsics,
    report: BuildReport,
    progress: bool,
    workers: int | None,
) -> list[EventObservation]:
    """Measure ``paths`` in a thread pool; skipped events and warnings go into ``report``."""
    odometry = _OdometryCache()

    def one(path: Path) -> EventObservation | Skipped:
        try:
            return observe_event(path, root, camera, odometry)
        except EggError as err:
            return Skipped(_relative(path, root), err.one_line())
        except (ValueError, TypeError, IndexError, OverflowError, OSError, cv2.error) as err:
            # Input no check above foresaw: still one event lost with a reason, not a traceback.
            return Skipped(
                _relative(path, root), f"{path}: unreadable event ({type(err).__name__}: {err})"
            )

    threads = workers or min(8, os.cpu_count() or 1)
    results: list[EventObservation] = []
    bar = counting_bar("measuring events", progress)
    with bar, ThreadPoolExecutor(max_workers=threads) as pool:
        task = bar.add_task("events", total=len(paths))
        for outcome in pool.map(one, paths):
            if isinstance(outcome, Skipped):
                report.skipped.append(outcome)
            else:
                results.append(outcome)
                report.warnings.extend(outcome.warnings)
                report.frames_read += outcome.frames_read
            bar.advance(task)
    return results


@dataclass
class _Placement:
    """Where an object has stayed since ``since`` (ns): the union of its visible extents."""

    extent: Extent
    since: int

    def to_json(self) -> dict[str, Any]:
        return {"lo": list(self.extent.lo), "hi": list(self.extent.hi), "since": self.since}

    @staticmethod
    def from_json(data: dict[str, Any]) -> _Placement | None:
        try:
            lo, hi = (tuple(float(v) for v in data[k]) for k in ("lo", "hi"))
            since = int(data["since"])
        except (KeyError, TypeError, ValueError, OverflowError):
            return None
        if len(lo) != 3 or len(hi) != 3:
            return None
        return _Placement(Extent((lo[0], lo[1], lo[2]), (hi[0], hi[1], hi[2])), since)


@dataclass
class _ObjectViews:
    """Views and first facts of an object created in this build, for its caption."""

    label: str
    room: str
    views: list[npt.NDArray[np.uint8]] = field(default_factory=list)


class _Assembler:
    """Folds measured events into the graph, in time order."""

    def __init__(
        self,
        graph: EventGroundingGraph,
        identifier: ReIdentifier,
        captioners: Captioners,
        captions: Mapping[str, str],
        report: BuildReport,
    ) -> None:
        self.graph = graph
        self.identifier = identifier
        self.captioners = captioners
        self.captions = captions
        self.report = report
        self.tracks = {obj.id: _track_of(obj) for obj in graph.objects.values()}
        self.new_objects: dict[int, _ObjectViews] = {}
        self.touched: set[int] = set()
        self.room_poses: dict[int, list[Vec3]] = {}
        self.placements: dict[int, _Placement] = {}
        self.supports = SupportTracker(graph, self._extent)
        self.room_edges: dict[int, SpatialEdge | None] = {}

    def add(self, obs: EventObservation) -> None:
        """Add one measured event: objects, positions, room, event node and edges."""
        room = self._room(obs.location)
        assigned = self.identifier.assign(self.graph, self.tracks, obs.sightings)
        objects = [
            self.graph.objects[oid] if oid is not None else self._new_object(s, obs.location)
            for s, oid in zip(obs.sightings, assigned, strict=True)
        ]
        caption = self.captioners.events.caption_event(
            EventCaptionRequest(
                start=obs.start,
                end=obs.end,
                room=obs.location,
                objects=[
                    EventObject(o.name, s.object_class, s.role or None, _displacement(s))
                    for s, o in zip(obs.sightings, objects, strict=True)
                ],
                keyframes=obs.keyframes,
                clip=obs.clip,
                annotation=obs.description,
            )
        )
        for sighting, obj in zip(obs.sightings, objects, strict=True):
            self._record(sighting, obj, room, obs)
        roles = {o.id: caption.roles.get(o.name, "") for o in objects}
        self._support(obs, objects, room, roles)
        self.graph.add_event(
            obs.start,
            obs.end,
            caption.summary,
            room=room.id,
            roles=roles,
            poses=obs.poses,
            attributes={"source": obs.key},
        )
        self.room_poses.setdefault(room.id, []).extend(p.camera.position for p in obs.poses)
        self.report.events_added += 1

    def _support(
        self,
        obs: EventObservation,
        objects: list[ObjectNode],
        room: RoomNode,
        roles: Mapping[int, str],
    ) -> None:
        """Keep each object's support edge (what it rests on or in) at its first and last frame.

        The event's furniture is placed first, so a table seen in this event holds what rests
        on it now. At the last frame a role that puts the object on a place of the event
        ("left on the table") wins over geometry, which a partial view of the place can miss.
        """
        kinds = [place_kind(obj.object_class) for obj in objects]
        for obj, kind in zip(objects, kinds, strict=True):
            if kind is not None:
                self.supports.furnish(obj, room.id)
        if all(kind is not None for kind in kinds):
            return
        # The room's furniture boxes are made once per event, not once per frame placed: they
        # do not change while this event's sightings are placed.
        furniture = self.supports.furniture_in(room.id)

        def place_at(obj: ObjectNode, t: int) -> tuple[ObjectNode, str] | None:
            sample = obj.position_at(t)
            return resting_place(sample.position, furniture) if sample is not None else None

        for s, obj, kind in zip(obs.sightings, objects, kinds, strict=True):
            if kind is not None:
                continue
            if s.first is not None:
                self.supports.observe(obj, s.first_t, place_at(obj, s.first_t))
            by_role = place_from_roles(obj, roles, self.graph)
            if by_role is not None or s.last is not None:
                self.supports.observe(obj, s.last_t, by_role or place_at(obj, s.last_t))

    def _extent(self, obj: ObjectNode) -> Extent | None:
        placement = self._placement(obj)
        return placement.extent if placement is not None else None

    def _room(self, name: str) -> RoomNode:
        try:
            return self.graph.room_named(name)
        except LookupFailed:
            self.report.rooms_added += 1
            return self.graph.add_room(name)

    def _new_object(self, sighting: Sighting, room: str) -> ObjectNode:
        if self.identifier.keeps_names:
            name = sighting.label
        else:
            stem = _slug(sighting.object_class)
            if sighting.appearance is not None:
                stem = f"{sighting.appearance.colour_name()}_{stem}"
            name = _unique(self.graph, stem)
        obj = self.graph.add_object(name, sighting.object_class)
        self.tracks[obj.id] = Track(obj.id, obj.object_class, None, None, None)
        self.new_objects[obj.id] = _ObjectViews(sighting.label, room)
        self.report.objects_added += 1
        return obj

    def _record(self, s: Sighting, obj: ObjectNode, room: RoomNode, obs: EventObservation) -> None:
        """Append the sighting's positions, update re-id state, and the room inclusion edge."""
        for t, position, extent in (
            (s.first_t, s.first, s.first_extent),
            (s.last_t, s.last, s.last_extent),
        ):
            if position is None:
                continue
            if extent is None or (obj.positions and t < obj.positions[-1].t):
                obj.add_position(t, position)
                self.placements.pop(obj.id, None)
            else:
                self._place(obj, t, extent)
        track = self.tracks[obj.id]
        if s.appearance is not None:
            track.appearance = (
                s.appearance if track.appearance is None else track.appearance.merged(s.appearance)
            )
        latest = obj.positions[-1] if obj.positions else None
        if latest is not None:
            track.position, track.t = latest.position, latest.t
        self.touched.add(obj.id)
        views = self.new_objects.get(obj.id)
        if views is not None:
            views.views.extend(s.views)
            views.views.sort(key=lambda v: -v.shape[0] * v.shape[1])
            del views.views[MAX_VIEWS:]
        self._include(obj, room, s.first_t, obs.key)
        self.report.sightings.append(
            SightingRecord(obs.key, s.label, obj.id, obj.name, s.first_t, s.first, s.last_t, s.last)
        )

    def _place(self, obj: ObjectNode, t: int, extent: Extent) -> None:
        """Add the position seen at ``t``, fusing it with the views of the same placement.

        A view whose extent lies mostly within the object's current placement (``SAME_PLACE``)
        shows the object where it was: the placement's extent grows to hold both and every
        position sample since the placement began moves to the new centre — a desk cut by the
        image border in one view and whole in another ends up at its true centre in both. A view
        elsewhere starts a new placement (the object moved).
        """
        current = self._placement(obj)
        if current is None or current.extent.overlap(extent) < SAME_PLACE:
            self.placements[obj.id] = _Placement(extent, t)
            obj.add_position(t, extent.centre)
            return
        fused = current.extent.union(extent)
        if fused != current.extent:
            centre = fused.centre
            first = bisect_left(obj.positions, current.since, key=lambda p: p.t)
            for i in range(first, len(obj.positions)):
                obj.positions[i] = PositionSample(obj.positions[i].t, centre)
            current.extent = fused
        obj.add_position(t, current.extent.centre)

    def _placement(self, obj: ObjectNode) -> _Placement | None:
        if obj.id not in self.placements:
            stored = obj.attributes.get(PLACEMENT)
            found = _Placement.from_json(stored) if isinstance(stored, dict) else None
            if found is None:
                return None
            self.placements[obj.id] = found
        return self.placements[obj.id]

    def _current_room_edge(self, obj: ObjectNode) -> SpatialEdge | None:
        """Return the object's latest-starting room edge: found once per build, then kept.

        Looking it up among every room edge the object ever had, at every sighting, made a
        year's build quadratic in the object's room changes.
        """
        if obj.id not in self.room_edges:
            edges = [e for e in self.graph.parent_edges(obj.id) if e.parent in self.graph.rooms]
            self.room_edges[obj.id] = max(edges, key=lambda e: e.start, default=None)
        return self.room_edges[obj.id]

    def _include(self, obj: ObjectNode, room: RoomNode, t: int, key: str) -> None:
        """Keep e^S(room, obj): open it when the object is seen in a new room, close the old."""
        current = self._current_room_edge(obj)
        if current is not None and t < current.start:
            edges = self.graph.parent_edges(obj.id)
            if not any(e.parent == room.id and e.valid_at(t) for e in edges):
                self.report.warnings.append(
                    f"{key}: {obj.name} seen in {room.name} before its latest room change; "
                    "room history left as it was (out of time order)"
                )
            return
        if current is not None and current.end is None:
            if current.parent == room.id:
                return
            self.graph.close_spatial_edge(current.id, t)
        self.room_edges[obj.id] = self.graph.add_spatial_edge(room.id, obj.id, t)

    def finish(self) -> set[int]:
        """Place rooms at their mean observation position; caption new objects; store re-id state.

        Returns the ids of the objects the batch changed. The batch's own state is then cleared,
        so that an online ingest can go on with the same assembler (``Ingestor``) and keep what
        it knows of every object without reading it again.
        """
        for room_id, positions in self.room_poses.items():
            room = self.graph.rooms[room_id]
            seen = int(room.attributes.get("observed_poses", 0))
            mean = np.mean(np.asarray(positions), axis=0)
            if seen:
                mean = (np.asarray(room.position) * seen + mean * len(positions)) / (
                    seen + len(positions)
                )
            room.position = (float(mean[0]), float(mean[1]), float(mean[2]))
            room.attributes["observed_poses"] = seen + len(positions)
        for object_id, info in self.new_objects.items():
            obj = self.graph.objects[object_id]
            appearance = self.tracks[object_id].appearance
            obj.caption = self.captioners.objects.caption_object(
                ObjectCaptionRequest(
                    name=obj.name,
                    object_class=obj.object_class,
                    views=tuple(info.views),
                    annotation=self.captions.get(info.label),
                    colour=appearance.colour_name() if appearance else None,
                    room=info.room,
                )
            )
        for object_id in self.touched:
            attributes = self.graph.objects[object_id].attributes
            appearance = self.tracks[object_id].appearance
            if appearance is not None:
                attributes["appearance"] = appearance.to_json()
            placement = self.placements.get(object_id)
            if placement is not None:
                attributes[PLACEMENT] = placement.to_json()
            else:
                attributes.pop(PLACEMENT, None)
        changed = set(self.touched)
        self.room_poses.clear()
        self.new_objects.clear()
        self.touched.clear()
        return changed


def _track_of(obj: ObjectNode) -> Track:
    latest = obj.positions[-1] if obj.positions else None
    stored = obj.attributes.get("appearance")
    appearance = Appearance.from_json(stored) if isinstance(stored, dict) else None
    return Track(
        obj.id,
        obj.object_class,
        appearance,
        latest.position if latest else None,
        latest.t if latest else None,
    )


def _displacement(s: Sighting) -> float | None:
    if s.first is None or s.last is None:
        return None
    return math.dist(s.first, s.last)


def _slug(text: str) -> str:
    return "_".join("".join(c if c.isalnum() else " " for c in text.lower()).split()) or "object"


def _unique(graph: EventGroundingGraph, stem: str) -> str:
    """Return ``stem_<k>`` with the smallest k not yet an object name (``red_mug_0``)."""
    k = 0
    while True:
        try:
            graph.object_named(f"{stem}_{k}")
        except LookupFailed:
            return f"{stem}_{k}"
        k += 1


def _relative(path: Path, root: Path) -> str:
    try:
        return path.relative_to(root).as_posix()
    except ValueError:
        return str(path)

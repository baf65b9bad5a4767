"""One event YAML → what the robot measured: poses, and each object's first/last position (§V-A).

This is the perception half of the builder and touches no graph, so events can be measured in
parallel threads (image decoding and the numpy work release the GIL). For each involved object
and each of its first and last frames: rasterize the polygon mask, back-project the masked pixels
with valid depth through the intrinsics, move them to the map frame with that frame's camera
pose, and take a robust centre; the masked colour pixels give its appearance. The paper records
"only the initial and final positions of each object for each recorded event" — so do we.

Problems are reported at the smallest scope that loses something: a defect of one object's frame
(missing file, depth of the wrong shape, a mask outside the image, no valid depth under the mask)
is a warning and loses that position sample; an event whose geometry cannot be recovered at all
(no position for any object, a missing odometry entry for its first or last frame, a malformed
YAML) raises ``DatasetError`` and the builder skips it.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import cv2
import numpy as np
import numpy.typing as npt

from eggraph.errors import DatasetError, EggError
from eggraph.graph import ObservationPose, Vec3
from eggraph.ingest.layout import (
    EventFile,
    FrameOdometry,
    color_frame,
    depth_frame,
    parse_event_file,
    resolve,
)
from eggraph.perception.appearance import Appearance, appearance_of
from eggraph.perception.camera import CameraIntrinsics, Pixels
from eggraph.perception.geometry import Extent, to_map, visible_extent
from eggraph.perception.masks import Mask, rasterize

KEYFRAMES = 8
"""Colour frames of the clip handed to an event captioner (evenly spaced, first and last)."""

VIEW_MARGIN = 0.15
"""Context kept around an object's mask box in the crops handed to an object captioner."""

OdometryLookup = Callable[[Path], dict[int, FrameOdometry]]


@dataclass(frozen=True)
class Sighting:
    """One involved object of one event as measured: positions (m) and times (ns) of its frames.

    ``label`` is the name the dataset gives it (an identity only under ``--reid name``); ``role``
    the dataset's description of its part in the event ("" when none); ``views`` BGR crops around
    its masks, for an object captioner; ``first``/``last`` are None when that frame's geometry
    could not be recovered. ``first_extent``/``last_extent`` are the visible boxes the positions
    are the centres of (None for records, whose positions come measured).
    """

    label: str
    object_class: str
    role: str
    first_t: int
    last_t: int
    first: Vec3 | None
    last: Vec3 | None
    appearance: Appearance | None
    views: tuple[npt.NDArray[np.uint8], ...] = ()
    first_extent: Extent | None = None
    last_extent: Extent | None = None

    @property
    def size_m(self) -> float | None:
        """Return the longest side (m) of the larger of the two visible extents, if measured."""
        sides = [
            max(h - lo for lo, h in zip(e.lo, e.hi, strict=True))
            for e in (self.first_extent, self.last_extent)
            if e is not None
        ]
        return max(sides) if sides else None

    @property
    def located(self) -> bool:
        """Return whether at least one of the two positions was recovered."""
        return self.first is not None or self.last is not None


@dataclass(frozen=True)
class EventObservation:
    """An event as measured: interval T (ns), observation poses p_T, room, objects (§IV-A).

    ``key`` is the event YAML's path relative to the dataset root and ``digest`` identifies its
    content (the ``--append`` bookkeeping); ``description`` is the dataset's summary, if any;
    ``keyframes`` are colour frames of the clip for an event captioner; ``frames_read`` counts
    the RGB-D frames whose colour or depth image was read.
    """

    key: str
    digest: str
    start: int
    end: int
    location: str
    description: str | None
    poses: tuple[ObservationPose, ...]
    sightings: tuple[Sighting, ...]
    keyframes: tuple[Path, ...] = ()
    clip: Path | None = None
    warnings: tuple[str, ...] = ()
    frames_read: int = 0


@dataclass
class _Frames:
    """The colour and depth frames of one event, each read once."""

    image_dir: Path
    camera: CameraIntrinsics
    colour: dict[int, npt.NDArray[np.uint8] | None] = field(default_factory=dict)
    depth: dict[int, npt.NDArray[np.float32]] = field(default_factory=dict)
    warnings: list[str] = field(default_factory=list)
    read: set[int] = field(default_factory=set)

    def depth_of(self, frame: int) -> npt.NDArray[np.float32]:
        if frame not in self.depth:
            path = depth_frame(self.image_dir, frame)
            try:
                array = np.load(path, allow_pickle=False)
            except FileNotFoundError:
                raise DatasetError("missing depth frame", file=path) from None
            except (OSError, ValueError) as err:
                raise DatasetError(f"unreadable depth frame: {err}", file=path) from err
            self.read.add(frame)
            if array.shape != self.camera.shape or not np.issubdtype(array.dtype, np.floating):
                raise DatasetError(
                    f"depth is {array.dtype} {array.shape}, expected float metres "
                    f"{self.camera.shape} (camera height × width)",
                    file=path,
                    field="depth",
                )
            self.depth[frame] = array
        return self.depth[frame]

    def colour_of(self, frame: int) -> npt.NDArray[np.uint8] | None:
        if frame not in self.colour:
            path = color_frame(self.image_dir, frame)
            raw = cv2.imread(str(path), cv2.IMREAD_COLOR)
            image = None if raw is None else np.asarray(raw, dtype=np.uint8)
            if image is None:
                self.warnings.append(f"{path}: missing or unreadable colour frame")
            else:
                self.read.add(frame)
                if image.shape[:2] != self.camera.shape:
                    self.warnings.append(
                        f"{path}: colour frame is {image.shape[1]}x{image.shape[0]}, camera is "
                        f"{self.camera.width}x{self.camera.height}; appearance not measured"
                    )
                    image = None
            self.colour[frame] = image
        return self.colour[frame]


def observe_event(
    path: Path,
    root: Path,
    camera: CameraIntrinsics,
    odometry: OdometryLookup,
) -> EventObservation:
    """Measure the event described by the YAML at ``path`` (§V-A).

    ``odometry`` returns the parsed image odometry of a JSON file (the builder caches it per
    batch). Raises ``DatasetError`` when the event cannot be recovered at all.
    """
    spec, digest = parse_event_file(path)
    odom_path = resolve(spec.image_odometry_file, path)
    frames_odom = odometry(odom_path)
    image_dir = resolve(spec.image_path, path)
    warnings: list[str] = []

    def pose_of(frame: int, key: str) -> FrameOdometry:
        found = frames_odom.get(frame)
        if found is None:
            raise DatasetError(
                f"no odometry for frame {frame} (named by {key} in {path.name})",
                file=odom_path,
                field=str(frame),
            )
        return found

    start = pose_of(spec.from_frame, "from_frame")
    end = pose_of(spec.to_frame, "to_frame")
    span = spec.to_frame - spec.from_frame + 1
    frame_ids = (
        range(spec.from_frame, spec.to_frame + 1)  # the usual case: a short event
        if span <= len(frames_odom)
        else sorted(f for f in frames_odom if spec.from_frame <= f <= spec.to_frame)
    )
    poses = [frames_odom[f] for f in frame_ids if f in frames_odom]
    missing = span - len(poses)
    if missing:
        warnings.append(
            f"{odom_path}: odometry gap, {missing} of frames {spec.from_frame}–{spec.to_frame} "
            f"missing ({path.name}); poses from the others"
        )
    frames = _Frames(image_dir, camera)
    sightings = [_sight(name, spec, path, frames, pose_of) for name in spec.objects_of_interest]
    warnings.extend(frames.warnings)
    if sightings and not any(s.located for s in sightings):
        raise DatasetError(
            "no object position could be recovered: " + "; ".join(frames.warnings[-3:] or ["?"]),
            file=path,
            field="objects_of_interest",
        )
    return EventObservation(
        key=_relative(path, root),
        digest=digest,
        start=start.timestamp,
        end=end.timestamp,
        location=spec.location,
        description=spec.event_description or None,
        poses=tuple(p.observation() for p in poses),
        sightings=tuple(sightings),
        keyframes=_keyframes(image_dir, spec.from_frame, spec.to_frame),
        clip=resolve(spec.clip_path, path) if spec.clip_path else None,
        warnings=tuple(warnings),
        frames_read=len(frames.read),
    )


def _sight(
    name: str,
    spec: EventFile,
    path: Path,
    frames: _Frames,
    pose_of: Callable[[int, str], FrameOdometry],
) -> Sighting:
    """Measure one object of interest at its first and last frame."""
    obj = spec.objects_of_interest[name]
    prefix = f"objects_of_interest.{name}"
    extents: list[Extent | None] = []
    appearance: Appearance | None = None
    views: list[npt.NDArray[np.uint8]] = []
    times = []
    for which, frame, polygon in (
        ("first", obj.first_frame, obj.first_mask),
        ("last", obj.last_frame, obj.last_mask),
    ):
        odom = pose_of(frame, f"{prefix}.{which}_frame")
        times.append(odom.timestamp)
        try:
            mask = rasterize(
                polygon, frames.camera.width, frames.camera.height, field=f"{prefix}.{which}_mask"
            )
        except EggError as err:
            frames.warnings.append(f"{path}: {err.field}: {err.message}")
            extents.append(None)
            continue
        pixels = mask.pixels()
        extents.append(_locate(frames, frame, pixels, odom, path, f"{prefix}.{which}_mask"))
        image = frames.colour_of(frame)
        if image is not None:
            seen = appearance_of(image, pixels)
            appearance = seen if appearance is None else appearance.merged(seen)
            views.append(_crop(image, mask))
    return Sighting(
        label=name,
        object_class=obj.object_class,
        role=obj.description,
        first_t=times[0],
        last_t=times[1],
        first=extents[0].centre if extents[0] else None,
        last=extents[1].centre if extents[1] else None,
        appearance=appearance,
        views=tuple(views),
        first_extent=extents[0],
        last_extent=extents[1],
    )


def _locate(
    frames: _Frames, frame: int, pixels: Pixels, odom: FrameOdometry, path: Path, key: str
) -> Extent | None:
    """Return the map-frame extent of the valid depth at ``pixels`` in ``frame``, or None (warned)."""
    try:
        depth = frames.depth_of(frame)
    except EggError as err:
        frames.warnings.append(err.one_line())
        return None
    points = frames.camera.backproject(depth, pixels)
    extent = visible_extent(to_map(points, odom.camera))
    if extent is None:
        frames.warnings.append(
            f"{path}: {key}: only {len(points)} of {len(pixels[0])} masked pixels have valid "
            f"depth in {depth_frame(frames.image_dir, frame).name} (zero or NaN depth)"
        )
    return extent


def _crop(image: npt.NDArray[np.uint8], mask: Mask) -> npt.NDArray[np.uint8]:
    """Return the BGR crop around ``mask`` with ``VIEW_MARGIN`` of context on each side."""
    x0, y0, x1, y1 = mask.bounds
    mx, my = int((x1 - x0) * VIEW_MARGIN), int((y1 - y0) * VIEW_MARGIN)
    h, w = image.shape[:2]
    return image[max(0, y0 - my) : min(h, y1 + my), max(0, x0 - mx) : min(w, x1 + mx)].copy()


def _keyframes(image_dir: Path, first: int, last: int) -> tuple[Path, ...]:
    count = min(KEYFRAMES, last - first + 1)
    if count == 1:
        return (color_frame(image_dir, first),)
    step = (last - first) / (count - 1)
    return tuple(color_frame(image_dir, first + round(i * step)) for i in range(count))


def _relative(path: Path, root: Path) -> str:
    try:
        return path.resolve().relative_to(root.resolve()).as_posix()
    except ValueError:
        return path.as_posix()

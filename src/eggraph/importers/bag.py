"""ROS bags (ROS 1 ``.bag``, ROS 2 folders) → an EGG-layout dataset that ``egg build`` reads.

A robot records its camera, not events. The bag gives the frames and the poses (§V-A's
observations): colour and depth images, the intrinsics of a CameraInfo, and the camera's pose
in the map from an odometry topic or the TF tree. Which spans of time are events comes from
elsewhere:

- ``events``: a YAML list of events, each with ``start``/``end`` (ns since the epoch, or
  ``YYYY-MM-DD HH:MM:SS`` in the scene timezone), ``location``, optionally
  ``event_description``, and ``objects_of_interest`` ``{name: {object_class, first_mask,
  last_mask, description}}`` — masks as polygons at the event's first and last frame, as the
  EGG layout has them;
- or none (``captioner="vlm"``): the recording is cut into windows of ``window_ns`` that the
  VLM event captioner of ``egg build --captioner vlm`` describes from their keyframes.

Written: ``camera.yaml``, ``scene.yaml``, ``batch_1/event_NNNN.yaml`` with the frames in
``batch_1/event_NNNN/color|depth`` and the poses in ``batch_1/image_odometry.json`` — paths
relative to the YAML's folder, as the reference implementation joins them. Depth in millimetres
(``16UC1``) becomes float32 metres. A frame's pose is interpolated between the poses around it
(linear in position, normalized linear in rotation); a frame outside the poses is dropped.

Reading goes through ``rosbags`` (the optional extra ``bags``).
"""

from __future__ import annotations

import bisect
import json
import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import cv2
import numpy as np
import numpy.typing as npt
import yaml

from eggraph.clock import NS_PER_S, parse_wall, zone
from eggraph.errors import EggError, SourceError
from eggraph.fileio import write_atomic
from eggraph.importers.common import parse_yaml, read_text
from eggraph.perception.geometry import quaternion_product
from eggraph.progress import counting_bar

EXTRA = "bags"
MAX_FRAMES = 8
"""Frames kept per event (always its first and last), evenly spread."""

PAIR_TOLERANCE_NS = 50_000_000
"""How far apart (ns) a colour and a depth frame may be and still be one RGB-D frame."""

Quat = tuple[float, float, float, float]
Vec = tuple[float, float, float]


@dataclass(frozen=True, slots=True)
class StampedPose:
    """A pose of the camera's optical frame in the map at ``t`` (ns)."""

    t: int
    position: Vec
    orientation: Quat


@dataclass(frozen=True, slots=True)
class BagEvent:
    """An event to cut from the bag: interval (ns), room, caption, objects (EGG-layout keys)."""

    start: int
    end: int
    location: str
    description: str | None
    objects: dict[str, dict[str, Any]]


@dataclass
class BagReport:
    """What a bag import wrote."""

    bag: Path
    output: Path
    frames_read: int = 0
    frames_written: int = 0
    events: int = 0
    skipped: list[str] = field(default_factory=list)

    def summary(self) -> str:
        """Return one line a person reads after the import."""
        text = (
            f"{self.bag}: {self.frames_read} RGB-D frames read, {self.events} events with "
            f"{self.frames_written} frames written to {self.output}"
        )
        if self.skipped:
            text += f"; {len(self.skipped)} events skipped ({self.skipped[0]})"
        return text


# -- events ------------------------------------------------------------------------------------


def read_events(path: Path, timezone: str) -> list[BagEvent]:
    """Return the events of an events YAML; a bad one → ``SourceError`` naming the key."""
    data = parse_yaml(read_text(path), path)
    if isinstance(data, dict) and "events" in data:
        data = data["events"]
    if not isinstance(data, list) or not data:
        raise SourceError("expected a list of events", file=path)
    events = []
    for i, raw in enumerate(data):
        where = f"[{i}]"
        if not isinstance(raw, dict):
            raise SourceError("expected a mapping", file=path, field=where)
        start = _time(raw.get("start"), path, f"{where}.start", timezone)
        end = _time(raw.get("end"), path, f"{where}.end", timezone)
        if end < start:
            raise SourceError("end is before start", file=path, field=f"{where}.end")
        location = raw.get("location")
        if not isinstance(location, str) or not location.strip():
            raise SourceError("expected a room name", file=path, field=f"{where}.location")
        description = raw.get("event_description")
        if description is not None and not isinstance(description, str):
            raise SourceError("expected a string", file=path, field=f"{where}.event_description")
        objects = raw.get("objects_of_interest") or {}
        if not isinstance(objects, dict):
            raise SourceError("expected a mapping", file=path, field=f"{where}.objects_of_interest")
        clean: dict[str, dict[str, Any]] = {}
        for name, spec in objects.items():
            key = f"{where}.objects_of_interest.{name}"
            if not isinstance(spec, dict) or not isinstance(spec.get("object_class"), str):
                raise SourceError("expected object_class and masks", file=path, field=key)
            for mask in ("first_mask", "last_mask"):
                _polygon(spec.get(mask), path, f"{key}.{mask}")
            clean[str(name)] = {
                "object_class": spec["object_class"],
                "first_mask": spec["first_mask"],
                "last_mask": spec["last_mask"],
                "description": str(spec.get("description", "")),
            }
        events.append(BagEvent(start, end, location.strip(), description, clean))
    return sorted(events, key=lambda e: e.start)


def _time(value: Any, path: Path, where: str, timezone: str) -> int:
    if isinstance(value, str):
        try:
            return parse_wall(value, timezone, field=where)
        except EggError as err:
            raise SourceError(err.message, file=path, field=where) from None
    if isinstance(value, bool) or not isinstance(value, int) or not 0 <= value < 2**63:
        raise SourceError(
            f"expected ns since the epoch or 'YYYY-MM-DD HH:MM:SS', got {value!r}"[:120],
            file=path,
            field=where,
        )
    return value


def _polygon(value: Any, path: Path, where: str) -> None:
    ok = (
        isinstance(value, list)
        and len(value) >= 3
        and all(
            isinstance(p, list)
            and len(p) == 2
            and all(isinstance(c, int) and not isinstance(c, bool) and abs(c) < 2**31 for c in p)
            for p in value
        )
    )
    if not ok:
        raise SourceError("expected a polygon [[x, y], ...] of ≥ 3 pixels", file=path, field=where)


# -- poses -------------------------------------------------------------------------------------


def _stamp(header: Any) -> int:
    return int(header.stamp.sec) * NS_PER_S + int(header.stamp.nanosec)


def _rotate(q: Quat, v: Vec) -> Vec:
    x, y, z, w = q
    conj: Quat = (-x, -y, -z, w)
    rx, ry, rz, _ = quaternion_product(quaternion_product(q, (v[0], v[1], v[2], 0.0)), conj)
    return (rx, ry, rz)


def _compose(parent: tuple[Vec, Quat], child: tuple[Vec, Quat]) -> tuple[Vec, Quat]:
    (pt, pq), (ct, cq) = parent, child
    r = _rotate(pq, ct)
    return (pt[0] + r[0], pt[1] + r[1], pt[2] + r[2]), _normalized(quaternion_product(pq, cq))


def _normalized(q: Quat) -> Quat:
    n = math.sqrt(sum(c * c for c in q)) or 1.0
    return (q[0] / n, q[1] / n, q[2] / n, q[3] / n)


class TfTree:
    """Transforms of a bag's ``/tf`` and ``/tf_static``: each child frame's parent over time."""

    def __init__(self) -> None:
        self.links: dict[str, tuple[str, list[int], list[tuple[Vec, Quat]]]] = {}

    def add(
        self, parent: str, child: str, t: int, transform: tuple[Vec, Quat], static: bool
    ) -> None:
        """Record ``parent`` → ``child`` at ``t`` (ns); a static transform holds at every time."""
        parent, child = parent.lstrip("/"), child.lstrip("/")
        entry = self.links.setdefault(child, (parent, [], []))
        if entry[0] != parent:
            return  # a frame has one parent in a TF tree; later contradictions are ignored
        at = -1 if static else t
        i = bisect.bisect_right(entry[1], at)
        entry[1].insert(i, at)
        entry[2].insert(i, transform)

    def lookup(self, target: str, source: str, t: int) -> tuple[Vec, Quat] | None:
        """Return the pose of frame ``source`` in ``target`` at ``t`` (latest transforms ≤ t)."""
        chain: list[tuple[Vec, Quat]] = []
        frame = source.lstrip("/")
        target = target.lstrip("/")
        for _ in range(64):
            if frame == target:
                pose: tuple[Vec, Quat] = ((0.0, 0.0, 0.0), (0.0, 0.0, 0.0, 1.0))
                for link in reversed(chain):
                    pose = _compose(pose, link)
                return pose
            entry = self.links.get(frame)
            if entry is None:
                return None
            parent, times, transforms = entry
            i = bisect.bisect_right(times, t)
            if i == 0:
                return None
            chain.append(transforms[i - 1])
            frame = parent
        return None


def _interpolate(poses: Sequence[StampedPose], times: Sequence[int], t: int) -> StampedPose | None:
    """Return the pose at ``t`` between the two around it, or None outside them."""
    i = bisect.bisect_left(times, t)
    if i < len(times) and times[i] == t:
        return poses[i]
    if i == 0 or i == len(times):
        return None
    a, b = poses[i - 1], poses[i]
    f = (t - a.t) / (b.t - a.t)
    position = tuple(a.position[k] + f * (b.position[k] - a.position[k]) for k in range(3))
    qb = b.orientation
    if sum(x * y for x, y in zip(a.orientation, qb, strict=True)) < 0:
        qb = (-qb[0], -qb[1], -qb[2], -qb[3])
    q = _normalized(
        (
            a.orientation[0] + f * (qb[0] - a.orientation[0]),
            a.orientation[1] + f * (qb[1] - a.orientation[1]),
            a.orientation[2] + f * (qb[2] - a.orientation[2]),
            a.orientation[3] + f * (qb[3] - a.orientation[3]),
        )
    )
    return StampedPose(t, (position[0], position[1], position[2]), q)


# -- images ------------------------------------------------------------------------------------


def decode_colour(msg: Any, msgtype: str) -> npt.NDArray[np.uint8]:
    """Return a BGR image of an Image (rgb8, bgr8, rgba8, bgra8, mono8) or CompressedImage."""
    data = np.asarray(msg.data, dtype=np.uint8)
    if msgtype.endswith("CompressedImage"):
        decoded = cv2.imdecode(data, cv2.IMREAD_COLOR)
        if decoded is None:
            raise SourceError("cannot decode the compressed colour image", field="--color")
        return np.asarray(decoded, dtype=np.uint8)
    encoding = msg.encoding.lower()
    channels = {"rgb8": 3, "bgr8": 3, "rgba8": 4, "bgra8": 4, "mono8": 1}.get(encoding)
    if channels is None:
        raise SourceError(f"colour encoding {msg.encoding!r} is not supported", field="--color")
    rows = data.reshape(msg.height, msg.step)[:, : msg.width * channels]
    image = rows.reshape(msg.height, msg.width, channels)
    conversion = {
        "rgb8": cv2.COLOR_RGB2BGR,
        "rgba8": cv2.COLOR_RGBA2BGR,
        "bgra8": cv2.COLOR_BGRA2BGR,
        "mono8": cv2.COLOR_GRAY2BGR,
    }.get(encoding)
    converted = cv2.cvtColor(image, conversion) if conversion is not None else image.copy()
    return np.asarray(converted, dtype=np.uint8)


def decode_depth(msg: Any) -> npt.NDArray[np.float32]:
    """Return float32 metres of a depth Image: ``16UC1`` (mm) or ``32FC1`` (m); 0 = no return."""
    encoding = msg.encoding.upper()
    names = {"16UC1": "uint16", "MONO16": "uint16", "32FC1": "float32"}
    dtype: np.dtype[Any] | None = np.dtype(names[encoding]) if encoding in names else None
    if dtype is None:
        raise SourceError(f"depth encoding {msg.encoding!r} is not supported", field="--depth")
    if msg.is_bigendian:
        dtype = dtype.newbyteorder(">")
    raw = np.asarray(msg.data, dtype=np.uint8).reshape(msg.height, msg.step)
    values = raw[:, : msg.width * dtype.itemsize].copy().view(dtype).reshape(msg.height, msg.width)
    depth = values.astype(np.float32)
    if dtype.kind == "u":
        depth /= 1000.0
    depth[~np.isfinite(depth)] = 0.0
    return depth


# -- the import --------------------------------------------------------------------------------


@dataclass(frozen=True, slots=True)
class _Frame:
    t: int
    colour: npt.NDArray[np.uint8]
    depth: npt.NDArray[np.float32]
    pose: StampedPose


def import_bag(
    bag: str | Path,
    output: str | Path,
    *,
    color: str,
    depth: str,
    camera_info: str,
    odom: str | None = None,
    tf: tuple[str, str] | None = None,
    events: str | Path | None = None,
    captioner: str | None = None,
    window_ns: int = 10 * NS_PER_S,
    timezone: str = "UTC",
    max_frames: int = MAX_FRAMES,
    progress: bool = True,
) -> BagReport:
    """Write the EGG-layout dataset of ``bag`` into ``output`` and return what was written.

    Args:
        bag: a ROS 1 ``.bag`` file or a ROS 2 bag folder.
        output: the dataset folder to write (made if missing).
        color, depth, camera_info: topics of the colour images (Image or CompressedImage),
            depth images (Image, 16UC1 mm or 32FC1 m) and the CameraInfo.
        odom: an Odometry topic whose pose is the camera optical frame's in the map; or
        tf: ``(map frame, camera optical frame)`` looked up in ``/tf`` and ``/tf_static``.
        events: the events YAML (see the module docstring); or
        captioner: ``"vlm"``: windows of ``window_ns`` for ``egg build --captioner vlm``.
        timezone: the scene timezone (``scene.yaml``; wall-clock times in ``events``).
        max_frames: frames written per event (first and last always).
    """
    try:
        from rosbags.highlevel import AnyReader
        from rosbags.typesys import Stores, get_typestore
    except ImportError:
        raise SourceError(
            f"reading ROS bags needs the optional extra: pip install 'eggraph[{EXTRA}]'",
            file=bag,
        ) from None
    source, out = Path(bag), Path(output)
    zone(timezone)
    if (odom is None) == (tf is None):
        raise EggError("give one of --odom TOPIC or --tf MAP:CAMERA_FRAME", field="--odom")
    if (events is None) == (captioner is None):
        raise EggError("give one of --events EVENTS.yaml or --captioner vlm", field="--events")
    if captioner is not None and captioner != "vlm":
        raise EggError(f"unknown captioner {captioner!r}; expected vlm", field="--captioner")
    planned = read_events(Path(events), timezone) if events is not None else None
    if not source.exists():
        raise SourceError("no such bag", file=source)
    report = BagReport(source, out)
    try:
        reader = AnyReader([source], default_typestore=get_typestore(Stores.ROS2_HUMBLE))
        reader.open()
    except Exception as err:  # rosbags raises its own error classes for every defect
        raise SourceError(f"not a readable ROS bag: {_first_line(err)}", file=source) from None
    try:
        frames = _read_frames(
            reader, source, color, depth, camera_info, odom, tf, out, report, progress
        )
    except SourceError as err:
        raise SourceError(err.message, file=err.file or source, field=err.field) from None
    except EggError:
        raise
    except Exception as err:  # a message that does not deserialize, a truncated chunk, ...
        raise SourceError(f"cannot read the bag: {_first_line(err)}", file=source) from None
    finally:
        reader.close()
    if not frames:
        raise SourceError("no colour frame has a depth frame and a pose", file=source)
    if planned is None:
        planned = _windows(frames, window_ns)
    _write_dataset(out, frames, planned, timezone, max_frames, report)
    return report


def _first_line(err: BaseException) -> str:
    text = str(err).strip()
    return text.splitlines()[0] if text else type(err).__name__


def _read_frames(
    reader: Any,
    source: Path,
    color: str,
    depth: str,
    camera_info: str,
    odom: str | None,
    tf: tuple[str, str] | None,
    out: Path,
    report: BagReport,
    progress: bool,
) -> list[_Frame]:
    topics = {c.topic: c for c in reader.connections}
    wanted = [color, depth, camera_info, *([odom] if odom else [])]
    missing = [t for t in wanted if t not in topics]
    if missing:
        raise SourceError(
            f"no topic {missing[0]!r} in the bag (it has: {', '.join(sorted(topics)) or 'none'})",
            field="topics",
        )
    connections = [topics[t] for t in wanted]
    tf_topics = [c for c in reader.connections if c.topic in ("/tf", "/tf_static")] if tf else []
    colours: list[tuple[int, Any, str]] = []
    depths: list[tuple[int, Any]] = []
    poses: list[StampedPose] = []
    tree = TfTree()
    info = None
    bar = counting_bar("reading the bag", progress, eta=False)
    total = sum(c.msgcount for c in [*connections, *tf_topics])
    with bar:
        task = bar.add_task("messages", total=total)
        for connection, _, raw in reader.messages(connections=[*connections, *tf_topics]):
            msg = reader.deserialize(raw, connection.msgtype)
            bar.advance(task)
            if connection.topic == camera_info:
                info = info or msg
            elif connection.topic == color:
                colours.append((_stamp(msg.header), msg, connection.msgtype))
            elif connection.topic == depth:
                depths.append((_stamp(msg.header), msg))
            elif odom is not None and connection.topic == odom:
                p = msg.pose.pose
                poses.append(
                    StampedPose(
                        _stamp(msg.header),
                        (p.position.x, p.position.y, p.position.z),
                        _normalized(
                            (p.orientation.x, p.orientation.y, p.orientation.z, p.orientation.w)
                        ),
                    )
                )
            else:
                for ts in msg.transforms:
                    tr = ts.transform
                    tree.add(
                        ts.header.frame_id,
                        ts.child_frame_id,
                        _stamp(ts.header),
                        (
                            (tr.translation.x, tr.translation.y, tr.translation.z),
                            _normalized(
                                (tr.rotation.x, tr.rotation.y, tr.rotation.z, tr.rotation.w)
                            ),
                        ),
                        connection.topic == "/tf_static",
                    )
    if info is None:
        raise SourceError("the camera-info topic holds no message", field=camera_info)
    _write_camera(out, info)
    poses.sort(key=lambda p: p.t)
    times = [p.t for p in poses]
    depths.sort(key=lambda d: d[0])
    depth_times = [d[0] for d in depths]
    frames = []
    for t, msg, msgtype in sorted(colours, key=lambda c: c[0]):
        i = bisect.bisect_left(depth_times, t)
        near = [j for j in (i - 1, i) if 0 <= j < len(depths)]
        if not near:
            continue
        j = min(near, key=lambda k: abs(depth_times[k] - t))
        if abs(depth_times[j] - t) > PAIR_TOLERANCE_NS:
            continue
        if tf is not None:
            found = tree.lookup(tf[0], tf[1], t)
            pose = StampedPose(t, found[0], found[1]) if found is not None else None
        else:
            pose = _interpolate(poses, times, t)
        if pose is None:
            continue
        colour = decode_colour(msg, msgtype)
        depth_image = decode_depth(depths[j][1])
        if colour.shape[:2] != depth_image.shape or colour.shape[:2] != (info.height, info.width):
            raise SourceError(
                f"colour {colour.shape[:2]}, depth {depth_image.shape} and camera info "
                f"({info.height}, {info.width}) differ in size",
                field="--depth",
            )
        frames.append(_Frame(t, colour, depth_image, pose))
    report.frames_read = len(frames)
    return frames


def _write_camera(out: Path, info: Any) -> None:
    k = [float(v) for v in np.asarray(info.k if hasattr(info, "k") else info.K).ravel()]
    if len(k) != 9 or not all(math.isfinite(v) for v in k) or k[0] <= 0 or k[4] <= 0:
        raise SourceError(f"camera info K {k} is not a camera matrix", field="camera_info")
    camera = {
        "fx": k[0],
        "fy": k[4],
        "cx": k[2],
        "cy": k[5],
        "width": int(info.width),
        "height": int(info.height),
    }
    write_atomic(out / "camera.yaml", yaml.safe_dump(camera, sort_keys=False))


def _windows(frames: Sequence[_Frame], window_ns: int) -> list[BagEvent]:
    """Cut the recording into windows of ``window_ns``, each an event for the VLM captioner."""
    events = []
    start = frames[0].t
    while start <= frames[-1].t:
        end = start + window_ns - 1
        if any(start <= f.t <= end for f in frames):
            events.append(BagEvent(start, min(end, frames[-1].t), "unknown", None, {}))
        start += window_ns
    return events


def _spread(indices: list[int], count: int) -> list[int]:
    """Return ``count`` of ``indices`` evenly spread, always the first and the last."""
    if len(indices) <= count:
        return indices
    step = (len(indices) - 1) / (count - 1)
    return sorted({indices[round(k * step)] for k in range(count)})


def _write_dataset(
    out: Path,
    frames: Sequence[_Frame],
    events: Sequence[BagEvent],
    timezone: str,
    max_frames: int,
    report: BagReport,
) -> None:
    batch = out / "batch_1"
    odometry: dict[str, Any] = {}
    next_id = 0
    for number, event in enumerate(events, start=1):
        inside = [i for i, f in enumerate(frames) if event.start <= f.t <= event.end]
        if not inside:
            report.skipped.append(f"event {number}: no frame between its start and end")
            continue
        chosen = _spread(inside, max(2, max_frames))
        name = f"event_{number:04d}"
        ids = []
        for i in chosen:
            frame = frames[i]
            frame_id = next_id
            next_id += 1
            ok, png = cv2.imencode(".png", frame.colour)
            if not ok:
                raise SourceError("cannot encode a colour frame as PNG")
            write_atomic(batch / name / "color" / f"color_frame_{frame_id:04d}.png", png.tobytes())
            write_atomic(
                batch / name / "depth" / f"depth_frame_{frame_id:04d}.npy", _npy(frame.depth)
            )
            odometry[str(frame_id)] = {
                "timestamp": frame.t,
                "camera_odom": [list(frame.pose.position), list(frame.pose.orientation)],
            }
            ids.append(frame_id)
            report.frames_written += 1
        objects = {
            label: spec | {"first_frame": ids[0], "last_frame": ids[-1]}
            for label, spec in event.objects.items()
        }
        record = {
            "clip_path": f"{name}/color",
            "image_path": name,
            "image_odometry_file": "image_odometry.json",
            "from_frame": ids[0],
            "to_frame": ids[-1],
            "location": event.location,
            "event_description": event.description,
            "objects_of_interest": objects,
        }
        write_atomic(batch / f"{name}.yaml", yaml.safe_dump(record, sort_keys=False))
        report.events += 1
    write_atomic(batch / "image_odometry.json", json.dumps(odometry, indent=1) + "\n")
    write_atomic(out / "scene.yaml", yaml.safe_dump({"timezone": timezone}))


def _npy(array: npt.NDArray[np.float32]) -> bytes:
    import io

    buffer = io.BytesIO()
    np.save(buffer, array, allow_pickle=False)
    return buffer.getvalue()

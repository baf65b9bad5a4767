"""``egg sim --check``: back-project every mask through its depth frame and pose, compare with truth.

For each object of interest, at its first and last masked frame, the polygon is filled
(``cv2.fillPoly``), the pixels with a depth return are lifted to the optical frame with the
intrinsics of ``camera.yaml`` and moved to the map frame with that frame's ``camera_odom``, and
their centroid is compared with the truth log's centroid of the same surface points (the exact
hit points the renderer drew at the pixels inside that polygon that got a depth return), so the
only expected difference is the sensor noise. That checks the renderer and the writer —
intrinsics, pose convention, depth units, frame ids, polygons — not any builder. The distance to
the object's true centre is reported too: it is larger by nature (a camera sees the near side of
a mug, a few centimetres in front of its axis).
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt
import yaml

from eggraph.errors import DatasetError
from eggraph.sim.camera import matrix_from_quaternion
from eggraph.sim.dataset import iter_event_yamls
from eggraph.sim.masks import polygon_to_mask

DEFAULT_TOLERANCE_M = 0.01
EVENT_KEYS: dict[str, type | tuple[type, ...]] = {
    "clip_path": str,
    "image_path": str,
    "objects_of_interest": dict,
    "image_odometry_file": str,
    "from_frame": int,
    "to_frame": int,
    "first_person_mask": list,
    "location": str,
    "event_description": str,
}
OBJECT_KEYS: dict[str, type | tuple[type, ...]] = {
    "object_class": str,
    "first_frame": int,
    "last_frame": int,
    "first_mask": list,
    "last_mask": list,
    "description": str,
}


@dataclass(frozen=True)
class MaskError:
    """One back-projected mask and how far its centroid is from the truth."""

    event: str
    name: str
    frame: int
    surface_error_m: float
    centre_error_m: float | None
    pixels: int


@dataclass
class CheckReport:
    """The self-check's result over a whole dataset."""

    events: int
    errors: list[MaskError] = field(default_factory=list)
    skipped: int = 0
    tolerance_m: float = DEFAULT_TOLERANCE_M

    @property
    def masks(self) -> int:
        return len(self.errors)

    def _surface(self) -> npt.NDArray[np.float64]:
        return np.array([e.surface_error_m for e in self.errors], dtype=np.float64)

    @property
    def median_m(self) -> float:
        return float(np.median(self._surface())) if self.errors else float("nan")

    @property
    def p95_m(self) -> float:
        return float(np.percentile(self._surface(), 95)) if self.errors else float("nan")

    @property
    def max_m(self) -> float:
        return float(self._surface().max()) if self.errors else float("nan")

    @property
    def centre_median_m(self) -> float:
        centre = [e.centre_error_m for e in self.errors if e.centre_error_m is not None]
        return float(np.median(centre)) if centre else float("nan")

    @property
    def passed(self) -> bool:
        return bool(self.errors) and self.median_m <= self.tolerance_m

    def worst(self, count: int = 5) -> list[MaskError]:
        return sorted(self.errors, key=lambda e: -e.surface_error_m)[:count]


def _beside(event_yaml: Path, reference: str) -> Path:
    """Return the file an event YAML names: relative to the YAML's folder (the reference's way),
    else to the dataset root (datasets written before the simulator followed it)."""
    beside = event_yaml.parent / reference
    return beside if beside.exists() else event_yaml.parent.parent / reference


def _load_yaml(path: Path) -> Any:
    try:
        return yaml.safe_load(path.read_text(encoding="utf-8"))
    except (OSError, yaml.YAMLError) as err:
        raise DatasetError(f"cannot read YAML: {err}", file=path) from err


def _load_json(path: Path) -> Any:
    try:
        return json.loads(path.read_text(encoding="utf-8"))
    except (OSError, json.JSONDecodeError) as err:
        raise DatasetError(f"cannot read JSON: {err}", file=path) from err


def _require(
    mapping: Any, keys: dict[str, type | tuple[type, ...]], file: Path, prefix: str = ""
) -> None:
    if not isinstance(mapping, dict):
        raise DatasetError("expected a mapping", file=file, field=prefix or None)
    for key, kind in keys.items():
        if key not in mapping:
            raise DatasetError("missing key", file=file, field=prefix + key)
        value = mapping[key]
        if not isinstance(value, kind) or (kind is int and isinstance(value, bool)):
            raise DatasetError(
                f"expected {getattr(kind, '__name__', kind)}, got {type(value).__name__}",
                file=file,
                field=prefix + key,
            )


def back_project(
    depth: npt.NDArray[np.float32],
    mask: npt.NDArray[np.bool_],
    intrinsics: dict[str, float],
    camera_odom: list[list[float]],
) -> npt.NDArray[np.float64]:
    """Return the map-frame points (N × 3) of the masked pixels that have a depth return."""
    rows, cols = np.nonzero(mask & (depth > 0))
    z = depth[rows, cols].astype(np.float64)
    x = (cols - intrinsics["cx"]) * z / intrinsics["fx"]
    y = (rows - intrinsics["cy"]) * z / intrinsics["fy"]
    (tx, ty, tz), (qx, qy, qz, qw) = camera_odom
    rotation = matrix_from_quaternion((qx, qy, qz, qw))
    return np.stack((x, y, z), axis=1) @ rotation.T + np.array([tx, ty, tz])


def check_dataset(root: Path, tolerance_m: float = DEFAULT_TOLERANCE_M) -> CheckReport:
    """Back-project every mask of the dataset at ``root`` and measure it against the truth log."""
    if not root.is_dir():
        raise DatasetError("no such dataset folder", file=root)
    camera = _load_yaml(root / "camera.yaml")
    _require(
        camera,
        dict.fromkeys(("fx", "fy", "cx", "cy", "width", "height"), (int, float)),
        root / "camera.yaml",
    )
    truth = _load_json(root / "truth.json")
    observations = {
        a["observation"]["yaml"]: a
        for a in truth.get("activities", [])
        if a.get("observation") and a["observation"].get("yaml")
    }
    yamls = list(iter_event_yamls(root))
    if not yamls:
        raise DatasetError(
            "no event YAMLs to check (was the dataset written without rendering?)", file=root
        )
    report = CheckReport(events=len(yamls), tolerance_m=tolerance_m)
    odometry_cache: dict[Path, Any] = {}
    height, width = int(camera["height"]), int(camera["width"])
    for path in yamls:
        event = _load_yaml(path)
        _require(event, EVENT_KEYS, path)
        relative = path.relative_to(root).as_posix()
        activity = observations.get(relative)
        if activity is None:
            raise DatasetError("no activity in truth.json maps to this event", file=path)
        odometry_file = _beside(path, event["image_odometry_file"])
        if odometry_file not in odometry_cache:
            odometry_cache[odometry_file] = _load_json(odometry_file)
        odometry = odometry_cache[odometry_file]
        surfaces = activity["observation"]["objects"]
        involved = {i["name"]: i for i in activity["involved"]}
        for name, entry in event["objects_of_interest"].items():
            _require(entry, OBJECT_KEYS, path, prefix=f"objects_of_interest.{name}.")
            for which in ("first", "last"):
                frame = entry[f"{which}_frame"]
                expected = surfaces.get(name, {}).get(f"{which}_surface")
                if expected is None:
                    report.skipped += 1
                    continue
                image_dir = _beside(path, event["image_path"])
                depth_file = image_dir / "depth" / f"depth_frame_{frame:04d}.npy"
                try:
                    depth = np.load(depth_file, allow_pickle=False)
                except (OSError, ValueError) as err:
                    raise DatasetError(f"cannot read depth: {err}", file=depth_file) from err
                if depth.shape != (height, width):
                    raise DatasetError(
                        f"depth is {depth.shape}, camera.yaml says {(height, width)}",
                        file=depth_file,
                    )
                pose = odometry.get(str(frame))
                if pose is None:
                    raise DatasetError(f"frame {frame} missing", file=root / odometry_file)
                mask = polygon_to_mask(entry[f"{which}_mask"], height, width)
                points = back_project(depth, mask, camera, pose["camera_odom"])
                if len(points) == 0:
                    report.skipped += 1
                    continue
                centroid = points.mean(axis=0)
                surface_error = float(np.linalg.norm(centroid - np.array(expected)))
                centre_error = None
                key = {
                    event["from_frame"]: "first_position",
                    event["to_frame"]: "last_position",
                }.get(frame)
                if key is not None and name in involved:
                    centre_error = float(np.linalg.norm(centroid - np.array(involved[name][key])))
                report.errors.append(
                    MaskError(relative, name, frame, surface_error, centre_error, len(points))
                )
    return report

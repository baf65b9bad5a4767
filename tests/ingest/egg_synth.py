"""Tiny EGG-layout datasets with known geometry, written by the tests themselves.

A camera at height 1 m looks level along map +x; objects are fronto-parallel squares of one
colour at a known depth in front of a grey wall 4 m away, so each object's map position is known
exactly: pixel (u, v) at depth z is (x + z, y - (u - cx) z / fx, 1 - (v - cy) z / fy).
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import cv2
import numpy as np
import yaml

from eggraph.perception.camera import CameraIntrinsics

CAMERA = CameraIntrinsics(fx=100.0, fy=100.0, cx=79.5, cy=59.5, width=160, height=120)
LOOK_ALONG_X = [-0.5, 0.5, -0.5, 0.5]
WALL_DEPTH = 4.0
FRAME_NS = 100_000_000
T0 = 1_767_261_600 * 1_000_000_000  # 2026-01-01 10:00 UTC

RED = (40, 35, 190)
WHITE = (232, 236, 236)
BLUE = (185, 75, 35)
YELLOW = (35, 195, 235)

Vec3 = tuple[float, float, float]


@dataclass(frozen=True)
class Square:
    """An object drawn as a ``size``-pixel square with top-left (u, v), at ``depth`` metres."""

    label: str
    object_class: str
    bgr: tuple[int, int, int]
    u: int
    v: int
    size: int = 20
    depth: float = 2.0
    seen_width: int | None = None

    def polygon(self) -> list[list[int]]:
        """Return the mask: the whole square, or its left ``seen_width`` columns (the rest hidden)."""
        right = (self.seen_width or self.size) - 1
        last = self.size - 1
        u, v = self.u, self.v
        return [[u, v], [u + right, v], [u + right, v + last], [u, v + last]]

    def position(self, camera_xy: tuple[float, float]) -> Vec3:
        cu = self.u + (self.size - 1) / 2
        cv = self.v + (self.size - 1) / 2
        z = self.depth
        return (
            camera_xy[0] + z,
            camera_xy[1] - (cu - CAMERA.cx) * z / CAMERA.fx,
            1.0 - (cv - CAMERA.cy) * z / CAMERA.fy,
        )


@dataclass
class SynthDataset:
    """Writes batches of events; ``expected`` holds the true positions by (event key, label)."""

    root: Path
    timezone: str = "Europe/Helsinki"
    captions: dict[str, str] = field(default_factory=dict)
    expected: dict[tuple[str, str], tuple[Vec3, Vec3]] = field(default_factory=dict)
    _odometry: dict[int, dict[str, Any]] = field(default_factory=dict)
    _next_frame: dict[int, int] = field(default_factory=dict)
    _events: dict[int, int] = field(default_factory=dict)
    clock: int = T0

    def __post_init__(self) -> None:
        self.root.mkdir(parents=True, exist_ok=True)
        intrinsics = {
            "fx": CAMERA.fx,
            "fy": CAMERA.fy,
            "cx": CAMERA.cx,
            "cy": CAMERA.cy,
            "width": CAMERA.width,
            "height": CAMERA.height,
        }
        (self.root / "camera.yaml").write_text(yaml.safe_dump(intrinsics))
        (self.root / "scene.yaml").write_text(yaml.safe_dump({"timezone": self.timezone}))

    def event(
        self,
        batch: int,
        location: str,
        first: list[Square],
        last: list[Square] | None = None,
        *,
        camera_xy: tuple[float, float] = (0.0, 0.0),
        frames: int = 5,
        gap_s: float = 600.0,
        description: str | None = None,
        roles: dict[str, str] | None = None,
    ) -> tuple[str, Path]:
        """Write one event (first and last frames drawn, every frame in the odometry).

        Paths in the YAML are relative to the dataset root and frames live in the event's own
        folder, as the simulator writes them.

        Returns the event's dataset key and YAML path.
        """
        last = first if last is None else last
        self.clock += int(gap_s * 1e9)
        start = self._next_frame.get(batch, 0)
        self._next_frame[batch] = start + frames
        odom = self._odometry.setdefault(batch, {})
        position = [camera_xy[0], camera_xy[1], 1.0]
        for i in range(frames):
            odom[str(start + i)] = {
                "timestamp": self.clock + i * FRAME_NS,
                "base_odom": [[camera_xy[0], camera_xy[1], 0.0], [0.0, 0.0, 0.0, 1.0]],
                "camera_odom": [position, LOOK_ALONG_X],
            }
        self.clock += frames * FRAME_NS
        end = start + frames - 1
        index = self._events.get(batch, 0)
        self._events[batch] = index + 1
        image_path = f"batch_{batch}/event_{index:03d}"
        self._draw(self.root / image_path, start, first)
        self._draw(self.root / image_path, end, last)
        key = f"{image_path}.yaml"
        by_label = {s.label: s for s in last}
        spec: dict[str, Any] = {
            "clip_path": f"{image_path}/color",
            "image_path": image_path,
            "image_odometry_file": f"batch_{batch}/image_odometry.json",
            "from_frame": start,
            "to_frame": end,
            "location": location,
            "first_person_mask": None,
            "objects_of_interest": {
                s.label: {
                    "object_class": s.object_class,
                    "first_frame": start,
                    "last_frame": end,
                    "first_mask": s.polygon(),
                    "last_mask": by_label[s.label].polygon(),
                    "description": (roles or {}).get(s.label, ""),
                }
                for s in first
            },
        }
        if description is not None:
            spec["event_description"] = description
        for s in first:
            self.expected[(key, s.label)] = (
                s.position(camera_xy),
                by_label[s.label].position(camera_xy),
            )
        path = self.root / key
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(yaml.safe_dump(spec, sort_keys=False))
        self.flush()
        return key, path

    def _draw(self, image_dir: Path, frame: int, squares: list[Square]) -> None:
        colour = np.full((CAMERA.height, CAMERA.width, 3), 128, np.uint8)
        depth = np.full(CAMERA.shape, WALL_DEPTH, np.float32)
        for s in sorted(squares, key=lambda s: -s.depth):
            colour[s.v : s.v + s.size, s.u : s.u + s.size] = s.bgr
            depth[s.v : s.v + s.size, s.u : s.u + s.size] = s.depth
        (image_dir / "color").mkdir(parents=True, exist_ok=True)
        (image_dir / "depth").mkdir(parents=True, exist_ok=True)
        cv2.imwrite(str(image_dir / "color" / f"color_frame_{frame:04d}.png"), colour)
        np.save(image_dir / "depth" / f"depth_frame_{frame:04d}.npy", depth)

    def flush(self) -> None:
        """Write each batch's image odometry and the object captions."""
        for batch, odom in self._odometry.items():
            (self.root / f"batch_{batch}" / "image_odometry.json").write_text(json.dumps(odom))
        if self.captions:
            (self.root / "object_captions.json").write_text(json.dumps(self.captions))

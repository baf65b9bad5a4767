"""The robot's RGB-D camera and the poses it writes: base, camera optical frame, map frame.

Conventions (the dataset README repeats them, because the builder must transform the same way):

- Map frame: ROS REP-103, x forward / y left / z up, metres; the floor is z = 0.
- ``base_odom`` is the pose of the robot base (``base_link``) in the map: on the floor, yawed.
- ``camera_odom`` is the pose of the camera's *optical* frame in the map: x right, y down,
  z forward (out of the lens). A pixel (u, v) with depth d (metres, along the optical z axis, not
  the ray length) is the optical point p = ((u - cx) d / fx, (v - cy) d / fy, d), and its map
  position is ``R(q) @ p + t`` with ``[t, q] = camera_odom`` and q = (qx, qy, qz, qw).
- Pixel (u, v) is column u, row v of the image, integer coordinates at the pixel centre.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np
import numpy.typing as npt

from eggraph.errors import EggError

Vec3 = tuple[float, float, float]
Quat = tuple[float, float, float, float]
Matrix = npt.NDArray[np.float64]

#: The optical frame (x right, y down, z forward) in the body frame (REP-103: x forward, y left,
#: z up): the quaternion of the rotation whose columns are (0, -1, 0), (0, 0, -1), (1, 0, 0).
BODY_TO_OPTICAL: Quat = (-0.5, 0.5, -0.5, 0.5)


@dataclass(frozen=True)
class CameraSpec:
    """Pinhole intrinsics, mounting and depth behaviour of the robot's RGB-D camera.

    The defaults are those of the paper's Orbbec Astra 2 on a Stretch 2 (§VI-A): 800×600,
    fx ≈ fy ≈ 693 px, principal point near the image centre, about 1.25 m above the floor.
    Depth is z-depth in metres; pixels nearer than ``min_range_m`` or farther than ``max_range_m``
    have no return (0), as do a ``dropout`` fraction at random, more on dark, shiny or
    transparent materials, and an ``edge_dropout`` share of the pixels on depth edges; returned
    depth carries noise of σ = ``noise_per_m2`` · z².
    """

    width: int = 800
    height: int = 600
    fx: float = 693.0
    fy: float = 693.0
    cx: float = 410.0
    cy: float = 300.0
    mount_height_m: float = 1.25
    mount_forward_m: float = 0.05
    min_range_m: float = 0.35
    max_range_m: float = 6.0
    dropout: float = 0.01
    edge_dropout: float = 0.5
    noise_per_m2: float = 0.0008

    def __post_init__(self) -> None:
        if self.width < 16 or self.height < 16:
            raise EggError(f"camera image too small: {self.width}×{self.height}", field="camera")
        if self.fx <= 0 or self.fy <= 0:
            raise EggError("camera focal lengths must be positive", field="camera")

    def scaled(self, width: int, height: int) -> CameraSpec:
        """Return this camera at another resolution, intrinsics scaled to keep the field of view."""
        sx, sy = width / self.width, height / self.height
        return replace(
            self,
            width=width,
            height=height,
            fx=round(self.fx * sx, 3),
            fy=round(self.fy * sy, 3),
            cx=round(self.cx * sx, 3),
            cy=round(self.cy * sy, 3),
        )

    def intrinsics(self) -> dict[str, float | int]:
        """Return the ``camera.yaml`` mapping (fx, fy, cx, cy, width, height)."""
        return {
            "fx": self.fx,
            "fy": self.fy,
            "cx": self.cx,
            "cy": self.cy,
            "width": self.width,
            "height": self.height,
        }


def multiply(a: Quat, b: Quat) -> Quat:
    """Return the Hamilton product a ⊗ b of quaternions (x, y, z, w): rotate by b, then by a."""
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return (
        aw * bx + ax * bw + ay * bz - az * by,
        aw * by - ax * bz + ay * bw + az * bx,
        aw * bz + ax * by - ay * bx + az * bw,
        aw * bw - ax * bx - ay * by - az * bz,
    )


def matrix_from_quaternion(quaternion: Quat) -> Matrix:
    """Return the rotation matrix of a quaternion (x, y, z, w); it need not be normalised."""
    x, y, z, w = quaternion
    n = math.sqrt(x * x + y * y + z * z + w * w)
    if n == 0:
        raise EggError("zero quaternion", field="quaternion")
    x, y, z, w = x / n, y / n, z / n, w / n
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


@dataclass(frozen=True, slots=True)
class RobotPose:
    """Where the robot stands and looks: base on the floor at (x, y) with ``yaw``, camera pitched.

    ``pitch`` (rad) tilts the camera down when positive.
    """

    x: float
    y: float
    yaw: float
    pitch: float

    def base_odom(self) -> list[list[float]]:
        """Return ``[[x, y, z], [qx, qy, qz, qw]]`` of the base in the map frame."""
        half = self.yaw / 2
        return [
            _rounded((self.x, self.y, 0.0)),
            _rounded(_canonical((0.0, 0.0, math.sin(half), math.cos(half)))),
        ]

    def camera_position(self, camera: CameraSpec) -> Vec3:
        """Return the optical centre in the map frame (on the mast above the base)."""
        return (
            self.x + camera.mount_forward_m * math.cos(self.yaw),
            self.y + camera.mount_forward_m * math.sin(self.yaw),
            camera.mount_height_m,
        )

    def camera_quaternion(self) -> Quat:
        """Return the optical frame's orientation in the map frame: yaw, then pitch, then optical."""
        yaw, pitch = self.yaw / 2, self.pitch / 2
        turned = multiply(
            (0.0, 0.0, math.sin(yaw), math.cos(yaw)), (0.0, math.sin(pitch), 0.0, math.cos(pitch))
        )
        return _canonical(multiply(turned, BODY_TO_OPTICAL))

    def camera_odom(self, camera: CameraSpec) -> list[list[float]]:
        """Return ``[[x, y, z], [qx, qy, qz, qw]]`` of the optical frame in the map frame.

        The written (rounded) pose is the one the renderer uses, so a reader that back-projects
        with it reproduces the rendered geometry exactly.
        """
        return [_rounded(self.camera_position(camera)), _rounded(self.camera_quaternion())]


def _canonical(q: Quat) -> Quat:
    """Return the unit quaternion with w ≥ 0 (q and -q are the same rotation)."""
    x, y, z, w = q
    n = math.sqrt(x * x + y * y + z * z + w * w)
    if w < 0:
        n = -n
    return (x / n, y / n, z / n, w / n)


def _rounded(values: tuple[float, ...], digits: int = 6) -> list[float]:
    """Round for stable, compact files; ``+ 0.0`` turns ``-0.0`` into ``0.0``."""
    return [round(v, digits) + 0.0 for v in values]

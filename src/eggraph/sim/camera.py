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

#: Columns are the optical axes (x right, y down, z forward) written in the body frame (REP-103).
BODY_TO_OPTICAL: Matrix = np.array([[0.0, 0.0, 1.0], [-1.0, 0.0, 0.0], [0.0, -1.0, 0.0]])


@dataclass(frozen=True)
class CameraSpec:
    """Pinhole intrinsics, mounting and depth behaviour of the robot's RGB-D camera.

    The defaults are those of the paper's Orbbec Astra 2 on a Stretch 2 (§VI-A): 800×600,
    fx ≈ fy ≈ 693 px, principal point near the image centre, about 1.25 m above the floor.
    Depth is z-depth in metres; pixels nearer than ``min_range_m`` or farther than ``max_range_m``
    have no return (0), as do a ``dropout`` fraction at random and more on dark, shiny or
    transparent materials; returned depth carries noise of σ = ``noise_per_m2`` · z².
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


def rot_z(angle: float) -> Matrix:
    """Return the rotation by ``angle`` (rad) about z (yaw, counter-clockwise seen from above)."""
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def rot_y(angle: float) -> Matrix:
    """Return the rotation by ``angle`` (rad) about y; positive tilts the x axis downwards."""
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def quaternion_from_matrix(rotation: Matrix) -> Quat:
    """Return the unit quaternion (x, y, z, w), w ≥ 0, of a rotation matrix."""
    m = rotation
    trace = m[0, 0] + m[1, 1] + m[2, 2]
    if trace > 0:
        s = 2.0 * math.sqrt(trace + 1.0)
        w, x, y, z = (
            0.25 * s,
            (m[2, 1] - m[1, 2]) / s,
            (m[0, 2] - m[2, 0]) / s,
            (m[1, 0] - m[0, 1]) / s,
        )
    elif m[0, 0] > m[1, 1] and m[0, 0] > m[2, 2]:
        s = 2.0 * math.sqrt(1.0 + m[0, 0] - m[1, 1] - m[2, 2])
        w, x, y, z = (
            (m[2, 1] - m[1, 2]) / s,
            0.25 * s,
            (m[0, 1] + m[1, 0]) / s,
            (m[0, 2] + m[2, 0]) / s,
        )
    elif m[1, 1] > m[2, 2]:
        s = 2.0 * math.sqrt(1.0 + m[1, 1] - m[0, 0] - m[2, 2])
        w, x, y, z = (
            (m[0, 2] - m[2, 0]) / s,
            (m[0, 1] + m[1, 0]) / s,
            0.25 * s,
            (m[1, 2] + m[2, 1]) / s,
        )
    else:
        s = 2.0 * math.sqrt(1.0 + m[2, 2] - m[0, 0] - m[1, 1])
        w, x, y, z = (
            (m[1, 0] - m[0, 1]) / s,
            (m[0, 2] + m[2, 0]) / s,
            (m[1, 2] + m[2, 1]) / s,
            0.25 * s,
        )
    sign = -1.0 if w < 0 else 1.0
    norm = math.sqrt(w * w + x * x + y * y + z * z) * sign
    return (x / norm, y / norm, z / norm, w / norm)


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


@dataclass(frozen=True)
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
        quaternion = quaternion_from_matrix(rot_z(self.yaw))
        return [_rounded((self.x, self.y, 0.0)), _rounded(quaternion)]

    def camera_rotation(self) -> Matrix:
        """Return R mapping optical-frame vectors to map-frame vectors."""
        return rot_z(self.yaw) @ rot_y(self.pitch) @ BODY_TO_OPTICAL

    def camera_position(self, camera: CameraSpec) -> Vec3:
        """Return the optical centre in the map frame (on the mast above the base)."""
        return (
            self.x + camera.mount_forward_m * math.cos(self.yaw),
            self.y + camera.mount_forward_m * math.sin(self.yaw),
            camera.mount_height_m,
        )

    def camera_odom(self, camera: CameraSpec) -> list[list[float]]:
        """Return ``[[x, y, z], [qx, qy, qz, qw]]`` of the optical frame in the map frame.

        The written (rounded) quaternion is the one the renderer uses, so a reader that
        back-projects with it reproduces the rendered geometry exactly.
        """
        return [_rounded(self.camera_position(camera)), _rounded(self.camera_quaternion())]

    def camera_quaternion(self) -> Quat:
        """Return the optical frame's orientation (x, y, z, w) in the map frame."""
        return quaternion_from_matrix(self.camera_rotation())


def _rounded(values: tuple[float, ...], digits: int = 6) -> list[float]:
    """Round for stable, compact files; ``+ 0.0`` turns ``-0.0`` into ``0.0``."""
    return [round(v, digits) + 0.0 for v in values]

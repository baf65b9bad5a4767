"""Rigid transforms and robust object centres: masked depth → a map-frame position (§V-A).

The paper retrieves an object's position "by projecting its segmented point cloud from the depth
image". Here: back-project the masked pixels (``CameraIntrinsics.backproject``), move the points
to the map frame with the camera's optical-frame pose (position + quaternion x, y, z, w, in the
REP-103 map frame), and estimate the centre of the object's body from the visible surface
(``visible_extent``) — robustly, because segmentation bleeds onto the background at the mask
border and depth sensors return flying pixels there.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from eggraph.errors import DatasetError
from eggraph.graph import Pose, Vec3

FloatArray = npt.NDArray[np.float64]

MIN_POINTS = 5
"""Fewest valid depth points a centre is computed from; fewer is a failed observation."""

OUTLIER_MADS = 6.0
"""Points whose distance to the median exceeds the median distance by more than this many
scaled median absolute deviations are outliers (background, flying pixels). Wide, because a
large object's own extent spreads the distances."""

MIN_SIDE_M = 0.01
"""Sides of a visible extent count as at least this long (m) when overlaps are compared, so a
phone's 1 cm thickness, measured a few millimetres apart in two views, still overlaps."""

EXTENT_PERCENTILE = 0.5
"""The visible extent of an object runs from this percentile of its inlier points to 100 minus
it, per axis: the extremes, less the last stray pixels."""


def quaternion_product(a: Sequence[float], b: Sequence[float]) -> tuple[float, float, float, float]:
    """Return the Hamilton product a ⊗ b of quaternions (x, y, z, w): rotate by b, then by a.

    (The simulator keeps its own copy, ``sim.camera.multiply``: it imports nothing of the
    pipeline it is the truth for.)
    """
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return (
        aw * bx + ax * bw + ay * bz - az * by,
        aw * by - ax * bz + ay * bw + az * bx,
        aw * bz + ax * by - ay * bx + az * bw,
        aw * bw - ax * bx - ay * by - az * bz,
    )


def quaternion_matrix(q: Sequence[float]) -> FloatArray:
    """Return the 3×3 rotation matrix of the unit quaternion ``q`` = (x, y, z, w).

    ``q`` is normalised first (poses serialised with a few digits are not exactly unit);
    a zero or non-finite quaternion raises ``DatasetError``.
    """
    if len(q) != 4:
        raise DatasetError(
            f"a quaternion has 4 components (x, y, z, w), got {len(q)}", field="orientation"
        )
    x, y, z, w = (float(c) for c in q)
    norm = math.sqrt(x * x + y * y + z * z + w * w)
    if not math.isfinite(norm) or norm < 1e-9:
        raise DatasetError(f"quaternion {tuple(q)} is not a rotation", field="orientation")
    x, y, z, w = x / norm, y / norm, z / norm, w / norm
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


def to_map(points: FloatArray, pose: Pose) -> FloatArray:
    """Return optical-frame ``points`` (N, 3) in the map frame (m): ``R(q) @ p + t``.

    ``pose`` is the camera's *optical* frame (x right, y down, z forward) in the map, as the
    dataset's ``camera_odom`` stores it.
    """
    rotation = quaternion_matrix(pose.orientation)
    return points @ rotation.T + np.asarray(pose.position, dtype=np.float64)


def inliers(points: FloatArray) -> FloatArray:
    """Return the points without outliers (``OUTLIER_MADS``), or all of them if too few remain."""
    median = np.median(points, axis=0)
    distance = np.linalg.norm(points - median, axis=1)
    typical = float(np.median(distance))
    spread = 1.4826 * float(np.median(np.abs(distance - typical)))
    kept = points[distance <= typical + OUTLIER_MADS * spread]
    return kept if len(kept) >= MIN_POINTS else points


@dataclass(frozen=True, slots=True)
class Extent:
    """An axis-aligned box in the map frame (m), corners ``lo`` and ``hi``: what of an object
    was seen. Its ``centre`` is the position estimate; ``union`` fuses views of an object that
    did not move (§V-A: the paper gathers views "from multiple perspectives")."""

    lo: Vec3
    hi: Vec3

    @property
    def centre(self) -> Vec3:
        """Return the middle of the box."""
        lo, hi = self.lo, self.hi
        return ((lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, (lo[2] + hi[2]) / 2)

    def overlap(self, other: Extent) -> float:
        """Return how much the boxes overlap, in [0, 1]: per axis the shared length over the
        shorter side (sides taken as at least ``MIN_SIDE_M``), multiplied over the axes.

        1 when one box lies within the other — a partial view of an object inside a fuller
        one; 0 when they are apart — the object moved at least its own size.
        """
        ratio = 1.0
        for a0, a1, b0, b1 in zip(self.lo, self.hi, other.lo, other.hi, strict=True):
            shared = min(a1, b1) - max(a0, b0)
            side = max(min(a1 - a0, b1 - b0), MIN_SIDE_M)
            ratio *= min(1.0, max(0.0, shared + MIN_SIDE_M) / side)
        return ratio

    def union(self, other: Extent) -> Extent:
        """Return the smallest box holding both."""
        lo = tuple(min(a, b) for a, b in zip(self.lo, other.lo, strict=True))
        hi = tuple(max(a, b) for a, b in zip(self.hi, other.hi, strict=True))
        return Extent((lo[0], lo[1], lo[2]), (hi[0], hi[1], hi[2]))


def visible_extent(points: FloatArray) -> Extent | None:
    """Return the visible extent of an object from its map-frame points, or None if too few.

    An object's position is the centre of its body, but a depth camera sees only its near
    surface: the median of the points is pulled towards the camera by about the object's radius
    and, for a table seen from above, up to its top. So: drop outliers (``inliers``), then take
    the visible extent along each map axis (from the ``EXTENT_PERCENTILE`` to the
    100 − ``EXTENT_PERCENTILE`` percentile). Its centre is the body's centre whenever the
    object's top or far edge is in view, as it is for objects below the camera; an object seen
    only from the side is placed short of its centre by up to half its depth, and one cut by the
    image border by up to half what is cut. With fewer than ``MIN_POINTS`` points the
    observation is too thin to trust and None is returned.
    """
    if len(points) < MIN_POINTS:
        return None
    lo, hi = np.percentile(inliers(points), [EXTENT_PERCENTILE, 100 - EXTENT_PERCENTILE], axis=0)
    return Extent(
        (float(lo[0]), float(lo[1]), float(lo[2])), (float(hi[0]), float(hi[1]), float(hi[2]))
    )

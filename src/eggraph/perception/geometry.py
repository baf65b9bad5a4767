"""Rigid transforms and robust object centres: masked depth → a map-frame position (§V-A).

The paper retrieves an object's position "by projecting its segmented point cloud from the depth
image". Here: back-project the masked pixels (``CameraIntrinsics.backproject``), move the points
to the map frame with the camera's optical-frame pose (position + quaternion x, y, z, w, in the
REP-103 map frame), and estimate the centre of the object's body from the visible surface
(``object_centre``) — robustly, because segmentation bleeds onto the background at the mask
border and depth sensors return flying pixels there.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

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

EXTENT_PERCENTILE = 0.5
"""The visible extent of an object runs from this percentile of its inlier points to 100 minus
it, per axis: the extremes, less the last stray pixels."""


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


def object_centre(points: FloatArray) -> Vec3 | None:
    """Return an object's centre (m) from its visible map-frame points, or None if too few.

    An object's position is the centre of its body, but a depth camera sees only its near
    surface: the median of the points is pulled towards the camera by about the object's radius
    and, for a table seen from above, up to its top. So: drop outliers (``inliers``), then take
    the middle of the visible extent along each map axis (from the ``EXTENT_PERCENTILE`` to the
    100 − ``EXTENT_PERCENTILE`` percentile). That is the body's centre whenever the object's top
    or far edge is in view, as it is for objects below the camera; an object seen only from the
    side is placed short of its centre by up to half its depth. With fewer than ``MIN_POINTS``
    points the observation is too thin to trust and None is returned.
    """
    if len(points) < MIN_POINTS:
        return None
    lo, hi = np.percentile(inliers(points), [EXTENT_PERCENTILE, 100 - EXTENT_PERCENTILE], axis=0)
    centre = (lo + hi) / 2
    return (float(centre[0]), float(centre[1]), float(centre[2]))

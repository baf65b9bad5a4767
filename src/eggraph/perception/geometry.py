"""Rigid transforms and robust object centres: masked depth → a map-frame position (§V-A).

The paper retrieves an object's position "by projecting its segmented point cloud from the depth
image". Here: back-project the masked pixels (``CameraIntrinsics.backproject``), move the points
to the map frame with the camera's optical-frame pose (position + quaternion x, y, z, w, in the
REP-103 map frame), and take a robust centre — segmentation bleeds onto the background at the
mask border and depth sensors return flying pixels there, so a plain mean would be dragged.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import numpy.typing as npt

from eggraph.errors import DatasetError
from eggraph.graph import Pose, Vec3

FloatArray = npt.NDArray[np.float64]

MIN_POINTS = 10
"""Fewest valid depth points a centre is computed from; fewer is a failed observation."""

OUTLIER_MADS = 3.0
"""Points farther from the median than this many (scaled) median absolute deviations are
dropped before the final centre."""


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


def robust_centre(points: FloatArray) -> Vec3 | None:
    """Return a robust centre of a point cloud (m), or None with too few points.

    The component-wise median; then the points whose distance to it is at most the median
    distance plus ``OUTLIER_MADS`` scaled MADs of the distances (so background pixels at the
    mask border and flying pixels drop out); then the component-wise median of those. With
    fewer than ``MIN_POINTS`` points the observation is too thin to trust and None is returned.
    """
    if len(points) < MIN_POINTS:
        return None
    median = np.median(points, axis=0)
    distance = np.linalg.norm(points - median, axis=1)
    typical = float(np.median(distance))
    spread = 1.4826 * float(np.median(np.abs(distance - typical)))
    inliers = points[distance <= typical + OUTLIER_MADS * spread]
    if len(inliers) >= MIN_POINTS:
        median = np.median(inliers, axis=0)
    return (float(median[0]), float(median[1]), float(median[2]))

"""Instance masks: polygons of pixel vertices rasterized to boolean images (§V-A).

The EGG layout stores an object's segmentation in a frame as a polygon — a list of ``[x, y]``
pixel vertices, what ``cv2.fillPoly`` takes — or as several such polygons for an object split by
an occluder. Rasterizing is the one step between the annotation and the depth pixels that are
back-projected, so every defect (too few vertices, vertices outside the image, no pixel covered)
is refused here with a message, not carried on as an empty point cloud.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import cv2
import numpy as np
import numpy.typing as npt

from eggraph.errors import DatasetError
from eggraph.perception.camera import Pixels

BoolArray = npt.NDArray[np.bool_]

MAX_PIXELS = 5_000
"""Masked pixels measured per object and frame at most: a table at 800×600 covers 10^5, and its
extent percentiles and colour histogram come out the same from an even sample of 5000 (position
errors on simulator data unchanged to 0.1 cm), at a quarter of the time of 20 000."""


def polygons_of(raw: Any, *, field: str = "mask") -> list[npt.NDArray[np.int32]]:
    """Return the polygons in ``raw`` (one ``[[x, y], ...]`` or a list of them) as int arrays.

    Coordinates are rounded to the nearest pixel. One or two vertices are a valid (point or line)
    outline of a sliver, as a contour tracer writes it. Raises ``DatasetError`` (naming
    ``field``) for anything that is not a non-empty list of finite 2-D vertices.
    """
    if not isinstance(raw, (list, tuple)) or not raw:
        raise DatasetError("mask is empty or not a list of [x, y] vertices", field=field)
    nested = isinstance(raw[0], (list, tuple)) and raw[0] and isinstance(raw[0][0], (list, tuple))
    groups = raw if nested else [raw]
    polygons = []
    for group in groups:
        try:
            points = np.asarray(group, dtype=np.float64)
        except (TypeError, ValueError, OverflowError) as err:
            raise DatasetError("mask vertices must be [x, y] number pairs", field=field) from err
        if points.ndim != 2 or points.shape[1] != 2:
            raise DatasetError(
                f"mask vertices must be [x, y] pairs, got shape {points.shape}", field=field
            )
        if not len(points):
            raise DatasetError("mask polygon has no vertices", field=field)
        if not np.isfinite(points).all():
            raise DatasetError("mask has a NaN or infinite vertex", field=field)
        if (np.abs(points) >= 2**31 - 1).any():
            raise DatasetError(
                "mask has a vertex beyond any image (|x| or |y| ≥ 2^31)", field=field
            )
        polygons.append(np.rint(points).astype(np.int32))
    return polygons


@dataclass(frozen=True)
class Mask:
    """A rasterized instance mask, kept as the filled box around its polygons.

    ``box`` is the boolean mask of the pixel rectangle whose top-left pixel is (``x0``, ``y0``):
    an object covers a small part of an 800×600 frame, so working in its box keeps every later
    step (pixel lists, crops) proportional to the object, not to the frame.
    """

    box: BoolArray
    x0: int
    y0: int

    @property
    def area(self) -> int:
        """Return the number of masked pixels."""
        return int(np.count_nonzero(self.box))

    @property
    def bounds(self) -> tuple[int, int, int, int]:
        """Return (x0, y0, x1, y1), the half-open pixel box of the mask in the frame."""
        height, width = self.box.shape
        return self.x0, self.y0, self.x0 + width, self.y0 + height

    def pixels(self, limit: int = MAX_PIXELS) -> Pixels:
        """Return frame (rows, columns) of the masked pixels, every k-th in raster order if over
        ``limit`` — a deterministic sample spread evenly over the mask."""
        rows, cols = np.nonzero(self.box)
        step = -(-len(rows) // limit)
        if step > 1:
            rows, cols = rows[::step], cols[::step]
        return rows + self.y0, cols + self.x0


def rasterize(raw: Any, width: int, height: int, *, field: str = "mask") -> Mask:
    """Return the ``Mask`` of the polygon(s) ``raw`` in a ``width`` × ``height`` frame (§V-A).

    Every vertex must lie in the image, ``0 <= x <= width`` and ``0 <= y <= height`` (a vertex
    on the far border is common in segmenter output). The filled area must cover at least one
    pixel. Both are refused with a ``DatasetError`` naming ``field``: a mask outside the image
    means the mask belongs to another camera or frame, and its depth would be meaningless.
    """
    polygons = polygons_of(raw, field=field)
    points = np.vstack(polygons)
    xs, ys = points[:, 0], points[:, 1]
    if xs.min() < 0 or ys.min() < 0 or xs.max() > width or ys.max() > height:
        raise DatasetError(
            f"mask vertex outside the {width}x{height} image "
            f"(x in [{xs.min()}, {xs.max()}], y in [{ys.min()}, {ys.max()}])",
            field=field,
        )
    x0, y0 = int(xs.min()), int(ys.min())
    x1, y1 = min(int(xs.max()), width - 1) + 1, min(int(ys.max()), height - 1) + 1
    canvas = np.zeros((max(1, y1 - y0), max(1, x1 - x0)), dtype=np.uint8)
    cv2.fillPoly(canvas, [p - (x0, y0) for p in polygons], 1)
    if not canvas.any():
        raise DatasetError("mask covers no pixel", field=field)
    return Mask(canvas.astype(bool), x0, y0)

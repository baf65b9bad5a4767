"""Instance masks: polygons of pixel vertices rasterized to boolean images (§V-A).

The EGG layout stores an object's segmentation in a frame as a polygon — a list of ``[x, y]``
pixel vertices, what ``cv2.fillPoly`` takes — or as several such polygons for an object split by
an occluder. Rasterizing is the one step between the annotation and the depth pixels that are
back-projected, so every defect (too few vertices, vertices outside the image, no pixel covered)
is refused here with a message, not carried on as an empty point cloud.
"""

from __future__ import annotations

from typing import Any

import cv2
import numpy as np
import numpy.typing as npt

from eggraph.errors import DatasetError

BoolArray = npt.NDArray[np.bool_]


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
        except (TypeError, ValueError) as err:
            raise DatasetError("mask vertices must be [x, y] number pairs", field=field) from err
        if points.ndim != 2 or points.shape[1] != 2:
            raise DatasetError(
                f"mask vertices must be [x, y] pairs, got shape {points.shape}", field=field
            )
        if not len(points):
            raise DatasetError("mask polygon has no vertices", field=field)
        if not np.isfinite(points).all():
            raise DatasetError("mask has a NaN or infinite vertex", field=field)
        polygons.append(np.rint(points).astype(np.int32))
    return polygons


def rasterize(raw: Any, width: int, height: int, *, field: str = "mask") -> BoolArray:
    """Return the (height, width) boolean mask of the polygon(s) ``raw`` (§V-A).

    Every vertex must lie in the image, ``0 <= x <= width`` and ``0 <= y <= height`` (a vertex
    on the far border is common in segmenter output). The filled area must cover at least one
    pixel. Both are refused with a ``DatasetError`` naming ``field``: a mask outside the image
    means the mask belongs to another camera or frame, and its depth would be meaningless.
    """
    polygons = polygons_of(raw, field=field)
    for poly in polygons:
        xs, ys = poly[:, 0], poly[:, 1]
        if xs.min() < 0 or ys.min() < 0 or xs.max() > width or ys.max() > height:
            raise DatasetError(
                f"mask vertex outside the {width}x{height} image "
                f"(x in [{xs.min()}, {xs.max()}], y in [{ys.min()}, {ys.max()}])",
                field=field,
            )
    canvas = np.zeros((height, width), dtype=np.uint8)
    cv2.fillPoly(canvas, polygons, 1)
    mask = canvas.astype(bool)
    if not mask.any():
        raise DatasetError("mask covers no pixel", field=field)
    return mask


def bounding_box(mask: BoolArray) -> tuple[int, int, int, int]:
    """Return (x0, y0, x1, y1), the half-open pixel box around a non-empty mask."""
    rows = np.flatnonzero(mask.any(axis=1))
    cols = np.flatnonzero(mask.any(axis=0))
    return int(cols[0]), int(rows[0]), int(cols[-1]) + 1, int(rows[-1]) + 1


MAX_PIXELS = 20_000
"""Masked pixels measured per object and frame at most: a table at 800×600 covers 10^5, and its
extent percentiles and colour histogram are as good from an even fifth of them."""


def sample_pixels(
    mask: BoolArray, limit: int = MAX_PIXELS
) -> tuple[npt.NDArray[np.intp], npt.NDArray[np.intp]]:
    """Return (rows, columns) of the masked pixels, every k-th in raster order if over ``limit``.

    The stride is deterministic (same input, same sample) and spreads the sample evenly.
    """
    rows, cols = np.nonzero(mask)
    step = -(-len(rows) // limit)
    return (rows[::step], cols[::step]) if step > 1 else (rows, cols)

"""Instance masks as polygons: what the EGG layout stores as ``first_mask``/``last_mask``.

A polygon is a list of ``[x, y]`` pixel vertices (x = column, y = row), exactly what
``cv2.fillPoly`` takes. A mask split by an occluder keeps its largest piece, as an annotator's
single outline would; holes are filled.
"""

from __future__ import annotations

import cv2
import numpy as np
import numpy.typing as npt

BoolArray = npt.NDArray[np.bool_]


def mask_to_polygon(mask: BoolArray) -> list[list[int]]:
    """Return the outline of the largest connected piece of ``mask`` (empty if none)."""
    contours, _ = cv2.findContours(
        mask.astype(np.uint8), cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_SIMPLE
    )
    if not contours:
        return []
    areas = [cv2.contourArea(c) + len(c) for c in contours]
    largest = contours[int(np.argmax(areas))]
    return [[int(x), int(y)] for x, y in largest.reshape(-1, 2)]


def polygon_to_mask(polygon: list[list[int]], height: int, width: int) -> BoolArray:
    """Return the filled polygon as a boolean mask of ``height`` × ``width``."""
    canvas = np.zeros((height, width), dtype=np.uint8)
    if len(polygon) >= 1:
        points = np.asarray(polygon, dtype=np.int32).reshape(-1, 1, 2)
        cv2.fillPoly(canvas, [points], 1)
    return canvas.astype(bool)

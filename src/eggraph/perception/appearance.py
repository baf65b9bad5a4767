"""Appearance of a masked object crop: a colour histogram, its similarity, a colour name (§V-A).

Two uses. Re-identification by appearance compares an observation with the objects already in
the graph: a hue–saturation histogram of the masked pixels is cheap, insensitive to the
robot's distance to the object and, with a separate bin row for dark and unsaturated pixels,
tells a white plate from a grey one. The offline captioner, when no annotation exists, names
the dominant colour (the paper's captions describe appearance: "a red mug").
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import cv2
import numpy as np
import numpy.typing as npt

from eggraph.errors import DatasetError
from eggraph.perception.camera import Pixels

HUE_BINS = 18
"""Hue bins (10° each) for the saturated, lit pixels."""

SAT_BINS = 3
"""Saturation bins for the saturated, lit pixels."""

GREY_BINS = 4
"""Value bins for pixels too dark or too grey to have a hue (black … white)."""

BINS = HUE_BINS * SAT_BINS + GREY_BINS

_CHROMA_MIN_SAT = 40
_CHROMA_MIN_VAL = 40

_PALETTE: dict[str, tuple[int, int, int]] = {
    # name: RGB
    "red": (200, 30, 30),
    "orange": (235, 130, 30),
    "yellow": (230, 210, 40),
    "green": (40, 150, 60),
    "teal": (30, 150, 150),
    "blue": (40, 80, 200),
    "purple": (120, 50, 160),
    "pink": (235, 130, 180),
    "brown": (120, 75, 40),
    "black": (20, 20, 20),
    "grey": (128, 128, 128),
    "white": (235, 235, 235),
}
_PALETTE_LAB = cv2.cvtColor(
    np.array([[rgb[::-1] for rgb in _PALETTE.values()]], dtype=np.uint8), cv2.COLOR_BGR2LAB
)[0].astype(np.float64)


@dataclass(frozen=True, slots=True)
class Appearance:
    """An L1-normalised colour histogram of a masked crop and the crop's median Lab colour.

    ``histogram`` has ``HUE_BINS * SAT_BINS + GREY_BINS`` bins; ``pixels`` is how many masked
    pixels it was made from (its weight when appearances of several views are merged).
    """

    histogram: npt.NDArray[np.float64]
    lab: tuple[float, float, float]
    pixels: int

    def similarity(self, other: Appearance) -> float:
        """Return the Bhattacharyya coefficient of the two histograms, in [0, 1] (1 = same)."""
        return float(np.sqrt(self.histogram * other.histogram).sum())

    def merged(self, other: Appearance) -> Appearance:
        """Return the pixel-weighted mean of two appearances (an object seen in two views)."""
        total = self.pixels + other.pixels
        a, b = self.pixels / total, other.pixels / total
        lab = tuple(a * x + b * y for x, y in zip(self.lab, other.lab, strict=True))
        return Appearance(a * self.histogram + b * other.histogram, (lab[0], lab[1], lab[2]), total)

    def to_json(self) -> dict[str, Any]:
        """Return a JSON mapping (histogram rounded to 5 decimals) for ``object.attributes``."""
        return {
            "histogram": [round(float(v), 5) for v in self.histogram],
            "lab": [round(v, 2) for v in self.lab],
            "pixels": self.pixels,
        }

    @staticmethod
    def from_json(data: dict[str, Any]) -> Appearance | None:
        """Return the appearance stored by ``to_json``, or None if it is not one of this layout."""
        try:
            histogram = np.asarray(data["histogram"], dtype=np.float64)
            lab = tuple(float(v) for v in data["lab"])
            pixels = int(data["pixels"])
        except (KeyError, TypeError, ValueError, OverflowError):
            return None
        if histogram.shape != (BINS,) or len(lab) != 3 or pixels <= 0 or histogram.sum() <= 0:
            return None
        return Appearance(histogram / histogram.sum(), (lab[0], lab[1], lab[2]), pixels)

    def colour_name(self) -> str:
        """Return the palette colour nearest the median colour in CIELAB (e.g. "red")."""
        distance = np.linalg.norm(_PALETTE_LAB - np.asarray(self.lab), axis=1)
        return list(_PALETTE)[int(np.argmin(distance))]


def appearance_of(image: npt.NDArray[np.uint8], pixels: Pixels) -> Appearance:
    """Return the ``Appearance`` of BGR ``image`` at ``pixels`` (rows, columns; see masks).

    Vectorized: the pixels are gathered into one row, converted to HSV and CIELAB once, and
    binned with one ``bincount``. Its weight (``pixels``) is the number of pixels sampled.
    """
    rows, cols = pixels
    if image.ndim != 3 or image.shape[2] != 3:
        raise DatasetError(f"colour frame must be H×W×3, got {image.shape}", field="color")
    if not len(rows):
        raise DatasetError("mask covers no pixel", field="mask")
    row = np.ascontiguousarray(image[rows, cols][None, :, :])
    hsv = cv2.cvtColor(row, cv2.COLOR_BGR2HSV)[0].astype(np.int64)
    lab = cv2.cvtColor(row, cv2.COLOR_BGR2LAB)[0].astype(np.float64)
    h, s, v = hsv[:, 0], hsv[:, 1], hsv[:, 2]
    chroma = (s >= _CHROMA_MIN_SAT) & (v >= _CHROMA_MIN_VAL)
    hue_bin = ((h + 90 // HUE_BINS) % 180) * HUE_BINS // 180  # bins centred on 0° (red)
    sat_bin = np.minimum((s - _CHROMA_MIN_SAT) * SAT_BINS // (256 - _CHROMA_MIN_SAT), SAT_BINS - 1)
    grey_bin = HUE_BINS * SAT_BINS + np.minimum(v * GREY_BINS // 256, GREY_BINS - 1)
    bins = np.where(chroma, hue_bin * SAT_BINS + sat_bin, grey_bin)
    counts = np.bincount(bins, minlength=BINS).astype(np.float64)
    median_lab = np.median(lab, axis=0)
    return Appearance(
        counts / counts.sum(), (median_lab[0], median_lab[1], median_lab[2]), len(bins)
    )

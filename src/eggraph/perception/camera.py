"""The pinhole camera model: intrinsics from YAML, back-projection of depth pixels (§V-A).

The EGG reference stores a camera as a flat YAML mapping ``fx, fy, cx, cy, width, height``
(pixels). Back-projection is into the camera's *optical* frame (x right, y down, z forward, the
frame a depth image is measured in); ``eggraph.perception.geometry`` takes it to the map frame.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt
import yaml

from eggraph.errors import DatasetError

FloatArray = npt.NDArray[np.float64]
Pixels = tuple[npt.NDArray[np.intp], npt.NDArray[np.intp]]
"""Pixel coordinates as (rows, columns) index arrays, as ``np.nonzero`` returns them."""

_KEYS = ("fx", "fy", "cx", "cy", "width", "height")


@dataclass(frozen=True, slots=True)
class CameraIntrinsics:
    """Pinhole intrinsics in pixels: focal lengths, principal point, and the image size."""

    fx: float
    fy: float
    cx: float
    cy: float
    width: int
    height: int

    def __post_init__(self) -> None:
        for name in ("fx", "fy"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0):
                raise DatasetError(
                    f"focal length must be a positive number, got {value!r}", field=name
                )
        for name in ("cx", "cy"):
            if not math.isfinite(getattr(self, name)):
                raise DatasetError("principal point must be finite", field=name)
        for name in ("width", "height"):
            if getattr(self, name) <= 0:
                raise DatasetError("image size must be positive", field=name)

    @property
    def shape(self) -> tuple[int, int]:
        """Return (height, width), the numpy shape of a frame from this camera."""
        return (self.height, self.width)

    @classmethod
    def from_mapping(cls, data: Any, *, file: str | Path | None = None) -> CameraIntrinsics:
        """Return intrinsics from a mapping with ``fx, fy, cx, cy, width, height``.

        Raises ``DatasetError`` naming ``file`` and the missing or malformed key.
        """
        if not isinstance(data, dict):
            raise DatasetError("camera file must hold a mapping of intrinsics", file=file)
        values: dict[str, float] = {}
        for key in _KEYS:
            if key not in data:
                raise DatasetError("missing camera intrinsic", file=file, field=key)
            raw = data[key]
            if isinstance(raw, bool) or not isinstance(raw, (int, float)):
                raise DatasetError(f"expected a number, got {raw!r}", file=file, field=key)
            values[key] = float(raw)
        for key in ("width", "height"):
            if not values[key].is_integer():
                raise DatasetError(
                    f"expected a whole number of pixels, got {values[key]}", file=file, field=key
                )
        try:
            return cls(
                values["fx"],
                values["fy"],
                values["cx"],
                values["cy"],
                int(values["width"]),
                int(values["height"]),
            )
        except DatasetError as err:
            raise DatasetError(err.message, file=file, field=err.field) from err

    def backproject(self, depth: npt.NDArray[np.floating[Any]], pixels: Pixels) -> FloatArray:
        """Return the (N, 3) optical-frame points (m) of ``pixels`` (rows, columns) with valid depth.

        A pixel (u, v) with depth z (m) is ``((u - cx) z / fx, (v - cy) z / fy, z)``. Pixels
        whose depth is zero (no return), negative, NaN or infinite are dropped. Vectorized: one
        gather, no per-pixel Python loop.
        """
        if depth.shape != self.shape:
            raise DatasetError(f"depth shape {depth.shape} != camera {self.shape}", field="depth")
        vs, us = pixels
        z = depth[vs, us].astype(np.float64, copy=False)
        keep = np.isfinite(z) & (z > 0)
        z = z[keep]
        x = (us[keep] - self.cx) * z / self.fx
        y = (vs[keep] - self.cy) * z / self.fy
        return np.column_stack((x, y, z))


def load_camera(path: str | Path) -> CameraIntrinsics:
    """Read intrinsics from a camera YAML (``fx, fy, cx, cy, width, height``)."""
    path = Path(path)
    try:
        data = yaml.safe_load(path.read_text(encoding="utf-8"))
    except OSError as err:
        raise DatasetError(f"cannot read camera file: {err.strerror or err}", file=path) from err
    except UnicodeDecodeError as err:
        raise DatasetError(f"not UTF-8 text: {err}", file=path) from err
    except yaml.YAMLError as err:
        raise DatasetError(f"not valid YAML: {err}".replace("\n", " "), file=path) from err
    return CameraIntrinsics.from_mapping(data, file=path)

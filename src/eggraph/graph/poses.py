"""Poses, and an event's observation poses packed into bytes, losslessly.

An event has a few poses (one per observed frame) and a reader always wants all of them, so a
store keeps them in one column, and an event loaded from a store keeps them packed until they
are read: 10^2 bytes where the objects took 10^3 per event. Layout (little-endian): the pose
count n, then n times (int64 ns), n camera poses (7 float64: position, quaternion), n flags
(1 = a base pose follows), then the base poses that exist (7 float64 each).
"""

from __future__ import annotations

import struct
from collections.abc import Sequence
from dataclasses import dataclass

from eggraph.errors import FormatError

Vec3 = tuple[float, float, float]
Quat = tuple[float, float, float, float]


@dataclass(frozen=True, slots=True)
class Pose:
    """A rigid pose in the map frame: position (m) and quaternion (x, y, z, w)."""

    position: Vec3
    orientation: Quat = (0.0, 0.0, 0.0, 1.0)


@dataclass(frozen=True, slots=True)
class ObservationPose:
    """The robot's base and camera poses at one observed frame, stamped in ns."""

    t: int
    camera: Pose
    base: Pose | None = None


def pack_poses(poses: Sequence[ObservationPose]) -> bytes:
    """Return the bytes of ``poses``.

    One ``struct.pack`` per section over a flat list: a year's build packs 10^5 events, and
    generators over every coordinate cost a tenth of its store writes.
    """
    n = len(poses)
    head: list[float | int] = [n]
    head += [p.t for p in poses]
    bases: list[float] = []
    for p in poses:
        head += p.camera.position
        head += p.camera.orientation
        if p.base is not None:
            bases += p.base.position
            bases += p.base.orientation
    return b"".join(
        (
            struct.pack(f"<I{n}q{7 * n}d", *head),
            bytes(p.base is not None for p in poses),
            struct.pack(f"<{len(bases)}d", *bases),
        )
    )


def unpack_poses(data: bytes) -> tuple[ObservationPose, ...]:
    """Return the poses packed in ``data``; malformed bytes raise ``FormatError``."""
    try:
        (n,) = struct.unpack_from("<I", data)
        times = struct.unpack_from(f"<{n}q", data, 4)
        cameras = struct.unpack_from(f"<{7 * n}d", data, 4 + 8 * n)
        flags = data[4 + 64 * n : 4 + 65 * n]
        bases = struct.unpack_from(f"<{7 * sum(flags)}d", data, 4 + 65 * n)
    except (struct.error, TypeError) as err:
        raise FormatError(f"malformed observation poses: {err}", field="events.poses") from None
    poses: list[ObservationPose] = []
    b = 0
    for i in range(n):
        c = cameras[7 * i : 7 * i + 7]
        base = None
        if flags[i]:
            v = bases[7 * b : 7 * b + 7]
            base = Pose((v[0], v[1], v[2]), (v[3], v[4], v[5], v[6]))
            b += 1
        poses.append(
            ObservationPose(times[i], Pose((c[0], c[1], c[2]), (c[3], c[4], c[5], c[6])), base)
        )
    return tuple(poses)


def checked_packed(data: bytes) -> bytes:
    """Return ``data`` if its length is that of the poses its header and flags announce.

    What a reader that keeps poses packed checks at load, so a damaged column still fails
    there, in one line, rather than at some later read. Raises ``FormatError`` otherwise.
    """
    if len(data) >= 4:
        (n,) = struct.unpack_from("<I", data)
        flags = data[4 + 64 * n : 4 + 65 * n]
        if len(flags) == n and len(data) == 4 + 65 * n + 56 * sum(flags):
            return data
    raise FormatError("malformed observation poses: wrong length", field="events.poses")

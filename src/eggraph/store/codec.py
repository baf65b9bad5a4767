"""Packing an event's observation poses into one column, losslessly.

An event has a few poses (one per observed frame) and a reader always wants all of them, so a
row per pose would triple the rows to read on open for nothing. Layout (little-endian): the
pose count n, then n times (int64 ns), n camera poses (7 float64: position, quaternion), n
flags (1 = a base pose follows), then the base poses that exist (7 float64 each).
"""

from __future__ import annotations

import struct
from collections.abc import Sequence

from eggraph.errors import FormatError
from eggraph.graph import ObservationPose, Pose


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

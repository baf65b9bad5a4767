"""The person as a simple body: where they stand to reach something, their hands, their parts.

The person stands ``STAND_OFF_M`` outside the edge of the support they work at, facing the spot;
what they carry rests on a hand ``HAND_REACH_M`` in front of them at ``HAND_HEIGHT_M``. The
simulator's truth log and the renderer both take carried objects' positions from here, so a held
mug is exactly where it is drawn.
"""

from __future__ import annotations

import math

from eggraph.sim.world import PALETTE, Cylinder, Part, Room, Support, WorldObject

Vec3 = tuple[float, float, float]
Pose2 = tuple[float, float, float]

STAND_OFF_M = 0.4
HAND_REACH_M = 0.34
HAND_SPREAD_M = 0.16
HAND_HEIGHT_M = 0.95
SKIN = (224, 180, 150)


def facing(x: float, y: float, tx: float, ty: float) -> float:
    """Return the yaw (rad) that looks from (x, y) towards (tx, ty)."""
    return round(math.atan2(ty - y, tx - x), 4)


def stand_at(room: Room, support: Support | None, point: tuple[float, float]) -> Pose2:
    """Return the pose (x, y, yaw) from which the person reaches ``point``.

    At a support the person stands at the nearest accessible edge; at a floor fixture (a plant)
    ``support`` is None and they stand between it and the room centre.
    """
    px, py = point
    x0, y0, x1, y1 = room.rect
    margin = 0.3
    if support is None:
        cx, cy, _ = room.centre
        dx, dy = cx - px, cy - py
        norm = math.hypot(dx, dy) or 1.0
        sx, sy = px + 0.6 * dx / norm, py + 0.6 * dy / norm
    else:
        a0, b0, a1, b1 = support.rect
        ca, cb = min(max(px, a0 + 0.1), a1 - 0.1), min(max(py, b0 + 0.1), b1 - 0.1)
        sides = {
            "-y": (ca, b0 - STAND_OFF_M),
            "+y": (ca, b1 + STAND_OFF_M),
            "-x": (a0 - STAND_OFF_M, cb),
            "+x": (a1 + STAND_OFF_M, cb),
        }
        options = [sides[s] for s in support.access]
        inside = [o for o in options if room.contains(o[0], o[1], margin)] or options
        sx, sy = min(inside, key=lambda o: (o[0] - px) ** 2 + (o[1] - py) ** 2)
    sx = min(max(sx, x0 + margin), x1 - margin)
    sy = min(max(sy, y0 + margin), y1 - margin)
    return (round(sx, 3), round(sy, 3), facing(sx, sy, px, py))


def exit_pose(room: Room) -> Pose2:
    """Return the pose at the door, leaving the room."""
    dx, dy = room.door
    return (dx, dy, round(-math.pi / 2, 4))


def hand_point(pose: Pose2, hand: int) -> tuple[float, float]:
    """Return the (x, y) of the right (``hand`` 0) or left (1) hand of a person at ``pose``."""
    x, y, yaw = pose
    side = -HAND_SPREAD_M if hand == 0 else HAND_SPREAD_M
    c, s = math.cos(yaw), math.sin(yaw)
    return (x + HAND_REACH_M * c - side * s, y + HAND_REACH_M * s + side * c)


def held_position(pose: Pose2, hand: int, obj: WorldObject) -> Vec3:
    """Return the position of ``obj`` resting on the given hand (bottom of its body on the palm)."""
    hx, hy = hand_point(pose, hand)
    return (round(hx, 4), round(hy, 4), round(HAND_HEIGHT_M + obj.drop, 4))


def person_parts(
    pose: Pose2, shirt: str, trousers: str, hands: tuple[bool, bool]
) -> tuple[Part, ...]:
    """Return the body at ``pose``: legs, torso, arms, head, and a hand under each load."""
    x, y, yaw = pose
    c, s = math.cos(yaw), math.sin(yaw)

    def at(forward: float, left: float) -> tuple[float, float]:
        return (x + forward * c - left * s, y + forward * s + left * c)

    parts: list[Part] = []
    for left in (-0.1, 0.1):
        lx, ly = at(0.0, left)
        parts.append(Part(Cylinder(lx, ly, 0.0, 0.86, 0.07), PALETTE[trousers], "fabric"))
    parts.append(Part(Cylinder(x, y, 0.86, 1.45, 0.17), PALETTE[shirt], "fabric"))
    parts.append(Part(Cylinder(x, y, 1.45, 1.52, 0.05), SKIN, "skin"))
    parts.append(Part(Cylinder(x, y, 1.52, 1.74, 0.1), SKIN, "skin"))
    for hand, busy in enumerate(hands):
        left = HAND_SPREAD_M + 0.06 if hand == 1 else -HAND_SPREAD_M - 0.06
        ax, ay = at(0.0, left)
        parts.append(
            Part(Cylinder(ax, ay, 0.9 if not busy else 1.05, 1.42, 0.045), PALETTE[shirt], "fabric")
        )
        if busy:
            hx, hy = hand_point(pose, hand)
            parts.append(
                Part(Cylinder(hx, hy, HAND_HEIGHT_M - 0.06, HAND_HEIGHT_M, 0.035), SKIN, "skin")
            )
    return tuple(parts)

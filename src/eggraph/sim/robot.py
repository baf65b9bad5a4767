"""Where the robot stands to watch an activity, and how its camera moves during the event.

The robot parks 1.4–3 m from the activity, beside the person rather than behind them, inside the
room and clear of the furniture that stands on the floor, and points its camera at the middle of
what happens; with frames to render it tries several such places and keeps the one whose first
and last views show the involved objects and the person best. During
an event it holds still except for small turns of the base (a few tenths of a degree per frame).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Iterator, Sequence
from itertools import islice

from eggraph.sim.body import Pose2
from eggraph.sim.camera import CameraSpec, RobotPose
from eggraph.sim.dice import Dice
from eggraph.sim.world import Box, Rect, World

Vec3 = tuple[float, float, float]

ROBOT_RADIUS_M = 0.3
#: Directions around the activity, relative to where the person stands: beside the person first
#: (neither looking past their back nor into their face), then further round.
_OFFSETS_RAD = tuple(
    math.radians(d)
    for d in (90, -90, 70, -70, 110, -110, 130, -130, 50, -50, 155, -155, 180, 30, -30)
)
_RADII_M = (2.1, 2.6, 1.7, 3.0, 1.4)


class RobotPlanner:
    """Chooses observation poses in one world (floor obstacles cached per room)."""

    def __init__(self, world: World, camera: CameraSpec) -> None:
        self.world = world
        self.camera = camera
        self._obstacles: dict[str, list[Rect]] = {}

    def obstacles(self, room: str) -> list[Rect]:
        """Return the floor footprints (grown by the robot's radius) of the room's fixtures."""
        if room not in self._obstacles:
            rects: list[Rect] = []
            for fixture in self.world.fixtures_in(room):
                for part in fixture.parts:
                    shape = part.shape
                    if isinstance(shape, Box):
                        if shape.lo[2] > 0.6:
                            continue
                        rect = (shape.lo[0], shape.lo[1], shape.hi[0], shape.hi[1])
                    else:
                        if shape.z0 > 0.6:
                            continue
                        r = shape.radius
                        rect = (shape.cx - r, shape.cy - r, shape.cx + r, shape.cy + r)
                    g = ROBOT_RADIUS_M
                    rects.append((rect[0] - g, rect[1] - g, rect[2] + g, rect[3] + g))
            self._obstacles[room] = rects
        return self._obstacles[room]

    def candidates(
        self, room_name: str, focus: Vec3, person: Sequence[Pose2]
    ) -> Iterator[RobotPose]:
        """Yield the free poses around ``focus``, best guess first (deterministic order).

        If no ring position is free, yield the room centre.
        """
        room = self.world.rooms[room_name]
        fx, fy, _ = focus
        px, py, pyaw = person[0]
        away = math.hypot(py - fy, px - fx) > 0.05
        back = math.atan2(py - fy, px - fx) if away else pyaw + math.pi
        obstacles = self.obstacles(room_name)
        margin = ROBOT_RADIUS_M + 0.1
        found = False
        for radius in _RADII_M:
            for offset in _OFFSETS_RAD:
                angle = back + offset
                x, y = fx + radius * math.cos(angle), fy + radius * math.sin(angle)
                if not room.contains(x, y, margin):
                    continue
                if any(a <= x <= c and b <= y <= d for a, b, c, d in obstacles):
                    continue
                if any((x - q[0]) ** 2 + (y - q[1]) ** 2 < 0.36 for q in person):
                    continue
                found = True
                yield self.looking_at(x, y, focus)
        if not found:
            cx, cy, _ = room.centre
            yield self.looking_at(cx, cy, focus)

    def looking_at(self, x: float, y: float, focus: Vec3) -> RobotPose:
        """Return the pose at (x, y) whose camera looks at ``focus``."""
        fx, fy, fz = focus
        yaw = math.atan2(fy - y, fx - x)
        distance = math.hypot(fx - x, fy - y)
        pitch = math.atan2(
            self.camera.mount_height_m - fz, max(distance - self.camera.mount_forward_m, 0.1)
        )
        return RobotPose(
            round(x, 4), round(y, 4), round(yaw, 5), round(min(max(pitch, -0.2), 0.75), 5)
        )

    def choose(
        self,
        candidates: Iterable[RobotPose],
        score: Callable[[RobotPose], float] | None = None,
        perfect: float = math.inf,
        limit: int = 16,
    ) -> RobotPose:
        """Return the first candidate, or the best-scoring of the first ``limit`` (ties: earlier).

        Scoring stops at the first candidate that reaches ``perfect``.
        """
        poses = iter(candidates)
        first = next(poses)
        if score is None:
            return first
        best, best_score = first, score(first)
        for pose in islice(poses, limit - 1):
            if best_score >= perfect:
                break
            value = score(pose)
            if value > best_score:
                best, best_score = pose, value
        return best


def frame_poses(pose: RobotPose, count: int, dice: Dice) -> list[RobotPose]:
    """Return the robot pose at each of ``count`` frames: small base turns around ``pose``."""
    return [
        RobotPose(
            pose.x,
            pose.y,
            round(pose.yaw + (0.0 if k == 0 else dice.uniform(-0.01, 0.01)), 5),
            pose.pitch,
        )
        for k in range(count)
    ]


def focus_of(points: Sequence[Vec3]) -> Vec3:
    """Return the mean of ``points`` (what the camera centres on)."""
    n = len(points)
    return (
        sum(p[0] for p in points) / n,
        sum(p[1] for p in points) / n,
        sum(p[2] for p in points) / n,
    )

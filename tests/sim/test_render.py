"""The renderer's geometry: z-depth, instance ids, the optical-frame pose convention, sensor effects."""

from __future__ import annotations

import math

import numpy as np
import pytest

from eggraph.sim.camera import CameraSpec, RobotPose, matrix_from_quaternion
from eggraph.sim.check import back_project
from eggraph.sim.render import ROOM_INSTANCE, Renderer
from eggraph.sim.world import Box, Cylinder, Part, Room

EXACT = CameraSpec(dropout=0.0, edge_dropout=0.0, noise_per_m2=0.0).scaled(160, 120)


def _room(length: float = 5.0) -> Room:
    return Room(
        "lab",
        "office",
        (0.0, 0.0, length, 4.0),
        2.6,
        (200, 200, 200),
        (120, 120, 120),
        (240, 240, 240),
        (4.0, 0.25),
        (),
    )


def _centre(camera: CameraSpec) -> tuple[int, int]:
    return int(camera.cy), int(camera.cx)


def test_optical_axis_is_forward_and_image_y_is_down() -> None:
    pose = RobotPose(1.0, 2.0, math.pi / 2, 0.3)
    (_, quaternion) = pose.camera_odom(EXACT)
    rotation = matrix_from_quaternion((quaternion[0], quaternion[1], quaternion[2], quaternion[3]))
    forward, right, down = rotation @ [0, 0, 1], rotation @ [1, 0, 0], rotation @ [0, 1, 0]
    assert forward == pytest.approx([0.0, math.cos(0.3), -math.sin(0.3)], abs=1e-5)
    assert right == pytest.approx([1.0, 0.0, 0.0], abs=1e-5)  # facing +y, right is +x
    assert down[2] < -0.9
    assert pose.base_odom() == [
        [1.0, 2.0, 0.0],
        pytest.approx([0.0, 0.0, math.sin(math.pi / 4), math.cos(math.pi / 4)], abs=1e-6),
    ]


def test_depth_is_z_depth_to_the_wall_a_box_and_a_cylinder() -> None:
    renderer = Renderer(EXACT)
    pose = RobotPose(1.0, 2.0, 0.0, 0.0)
    v, u = _centre(EXACT)
    wall = renderer.render(_room(), [], pose, 0)
    assert wall.depth[v, u] == pytest.approx(5.0 - 1.05, abs=1e-5)
    assert wall.instance[v, u] == ROOM_INSTANCE
    box = Part(Box((3.0, 1.8, 1.0), (3.2, 2.2, 1.5)), (255, 0, 0))
    frame = renderer.render(_room(), [(box, 7)], pose, 0)
    assert frame.depth[v, u] == pytest.approx(3.0 - 1.05, abs=1e-5)
    assert frame.instance[v, u] == 7
    blue, green, red = (int(c) for c in frame.colour_bgr[v, u])
    assert red > 2 * green and red > 2 * blue
    off_axis = frame.depth[
        v, u + 10
    ]  # same face, oblique ray: z-depth is still the distance along x
    assert frame.instance[v, u + 10] == 7 and off_axis == pytest.approx(1.95, abs=1e-4)
    cylinder = Part(Cylinder(3.0, 2.0, 0.0, 2.0, 0.1), (0, 255, 0))
    frame = renderer.render(_room(), [(cylinder, 9)], pose, 0)
    assert frame.depth[v, u] == pytest.approx(3.0 - 0.1 - 1.05, abs=1e-4)
    assert frame.instance[v, u] == 9


def test_back_projection_through_the_written_pose_lands_on_the_surface() -> None:
    renderer = Renderer(EXACT)
    pose = RobotPose(0.7, 1.1, 0.35, 0.25)
    box = Part(Box((2.5, 1.4, 0.6), (2.8, 2.0, 1.0)), (0, 0, 255))
    frame = renderer.render(_room(), [(box, 5)], pose, 0)
    mask = frame.instance == 5
    points = back_project(frame.depth, mask, EXACT.intrinsics(), pose.camera_odom(EXACT))
    assert len(points) > 50
    on_front = np.isclose(points[:, 0], 2.5, atol=1e-3)
    on_side = np.isclose(points[:, 1], 1.4, atol=1e-3) | np.isclose(points[:, 2], 1.0, atol=1e-3)
    assert (on_front | on_side).all()
    centroid = frame.surface_centroid(mask)
    assert centroid is not None and np.allclose(points.mean(axis=0), centroid, atol=1e-4)


def test_sensor_drops_far_returns_and_adds_seeded_noise() -> None:
    pose = RobotPose(0.5, 2.0, 0.0, 0.0)
    v, u = _centre(EXACT)
    far = Renderer(EXACT).render(_room(length=9.0), [], pose, 0)
    assert far.depth[v, u] == 0.0 and far.in_range[v, u] == np.False_
    noisy = CameraSpec().scaled(160, 120)
    first = Renderer(noisy).render(_room(), [], pose, 42)
    again = Renderer(noisy).render(_room(), [], pose, 42)
    other = Renderer(noisy).render(_room(), [], pose, 43)
    assert np.array_equal(first.depth, again.depth)
    assert not np.array_equal(first.depth, other.depth)
    returned = first.depth > 0
    assert 0.002 < 1 - returned.mean() < 0.2
    assert np.abs(first.depth[returned] - first.exact_depth[returned]).max() < 0.1

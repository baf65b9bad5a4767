"""Camera model, masks and back-projection: a known pose and depth give a known point (§V-A)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from eggraph.errors import DatasetError
from eggraph.graph import Pose
from eggraph.perception.camera import CameraIntrinsics, load_camera
from eggraph.perception.geometry import Extent, quaternion_matrix, to_map, visible_extent
from eggraph.perception.masks import rasterize

CAMERA = CameraIntrinsics(fx=100.0, fy=100.0, cx=80.0, cy=60.0, width=160, height=120)

# The optical frame of a camera at (1, 2, 1.5) looking along map +x, level: optical z (forward)
# = map x, optical x (right) = map -y, optical y (down) = map -z.
LOOKING_ALONG_X = (-0.5, 0.5, -0.5, 0.5)


def test_quaternion_matrix_is_a_rotation_for_unnormalised_input() -> None:
    r = quaternion_matrix((0.0, 0.0, 2.0, 2.0))  # 90° about z, scaled by 2√2
    assert np.allclose(r @ [1.0, 0.0, 0.0], [0.0, 1.0, 0.0])
    assert np.allclose(r @ r.T, np.eye(3))


def test_quaternion_matrix_refuses_a_zero_quaternion() -> None:
    with pytest.raises(DatasetError, match="not a rotation"):
        quaternion_matrix((0.0, 0.0, 0.0, 0.0))


def test_a_known_pose_and_depth_give_a_known_point() -> None:
    depth = np.full(CAMERA.shape, 2.0, dtype=np.float32)
    mask = np.zeros(CAMERA.shape, dtype=bool)
    mask[60, 80] = True  # the principal point: straight ahead
    mask[60, 130] = True  # 50 px right of it: 1 m right at 2 m depth
    points = CAMERA.backproject(depth, np.nonzero(mask))
    assert np.allclose(points, [[0.0, 0.0, 2.0], [1.0, 0.0, 2.0]])
    world = to_map(points, Pose((1.0, 2.0, 1.5), LOOKING_ALONG_X))
    # Straight ahead is 2 m along +x; "right" of a camera looking along +x is map -y.
    assert np.allclose(world, [[3.0, 2.0, 1.5], [3.0, 1.0, 1.5]])


def test_pixels_below_the_principal_point_are_below_the_camera_in_the_map() -> None:
    depth = np.full(CAMERA.shape, 1.0, dtype=np.float32)
    mask = np.zeros(CAMERA.shape, dtype=bool)
    mask[110, 80] = True  # 50 px down
    world = to_map(
        CAMERA.backproject(depth, np.nonzero(mask)), Pose((0.0, 0.0, 1.0), LOOKING_ALONG_X)
    )
    assert np.allclose(world, [[1.0, 0.0, 0.5]])


def test_backproject_drops_zero_nan_negative_and_infinite_depth() -> None:
    depth = np.full(CAMERA.shape, 1.5, dtype=np.float32)
    depth[0, :4] = [0.0, np.nan, -1.0, np.inf]
    mask = np.zeros(CAMERA.shape, dtype=bool)
    mask[0, :5] = True
    points = CAMERA.backproject(depth, np.nonzero(mask))
    assert points.shape == (1, 3)
    assert points[0, 2] == pytest.approx(1.5)


def test_backproject_refuses_a_depth_of_the_wrong_shape() -> None:
    with pytest.raises(DatasetError, match="shape"):
        CAMERA.backproject(np.ones((10, 10), np.float32), np.nonzero(np.ones((10, 10), bool)))


def test_visible_extent_is_the_middle_of_the_body_without_background_and_flying_pixels() -> None:
    rng = np.random.default_rng(0)
    body = rng.uniform([0.9, 1.9, 0.7], [1.1, 2.1, 0.9], size=(2000, 3))
    background = rng.normal([4.0, 2.0, 0.8], 0.02, size=(60, 3))  # mask bled onto a far wall
    flying = rng.uniform(-5, 5, size=(10, 3))
    extent = visible_extent(np.vstack([body, background, flying]))
    assert extent is not None
    centre = extent.centre
    assert math.dist(centre, (1.0, 2.0, 0.8)) < 0.005


def test_visible_extent_finds_a_mug_seen_from_above_not_its_near_side() -> None:
    """A mug (r = 4 cm) below the camera: its top disc and near side are in view."""
    rng = np.random.default_rng(1)
    angle = rng.uniform(np.pi / 2, 3 * np.pi / 2, 600)  # the half of the side facing -x
    side = np.column_stack(
        (1.0 + 0.04 * np.cos(angle), 2.0 + 0.04 * np.sin(angle), rng.uniform(0.8, 0.9, 600))
    )
    radius, turn = 0.04 * np.sqrt(rng.uniform(0, 1, 300)), rng.uniform(0, 2 * np.pi, 300)
    top = np.column_stack(
        (1.0 + radius * np.cos(turn), 2.0 + radius * np.sin(turn), np.full(300, 0.9))
    )
    points = np.vstack([side, top])
    extent = visible_extent(points)
    assert extent is not None
    centre = extent.centre
    assert math.dist(centre, (1.0, 2.0, 0.85)) < 0.004
    assert math.dist(np.median(points, axis=0), (1.0, 2.0, 0.85)) > 0.02  # a plain median's error


def test_visible_extent_of_a_table_top_is_its_middle() -> None:
    """A table top seen from above: the middle of what is in view."""
    u, v = np.meshgrid(np.linspace(0, 1.2, 60), np.linspace(0, 0.8, 40))
    points = np.column_stack((u.ravel(), v.ravel(), np.full(u.size, 0.75)))
    extent = visible_extent(points)
    assert extent is not None
    assert extent.centre == pytest.approx((0.6, 0.4, 0.75), abs=0.01)


def test_visible_extent_needs_enough_points() -> None:
    assert visible_extent(np.ones((3, 3))) is None


def test_extents_overlap_when_one_view_lies_within_another_and_not_after_a_move() -> None:
    desk = Extent((0.0, 0.0, 0.0), (1.5, 0.7, 0.75))
    cut_view = Extent((0.1, 0.0, 0.33), (1.5, 0.7, 0.75))  # legs cut by the image border
    assert desk.overlap(cut_view) == pytest.approx(1.0)
    assert desk.union(cut_view) == desk
    mug = Extent((1.0, 2.0, 0.75), (1.084, 2.084, 0.845))
    slid = Extent((1.06, 2.0, 0.75), (1.144, 2.084, 0.845))  # moved 6 cm: most of it elsewhere
    assert mug.overlap(slid) < 0.5
    phone = Extent((0.0, 0.0, 0.750), (0.075, 0.155, 0.760))
    again = Extent((0.002, 0.001, 0.753), (0.077, 0.156, 0.763))  # 3 mm of depth noise
    assert phone.overlap(again) > 0.9
    assert mug.union(slid).centre == pytest.approx((1.072, 2.042, 0.7975))


def test_rasterize_fills_a_polygon_inclusive_of_its_vertices() -> None:
    mask = rasterize([[10, 20], [19, 20], [19, 29], [10, 29]], 160, 120)
    assert mask.area == 100
    assert mask.bounds == (10, 20, 20, 30)
    rows, cols = mask.pixels()
    assert (rows.min(), rows.max(), cols.min(), cols.max()) == (20, 29, 10, 19)


def test_a_vertex_on_the_far_border_is_inside_the_image() -> None:
    mask = rasterize([[150, 110], [160, 110], [160, 120], [150, 120]], 160, 120)
    assert mask.bounds == (150, 110, 160, 120)
    assert mask.area == 100


def test_mask_pixels_thin_large_masks_evenly_and_keep_small_ones() -> None:
    mask = rasterize([[10, 10], [149, 10], [149, 109], [10, 109]], 160, 120)  # 14 000 pixels
    rows, cols = mask.pixels(limit=1000)
    assert 900 <= len(rows) <= 1000
    assert rows.min() < 15 and rows.max() > 105  # spread over the whole mask
    assert ((rows >= 10) & (rows < 110) & (cols >= 10) & (cols < 150)).all()
    assert len(mask.pixels(limit=20_000)[0]) == 14_000


def test_rasterize_takes_several_polygons() -> None:
    squares = [[[0, 0], [4, 0], [4, 4], [0, 4]], [[10, 10], [14, 10], [14, 14], [10, 14]]]
    assert rasterize(squares, 160, 120).area == 50


@pytest.mark.parametrize(
    ("polygon", "message"),
    [
        ([[10, 10], [200, 10], [200, 50]], "outside the 160x120 image"),
        ([[-5, 10], [20, 10], [20, 30]], "outside"),
        ([[10, 10], [20, 10]], None),  # a line: a sliver's outline
        ([[]], "pairs"),
        ([], "empty"),
        ([[10, 10], [20, 10], [float("nan"), 5]], "NaN"),
        ([[10, 10], [10, 10], [10, 10]], None),  # a degenerate polygon still covers its pixel
        ([["a", 1], [2, 3], [4, 5]], "number pairs"),
    ],
)
def test_rasterize_refuses_bad_masks(polygon: list[object], message: str | None) -> None:
    if message is None:
        assert rasterize(polygon, 160, 120).area in {1, 11}
        return
    with pytest.raises(DatasetError, match=message) as info:
        rasterize(polygon, 160, 120, field="objects_of_interest.mug.first_mask")
    assert info.value.field == "objects_of_interest.mug.first_mask"


def test_load_camera_reads_the_reference_yaml(tmp_path: Path) -> None:
    path = tmp_path / "cam.yaml"
    path.write_text("cx: 409.7\ncy: 300.5\nfx: 693.0\nfy: 693.2\nheight: 600\nwidth: 800\n")
    camera = load_camera(path)
    assert camera.shape == (600, 800)
    assert camera.fx == pytest.approx(693.0)


@pytest.mark.parametrize(
    ("text", "field"),
    [
        ("cx: 1\ncy: 1\nfx: 1\nheight: 6\nwidth: 8\n", "fy"),
        ("cx: 1\ncy: 1\nfx: 0\nfy: 1\nheight: 6\nwidth: 8\n", "fx"),
        ("cx: 1\ncy: 1\nfx: 1\nfy: 1\nheight: 6.5\nwidth: 8\n", "height"),
        ("cx: a\ncy: 1\nfx: 1\nfy: 1\nheight: 6\nwidth: 8\n", "cx"),
    ],
)
def test_load_camera_names_the_file_and_the_bad_key(tmp_path: Path, text: str, field: str) -> None:
    path = tmp_path / "cam.yaml"
    path.write_text(text)
    with pytest.raises(DatasetError) as info:
        load_camera(path)
    assert info.value.field == field
    assert info.value.file == str(path)


def test_load_camera_reports_a_missing_file(tmp_path: Path) -> None:
    with pytest.raises(DatasetError, match="cannot read camera file"):
        load_camera(tmp_path / "nope.yaml")

"""ROS bags (ROS 1 and 2, odometry or TF poses) become EGG-layout datasets that egg build reads."""

from __future__ import annotations

import json
import math
import os
from pathlib import Path

import pytest
import yaml
from typer.testing import CliRunner

from eggraph.cli import app
from eggraph.formats import load
from eggraph.ingest import build_graph

from .rosbag_synth import FRAMES, OBJECT, T0, write_bag, write_events

pytest.importorskip("rosbags", reason="rosbags (extra 'bags') not installed")
runner = CliRunner()

TOPICS = [
    "--color",
    "/camera/color/image_raw",
    "--depth",
    "/camera/depth/image_rect_raw",
    "--camera-info",
    "/camera/color/camera_info",
]


@pytest.mark.parametrize(
    ("ros1", "poses"),
    [
        (False, ["--odom", "/odom"]),
        (True, ["--tf", "map:camera_color_optical_frame"]),
        (False, ["--tf", "map:camera_color_optical_frame"]),
    ],
    ids=["ros2-odom", "ros1-tf", "ros2-tf"],
)
def test_a_bag_becomes_a_dataset_and_the_object_lands_where_it_is(
    tmp_path: Path, ros1: bool, poses: list[str]
) -> None:
    bag = write_bag(tmp_path / ("rec.bag" if ros1 else "rec"), ros1=ros1, use_tf="--tf" in poses)
    events = write_events(tmp_path / "events.yaml")
    dataset = tmp_path / "dataset"
    result = runner.invoke(
        app,
        [
            "import",
            "bag",
            str(bag),
            *TOPICS,
            *poses,
            "--events",
            str(events),
            "--timezone",
            "Europe/Helsinki",
            "--max-frames",
            "4",
            "-o",
            str(dataset),
            "--no-progress",
        ],
    )
    assert result.exit_code == 0, result.output
    assert f"{FRAMES} RGB-D frames read, 1 events with 4 frames written" in result.stdout
    camera = yaml.safe_load((dataset / "camera.yaml").read_text())
    assert (camera["fx"], camera["width"], camera["height"]) == (50.0, 64, 48)
    event_yaml = dataset / "batch_1" / "event_0001.yaml"
    spec = yaml.safe_load(event_yaml.read_text())
    # Paths are joined to the YAML's folder, as the reference loader does.
    for key in ("clip_path", "image_path", "image_odometry_file"):
        assert Path(os.path.join(os.path.dirname(event_yaml), spec[key])).exists()  # noqa: PTH118, PTH120
    odometry = json.loads((dataset / "batch_1" / "image_odometry.json").read_text())
    assert [v["timestamp"] for v in odometry.values()] == [
        T0 + k * 100_000_000 for k in (0, 3, 6, 9)
    ]
    # Interpolated (odometry) or chained (TF): frame 3's camera is at x = 0.3.
    assert odometry["1"]["camera_odom"][0] == pytest.approx([0.3, 0.0, 1.0], abs=1e-9)
    report = build_graph(dataset, progress=False)
    assert report.graph.timezone == "Europe/Helsinki"
    (event,) = report.graph.events.values()
    assert event.summary == "The person leaves a red mug on the shelf."
    mug = report.graph.object_named("red_mug")
    assert len(mug.positions) >= 2
    for sample in mug.positions:
        assert math.dist(sample.position, OBJECT) < 0.03


def test_without_events_the_recording_is_cut_into_windows_for_the_vlm(tmp_path: Path) -> None:
    bag = write_bag(tmp_path / "rec", ros1=False, use_tf=False)
    dataset = tmp_path / "dataset"
    result = runner.invoke(
        app,
        [
            "import",
            "bag",
            str(bag),
            *TOPICS,
            "--odom",
            "/odom",
            "--captioner",
            "vlm",
            "--window",
            "0.5",
            "-o",
            str(dataset),
            "--no-progress",
        ],
    )
    assert result.exit_code == 0, result.output
    assert "--captioner vlm" in result.stdout
    yamls = sorted((dataset / "batch_1").glob("*.yaml"))
    assert len(yamls) == 2
    spec = yaml.safe_load(yamls[0].read_text())
    assert spec["objects_of_interest"] == {} and spec["location"] == "unknown"
    report = build_graph(dataset, progress=False)
    assert len(report.graph.events) == 2


@pytest.mark.parametrize(
    ("change", "fragment"),
    [
        (["--color", "/nope"], "no topic '/nope' in the bag"),
        (["--tf", "map:nowhere"], "no colour frame has a depth frame and a pose"),
        (["--tf", "map"], "--tf: expected MAP:CAMERA_FRAME"),
    ],
)
def test_bad_arguments_are_one_line_and_exit_2(
    tmp_path: Path, change: list[str], fragment: str
) -> None:
    bag = write_bag(tmp_path / "rec", ros1=False, use_tf=False)
    events = write_events(tmp_path / "events.yaml")
    args = [*TOPICS, "--events", str(events)]
    if change[0] == "--color":
        args[1] = change[1]
        args += ["--odom", "/odom"]
    else:
        args += change
    result = runner.invoke(
        app, ["import", "bag", str(bag), *args, "-o", str(tmp_path / "ds"), "--no-progress"]
    )
    assert result.exit_code == 2, result.output
    (line,) = result.stderr.strip().splitlines()
    assert fragment in line


def test_a_file_that_is_not_a_bag_is_one_line(tmp_path: Path) -> None:
    fake = tmp_path / "fake.bag"
    fake.write_bytes(b"#ROSBAG V2.0\n\x00\x01garbage")
    events = write_events(tmp_path / "events.yaml")
    result = runner.invoke(
        app,
        [
            "import",
            "bag",
            str(fake),
            *TOPICS,
            "--odom",
            "/odom",
            "--events",
            str(events),
            "-o",
            str(tmp_path / "ds"),
            "--no-progress",
        ],
    )
    assert result.exit_code == 2
    (line,) = result.stderr.strip().splitlines()
    assert str(fake) in line


def test_a_dataset_from_a_bag_builds_through_the_cli(tmp_path: Path) -> None:
    bag = write_bag(tmp_path / "rec", ros1=False, use_tf=False)
    dataset = tmp_path / "dataset"
    runner.invoke(
        app,
        [
            "import",
            "bag",
            str(bag),
            *TOPICS,
            "--odom",
            "/odom",
            "--events",
            str(write_events(tmp_path / "e.yaml")),
            "-o",
            str(dataset),
            "--no-progress",
        ],
    )
    graph_file = tmp_path / "graph.json"
    result = runner.invoke(app, ["build", str(dataset), "-o", str(graph_file), "--no-progress"])
    assert result.exit_code == 0, result.output
    assert load(graph_file).object_named("red_mug").object_class == "mug"

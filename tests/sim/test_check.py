"""``egg sim --check`` passes on what the simulator writes and catches a broken pose or camera."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest
import yaml

from eggraph.errors import DatasetError
from eggraph.sim import check_dataset


def test_self_check_passes_with_millimetre_median(rendered: Path) -> None:
    report = check_dataset(rendered)
    assert report.masks >= 20 and report.passed
    assert report.median_m <= 0.01
    assert report.centre_median_m > report.median_m  # the visible surface is not the centre


def test_a_shifted_camera_pose_fails_the_check(rendered: Path, tmp_path: Path) -> None:
    broken = tmp_path / "broken"
    shutil.copytree(rendered, broken)
    for odometry_file in broken.glob("batch_*/image_odometry.json"):
        odometry = json.loads(odometry_file.read_text())
        for entry in odometry.values():
            entry["camera_odom"][0][0] += 0.05
        odometry_file.write_text(json.dumps(odometry))
    report = check_dataset(broken)
    assert not report.passed and report.median_m == pytest.approx(0.05, abs=0.01)


def test_wrong_intrinsics_fail_the_check(rendered: Path, tmp_path: Path) -> None:
    broken = tmp_path / "intrinsics"
    shutil.copytree(rendered, broken)
    camera = yaml.safe_load((broken / "camera.yaml").read_text())
    camera["fx"] *= 1.3
    camera["cx"] += 8
    (broken / "camera.yaml").write_text(yaml.safe_dump(camera))
    assert not check_dataset(broken).passed


def test_a_malformed_event_is_one_dataset_error_naming_the_key(
    rendered: Path, tmp_path: Path
) -> None:
    broken = tmp_path / "keys"
    shutil.copytree(rendered, broken)
    event_file = sorted(broken.glob("batch_1/event_*.yaml"))[0]
    event = yaml.safe_load(event_file.read_text())
    del event["from_frame"]
    event_file.write_text(yaml.safe_dump(event))
    with pytest.raises(DatasetError) as caught:
        check_dataset(broken)
    assert caught.value.field == "from_frame"


def test_records_without_frames_cannot_be_checked(records: Path) -> None:
    with pytest.raises(DatasetError, match="no event YAMLs"):
        check_dataset(records)

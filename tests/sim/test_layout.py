"""The dataset has exactly the EGG reference layout: keys, types, paths and frame ids."""

from __future__ import annotations

import csv
import json
import os
from pathlib import Path

import cv2
import numpy as np
import yaml

from eggraph.clock import parse_wall
from eggraph.sim import MODALITIES, load_truth
from eggraph.sim.dataset import iter_event_yamls

from .conftest import TINY_CAMERA

EVENT_TYPES = {
    "clip_path": str,
    "image_path": str,
    "objects_of_interest": dict,
    "image_odometry_file": str,
    "from_frame": int,
    "to_frame": int,
    "first_person_mask": list,
    "location": str,
    "event_description": str,
}
OBJECT_TYPES = {
    "object_class": str,
    "first_frame": int,
    "last_frame": int,
    "first_mask": list,
    "last_mask": list,
    "description": str,
}


def _polygon_ok(polygon: list[list[int]], width: int, height: int) -> bool:
    return all(
        isinstance(p, list) and len(p) == 2 and 0 <= p[0] < width and 0 <= p[1] < height
        for p in polygon
    )


def test_event_yamls_have_exactly_the_reference_keys_and_types(rendered: Path) -> None:
    yamls = list(iter_event_yamls(rendered))
    assert yamls
    rooms = yaml.safe_load((rendered / "scene.yaml").read_text())["rooms"]
    for path in yamls:
        event = yaml.safe_load(path.read_text())
        assert set(event) == set(EVENT_TYPES), path
        for key, kind in EVENT_TYPES.items():
            assert type(event[key]) is kind, (path, key)
        assert event["location"] in rooms
        assert event["from_frame"] < event["to_frame"]
        assert _polygon_ok(event["first_person_mask"], TINY_CAMERA.width, TINY_CAMERA.height)
        for name, entry in event["objects_of_interest"].items():
            assert set(entry) == set(OBJECT_TYPES), (path, name)
            for key, kind in OBJECT_TYPES.items():
                assert type(entry[key]) is kind, (path, name, key)
            assert event["from_frame"] <= entry["first_frame"] <= entry["last_frame"]
            assert entry["last_frame"] <= event["to_frame"]
            assert len(entry["first_mask"]) >= 3 and len(entry["last_mask"]) >= 3
            assert _polygon_ok(entry["first_mask"], TINY_CAMERA.width, TINY_CAMERA.height)


def _reference_join(event_yaml: Path, reference: str) -> Path:
    """Join a path of an event YAML as the reference loader does: to the YAML's own folder
    (``os.path.join(os.path.dirname(yaml_file), value)``)."""
    return Path(os.path.join(os.path.dirname(event_yaml), reference))  # noqa: PTH118, PTH120


def test_paths_resolve_the_reference_way_and_frame_ids_index_files_and_odometry(
    rendered: Path,
) -> None:
    for path in iter_event_yamls(rendered):
        event = yaml.safe_load(path.read_text())
        assert event["image_path"] == path.stem
        assert event["image_odometry_file"] == "image_odometry.json"
        assert event["clip_path"] == f"{path.stem}/color"
        for key in ("clip_path", "image_path", "image_odometry_file"):
            assert _reference_join(path, event[key]).exists(), (path, key)
        assert _reference_join(path, event["clip_path"]).is_dir()
        image_dir = _reference_join(path, event["image_path"])
        odometry = json.loads(_reference_join(path, event["image_odometry_file"]).read_text())
        stamps = []
        for frame in range(event["from_frame"], event["to_frame"] + 1):
            colour = cv2.imread(str(image_dir / "color" / f"color_frame_{frame:04d}.png"))
            depth = np.load(image_dir / "depth" / f"depth_frame_{frame:04d}.npy")
            assert colour is not None and colour.shape == (TINY_CAMERA.height, TINY_CAMERA.width, 3)
            assert depth.dtype == np.float32 and depth.shape == colour.shape[:2]
            assert (depth == 0).any() and (depth > 0).mean() > 0.5
            entry = odometry[str(frame)]
            assert set(entry) == {"timestamp", "base_odom", "camera_odom"}
            assert isinstance(entry["timestamp"], int)
            for pose in (entry["base_odom"], entry["camera_odom"]):
                assert len(pose) == 2 and len(pose[0]) == 3 and len(pose[1]) == 4
                assert abs(np.linalg.norm(pose[1]) - 1) < 1e-5
            assert entry["base_odom"][0][2] == 0.0
            assert entry["camera_odom"][0][2] == TINY_CAMERA.mount_height_m
            stamps.append(entry["timestamp"])
        assert stamps == sorted(stamps)


def test_frame_ids_run_through_a_batch_without_gaps(rendered: Path) -> None:
    for batch in sorted(rendered.glob("batch_*")):
        odometry = json.loads((batch / "image_odometry.json").read_text())
        assert [int(k) for k in odometry] == list(range(len(odometry)))
        covered: list[int] = []
        for path in sorted(batch.glob("event_*.yaml")):
            event = yaml.safe_load(path.read_text())
            covered += range(event["from_frame"], event["to_frame"] + 1)
        assert covered == list(range(len(odometry)))


def test_camera_scene_and_captions_files(rendered: Path) -> None:
    camera = yaml.safe_load((rendered / "camera.yaml").read_text())
    assert camera == TINY_CAMERA.intrinsics()
    scene = yaml.safe_load((rendered / "scene.yaml").read_text())
    assert scene["timezone"] == "Europe/Helsinki"
    for room in scene["rooms"].values():
        (x0, y0), (x1, y1) = room["bounds"]
        assert x0 <= room["centre"][0] <= x1 and y0 <= room["centre"][1] <= y1
    captions = json.loads((rendered / "object_captions.json").read_text())
    truth = load_truth(rendered)
    assert set(captions) == set(truth.objects)
    assert captions["red_mug_0"] == "A red ceramic mug with a handle."


def test_truth_maps_every_observed_activity_to_its_event_yaml(rendered: Path) -> None:
    truth = load_truth(rendered)
    yamls = {p.relative_to(rendered).as_posix() for p in iter_event_yamls(rendered)}
    mapped = [a.observation["yaml"] for a in truth.activities if a.observation]
    assert sorted(mapped) == sorted(yamls)
    assert all(a.observation is None for a in truth.activities if not a.observed)
    assert any(not a.observed for a in truth.activities)
    for activity in truth.activities:
        assert 1 <= len(activity.involved) <= 5
        assert activity.start < activity.end


def test_questions_csv_keeps_the_reference_three_columns(rendered: Path) -> None:
    lines = (rendered / "questions.csv").read_text().splitlines()
    assert lines[0] == "query|modality|answer"
    rows = list(csv.reader(lines[1:], delimiter="|", quoting=csv.QUOTE_NONE))
    assert len(rows) == 40 and all(len(r) == 3 for r in rows)
    assert {r[1] for r in rows} <= set(MODALITIES)
    for query, modality, answer in rows:
        if modality == "binary":
            assert answer in {"0", "1"}
        if modality == "time_point":
            parse_wall(answer, "Europe/Helsinki")
        assert query.endswith(("?", "."))


def test_questions_jsonl_records_carry_now_facts_and_answerability(rendered: Path) -> None:
    records = [json.loads(line) for line in (rendered / "questions.jsonl").read_text().splitlines()]
    csv_rows = (rendered / "questions.csv").read_text().splitlines()[1:]
    assert [r["question"] for r in records] == [row.split("|")[0] for row in csv_rows]
    truth = load_truth(rendered)
    ids = {a.id for a in truth.activities}
    nows = {r["now"] for r in records}
    assert len(nows) == 1 and next(iter(nows)).endswith("19:00:00")
    for record in records:
        assert set(record) == {
            "id",
            "question",
            "modality",
            "answer",
            "now",
            "intent",
            "facts",
            "answerable",
            "window",
            "seed",
        }
        assert record["seed"] == 3 and isinstance(record["answerable"], bool)
        for fact in record["facts"]:
            assert fact["id"] in ids if fact["kind"] == "event" else fact["name"] in truth.objects
        kind = {
            "text": str,
            "binary": bool,
            "node": list,
            "time_point": str,
            "time_interval": list,
            "duration": float,
            "position": list,
        }[record["modality"]]
        assert isinstance(record["answer"], kind), record
    assert sum(r["answerable"] for r in records) >= 0.7 * len(records)


def test_records_mode_writes_observation_records_and_no_frames(records: Path) -> None:
    assert not list(records.glob("batch_*"))
    truth = load_truth(records)
    observed = [a for a in truth.activities if a.observed]
    lines = (records / "observations.jsonl").read_text().splitlines()
    assert len(lines) == len(observed)
    for line, activity in zip(lines, observed, strict=True):
        record = json.loads(line)
        assert record["activity"] == activity.id
        assert (record["start"], record["end"]) == (activity.start, activity.end)
        assert record["location"] == activity.room
        assert record["event_description"] == activity.caption
        assert [p["timestamp"] for p in record["poses"]] == sorted(
            p["timestamp"] for p in record["poses"]
        )
        assert record["poses"][0]["timestamp"] == activity.start
        assert record["poses"][-1]["timestamp"] == activity.end
        for involvement in activity.involved:
            entry = record["objects"][involvement.name]
            assert entry["first_position"] == list(involvement.first_position)
            assert entry["last_position"] == list(involvement.last_position)
            assert entry["object_class"] == truth.objects[involvement.name].object_class

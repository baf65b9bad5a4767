"""Every reader, fed mutated files: a one-line ``EggError`` or a usable result, never a traceback.

Over 1,200 files in all (each reader's share below). A file that loads must also be usable
afterwards — saved in both formats, its times printed, questions asked — because a bad value
has to fail at load, not in a later command. Failures are collected and reported together with
the reader and the mutation's index, which reproduces it.
"""

from __future__ import annotations

import json
import traceback
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml

from eggraph.clock import format_wall
from eggraph.errors import EggError
from eggraph.formats import load
from eggraph.formats.native import dumps_native
from eggraph.formats.reference import graph_to_reference
from eggraph.graph import EventGroundingGraph
from eggraph.importers.actions import import_actions
from eggraph.importers.bag import read_events
from eggraph.importers.captions import import_captions
from eggraph.importers.hydra import import_hydra
from eggraph.importers.labels import read_label_map
from eggraph.ingest import build_graph
from eggraph.reason.memory import Memory
from tests.graph.random_graphs import make_graph
from tests.importers.shared import current_format

from .mutate import mutants

QUESTIONS = ("When was the mug last used?", "Where is the mug?", "How many events were there?")
T0 = 1_767_261_600 * 1_000_000_000
LOOK_ALONG_X = [[0.0, 0.0, 1.0], [-0.5, 0.5, -0.5, 0.5]]


def use(graph: EventGroundingGraph) -> None:
    """Do with a loaded graph what later commands do: save it, print its times, ask it."""
    dumps_native(graph)
    json.dumps(graph_to_reference(graph))
    span = graph.time_span()
    if span is not None:
        format_wall(span[0], graph.timezone)
        format_wall(span[1], graph.timezone)
    memory = Memory(graph)
    for question in QUESTIONS:
        answer = memory.ask(question)
        assert "internal error" not in answer.explanation, answer.explanation


def run_all(
    name: str,
    files: list[bytes],
    path: Path,
    read: Callable[[Path], Any],
) -> None:
    """Write each file to ``path`` and read it; collect anything but an ``EggError``."""
    failures = []
    loaded = 0
    for i, data in enumerate(files):
        path.write_bytes(data)
        try:
            read(path)
            loaded += 1
        except EggError as err:
            line = err.one_line()
            if "\n" in line:
                failures.append(f"{name}[{i}]: multi-line message {line!r}")
        except Exception:
            failures.append(f"{name}[{i}]: {traceback.format_exc(limit=-3)}")
    assert not failures, "\n".join(failures[:5]) + f"\n({len(failures)} of {len(files)} failed)"
    assert loaded < len(files), f"{name}: no mutation was refused; the mutations do nothing"


def json_mutants(doc: Any, count: int, salt: int) -> list[bytes]:
    return mutants(json.dumps(doc, indent=1), count, parse=json.loads, dump=json.dumps, salt=salt)


def yaml_mutants(doc: Any, count: int, salt: int) -> list[bytes]:
    return mutants(
        yaml.safe_dump(doc, sort_keys=False),
        count,
        parse=yaml.safe_load,
        dump=lambda d: yaml.safe_dump(d, sort_keys=False),
        salt=salt,
    )


# -- graph files ---------------------------------------------------------------------------------


def test_native_graph_files(tmp_path: Path) -> None:
    doc = json.loads(dumps_native(make_graph(5, rooms=2, objects=3, events=4)))
    run_all("native", json_mutants(doc, 150, 1), tmp_path / "g.json", lambda p: use(load(p)))


def test_reference_graph_files(tmp_path: Path) -> None:
    doc = graph_to_reference(make_graph(6, rooms=2, objects=3, events=4))
    run_all("reference", json_mutants(doc, 150, 2), tmp_path / "g.json", lambda p: use(load(p)))


# -- datasets ------------------------------------------------------------------------------------


def tiny_dataset(root: Path) -> Path:
    """A one-event EGG-layout dataset at 32×24: a mug 2 m in front of the camera."""
    batch = root / "batch_1"
    for frame in (0, 1):
        folder = batch / "event_0001"
        (folder / "color").mkdir(parents=True, exist_ok=True)
        (folder / "depth").mkdir(parents=True, exist_ok=True)
        import cv2

        colour = np.full((24, 32, 3), 200, np.uint8)
        colour[8:16, 10:18] = (30, 30, 200)
        depth = np.full((24, 32), 4.0, np.float32)
        depth[8:16, 10:18] = 2.0
        cv2.imwrite(str(folder / "color" / f"color_frame_{frame:04d}.png"), colour)
        np.save(folder / "depth" / f"depth_frame_{frame:04d}.npy", depth)
    odometry = {str(f): {"timestamp": T0 + f * 10**9, "camera_odom": LOOK_ALONG_X} for f in (0, 1)}
    (batch / "image_odometry.json").write_text(json.dumps(odometry))
    (root / "camera.yaml").write_text(
        "fx: 20.0\nfy: 20.0\ncx: 15.5\ncy: 11.5\nwidth: 32\nheight: 24\n"
    )
    (root / "scene.yaml").write_text("timezone: Europe/Helsinki\n")
    (root / "object_captions.json").write_text(json.dumps({"mug": "A red mug."}))
    square = [[10, 8], [17, 8], [17, 15], [10, 15]]
    event = {
        "clip_path": "event_0001/color",
        "image_path": "event_0001",
        "image_odometry_file": "image_odometry.json",
        "from_frame": 0,
        "to_frame": 1,
        "location": "kitchen",
        "event_description": "The person leaves the mug.",
        "objects_of_interest": {
            "mug": {
                "object_class": "mug",
                "first_frame": 0,
                "last_frame": 1,
                "first_mask": square,
                "last_mask": square,
                "description": "left",
            }
        },
    }
    (batch / "event_0001.yaml").write_text(yaml.safe_dump(event, sort_keys=False))
    return root


def build_and_use(root: Path) -> None:
    """Build and use the graph; a skipped event (its one-line reason) counts as refused."""
    report = build_graph(root, progress=False, workers=1)
    use(report.graph)
    for skipped in report.skipped:
        assert "\n" not in skipped.reason, skipped.reason
    if report.skipped:
        raise EggError(report.skipped[0].reason)


@pytest.mark.parametrize(
    ("relative", "count", "kind"),
    [
        ("batch_1/event_0001.yaml", 150, "yaml"),
        ("batch_1/image_odometry.json", 100, "json"),
        ("camera.yaml", 60, "yaml"),
        ("scene.yaml", 40, "yaml"),
        ("object_captions.json", 40, "json"),
    ],
)
def test_dataset_files(tmp_path: Path, relative: str, count: int, kind: str) -> None:
    root = tiny_dataset(tmp_path / "ds")
    target = root / relative
    seed = target.read_text()
    if kind == "json":
        files = json_mutants(json.loads(seed), count, hash(relative) % 1000)
    else:
        files = yaml_mutants(yaml.safe_load(seed), count, len(relative))
    run_all(relative, files, target, lambda _: build_and_use(root))


def test_observation_records(tmp_path: Path) -> None:
    pose = {"timestamp": T0, "camera_odom": LOOK_ALONG_X}
    record = {
        "batch": "batch_1", "event": "event_0001", "start": T0, "end": T0 + 10**9,
        "location": "kitchen", "event_description": "The person leaves the mug.", "poses": [pose],
        "objects": {"mug": {"object_class": "mug", "description": "left", "first_position": [2, 0, 1], "last_position": [2, 0, 1], "first_timestamp": T0, "last_timestamp": T0 + 10**9}},
    }  # fmt: skip
    root = tmp_path / "records"
    root.mkdir()
    files = mutants(json.dumps(record), 100, parse=json.loads, dump=json.dumps, salt=7)
    run_all("observations.jsonl", files, root / "observations.jsonl", lambda _: build_and_use(root))


# -- importers' inputs ---------------------------------------------------------------------------


def hydra_doc() -> dict[str, Any]:
    """A legacy Spark-DSG document: a building, a room, two places, an object, an agent pose."""
    box = {
        "type": "AABB",
        "min": [0.0, 0.0, 0.0],
        "max": [1.0, 1.0, 1.0],
        "world_P_center": [0.5, 0.5, 0.5],
    }
    invalid = {"type": "INVALID", "min": [0, 0, 0], "max": [0, 0, 0], "world_P_center": [0, 0, 0]}

    def node(symbol: str, index: int, layer: int, **attributes: Any) -> dict[str, Any]:
        return {
            "id": (ord(symbol) << 56) + index,
            "layer": layer,
            "attributes": {
                "position": [float(index), 1.0, 0.5],
                "bounding_box": invalid,
                "semantic_label": 0,
                "name": f"{symbol}({index})",
            }
            | attributes,
        }

    nodes = [
        node("B", 0, 5),
        node("R", 0, 4),
        node("p", 1, 3, distance=0.8),
        node("p", 2, 3, distance=0.6),
        node("O", 0, 2, bounding_box=box, semantic_label=5),
        {
            "id": (ord("a") << 56) + 0,
            "layer": 2,
            "prefix": 97,
            "timestamp": 5,
            "attributes": {"position": [0.0, 0.0, 0.0], "type": "AgentNodeAttributes"},
        },
    ]
    ids = [n["id"] for n in nodes]
    edges = [
        {"source": ids[a], "target": ids[b]}
        for a, b in [(0, 1), (1, 2), (1, 3), (2, 3), (2, 4), (2, 5)]
    ]
    return {"directed": False, "multigraph": False, "nodes": nodes, "edges": edges, "layer_ids": [2, 3, 4, 5], "mesh_layer_id": 1, "mesh_edges": []}  # fmt: skip


def test_hydra_scene_graphs(tmp_path: Path) -> None:
    legacy = hydra_doc()
    files = json_mutants(legacy, 60, 11) + json_mutants(current_format(legacy), 60, 12)

    def read(path: Path) -> None:
        graph, _ = import_hydra(path, labels="uhumans2", reader="json")
        use(graph)

    run_all("hydra", files, tmp_path / "dsg.json", read)


def test_caption_memories(tmp_path: Path) -> None:
    memory = {
        str(i): {
            "summary": text,
            "time": T0 + i * 60 * 10**9,
            "position": [i * 0.5, 0.0, 0.0],
            "theta": 0.1 * i,
        }
        for i, text in enumerate(
            [
                "A person <object0> is holding a mug in a kitchen.",
                "He is pouring water from a kettle into the mug on the counter.",
                "A person is using a laptop in an office.",
            ]
        )
    }

    def read(path: Path) -> None:
        graph, _ = import_captions(path, timezone="Europe/Helsinki")
        use(graph)

    run_all("captions", json_mutants(memory, 100, 13), tmp_path / "memory.json", read)


def test_action_logs(tmp_path: Path) -> None:
    steps = [
        {"start": T0, "end": T0 + 4 * 10**9, "location": "kitchen", "triplets": [["person", "verb", "pick-up"], ["pick-up", "dobj", "mug"], ["pick-up", "with", "hand2"], ["mug", "from", "shelf"]]},
        {"start": "2026-01-01 12:01:00", "end": "2026-01-01 12:01:30", "triplets": [["person", "verb", "put"], ["put", "dobj", "mug"], ["mug", "on", "table"]]},
    ]  # fmt: skip
    seed = "\n".join(json.dumps(s) for s in steps) + "\n"

    def parse(text: str) -> Any:
        return [json.loads(line) for line in text.splitlines()]

    def dump(doc: Any) -> str:
        lines = doc if isinstance(doc, list) else [doc]
        return "\n".join(json.dumps(line) for line in lines) + "\n"

    def read(path: Path) -> None:
        graph, _ = import_actions(path, timezone="Europe/Helsinki")
        use(graph)

    run_all(
        "actions", mutants(seed, 100, parse=parse, dump=dump, salt=14), tmp_path / "log.jsonl", read
    )


def test_bag_event_files(tmp_path: Path) -> None:
    square = [[1, 1], [5, 1], [5, 5]]
    events = [{"start": T0, "end": "2026-01-01 12:00:05", "location": "kitchen", "event_description": "x", "objects_of_interest": {"mug": {"object_class": "mug", "first_mask": square, "last_mask": square}}}]  # fmt: skip
    run_all(
        "bag events",
        yaml_mutants(events, 60, 15),
        tmp_path / "events.yaml",
        lambda p: read_events(p, "UTC"),
    )


def test_label_maps(tmp_path: Path) -> None:
    run_all(
        "labels",
        yaml_mutants({5: "chair", 11: "lamp", 16: "table"}, 40, 16),
        tmp_path / "labels.yaml",
        read_label_map,
    )


def test_ros_bags(tmp_path: Path) -> None:
    pytest.importorskip("rosbags", reason="rosbags (extra 'bags') not installed")
    import random

    from eggraph.importers.bag import import_bag
    from tests.importers.rosbag_synth import write_bag, write_events

    from .mutate import mutate_bytes

    seed = write_bag(tmp_path / "seed.bag", ros1=True, use_tf=False).read_bytes()
    events = write_events(tmp_path / "events.yaml")
    rng = random.Random(17)
    files = [mutate_bytes(seed, rng) for _ in range(40)]

    def read(path: Path) -> None:
        import_bag(
            path,
            tmp_path / "dataset",
            color="/camera/color/image_raw",
            depth="/camera/depth/image_rect_raw",
            camera_info="/camera/color/camera_info",
            odom="/odom",
            events=events,
            progress=False,
        )
        build_and_use(tmp_path / "dataset")

    run_all("bag", files, tmp_path / "rec.bag", read)

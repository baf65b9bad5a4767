"""Observation records (the simulator's ``--no-render`` output) and path resolution."""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import yaml
from egg_synth import RED, Square, SynthDataset

from eggraph.ingest import build_graph

S = 1_000_000_000
T0 = 1_767_261_600 * S


def record(
    event: int, start: int, location: str, objects: dict[str, Any], **extra: Any
) -> dict[str, Any]:
    pose = {
        "timestamp": start,
        "base_odom": [[1, 2, 0], [0, 0, 0, 1]],
        "camera_odom": [[1.05, 2, 1.25], [-0.5, 0.5, -0.5, 0.5]],
    }
    return {
        "activity": event,
        "batch": "batch_1",
        "event": f"event_{event:04d}",
        "start": start,
        "end": start + 20 * S,
        "location": location,
        "event_description": f"Event {event}.",
        "poses": [pose, {**pose, "timestamp": start + 20 * S}],
        "objects": objects,
        "person": {"first_position": [0, 0, 1], "last_position": [0, 0, 1]},
        **extra,
    }


def mug(first: list[float], last: list[float], start: int) -> dict[str, Any]:
    return {
        "object_class": "mug",
        "description": "Picked up.",
        "first_position": first,
        "last_position": last,
        "first_timestamp": start,
        "last_timestamp": start + 20 * S,
    }


def write(root: Path, records: list[dict[str, Any] | str]) -> None:
    root.mkdir(exist_ok=True)
    (root / "scene.yaml").write_text(yaml.safe_dump({"timezone": "Europe/Helsinki"}))
    lines = [r if isinstance(r, str) else json.dumps(r) for r in records]
    (root / "observations.jsonl").write_text("".join(f"{line}\n" for line in lines))


def test_records_build_the_same_kind_of_graph(tmp_path: Path) -> None:
    t1, t2 = T0, T0 + 3600 * S
    write(
        tmp_path,
        [
            record(1, t1, "coffee_room", {"red_mug_0": mug([1, 2, 0.95], [1.5, 2, 0.95], t1)}),
            record(2, t2, "office", {"red_mug_0": mug([8, 1, 0.8], [8, 1, 0.8], t2)}),
        ],
    )
    report = build_graph(tmp_path, progress=False)
    g = report.graph
    assert (report.events_added, len(g.rooms), len(g.objects)) == (2, 2, 1)
    mug_node = g.object_named("red_mug_0")
    assert [p.position for p in mug_node.positions] == [
        (1, 2, 0.95),
        (1.5, 2, 0.95),
        (8, 1, 0.8),
        (8, 1, 0.8),
    ]
    first = g.events[g.events_in_order()[0]]
    assert first.summary == "Event 1." and first.position == (1.05, 2, 1.25)
    assert [e.role for e in g.edges_of_event(first.id) if e.kind == "role"] == ["Picked up."]
    assert [(g.rooms[e.parent].name, e.end) for e in g.parent_edges(mug_node.id)] == [
        ("coffee_room", t2),
        ("office", None),
    ]


def test_bad_records_are_skipped_naming_the_line_and_key(tmp_path: Path) -> None:
    good = record(1, T0, "coffee_room", {"red_mug_0": mug([1, 2, 0.95], [1, 2, 0.95], T0)})
    missing = {k: v for k, v in good.items() if k != "location"}
    write(tmp_path, [good, "{not json", missing])
    report = build_graph(tmp_path, progress=False)
    assert report.events_added == 1
    file = tmp_path / "observations.jsonl"
    assert [(s.item, s.reason) for s in report.skipped] == [
        (
            "observations.jsonl line 2",
            f"{file}:2: malformed JSON: Expecting property name enclosed in double quotes",
        ),
        ("observations.jsonl line 3", f"{file}:3: location: missing key"),
    ]


def test_records_append_only_what_is_new_and_appearance_reid_uses_place(tmp_path: Path) -> None:
    t1, t2 = T0, T0 + 3600 * S
    one = record(1, t1, "coffee_room", {"m": mug([1, 2, 0.95], [1.5, 2, 0.95], t1)})
    write(tmp_path, [one])
    g = build_graph(tmp_path, reid="appearance", progress=False).graph
    write(
        tmp_path,
        [one, record(2, t2, "coffee_room", {"other": mug([1.52, 2, 0.95], [1.5, 2, 0.95], t2)})],
    )
    report = build_graph(tmp_path, reid="appearance", graph=g, progress=False)
    assert (report.events_added, report.events_already, report.objects_added) == (1, 1, 0)
    (obj,) = report.graph.objects.values()
    assert (obj.name, obj.caption) == ("mug_0", "A mug seen in the coffee room.")
    assert len(obj.positions) == 4


def test_relative_paths_are_also_found_beside_the_event_yaml(tmp_path: Path) -> None:
    ds = SynthDataset(tmp_path)
    key, path = ds.event(1, "kitchen", [Square("red_mug_0", "mug", RED, 30, 40)])
    spec = yaml.safe_load(path.read_text())
    spec["image_path"] = "event_000"  # batch-relative instead of root-relative
    spec["image_odometry_file"] = "image_odometry.json"
    path.write_text(yaml.safe_dump(spec))
    report = build_graph(tmp_path, progress=False)
    (sighting,) = report.sightings
    assert sighting.first is not None
    assert math.dist(sighting.first, ds.expected[(key, "red_mug_0")][0]) < 1e-6

"""Bad input: every defect gives a message naming the file and key; events are skipped, not fatal."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import yaml
from egg_synth import BLUE, RED, Square, SynthDataset

from eggraph.errors import EggError
from eggraph.ingest import BuildReport, build_graph


def two_events(root: Path) -> tuple[SynthDataset, Path, Path]:
    """A good event and one (``bad``) to break; both in batch 1, frames 0–4 and 5–9."""
    ds = SynthDataset(root)
    _, good = ds.event(1, "kitchen", [Square("mug", "mug", RED, 30, 40)])
    _, bad = ds.event(
        1, "kitchen", [Square("mug", "mug", RED, 30, 40), Square("book", "book", BLUE, 100, 50)]
    )
    return ds, good, bad


def build(root: Path) -> BuildReport:
    report = build_graph(root, progress=False)
    assert report.events_added + len(report.skipped) == 2
    return report


def edit(path: Path, change: dict[str, object]) -> None:
    spec = yaml.safe_load(path.read_text())
    for dotted, value in change.items():
        *parents, leaf = dotted.split(".")
        node = spec
        for part in parents:
            node = node[part]
        if value is None:
            del node[leaf]
        else:
            node[leaf] = value
    path.write_text(yaml.safe_dump(spec))


def frames(root: Path, event: int = 1) -> Path:
    return root / "batch_1" / f"event_{event:03d}"


def test_a_missing_depth_frame_loses_that_position_and_names_the_file(tmp_path: Path) -> None:
    two_events(tmp_path)
    (frames(tmp_path) / "depth" / "depth_frame_0005.npy").unlink()
    report = build(tmp_path)
    assert report.events_added == 2
    assert any("depth_frame_0005.npy: missing depth frame" in w for w in report.warnings)
    lost = [r for r in report.sightings if r.first is None]
    assert {r.label for r in lost} == {"mug", "book"}
    assert all(r.last is not None for r in report.sightings)


def test_an_event_with_no_recoverable_geometry_is_skipped_with_the_reason(tmp_path: Path) -> None:
    two_events(tmp_path)
    for frame in ("0005", "0009"):
        (frames(tmp_path) / "depth" / f"depth_frame_{frame}.npy").unlink()
    report = build(tmp_path)
    assert report.events_added == 1
    (skipped,) = report.skipped
    assert skipped.item == "batch_1/event_001.yaml"
    assert "objects_of_interest: no object position could be recovered" in skipped.reason
    assert "depth_frame_0009.npy" in skipped.reason
    assert len(report.graph.events) == 1


def test_depth_of_the_wrong_shape_is_named(tmp_path: Path) -> None:
    two_events(tmp_path)
    np.save(frames(tmp_path) / "depth" / "depth_frame_0005.npy", np.ones((60, 80), np.float32))
    report = build(tmp_path)
    assert any(
        "depth_frame_0005.npy: depth: depth is float32 (60, 80), expected float metres (120, 160)"
        in w
        for w in report.warnings
    )


@pytest.mark.parametrize("value", [0.0, np.nan])
def test_zero_or_nan_depth_under_a_mask_is_reported(tmp_path: Path, value: float) -> None:
    two_events(tmp_path)
    path = frames(tmp_path) / "depth" / "depth_frame_0005.npy"
    depth = np.load(path)
    depth[40:60, 30:50] = value  # the mug's square
    np.save(path, depth)
    report = build(tmp_path)
    (warning,) = [w for w in report.warnings if "valid depth" in w]
    assert (
        "event_001.yaml: objects_of_interest.mug.first_mask: only 0 of 400 masked pixels" in warning
    )
    mug = next(r for r in report.sightings if r.event.endswith("001.yaml") and r.label == "mug")
    assert mug.first is None and mug.last is not None


@pytest.mark.parametrize(
    ("mask", "message"),
    [
        ([[100, 100], [200, 100], [200, 110]], "mask vertex outside the 160x120 image"),
        ([], "mask is empty"),
    ],
)
def test_a_bad_mask_is_named_by_file_and_key(tmp_path: Path, mask: object, message: str) -> None:
    _, _, bad = two_events(tmp_path)
    edit(bad, {"objects_of_interest.book.first_mask": mask})
    report = build(tmp_path)
    assert any(
        f"event_001.yaml: objects_of_interest.book.first_mask: {message}" in w
        for w in report.warnings
    )


@pytest.mark.parametrize(
    ("key", "value", "field", "message"),
    [
        ("location", None, "location", "missing key"),
        (
            "objects_of_interest.book.first_frame",
            None,
            "objects_of_interest.book.first_frame",
            "missing key",
        ),
        ("from_frame", "soon", "from_frame", "valid integer"),
        ("to_frame", 1, "to_frame", "before from_frame"),
    ],
)
def test_missing_or_malformed_yaml_keys_skip_the_event(
    tmp_path: Path, key: str, value: object, field: str, message: str
) -> None:
    _, _, bad = two_events(tmp_path)
    edit(bad, {key: value})
    (skipped,) = build(tmp_path).skipped
    assert skipped.reason.startswith(f"{bad}: {field}: ")
    assert message in skipped.reason


def test_a_malformed_yaml_file_is_skipped(tmp_path: Path) -> None:
    _, _, bad = two_events(tmp_path)
    bad.write_text("location: [unclosed\n")
    (skipped,) = build(tmp_path).skipped
    assert skipped.reason.startswith(f"{bad}: not valid YAML")


def odometry(root: Path) -> Path:
    return root / "batch_1" / "image_odometry.json"


def test_an_odometry_gap_inside_an_event_is_a_warning(tmp_path: Path) -> None:
    two_events(tmp_path)
    data = json.loads(odometry(tmp_path).read_text())
    del data["7"]
    odometry(tmp_path).write_text(json.dumps(data))
    report = build(tmp_path)
    assert report.events_added == 2
    assert any(
        "image_odometry.json: odometry gap, 1 of frames 5–9 missing" in w for w in report.warnings
    )
    assert len(report.graph.events[report.graph.events_in_order()[1]].poses) == 4


def test_missing_odometry_for_an_event_boundary_skips_it_naming_the_frame(tmp_path: Path) -> None:
    two_events(tmp_path)
    data = json.loads(odometry(tmp_path).read_text())
    del data["5"]
    odometry(tmp_path).write_text(json.dumps(data))
    (skipped,) = build(tmp_path).skipped
    assert skipped.reason == (
        f"{odometry(tmp_path)}: 5: no odometry for frame 5 (named by from_frame in event_001.yaml)"
    )


def test_a_bad_odometry_file_skips_its_events(tmp_path: Path) -> None:
    two_events(tmp_path)
    data = json.loads(odometry(tmp_path).read_text())
    data["3"]["camera_odom"] = [[0, 0], [0, 0, 0, 1]]
    odometry(tmp_path).write_text(json.dumps(data))
    report = build_graph(tmp_path, progress=False)
    assert report.events_added == 0
    assert len(report.skipped) == 2
    assert all(
        s.reason.startswith(f"{odometry(tmp_path)}: 3.camera_odom.0") for s in report.skipped
    )
    odometry(tmp_path).unlink()
    report = build_graph(tmp_path, progress=False)
    assert all(s.reason == f"{odometry(tmp_path)}: no such file" for s in report.skipped)


def test_a_missing_colour_frame_keeps_the_geometry(tmp_path: Path) -> None:
    two_events(tmp_path)
    (frames(tmp_path, 0) / "color" / "color_frame_0000.png").unlink()
    (frames(tmp_path, 0) / "color" / "color_frame_0004.png").unlink()
    report = build(tmp_path)
    assert report.events_added == 2
    assert any(
        "color_frame_0000.png: missing or unreadable colour frame" in w for w in report.warnings
    )
    assert all(r.first is not None for r in report.sightings)


def test_the_summary_lists_skipped_events_and_warning_kinds(tmp_path: Path) -> None:
    from rich.console import Console

    _, _, bad = two_events(tmp_path)
    edit(bad, {"location": None})
    (frames(tmp_path, 0) / "color" / "color_frame_0000.png").unlink()
    console = Console(width=200, record=True)
    console.print(build(tmp_path).summary())
    text = console.export_text()
    assert "1 added, 1 skipped" in text
    assert "batch_1/event_001.yaml" in text and "location: missing key" in text
    assert "missing or unreadable colour frame" in text


def test_an_absurd_frame_range_is_refused_quickly(tmp_path: Path) -> None:
    _, _, bad = two_events(tmp_path)
    edit(bad, {"to_frame": 10**12})
    (skipped,) = build(tmp_path).skipped
    assert "no odometry for frame 1000000000000 (named by to_frame" in skipped.reason


def test_an_unforeseen_error_in_one_event_skips_only_that_event(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    from eggraph.ingest import builder

    _, _, bad = two_events(tmp_path)
    real = builder.observe_event

    def flaky(path: Path, *args: object) -> object:
        if path == bad:
            raise ValueError("boom")
        return real(path, *args)  # type: ignore[arg-type]

    monkeypatch.setattr(builder, "observe_event", flaky)
    (skipped,) = build(tmp_path).skipped
    assert skipped.reason == f"{bad}: unreadable event (ValueError: boom)"


def test_a_graph_with_a_broken_build_record_is_refused(tmp_path: Path) -> None:
    from eggraph.errors import DatasetError
    from eggraph.graph import EventGroundingGraph

    two_events(tmp_path)
    graph = EventGroundingGraph()
    graph.attributes["ingested"] = ["not", "a", "mapping"]
    with pytest.raises(DatasetError, match="build record is not a mapping"):
        build_graph(tmp_path, graph=graph, timezone="UTC", progress=False)


@pytest.mark.parametrize("name", ["camera.yaml", "scene.yaml", "object_captions.json"])
def test_a_dataset_file_that_is_not_utf8_is_one_error_naming_it(tmp_path: Path, name: str) -> None:
    two_events(tmp_path)
    (tmp_path / name).write_bytes(b"fx: \xff\xfe 500\n")
    with pytest.raises(EggError, match=f"{name}: (cannot read|not UTF-8)"):
        build_graph(tmp_path, progress=False)


def test_an_event_yaml_that_is_not_utf8_skips_only_that_event(tmp_path: Path) -> None:
    _, _, bad = two_events(tmp_path)
    bad.write_bytes(b"location: k\xff\xfeitchen\n")
    report = build(tmp_path)
    assert report.events_added == 1
    (skipped,) = report.skipped
    assert "not UTF-8" in skipped.reason

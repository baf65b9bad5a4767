"""The builder on small synthetic EGG-layout datasets with known geometry (§IV-A, §V-A)."""

from __future__ import annotations

import math
from pathlib import Path

import pytest
from egg_synth import BLUE, RED, WHITE, YELLOW, Square, SynthDataset

from eggraph.errors import DatasetError
from eggraph.graph import EventGroundingGraph
from eggraph.ingest import build_graph
from eggraph.ingest.builder import INGESTED


def kitchen_then_office(root: Path) -> SynthDataset:
    """A red mug used in the kitchen, moved there, then seen in the office; a book stays put."""
    ds = SynthDataset(root)
    ds.captions = {"red_mug_0": "A red ceramic mug with a handle."}
    ds.event(
        1,
        "kitchen",
        [
            Square("red_mug_0", "mug", RED, 30, 40),
            Square("blue_book_0", "book", BLUE, 100, 50, depth=2.5),
        ],
        description="Someone poured coffee into the red mug.",
        roles={"red_mug_0": "The person filled it with coffee."},
    )
    ds.event(
        1,
        "kitchen",
        [Square("red_mug_0", "mug", RED, 30, 40)],
        [Square("red_mug_0", "mug", RED, 70, 44)],
    )
    ds.event(2, "office", [Square("red_mug_0", "mug", RED, 60, 40)], camera_xy=(6.0, 1.0))
    return ds


def test_positions_are_the_back_projected_mask_centres(tmp_path: Path) -> None:
    ds = kitchen_then_office(tmp_path)
    report = build_graph(tmp_path, progress=False)
    assert len(report.sightings) == 4
    for record in report.sightings:
        first, last = ds.expected[(record.event, record.label)]
        assert record.first is not None and record.last is not None
        assert math.dist(record.first, first) < 1e-6
        assert math.dist(record.last, last) < 1e-6
    mug = report.graph.object_named("red_mug_0")
    assert len(mug.positions) == 6
    assert [p.t for p in mug.positions] == sorted(p.t for p in mug.positions)
    expected = [
        p
        for r in report.sightings
        if r.label == "red_mug_0"
        for p in ds.expected[(r.event, r.label)]
    ]
    assert all(
        math.dist(p.position, e) < 1e-6 for p, e in zip(mug.positions, expected, strict=True)
    )


def test_views_of_an_object_that_stayed_put_are_fused(tmp_path: Path) -> None:
    """A desk half hidden in one event and whole in the next: both events place it whole."""
    ds = SynthDataset(tmp_path)
    half = Square("desk", "desk", WHITE, 40, 30, size=60, seen_width=30)
    whole = Square("desk", "desk", WHITE, 40, 30, size=60)
    key, _ = ds.event(1, "office", [half])
    ds.event(1, "office", [whole])
    report = build_graph(tmp_path, progress=False)
    true_centre = ds.expected[(key, "desk")][0]
    half_view = report.sightings[0].first
    assert half_view is not None and math.dist(half_view, true_centre) > 0.25  # what it saw
    desk = report.graph.object_named("desk")
    assert len(desk.positions) == 4
    assert all(math.dist(p.position, true_centre) < 1e-6 for p in desk.positions)
    assert desk.attributes["placement"]["since"] == desk.positions[0].t


def test_events_rooms_roles_and_captions(tmp_path: Path) -> None:
    kitchen_then_office(tmp_path)
    report = build_graph(tmp_path, progress=False)
    g = report.graph
    assert g.timezone == "Europe/Helsinki"
    assert (report.events_added, report.objects_added, report.rooms_added) == (3, 2, 2)
    first, second, third = (g.events[i] for i in g.events_in_order())
    assert first.summary == "Someone poured coffee into the red mug."
    assert second.summary == "In the kitchen, someone moved a mug."
    assert third.summary == "In the office, someone used a mug."
    assert first.end - first.start == 4 * 100_000_000  # five frames, 100 ms apart
    assert len(first.poses) == 5
    assert first.position == pytest.approx((0.0, 0.0, 1.0))
    assert g.rooms[third.room].name == "office"
    assert g.rooms[third.room].position == pytest.approx((6.0, 1.0, 1.0))
    mug, book = g.object_named("red_mug_0"), g.object_named("blue_book_0")
    roles = {e.node: e.role for e in g.edges_of_event(first.id) if e.kind == "role"}
    assert roles == {
        mug.id: "The person filled it with coffee.",
        book.id: "The book was used and stayed in place.",
    }
    assert mug.caption == "A red ceramic mug with a handle."
    assert book.caption == "A blue book seen in the kitchen."
    assert "appearance" in mug.attributes


def test_an_object_is_in_a_room_until_it_is_seen_elsewhere(tmp_path: Path) -> None:
    kitchen_then_office(tmp_path)
    g = build_graph(tmp_path, progress=False).graph
    mug = g.object_named("red_mug_0")
    kitchen, office = g.room_named("kitchen"), g.room_named("office")
    edges = sorted(g.parent_edges(mug.id), key=lambda e: e.start)
    third = g.events[g.events_in_order()[2]]
    assert [(e.parent, e.end) for e in edges] == [(kitchen.id, third.start), (office.id, None)]
    assert edges[0].start == g.events[g.events_in_order()[0]].start
    assert g.room_of_object_at(mug.id, third.start - 1) == kitchen.id
    assert g.room_of_object_at(mug.id, third.end) == office.id
    book = g.object_named("blue_book_0")
    assert [(e.parent, e.end) for e in g.parent_edges(book.id)] == [(kitchen.id, None)]


def test_timezone_and_camera_can_be_given(tmp_path: Path) -> None:
    kitchen_then_office(tmp_path)
    camera = tmp_path / "other.yaml"
    camera.write_text((tmp_path / "camera.yaml").read_text())
    (tmp_path / "camera.yaml").unlink()
    with pytest.raises(DatasetError, match="give --camera"):
        build_graph(tmp_path, progress=False)
    g = build_graph(tmp_path, camera=camera, timezone="America/New_York", progress=False).graph
    assert g.timezone == "America/New_York"


def test_a_folder_without_batches_is_refused(tmp_path: Path) -> None:
    with pytest.raises(DatasetError, match="no batch_<n>/ folders"):
        build_graph(tmp_path, progress=False)
    with pytest.raises(DatasetError, match="does not exist"):
        build_graph(tmp_path / "missing", progress=False)


def test_append_adds_only_new_batches(tmp_path: Path) -> None:
    ds = kitchen_then_office(tmp_path / "full")
    full = build_graph(tmp_path / "full", progress=False).graph

    part = SynthDataset(tmp_path / "part")
    part.captions = ds.captions
    part.event(
        1,
        "kitchen",
        [
            Square("red_mug_0", "mug", RED, 30, 40),
            Square("blue_book_0", "book", BLUE, 100, 50, depth=2.5),
        ],
        description="Someone poured coffee into the red mug.",
        roles={"red_mug_0": "The person filled it with coffee."},
    )
    part.event(
        1,
        "kitchen",
        [Square("red_mug_0", "mug", RED, 30, 40)],
        [Square("red_mug_0", "mug", RED, 70, 44)],
    )
    first = build_graph(tmp_path / "part", progress=False)
    assert first.events_added == 2
    part.event(2, "office", [Square("red_mug_0", "mug", RED, 60, 40)], camera_xy=(6.0, 1.0))
    again = build_graph(tmp_path / "part", graph=first.graph, progress=False)
    assert (again.events_added, again.events_already, again.objects_added, again.rooms_added) == (
        1,
        2,
        0,
        1,
    )
    g = again.graph
    assert len(g.events) == len(full.events) == 3
    assert sorted(ingested_keys(g)) == sorted(ingested_keys(full))
    mug, full_mug = g.object_named("red_mug_0"), full.object_named("red_mug_0")
    assert mug.positions == full_mug.positions
    assert [(e.parent, e.start, e.end) for e in g.parent_edges(mug.id)] == [
        (e.parent, e.start, e.end) for e in full.parent_edges(full_mug.id)
    ]
    assert g.room_named("kitchen").position == pytest.approx(full.room_named("kitchen").position)
    nothing = build_graph(tmp_path / "part", graph=g, progress=False)
    assert (nothing.events_added, nothing.events_already) == (0, 3)


def ingested_keys(graph: EventGroundingGraph) -> list[str]:
    return list(graph.attributes[INGESTED]["events"].values())


def test_append_refuses_a_different_timezone(tmp_path: Path) -> None:
    kitchen_then_office(tmp_path)
    g = build_graph(tmp_path, progress=False).graph
    with pytest.raises(DatasetError, match="timezone"):
        build_graph(tmp_path, graph=g, timezone="UTC", progress=False)


def test_appearance_reid_recovers_identities_without_names(tmp_path: Path) -> None:
    """Labels change from event to event; colour, class and place must carry the identity."""
    ds = SynthDataset(tmp_path)
    truth: dict[tuple[str, str], str] = {}

    def event(
        location: str, first: list[Square], last: list[Square], who: list[str], **kw: object
    ) -> None:
        key, _ = ds.event(1, location, first, last, **kw)  # type: ignore[arg-type]
        for square, name in zip(first, who, strict=True):
            truth[(key, square.label)] = name

    event(
        "kitchen",
        [Square("obj1", "mug", RED, 20, 40), Square("obj2", "mug", WHITE, 90, 40)],
        [Square("obj1", "mug", RED, 20, 40), Square("obj2", "mug", WHITE, 90, 40)],
        ["red", "white"],
    )
    event(
        "kitchen",
        [Square("a", "mug", WHITE, 90, 40)],
        [Square("a", "mug", WHITE, 120, 40)],
        ["white"],
    )
    event(
        "kitchen",
        [Square("b", "book", YELLOW, 50, 60), Square("c", "mug", RED, 20, 40)],
        [Square("b", "book", YELLOW, 50, 60), Square("c", "mug", RED, 20, 70)],
        ["book", "red"],
    )
    event(
        "office",
        [Square("x", "mug", RED, 70, 40)],
        [Square("x", "mug", RED, 70, 40)],
        ["red"],
        camera_xy=(8.0, 0.0),
    )
    event(
        "kitchen",
        [Square("y", "mug", WHITE, 120, 40), Square("z", "mug", BLUE, 20, 40)],
        [Square("y", "mug", WHITE, 120, 40), Square("z", "mug", BLUE, 20, 40)],
        ["white", "blue"],
    )

    report = build_graph(tmp_path, reid="appearance", progress=False)
    g = report.graph
    assert len(g.objects) == 4
    assigned = {(r.event, r.label): r.object_name for r in report.sightings}
    groups: dict[str, set[str]] = {}
    for key, name in truth.items():
        groups.setdefault(name, set()).add(assigned[key])
    assert all(len(names) == 1 for names in groups.values()), groups
    assert {next(iter(v)) for v in groups.values()} == {
        "red_mug_0",
        "white_mug_0",
        "yellow_book_0",
        "blue_mug_0",
    }
    red = g.object_named("red_mug_0")
    assert red.caption == "A red mug seen in the kitchen."
    assert [
        g.rooms[e.parent].name for e in sorted(g.parent_edges(red.id), key=lambda e: e.start)
    ] == [
        "kitchen",
        "office",
    ]


def test_appearance_reid_survives_append(tmp_path: Path) -> None:
    ds = SynthDataset(tmp_path)
    ds.event(1, "kitchen", [Square("p", "mug", RED, 20, 40)])
    g = build_graph(tmp_path, reid="appearance", progress=False).graph
    ds.event(2, "kitchen", [Square("q", "mug", RED, 22, 40), Square("r", "mug", WHITE, 90, 40)])
    report = build_graph(tmp_path, reid="appearance", graph=g, progress=False)
    assert report.objects_added == 1
    assert sorted(report.graph.object_named(n).name for n in ("red_mug_0", "white_mug_0")) == [
        "red_mug_0",
        "white_mug_0",
    ]

"""A store loads its events compactly: poses packed, repeated values shared, nothing lost."""

from __future__ import annotations

import sqlite3
from pathlib import Path

import pytest

from eggraph.errors import FormatError
from eggraph.formats.native import dumps_native
from eggraph.graph import EventGroundingGraph, ObservationPose, Pose
from eggraph.store import Store
from eggraph.store.store import _Shared


def repeating_graph() -> EventGroundingGraph:
    """Return events that repeat a summary, a role and a position."""
    graph = EventGroundingGraph("Europe/Helsinki")
    room = graph.add_room("kitchen")
    mug = graph.add_object("mug_0", "mug")
    for k in range(3):
        graph.add_event(
            10 * k,
            10 * k + 5,
            "someone makes coffee",
            room=room.id,
            roles={mug.id: "used for coffee"},
            poses=[ObservationPose(10 * k, Pose((1.5, 2.5, 1.2)), Pose((1.5, 2.5, 0.0)))],
        )
        mug.add_position(10 * k, (0.5, 1.0, 0.8))
    return graph


def loaded(graph: EventGroundingGraph, path: Path) -> EventGroundingGraph:
    with Store.open(path) as store:
        store.put(graph)
    with Store.open(path, create=False) as store:
        return store.load()


def test_loaded_events_keep_poses_packed_and_share_repeated_values(tmp_path: Path) -> None:
    graph = repeating_graph()
    again = loaded(graph, tmp_path / "m.db")
    assert dumps_native(again) == dumps_native(graph)
    events = [again.events[i] for i in again.events_in_order()]
    assert all(isinstance(e._poses, bytes) for e in events)
    assert [e.poses for e in events] == [graph.events[e.id].poses for e in events]
    assert events[0].summary is events[1].summary is events[2].summary
    roles = [d for ev in events for d in again.edges_of_event(ev.id) if d.kind == "role"]
    assert roles[0].role is roles[1].role
    assert all(d.event is again.events[d.event].id for d in roles)
    positions = again.object_named("mug_0").positions
    assert positions[0].position is positions[1].position  # the same place, one tuple


def test_a_position_with_a_zero_is_not_shared_so_its_sign_survives() -> None:
    share = _Shared()  # SQLite stores -0.0 as 0.0, PostgreSQL keeps it
    plus = share.position((0.5, 0.0, 0.8))
    assert share.position((0.5, -0.0, 0.8)) is not plus
    first, second = (0.5, 1.0, float("0.8")), (0.5, 1.0, float("0.8"))  # two equal tuples
    assert first is not second and share.position(first) is share.position(second) is first


def test_a_damaged_poses_column_fails_the_load_in_one_line(tmp_path: Path) -> None:
    path = tmp_path / "m.db"
    with Store.open(path) as store:
        store.put(repeating_graph())
    db = sqlite3.connect(path)
    db.execute("UPDATE events SET poses = x'0200000001' WHERE id = (SELECT min(id) FROM events)")
    db.commit()
    db.close()
    with Store.open(path, create=False) as store, pytest.raises(FormatError, match="poses"):
        store.load()

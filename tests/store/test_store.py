"""The store keeps every record of the graph, grows in place, and refuses what it cannot read."""

from __future__ import annotations

import json
import sqlite3
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings

from eggraph import Memory
from eggraph.errors import StoreError
from eggraph.formats.native import dumps_native
from eggraph.graph import EventGroundingGraph, ObservationPose, Pose
from eggraph.ingest import build_graph
from eggraph.store import SCHEMA_VERSION, Store, schema
from tests.graph.random_graphs import graphs
from tests.store.records import make_records, write_dataset


def rich_graph() -> EventGroundingGraph:
    """Return a graph with every optional field: bounds, layers, states, base poses, ids."""
    graph = EventGroundingGraph("Europe/Helsinki")
    graph.attributes["note"] = {"k": [1, 2]}
    kitchen = graph.add_room("kitchen", (1.0, 2.0, 0.0), bounds=((0.0, 0.0, 0.0), (4.0, 4.0, 3.0)))
    graph.add_room("floor_1", layer="building", attributes={"observed_poses": 3})
    mug = graph.add_object("mug_0", "mug", "a red mug", attributes={"appearance": [0.5]})
    mug.add_position(20, (1.0, 1.0, 0.8))
    mug.add_position(10, (0.5, 1.0, 0.8))
    mug.add_state(15, "full")
    cam, base = Pose((1.0, 2.0, 1.2), (0.0, 0.0, 0.7, 0.7)), Pose((1.0, 2.0, 0.0))
    graph.add_event(
        10,
        30,
        "poured",
        room=kitchen.id,
        roles={mug.id: "poured into"},
        poses=[ObservationPose(10, cam, base), ObservationPose(30, cam)],
        position=(9.0, 9.0, 9.0),
        attributes={"source": "test", "robot": "r2"},
    )
    graph.add_event(40, 40, "seen")
    edge = graph.add_spatial_edge(kitchen.id, mug.id, 10)
    graph.add_spatial_edge(kitchen.id, mug.id, 50, relation="near")
    graph.close_spatial_edge(edge.id, 45)
    graph.add_event_edge(graph.events_in_order()[1], mug.id, "late edge", id=99)
    return graph


def stored_again(graph: EventGroundingGraph, location: str | Path) -> EventGroundingGraph:
    with Store.open(location) as store:
        store.put(graph)
    with Store.open(location, create=False) as store:
        assert store.integrity_problems() == []
        return store.load()


def test_a_graph_put_in_a_store_comes_back_identical(tmp_path: Path) -> None:
    graph = rich_graph()
    again = stored_again(graph, tmp_path / "m.db")
    assert dumps_native(again) == dumps_native(graph)
    assert again.events[graph.events_in_order()[0]].poses[0].base == Pose((1.0, 2.0, 0.0))


@settings(
    max_examples=15, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(graph=graphs)
def test_random_graphs_round_trip_through_sqlite(
    tmp_path: Path, graph: EventGroundingGraph
) -> None:
    path = tmp_path / f"{id(graph)}.db"
    assert dumps_native(stored_again(graph, path)) == dumps_native(graph)
    path.unlink()


def test_sqlite_store_is_one_wal_file_with_foreign_keys(tmp_path: Path) -> None:
    path = tmp_path / "m.db"
    stored_again(rich_graph(), path)
    db = sqlite3.connect(path)
    assert db.execute("PRAGMA journal_mode").fetchone()[0] == "wal"
    assert db.execute("PRAGMA integrity_check").fetchone()[0] == "ok"
    db.execute("PRAGMA foreign_keys=ON")
    with pytest.raises(sqlite3.IntegrityError):
        db.execute("INSERT INTO event_edges VALUES (1000, 424242, 0, '', 'role')")


def test_observed_events_equal_a_build_of_the_same_records(tmp_path: Path) -> None:
    records = make_records(60, seed=3)
    built = build_graph(write_dataset(tmp_path / "ds", records), progress=False).graph
    with Memory.open(tmp_path / "m.db") as memory:
        memory.graph.timezone = built.timezone
        for record in records[:20]:
            assert memory.observe(record) is not None
        memory.observe_many(records[20:])
        assert memory.observe(records[5]) is None  # the same source again adds nothing
    with Memory.open(tmp_path / "m.db") as memory:
        graph = memory.graph
        assert len(graph.events) == 60
        for name in ("red_mug_0", "phone_0"):
            assert graph.object_named(name).positions == built.object_named(name).positions
        assert sorted(
            (e.parent, e.child, e.start, e.end) for e in graph.spatial_edges.values()
        ) == sorted((e.parent, e.child, e.start, e.end) for e in built.spatial_edges.values())
        assert {e.attributes["robot"] for e in graph.events.values()} == {"robot"}
        assert memory.store.count("sources") == 60


def test_the_next_answer_sees_an_observed_event(tmp_path: Path) -> None:
    records = make_records(10, seed=1)
    with Memory.open(tmp_path / "m.db") as memory:
        memory.observe_many(records)
        late = make_records(11, seed=1)[10]
        late.update(event="event_late", location="attic")
        seen = {"first_timestamp": late["start"], "last_timestamp": late["end"]}
        late["objects"] = {
            "red_mug_0": {
                "object_class": "mug",
                "first_position": [1, 1, 1],
                "last_position": [1, 1, 1],
                **seen,
            }
        }
        memory.observe(late)
        answer = memory.ask("Where is the red mug?")
        assert "attic" in str(answer.value)


def test_appends_write_only_what_changed_and_reopen_to_the_same_graph(tmp_path: Path) -> None:
    with Memory.open(tmp_path / "m.db") as memory:
        memory.observe_many(make_records(30, seed=2))
        graph = memory.graph
        old_event = graph.events_in_order()[0]
        graph.add_event_edge(old_event, graph.object_named("book_0").id, "added later")
        graph.object_named("phone_0").add_state(graph.events[old_event].start, "ringing")
        with memory.store.transaction():
            memory.store.write()
        expected = dumps_native(graph)
    with Store.open(tmp_path / "m.db", create=False) as store:
        assert dumps_native(store.load()) == expected


def test_a_newer_schema_is_refused_in_one_line(tmp_path: Path) -> None:
    path = tmp_path / "m.db"
    Store.open(path).close()
    db = sqlite3.connect(path)
    db.execute("UPDATE meta SET value = ? WHERE key = 'schema_version'", (str(SCHEMA_VERSION + 1),))
    db.commit()
    db.close()
    with pytest.raises(StoreError) as err:
        Store.open(path)
    assert str(err.value) == (
        f"{path}: schema version {SCHEMA_VERSION + 1} is newer than this eggraph's "
        f"{SCHEMA_VERSION}; upgrade eggraph to open it"
    )


def test_an_older_store_is_migrated_on_open(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    path = tmp_path / "m.db"
    stored_again(rich_graph(), path)
    monkeypatch.setitem(schema.MIGRATIONS, 2, "CREATE TABLE notes (id {INT} PRIMARY KEY)")
    monkeypatch.setattr("eggraph.store.store.SCHEMA_VERSION", 2)
    with Store.open(path) as store:
        assert store.version() == 2
        assert store.engine.query("SELECT count(*) FROM notes") == [(0,)]
        assert len(store.load().events) == 2


def test_opening_a_missing_store_without_create_fails(tmp_path: Path) -> None:
    with pytest.raises(StoreError, match="no such store"):
        Store.open(tmp_path / "none.db", create=False)


def test_stored_json_attributes_are_json(tmp_path: Path) -> None:
    path = tmp_path / "m.db"
    stored_again(rich_graph(), path)
    db = sqlite3.connect(path)
    (attributes,) = db.execute("SELECT attributes FROM objects").fetchone()
    assert json.loads(attributes) == {"appearance": [0.5]}

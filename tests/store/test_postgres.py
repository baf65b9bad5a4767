"""The same store on a real PostgreSQL server, and a fleet of robots appending to it at once."""

from __future__ import annotations

import json
from pathlib import Path

from eggraph import Memory
from eggraph.formats.native import dumps_native
from eggraph.store import Store
from tests.store.records import make_records
from tests.store.test_crash import run_worker
from tests.store.test_store import rich_graph, stored_again


def test_a_graph_round_trips_through_postgres(pg_url: str) -> None:
    graph = rich_graph()
    assert dumps_native(stored_again(graph, pg_url)) == dumps_native(graph)


def test_observe_and_reopen_on_postgres(pg_url: str) -> None:
    records = make_records(25, seed=4)
    with Memory.open(pg_url) as memory:
        memory.observe_many(records[:20])
        for record in records[20:]:
            memory.observe(record)
        assert memory.observe(records[0]) is None
        expected = dumps_native(memory.graph)
    with Store.open(pg_url, create=False) as store:
        assert store.integrity_problems() == []
        assert dumps_native(store.load()) == expected


def test_a_fleet_appends_to_one_memory_at_once(tmp_path: Path, pg_url: str) -> None:
    Store.open(pg_url).close()
    workers = []
    for i, robot in enumerate(("r1", "r2", "r3")):
        records = tmp_path / f"{robot}.jsonl"
        lines = [json.dumps(r, sort_keys=True) for r in make_records(30, seed=i, batch=robot)]
        records.write_text("\n".join(lines) + "\n")
        workers.append(run_worker(pg_url, records, robot))
    for worker in workers:
        worker.communicate(timeout=300)
        assert worker.returncode == 0
    with Store.open(pg_url, create=False) as store:
        assert store.integrity_problems() == []
        graph = store.load()
    robots = [e.attributes["robot"] for e in graph.events.values()]
    assert sorted(set(robots)) == ["r1", "r2", "r3"]
    assert all(robots.count(r) == 30 for r in ("r1", "r2", "r3"))
    # One object seen by all three robots keeps one whole, time-sorted history.
    mug = graph.object_named("red_mug_0")
    assert [p.t for p in mug.positions] == sorted(p.t for p in mug.positions)
    assert len(graph.objects) == 4


def test_prune_by_robot_keeps_only_that_robots_events(tmp_path: Path) -> None:
    from eggraph.prune import robot_prune

    with Memory.open(tmp_path / "m.db") as memory:
        memory.observe_many(make_records(10, seed=1, batch="a"), robot="r1")
        memory.observe_many(make_records(5, seed=2, batch="b"), robot="r2")
        graph = memory.graph
        view = robot_prune(graph.view(), ["r2"])
        assert len(view.events) == 5
        assert {graph.events[e].attributes["robot"] for e in view.events} == {"r2"}
        assert view.spatial == graph.view().spatial

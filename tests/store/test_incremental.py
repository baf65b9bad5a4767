"""An append updates the open memory's graph indexes in place; its answers equal a fresh load's."""

from __future__ import annotations

from pathlib import Path

from eggraph import Memory
from eggraph.graph import EventGroundingGraph
from tests.graph.test_incremental_index import index_of
from tests.store.records import make_records

QUESTIONS = (
    "Where is the red mug?",
    "How many times was the phone moved?",
    "When was the book last moved?",
)


def indexes(graph: EventGroundingGraph) -> tuple[object, ...]:
    """Return the identities of the graph's index structures."""
    return (id(graph._starts), id(graph._start_order), id(graph._edges_of_node))


def test_observe_grows_the_indexes_in_place_and_answers_like_a_fresh_load(tmp_path: Path) -> None:
    records = make_records(40, seed=4)
    late_first = records[30:] + records[20:30]  # the last ten start before the ten before them
    with Memory.open(tmp_path / "m.db") as memory:
        memory.observe_many(records[:20])
        before = indexes(memory.graph)
        for record in late_first:
            memory.observe(record)
        assert indexes(memory.graph) == before
        answers = [memory.ask(q).value for q in QUESTIONS]
        grown = index_of(memory.graph)
    with Memory.open(tmp_path / "m.db", create=False) as fresh:
        assert index_of(fresh.graph) == grown
        assert [fresh.ask(q).value for q in QUESTIONS] == answers


def test_catching_up_with_another_writer_grows_the_indexes_in_place(tmp_path: Path) -> None:
    location = tmp_path / "m.db"
    with Memory.open(location, robot="r1") as one, Memory.open(location, robot="r2") as two:
        one.observe_many(make_records(15, seed=5))
        two.observe_many(make_records(5, seed=6, batch="batch_2"))  # catches up first
        before = indexes(two.graph)
        one.observe_many(make_records(15, seed=7, batch="batch_3"))
        two.observe(make_records(1, seed=8, batch="batch_4")[0])
        assert indexes(two.graph) == before
        assert len(two.graph.events) == 36
        grown = index_of(two.graph)
    with Memory.open(location, create=False) as fresh:
        assert index_of(fresh.graph) == grown


def test_the_ingestor_reads_the_graph_again_only_after_another_writer(tmp_path: Path) -> None:
    location = tmp_path / "m.db"
    with Memory.open(location, robot="r1") as one, Memory.open(location, robot="r2") as two:
        one.observe_many(make_records(10, seed=9))
        assembler = one._ingestor._assembler
        one.observe(make_records(1, seed=10, batch="batch_2")[0])
        assert one._ingestor._assembler is assembler  # its own appends: nothing to read again
        two.observe(make_records(1, seed=11, batch="batch_3")[0])
        one.observe(make_records(1, seed=12, batch="batch_4")[0])
        assert one._ingestor._assembler is not assembler  # caught up with r2's event
        assert len(one.graph.events) == 13

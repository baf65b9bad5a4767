"""The offline reasoner's index takes appended events in place, equal to one built afresh."""

from __future__ import annotations

from pathlib import Path

import pytest

from eggraph import Memory
from eggraph.reason.offline.grounding import GraphIndex
from tests.store.records import make_records


def _fields(index: GraphIndex) -> dict[str, object]:
    return {
        "docs": index.docs,
        "doc_texts": index.doc_texts,
        "events_of_doc": index.events_of_doc,
        "starts_of_doc": index.starts_of_doc,
        "doc_of_event": index.doc_of_event,
        "objects_of_doc": index.objects_of_doc,
        "postings": index.postings,
        "vocabulary": index.vocabulary,
        "object_keys": index.object_keys,
        "longest_event": index.longest_event,
        "latest_end": index.latest_end,
        "max_key_len": index.max_key_len,
    }


def test_appended_events_are_indexed_in_place_as_a_fresh_index_would(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    records = make_records(60, seed=3)
    with Memory.open(tmp_path / "m.db") as memory:
        memory.observe_many(records[:40])
        engine = memory.planner.engine  # type: ignore[attr-defined]
        index = engine.index(memory.graph)
        docs = index.docs
        before = memory.ask("How many times did someone move the mug?").value
        rebuilds: list[int] = []
        monkeypatch.setattr(GraphIndex, "_build", lambda self, graph: rebuilds.append(1))
        for record in records[40:]:
            memory.observe(record)
            assert engine.index(memory.graph) is index
        monkeypatch.undo()
        assert rebuilds == []  # never rebuilt: the same lists grew
        assert index.docs is docs
        assert _fields(index) == _fields(GraphIndex(memory.graph))
        after = memory.ask("How many times did someone move the mug?").value
        fresh = Memory(memory.graph).ask("How many times did someone move the mug?").value
        assert after == fresh
        assert int(after) > int(before)


def test_another_graph_or_new_rooms_rebuild(tmp_path: Path) -> None:
    with Memory.open(tmp_path / "a.db") as memory:
        memory.observe_many(make_records(10, seed=4))
        index = GraphIndex(memory.graph)
        extra = make_records(3, seed=5, batch="b")
        for record in extra:
            record["location"] = "garage"  # a room the graph has not seen
        memory.observe_many(extra)
        index.refresh(memory.graph)
        assert _fields(index) == _fields(GraphIndex(memory.graph))

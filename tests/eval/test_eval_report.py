"""Reports: evidence mapping, failure classes, trial summaries, and every written output."""

from __future__ import annotations

import csv
import json
from dataclasses import dataclass, replace
from pathlib import Path

import pytest
from PIL import Image
from rich.console import Console

from eggraph.eval.qa import QARecord
from eggraph.eval.report import (
    classify_failure,
    evidence_nodes,
    print_summary,
    summarize_evaluation,
    write_reports,
)
from eggraph.eval.runner import Evaluation, evaluate
from eggraph.graph import View
from eggraph.prune import Selection
from eggraph.reason.base import Answer, Modality
from eggraph.reason.registry import Reasoner

from .scene import TablePlanner, at, tiny_scene
from .test_eval_runner import REASONER, RECORDS


def test_evidence_maps_object_and_room_names_and_event_spans_to_node_ids() -> None:
    graph = tiny_scene()
    facts = {
        "objects": ["red_mug_0", "not_an_object"],
        "room": "office",
        "activity": {
            "id": 99,
            "start": at("2025-07-12 10:01:00"),
            "end": at("2025-07-12 10:20:00"),
        },
        "caption": "The person drinks.",
    }
    assert evidence_nodes(facts, graph) == {2, 1, 11}
    wall = {"start": "2025-07-12 08:59:00", "end": "2025-07-12 09:04:00"}
    assert evidence_nodes([wall], graph) == {10}
    unseen = {"start": at("2025-07-12 13:00:00"), "end": at("2025-07-12 13:05:00")}
    assert evidence_nodes(unseen, graph) == frozenset()
    assert evidence_nodes(None, graph) == frozenset()


def test_failure_classes() -> None:
    graph = tiny_scene()
    pruned = View(graph, frozenset({2, 1}), frozenset({11}))
    assert classify_failure([2, 11], pruned) == "reasoning"
    assert classify_failure(["red_mug_0", 11], pruned) == "reasoning"
    assert classify_failure([2, 12], pruned) == "pruning"
    assert classify_failure(["blue_mug_0"], pruned) == "pruning"
    assert classify_failure([], pruned) == "unclassified"
    assert classify_failure(["no_such_thing"], pruned) == "unclassified"
    assert classify_failure([999], pruned) == "pruning"  # ids come from the full graph
    assert classify_failure([2, 12], pruned, parsed=False) == "parse"


@dataclass
class Flaky:
    """Right on the first pass over the questions, wrong after (a model that varies by trial)."""

    calls: int = 0

    def answer(self, question: str, modality: Modality, view: View, now: int) -> Answer:
        self.calls += 1
        return Answer("office" if self.calls == 1 else "kitchen", modality, 1.0)


def test_summaries_average_metrics_over_trials_and_report_their_spread() -> None:
    record = QARecord(0, "Where?", Modality.TEXT, "office")
    reasoner = Reasoner(
        TablePlanner(default=Selection(events=frozenset({11}))), Flaky(), name="flaky"
    )
    evaluation = evaluate(tiny_scene(), [record], reasoner, strategies=["egg"], trials=2)
    (summary,) = summarize_evaluation(evaluation)
    assert summary.metrics["A_all"] == 0.5
    assert summary.metrics["S_text"] == 0.5
    assert summary.spread["A_all"] == pytest.approx(0.7071, abs=1e-4)
    assert summary.metrics["F1_binary"] is None
    assert summary.questions == 1
    assert summary.trials == 2
    assert summary.failures == {"pruning": 0, "reasoning": 0, "parse": 0, "unclassified": 1}
    assert summary.reported_tokens is None


@pytest.fixture(scope="module")
def evaluation() -> Evaluation:
    """The runner test's questions with EGG, no pruning and the caption memory."""
    return evaluate(
        tiny_scene(), RECORDS, REASONER, strategies=["egg", "egg-full", "caption-memory"]
    )


def test_summary_rows_match_the_questions(evaluation: Evaluation) -> None:
    egg, full, captions = summarize_evaluation(evaluation)
    assert (egg.strategy, full.strategy, captions.strategy) == ("egg", "egg-full", "caption-memory")
    assert egg.metrics["A_all"] == 0.5
    assert egg.metrics["F1_node"] == 1.0
    assert egg.metrics["A_time"] == 0.5
    assert egg.failures == {"pruning": 1, "reasoning": 1, "parse": 1, "unclassified": 1}
    assert full.compression == 0.0
    assert egg.compression > 0.0
    assert egg.tokens < full.tokens
    assert captions.questions == 7
    assert captions.skipped == 1
    assert captions.metrics["F1_node"] is None


def test_write_reports_writes_every_output_with_the_header(
    evaluation: Evaluation, tmp_path: Path
) -> None:
    out = tmp_path / "results"
    write_reports(evaluation, out)
    assert sorted(p.name for p in out.iterdir()) == [
        "failures.md", "questions.jsonl", "scores.png", "summary.csv", "summary.json",
        "summary.md", "tokens.png",
    ]  # fmt: skip

    lines = (out / "questions.jsonl").read_text(encoding="utf-8").splitlines()
    assert json.loads(lines[0])["header"] == evaluation.header
    rows = [json.loads(line) for line in lines[1:]]
    assert len(rows) == len(evaluation.rows) == 8 + 8 + 7
    first = rows[0]
    assert first["question"] == RECORDS[0].question
    assert first["modality"] == "text"
    assert first["gold"] == "office"
    assert {"score", "evidence", "context_chars", "tokens", "latency_s", "failure"} <= set(first)
    assert rows[2]["gold"] == ["laptop_0", "red_mug_0"]

    document = json.loads((out / "summary.json").read_text(encoding="utf-8"))
    assert document["header"]["reasoner"] == "table"
    assert [s["strategy"] for s in document["summaries"]] == ["egg", "egg-full", "caption-memory"]

    text = (out / "summary.csv").read_text(encoding="utf-8")
    comments = [line for line in text.splitlines() if line.startswith("#")]
    assert any(line.startswith("# reasoner:") for line in comments)
    table = list(csv.DictReader(line for line in text.splitlines() if not line.startswith("#")))
    assert [r["strategy"] for r in table] == ["egg", "egg-full", "caption-memory"]
    assert float(table[0]["A_all"]) == 0.5
    assert table[2]["F1_node"] == ""

    markdown = (out / "summary.md").read_text(encoding="utf-8")
    assert "- seed: null" in markdown
    assert "| Strategy | n | unans. | A_all |" in markdown
    assert "| egg | 8 | 0 | 0.50 |" in markdown
    assert "A_duration" in markdown
    assert "F1_binary" in markdown

    failures = (out / "failures.md").read_text(encoding="utf-8")
    assert "| egg | 4 | 1 | 1 | 1 | 1 |" in failures
    assert Q5_ROW in failures

    for name in ("scores.png", "tokens.png"):
        with Image.open(out / name) as image:
            assert image.format == "PNG"
            assert json.loads(image.info["Description"]) == evaluation.header
    assert not list(out.glob(".*.tmp"))


Q5_ROW = "| egg | 4 | time_point | When was the blue mug washed? | 2025-07-12 11:00:00 | null |"


def test_summary_prints_as_a_rich_table(evaluation: Evaluation) -> None:
    console = Console(record=True, width=200)
    print_summary(summarize_evaluation(evaluation), console)
    text = console.export_text()
    assert "caption-memory" in text
    assert "A_all" in text
    assert "n/a" in text


def test_unanswerable_questions_are_counted_apart_and_left_out_of_the_failure_analysis(
    tmp_path: Path,
) -> None:
    unanswerable = replace(RECORDS[4], index=8, answerable=False)  # pruned away, and unknowable
    evaluation = evaluate(tiny_scene(), [*RECORDS, unanswerable], REASONER, strategies=["egg"])
    (summary,) = summarize_evaluation(evaluation)
    assert (summary.questions, summary.unanswerable) == (9, 1)
    assert summary.metrics["A_all"] == 0.5  # the eight answerable questions, as before
    assert summary.metrics["A_unanswerable"] == 0.0
    assert sum(summary.failures.values()) == 4
    write_reports(evaluation, tmp_path)
    failures = (tmp_path / "failures.md").read_text(encoding="utf-8")
    assert "| egg | 8 | time_point |" not in failures
    assert "| egg | 4 | time_point |" in failures
    lines = (tmp_path / "questions.jsonl").read_text(encoding="utf-8").splitlines()
    last = json.loads(lines[-1])
    assert (last["index"], last["answerable"], last["failure"]) == (8, False, "pruning")


def test_event_facts_map_to_graph_events_through_the_activity_spans() -> None:
    graph = tiny_scene()
    spans = {7: (at("2025-07-12 10:00:00"), at("2025-07-12 10:12:00"))}
    facts = [
        {"kind": "event", "id": 7},
        {"kind": "event", "id": 8},
        {"kind": "object", "name": "kettle_0"},
    ]
    assert evidence_nodes(facts, graph, spans) == {11, 4}
    assert evidence_nodes(facts, graph) == {4}


@dataclass
class Metered:
    """An answerer that reports the prompt tokens its (imaginary) model calls used."""

    def answer(self, question: str, modality: Modality, view: View, now: int) -> Answer:
        return Answer("office", modality, 1.0, usage={"prompt_tokens": 1200, "calls": 2})


def test_prompt_tokens_an_llm_reports_are_summarized_beside_the_counted_ones() -> None:
    record = QARecord(0, "Where?", Modality.TEXT, "office")
    reasoner = Reasoner(
        TablePlanner(default=Selection(events=frozenset({11}))), Metered(), name="metered"
    )
    evaluation = evaluate(tiny_scene(), [record], reasoner, strategies=["egg", "caption-memory"])
    egg, captions = summarize_evaluation(evaluation)
    assert egg.reported_tokens == 1200.0
    assert captions.reported_tokens is None  # its own answerer calls no model
    console = Console(record=True, width=120)
    print_summary([egg, captions], console)
    assert "LLM tokens" in console.export_text()
    assert evaluation.rows[0].usage == {"prompt_tokens": 1200, "calls": 2}

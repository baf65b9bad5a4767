"""The runner over a tiny hand-made graph with an explicit planner and answerers (tests/eval/scene)."""

from __future__ import annotations

from dataclasses import dataclass, replace

import pytest

from eggraph.errors import EggError
from eggraph.eval.qa import QARecord
from eggraph.eval.runner import Evaluation, QuestionResult, evaluate
from eggraph.eval.tokens import count_tokens, json_text
from eggraph.formats.reference import view_to_reference_dict
from eggraph.graph import View
from eggraph.prune import Selection, TimeWindow
from eggraph.reason.base import Answer, Modality
from eggraph.reason.registry import Reasoner

from .scene import RoleAnswerer, TableAnswerer, TablePlanner, at, tiny_scene

Q1 = "Which room was the red mug last used in?"
Q2 = "Was the blue mug washed?"
Q3 = "What did the person use while working?"
Q4 = "When did the person make coffee?"
Q5 = "When was the blue mug washed?"
Q6 = "How long did the person work?"
Q7 = "Where is the laptop?"
Q8 = "What boiled the water?"

RECORDS = [
    QARecord(
        0,
        Q1,
        Modality.TEXT,
        "office",
        facts=[
            {"object": "red_mug_0", "start": "2025-07-12 10:00:00", "end": "2025-07-12 10:10:00"}
        ],
    ),
    QARecord(1, Q2, Modality.BINARY, True, facts={"objects": ["blue_mug_0"]}),
    QARecord(2, Q3, Modality.NODE, ("laptop_0", "red_mug_0"), facts=["laptop_0", "red_mug_0"]),
    QARecord(3, Q4, Modality.TIME_POINT, "2025-07-12 09:00:00", facts=[]),
    QARecord(
        4,
        Q5,
        Modality.TIME_POINT,
        "2025-07-12 11:00:00",
        facts={"activity": {"start": at("2025-07-12 11:00:00"), "end": at("2025-07-12 11:03:00")}},
    ),
    QARecord(5, Q6, Modality.DURATION, 600.0, facts=[{"object": "laptop_0"}]),
    QARecord(6, Q7, Modality.POSITION, (10.2, 0.3, 0.8), facts=["laptop_0"]),
    QARecord(7, Q8, Modality.TEXT, "the kettle"),
]

PLANNER = TablePlanner(
    {
        Q1: Selection(objects=frozenset({2})),
        Q2: Selection(events=frozenset({12})),
        Q3: Selection(events=frozenset({11})),
        Q4: Selection(
            time=TimeWindow(at("2025-07-12 08:30:00"), at("2025-07-12 09:30:00")),
            events=frozenset({10}),
        ),
        Q5: Selection(events=frozenset({10})),  # the planner picks the wrong event
        Q6: Selection(events=frozenset({11})),
        Q7: Selection(objects=frozenset({5})),
        Q8: Selection(events=frozenset({10})),
    }
)

TABLE = TableAnswerer(
    {
        Q1: ("office", (11,)),
        Q2: (True, (12,)),
        Q4: ("2025-07-12 09:01:30", (10,)),
        Q5: ("2025-07-12 11:00:30", (12,)),
        Q6: (60.0, (11,)),  # a reasoning slip: minutes read as seconds
        Q7: ("on the office table", (5,)),  # not a position: a parse failure
        Q8: ("a toaster", (10,)),
    }
)


@dataclass(frozen=True)
class Routed:
    """Node questions to ``RoleAnswerer``, the rest to ``TABLE``."""

    def answer(self, question: str, modality: Modality, view: View, now: int) -> Answer:
        if modality is Modality.NODE:
            return RoleAnswerer().answer(question, modality, view, now)
        return TABLE.answer(question, modality, view, now)


REASONER = Reasoner(PLANNER, Routed(), name="table")


def _run(*strategies: str, trials: int = 1) -> Evaluation:
    return evaluate(tiny_scene(), RECORDS, REASONER, strategies=strategies, trials=trials)


def _by_index(evaluation: Evaluation, strategy: str) -> dict[int, QuestionResult]:
    return {r.index: r for r in evaluation.rows if r.strategy == strategy}


def test_egg_scores_each_question_and_classifies_each_failure() -> None:
    rows = _by_index(_run("egg"), "egg")
    assert [rows[i].score for i in range(8)] == [1.0, 1.0, 1.0, 1.0, 0.0, 0.0, 0.0, 0.0]
    assert [rows[i].failure for i in range(4)] == [None] * 4
    assert rows[4].failure == "pruning"
    assert rows[4].needed == (12,)
    assert rows[4].missing == (12,)
    assert rows[4].unknown
    assert rows[5].failure == "reasoning"
    assert rows[6].failure == "parse"
    assert not rows[6].parsed
    assert rows[7].failure == "unclassified"


def test_egg_full_sees_everything_and_compresses_nothing() -> None:
    evaluation = _run("egg", "egg-full")
    full, egg = _by_index(evaluation, "egg-full"), _by_index(evaluation, "egg")
    assert full[4].score == 1.0  # the wrongly planned question, answered without pruning
    assert all(r.compression == 0.0 for r in full.values())
    assert all(0.0 < r.compression < 1.0 for r in egg.values())
    assert all(egg[i].context_chars < full[i].context_chars for i in egg)


def test_sizes_are_the_reference_json_and_its_tokens_with_the_question() -> None:
    graph = tiny_scene()
    evaluation = evaluate(graph, RECORDS[:1], REASONER, strategies=["egg-full"])
    (row,) = evaluation.rows
    context = json_text(view_to_reference_dict(graph.view()))
    assert row.context_chars == len(context)
    assert row.tokens == count_tokens(Q1) + count_tokens(context)
    assert row.latency_s > 0


def test_withholding_event_edges_hides_the_roles_from_the_reasoner() -> None:
    evaluation = _run("egg", "egg-no-edges")
    egg, edgeless = _by_index(evaluation, "egg"), _by_index(evaluation, "egg-no-edges")
    assert egg[2].score == 1.0
    assert edgeless[2].score == 0.0
    assert edgeless[2].failure == "reasoning"  # the nodes were there, the edges were not
    assert edgeless[0].score == 1.0  # same G_Q otherwise
    assert edgeless[2].context_chars < egg[2].context_chars


def test_spatial_only_has_no_events_and_event_only_no_spatial_nodes() -> None:
    evaluation = _run("spatial-only", "event-only")
    spatial, events = _by_index(evaluation, "spatial-only"), _by_index(evaluation, "event-only")
    assert spatial[0].unknown  # needs event 11
    assert spatial[0].failure == "pruning"
    assert spatial[0].missing == (11,)
    assert spatial[2].score == 0.0  # no event, no role edge
    assert events[0].score == 1.0
    assert events[2].score == 0.0  # no spatial node, no role edge


def test_caption_memory_skips_node_questions_and_uses_its_own_answerer() -> None:
    evaluation = _run("caption-memory")
    rows = _by_index(evaluation, "caption-memory")
    assert evaluation.skipped == {"caption-memory": 1}
    assert 2 not in rows
    assert rows[0].answer == "The person works on the laptop and drinks from the red mug."
    assert rows[0].evidence == (11,)
    assert rows[1].answer is True
    assert rows[4].answer == "2025-07-12 11:00:00"
    assert rows[4].score == 1.0


def test_same_inputs_give_the_same_results() -> None:
    def stripped(evaluation: Evaluation) -> list[QuestionResult]:
        return [replace(r, latency_s=0.0) for r in evaluation.rows]

    strategies = ("egg", "egg-no-edges", "egg-full", "spatial-only", "event-only", "caption-memory")
    first, second = _run(*strategies), _run(*strategies)
    assert stripped(first) == stripped(second)
    assert first.header == second.header


def test_trials_repeat_every_question() -> None:
    evaluation = _run("egg", trials=3)
    assert len(evaluation.rows) == 3 * len(RECORDS)
    assert sorted({r.trial for r in evaluation.rows}) == [0, 1, 2]
    assert evaluation.header["trials"] == 3


def test_questions_are_asked_at_their_own_now_else_the_runner_s_else_the_last_observation() -> None:
    graph = tiny_scene()
    own = replace(RECORDS[0], now="2025-07-12 12:00:00")
    default = evaluate(graph, [RECORDS[0]], REASONER, strategies=["egg"])
    given = evaluate(
        graph, [RECORDS[0]], REASONER, strategies=["egg"], now=at("2025-07-13 08:00:00")
    )
    mine = evaluate(graph, [own], REASONER, strategies=["egg"], now=at("2025-07-13 08:00:00"))
    assert default.rows[0].now == "2025-07-12 11:03:00"
    assert given.rows[0].now == "2025-07-13 08:00:00"
    assert mine.rows[0].now == "2025-07-12 12:00:00"


def test_the_header_records_what_reproduces_the_run() -> None:
    records = [replace(r, seed=42) for r in RECORDS]
    evaluation = evaluate(
        tiny_scene(), records, REASONER, strategies=["egg"], header={"qa": "q.jsonl"}
    )
    header = evaluation.header
    assert header["seed"] == 42
    assert header["reasoner"] == "table"
    assert header["strategies"] == ["egg"]
    assert header["judge"] == "lexical"
    assert header["now"] == "2025-07-12 11:03:00"
    assert header["timezone"] == "Europe/Helsinki"
    assert header["qa"] == "q.jsonl"
    assert header["questions"] == 8
    assert {"python", "eggraph", "quicktok-v1"} <= set(header["versions"])


def test_bad_arguments_are_one_line_errors() -> None:
    with pytest.raises(EggError, match="unknown strategy 'hydra'"):
        _run("hydra")
    with pytest.raises(EggError, match="trials must be at least 1"):
        _run("egg", trials=0)
    with pytest.raises(EggError, match="no strategy"):
        _run()
    with pytest.raises(EggError, match="named twice"):
        _run("egg", "egg")
    late = replace(RECORDS[0], now="at noon", line=9)
    with pytest.raises(EggError) as caught:
        evaluate(tiny_scene(), [late], REASONER, strategies=["egg"])
    assert caught.value.field == "line 9: now"

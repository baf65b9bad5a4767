"""The paper's metrics (§VI-A) on small hand-made cases, edge cases included."""

from __future__ import annotations

import pytest

from eggraph.clock import NS_PER_S, parse_wall
from eggraph.eval.metrics import (
    BinaryCounts,
    LexicalJudge,
    Scored,
    ScoredRow,
    binary_f1,
    duration_correct,
    interval_iou,
    is_unknown,
    node_f1,
    position_correct,
    score_answer,
    summarize,
    time_point_correct,
    token_f1,
)
from eggraph.reason.base import Modality

T0 = "2025-07-12 10:00:00"


# -- F1^binary ------------------------------------------------------------------------------------


def test_binary_f1_counts_true_as_the_positive_class() -> None:
    pairs = [(True, True), (True, False), (False, True), (False, False), (True, True)]
    counts = BinaryCounts.of(pairs)
    assert (counts.tp, counts.fp, counts.fn, counts.tn) == (2, 1, 1, 1)
    assert binary_f1(pairs) == pytest.approx(2 * 2 / (2 * 2 + 1 + 1))


def test_binary_f1_is_one_when_there_is_no_positive_at_all() -> None:
    assert binary_f1([(False, False), (False, False)]) == 1.0


def test_binary_f1_is_zero_when_every_positive_is_missed() -> None:
    assert binary_f1([(True, False), (False, False)]) == 0.0


def test_binary_f1_is_zero_when_only_false_positives_are_made() -> None:
    assert binary_f1([(False, True), (False, False)]) == 0.0


def test_binary_unknown_is_a_false_negative_on_true_and_a_false_positive_on_false() -> None:
    counts = BinaryCounts.of([(True, None), (False, None)])
    assert (counts.tp, counts.fp, counts.fn, counts.tn) == (0, 1, 1, 0)
    assert binary_f1([(False, None)]) == 0.0


def test_binary_f1_of_no_question_is_not_applicable() -> None:
    assert binary_f1([]) is None


# -- F1^node --------------------------------------------------------------------------------------


def test_node_f1_is_the_set_f1_of_names_case_insensitively() -> None:
    assert node_f1(["red_mug_0", "kettle_0"], ["Red_Mug_0"]) == pytest.approx(2 / 3)
    assert node_f1(["a", "b"], ["b", "a", "a"]) == 1.0
    assert node_f1(["a"], ["b"]) == 0.0


def test_node_f1_both_empty_is_one_and_one_empty_is_zero() -> None:
    assert node_f1([], []) == 1.0
    assert node_f1(["a"], []) == 0.0
    assert node_f1([], ["a"]) == 0.0


def test_node_unknown_scores_zero_even_against_an_empty_gold_list() -> None:
    assert node_f1([], None) == 0.0
    scored = score_answer(Modality.NODE, (), [], confidence=0.0)
    assert scored.score == 0.0
    assert scored.unknown
    assert score_answer(Modality.NODE, (), [], confidence=0.9).score == 1.0


# -- A^time and the extra modalities -----------------------------------------------------------


def test_time_point_is_correct_up_to_exactly_two_minutes() -> None:
    gold = parse_wall(T0, "UTC")
    assert time_point_correct(gold, gold + 120 * NS_PER_S)
    assert time_point_correct(gold, gold - 120 * NS_PER_S)
    assert not time_point_correct(gold, gold + 120 * NS_PER_S + 1)
    assert not time_point_correct(gold, gold - 121 * NS_PER_S)


def test_time_point_answers_are_read_in_the_scene_timezone() -> None:
    exact = score_answer(Modality.TIME_POINT, T0, "2025-07-12 10:02:00", timezone="Europe/Helsinki")
    late = score_answer(Modality.TIME_POINT, T0, "2025-07-12 10:02:01", timezone="Europe/Helsinki")
    assert exact.score == 1.0
    assert late.score == 0.0


def test_interval_iou_and_its_half_threshold() -> None:
    assert interval_iou((0, 10), (0, 10)) == 1.0
    assert interval_iou((0, 10), (5, 15)) == pytest.approx(5 / 15)
    assert interval_iou((0, 10), (0, 5)) == 0.5
    assert interval_iou((0, 10), (20, 30)) == 0.0
    assert interval_iou((7, 7), (7, 7)) == 1.0
    assert interval_iou((7, 7), (8, 8)) == 0.0
    half = score_answer(
        Modality.TIME_INTERVAL,
        ("2025-07-12 10:00:00", "2025-07-12 10:10:00"),
        ["2025-07-12 10:00:00", "2025-07-12 10:05:00"],
    )
    less = score_answer(
        Modality.TIME_INTERVAL,
        ("2025-07-12 10:00:00", "2025-07-12 10:10:00"),
        ["2025-07-12 10:00:00", "2025-07-12 10:04:59"],
    )
    assert (half.score, less.score) == (1.0, 0.0)


def test_duration_takes_ten_percent_or_a_minute_whichever_is_larger() -> None:
    assert duration_correct(100.0, 160.0)  # 60 s absolute
    assert not duration_correct(100.0, 160.5)
    assert duration_correct(1000.0, 1100.0)  # 10 %
    assert not duration_correct(1000.0, 1100.5)


def test_position_is_correct_within_half_a_metre() -> None:
    assert position_correct((0.0, 0.0, 0.0), (0.3, 0.4, 0.0))  # exactly 0.5 m
    assert not position_correct((0.0, 0.0, 0.0), (0.3, 0.4, 0.01))


# -- S^text: the deterministic judge ------------------------------------------------------------


@pytest.mark.parametrize(
    ("gold", "answer", "expected"),
    [
        ("office", "The office.", 1.0),
        ("the kitchen", "It was last used in the kitchen", 1.0),
        ("red_mug_0", "the red_mug_0 on the table", 1.0),
        ("three mugs", "3 mugs", 1.0),
        ("3 mugs", "2 mugs", 0.0),
        ("making coffee", "the person made coffee", 1.0),
        ("yes", "yes", 1.0),
        ("yes", "no", 0.0),
        ("office", "unknown", 0.0),
        ("office", "   ", 0.0),
    ],
)
def test_lexical_judge_rules(gold: str, answer: str, expected: float) -> None:
    assert LexicalJudge().score("q?", gold, answer) == expected


def test_lexical_judge_gives_token_f1_when_the_key_entity_is_incomplete() -> None:
    # gold content words: red, ceramic, mug; answer: red, mug, table → F1 = 2·(2/3·2/3)/(4/3)
    score = LexicalJudge().score("q?", "the red ceramic mug", "a red mug on the table")
    assert score == pytest.approx(2 / 3)
    assert token_f1(["a", "b"], ["c"]) == 0.0


def test_text_score_uses_the_given_judge_and_clamps_it() -> None:
    class Generous:
        name = "generous"

        def score(self, question: str, gold: str, answer: str) -> float:
            return 1.7

    assert score_answer(Modality.TEXT, "x", "y", judge=Generous()).score == 1.0


def test_a_failing_judge_is_not_mistaken_for_an_unreadable_answer() -> None:
    class Broken:
        name = "broken"

        def score(self, question: str, gold: str, answer: str) -> float:
            raise TypeError("the judge itself failed")

    with pytest.raises(TypeError, match="judge itself"):
        score_answer(Modality.TEXT, "x", "y", judge=Broken())


# -- one question, unknowns, parse failures -------------------------------------------------------


def test_unknown_answers_score_zero_in_every_modality() -> None:
    for modality, gold in [
        (Modality.TEXT, "office"),
        (Modality.BINARY, False),
        (Modality.TIME_POINT, T0),
        (Modality.DURATION, 10.0),
        (Modality.POSITION, (0.0, 0.0, 0.0)),
    ]:
        scored = score_answer(modality, gold, None)
        assert scored == Scored(0.0, unknown=True)
    assert is_unknown(Modality.TEXT, "Unknown", 1.0)
    assert is_unknown(Modality.BINARY, True, 0.0)
    assert not is_unknown(Modality.BINARY, False, 1.0)


def test_values_of_the_wrong_form_are_parse_failures() -> None:
    for modality, gold, value in [
        (Modality.TIME_POINT, T0, "ten o'clock"),
        (Modality.TIME_INTERVAL, (T0, T0), T0),
        (Modality.NODE, ("a",), "a"),
        (Modality.BINARY, True, "yes"),
        (Modality.DURATION, 3.0, "3 s"),
        (Modality.POSITION, (0.0, 0.0, 0.0), [0.0, 0.0]),
        (Modality.TEXT, "x", 3),
    ]:
        scored = score_answer(modality, gold, value)
        assert (scored.score, scored.parsed, scored.unknown) == (0.0, False, False), modality


def test_time_points_may_also_be_given_in_ns() -> None:
    assert score_answer(Modality.TIME_POINT, T0, parse_wall(T0, "UTC") + 5 * NS_PER_S).score == 1.0


# -- summaries ------------------------------------------------------------------------------------


def _row(modality: Modality, gold: object, value: object) -> ScoredRow:
    return ScoredRow(modality, gold, value, score_answer(modality, gold, value))


def test_summary_reports_each_modality_and_a_all_as_the_mean_question_score() -> None:
    rows = [
        _row(Modality.TEXT, "office", "office"),  # 1
        _row(Modality.TEXT, "office", "kitchen"),  # 0
        _row(Modality.BINARY, True, True),  # 1, TP
        _row(Modality.BINARY, False, True),  # 0, FP
        _row(Modality.BINARY, True, None),  # 0, FN (unknown)
        _row(Modality.NODE, ("a", "b"), ["a"]),  # 2/3
        _row(Modality.TIME_POINT, T0, "2025-07-12 10:02:00"),  # 1
    ]
    summary = summarize(rows)
    assert summary["S_text"] == 0.5
    assert summary["F1_binary"] == pytest.approx(2 / (2 + 1 + 1))
    assert summary["F1_node"] == pytest.approx(2 / 3)
    assert summary["A_time"] == 1.0
    assert summary["A_all"] == pytest.approx((1 + 0 + 1 + 0 + 0 + 2 / 3 + 1) / 7)
    assert summary["A_duration"] is None
    assert summary["A_position"] is None


def test_summary_of_nothing_is_all_not_applicable() -> None:
    assert set(summarize([]).values()) == {None}


def test_unanswerable_questions_are_scored_but_kept_out_of_the_paper_s_metrics() -> None:
    right = score_answer(Modality.BINARY, True, True)
    wrong = score_answer(Modality.BINARY, True, False)
    rows = [
        ScoredRow(Modality.BINARY, True, True, right, answerable=False),
        ScoredRow(Modality.BINARY, True, False, wrong, answerable=False),
        _row(Modality.BINARY, False, False),
    ]
    summary = summarize(rows)
    assert summary["A_unanswerable"] == 0.5
    assert summary["F1_binary"] == 1.0  # only the answerable question, a true negative
    assert summary["A_all"] == 1.0

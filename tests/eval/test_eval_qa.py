"""Reading QA sets: the reference CSV and the simulator's JSONL, and one-line errors naming the line."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from eggraph.errors import EggError
from eggraph.eval.qa import activity_spans, load_qa, modality_counts
from eggraph.reason.base import Modality

CSV = """query|modality|answer
Which room was the phone last seen used in?|text|office
Was the red mug ever used to make coffee?|binary|1
Was the kettle ever used in the office?|binary|0
What was left on the office table?|node|['red_mug_0', 'laptop_0']
When was the person first seen working?|time|2025-07-12 09:05:00
When did the person make coffee?|time_interval|["2025-07-12 10:00:00", "2025-07-12 10:04:30"]
How long did the person work?|duration|1800.5
Where is the red mug?|position|[1.0, 2.5, 0.9]
"""


def _write(tmp_path: Path, name: str, text: str) -> Path:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


def test_reference_csv_reads_into_typed_gold_answers(tmp_path: Path) -> None:
    records = load_qa(_write(tmp_path, "questions.csv", CSV))
    assert [r.modality for r in records] == [
        Modality.TEXT, Modality.BINARY, Modality.BINARY, Modality.NODE, Modality.TIME_POINT,
        Modality.TIME_INTERVAL, Modality.DURATION, Modality.POSITION,
    ]  # fmt: skip
    assert [r.answer for r in records] == [
        "office", True, False, ("red_mug_0", "laptop_0"), "2025-07-12 09:05:00",
        ("2025-07-12 10:00:00", "2025-07-12 10:04:30"), 1800.5, (1.0, 2.5, 0.9),
    ]  # fmt: skip
    assert [r.index for r in records] == list(range(8))
    assert records[0].line == 2
    assert records[0].now is None
    assert records[0].answerable
    assert modality_counts(records) == {
        "text": 1, "binary": 2, "node": 1, "time_point": 1, "time_interval": 1, "duration": 1,
        "position": 1,
    }  # fmt: skip


def test_csv_without_header_reads_too(tmp_path: Path) -> None:
    records = load_qa(_write(tmp_path, "q.csv", "Where?|text|office\n"))
    assert records[0].question == "Where?"
    assert records[0].line == 1


@pytest.mark.parametrize(
    ("row", "field", "message"),
    [
        ("Was it?|binary|maybe", "line 3: answer", "binary answer must be 0 or 1"),
        ("When?|time|yesterday", "line 3: answer", "expected 'YYYY-MM-DD HH:MM:SS'"),
        ("What?|node|red_mug_0", "line 3: answer", "expected a list for node"),
        ("What?|node|[1, 2]", "line 3: answer", "node answer must be a list of names"),
        ("What?|colour|red", "line 3: modality", "unknown modality 'colour'"),
        ("What?|text", "line 3: row", "expected 3 '|'-separated fields, got 2"),
        ("How long?|duration|long", "line 3: answer", "expected seconds"),
        ("Where?|position|[1, 2]", "line 3: answer", "position must be [x, y, z]"),
    ],
)
def test_bad_csv_rows_raise_one_line_naming_the_line(
    tmp_path: Path, row: str, field: str, message: str
) -> None:
    path = _write(tmp_path, "q.csv", f"query|modality|answer\nWhere?|text|office\n{row}\n")
    with pytest.raises(EggError) as caught:
        load_qa(path)
    assert caught.value.field == field
    assert message in caught.value.message
    assert str(path) in str(caught.value)
    assert "\n" not in str(caught.value)


def test_simulator_jsonl_keeps_now_intent_facts_and_seed(tmp_path: Path) -> None:
    lines = [
        {"question": "Where is the mug?", "modality": "position", "answer": [1, 2, 3],
         "now": "2025-07-12 12:00:00", "intent": "position_of_object",
         "facts": [{"object": "red_mug_0"}], "answerable": True, "seed": 7},
        {"question": "Was the drone used?", "modality": "binary", "answer": True,
         "now": 1752321600000000000, "intent": "unseen_object", "facts": [],
         "answerable": False, "seed": 7},
    ]  # fmt: skip
    text = "\n".join(json.dumps(doc) for doc in lines) + "\n\n"
    records = load_qa(_write(tmp_path, "questions.jsonl", text))
    first, second = records
    assert first.answer == (1.0, 2.0, 3.0)
    assert first.now == "2025-07-12 12:00:00"
    assert first.intent == "position_of_object"
    assert first.facts == [{"object": "red_mug_0"}]
    assert first.seed == 7
    assert second.answer is True
    assert not second.answerable
    assert second.now == 1752321600000000000


@pytest.mark.parametrize(
    ("line", "field", "message"),
    [
        ("{not json", "line 1: json", "not JSON"),
        ("[1, 2]", "line 1: json", "expected a JSON object"),
        ('{"modality": "text", "answer": "x"}', "line 1: question", "missing or empty question"),
        ('{"question": "q", "modality": "binary", "answer": "yes"}', "line 1: answer", "binary"),
        ('{"question": "q", "modality": "text", "answer": "x", "now": 1.5}', "line 1: now", "ns"),
        (
            '{"question": "q", "modality": "time_interval", "answer": '
            '["2025-07-12 10:00:00", "2025-07-12 09:00:00"]}',
            "line 1: answer",
            "ends before",
        ),
    ],
)
def test_bad_jsonl_lines_raise_one_line_naming_the_line(
    tmp_path: Path, line: str, field: str, message: str
) -> None:
    with pytest.raises(EggError) as caught:
        load_qa(_write(tmp_path, "q.jsonl", line + "\n"))
    assert caught.value.field == field
    assert message in caught.value.message


def test_missing_empty_and_undecodable_files_are_one_line_errors(tmp_path: Path) -> None:
    with pytest.raises(EggError, match="not found"):
        load_qa(tmp_path / "absent.csv")
    with pytest.raises(EggError, match="no questions"):
        load_qa(_write(tmp_path, "empty.csv", "query|modality|answer\n"))
    bad = tmp_path / "latin.csv"
    bad.write_bytes(b"Where?|text|office\nCaf\xe9?|text|x\n")
    with pytest.raises(EggError) as caught:
        load_qa(bad)
    assert caught.value.field == "line 2"


def test_activity_spans_come_from_the_simulator_s_observed_activities(tmp_path: Path) -> None:
    from eggraph.sim import load_truth, simulate

    simulate(tmp_path / "sim", seed=5, days=1, render=False, progress=False, questions=4)
    spans = activity_spans(tmp_path / "sim" / "truth.json")
    truth = load_truth(tmp_path / "sim")
    observed = [a for a in truth.activities if a.observed]
    assert observed
    assert spans == {a.id: (a.start, a.end) for a in observed}
    records = load_qa(tmp_path / "sim" / "questions.jsonl")
    assert len(records) == 4
    assert all(r.seed == 5 for r in records)

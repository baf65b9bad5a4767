"""Question–answer sets: the reference CSV and the simulator's richer JSONL, read into typed records.

The paper's dataset (§VI-A) pairs each question with a gold answer in one of four modalities; the
reference implementation stores it as a pipe-delimited CSV ``query|modality|answer``. The
simulator writes the same CSV and a JSONL with more per question: the ``now`` it was asked at,
its intent, the truth facts it was generated from (which the failure analysis maps to graph
nodes), whether the robot's observations alone give its answer, and the seed.

Gold answers take the modality's form (see ``Modality``):

=============  ===================================  =========================================
modality       CSV cell                             Python value
=============  ===================================  =========================================
text           free text                            str
binary         ``0``/``1`` (or true/false, yes/no)  bool
node           Python-style list ``['a', 'b']``     tuple[str, ...]
time_point     ``YYYY-MM-DD HH:MM:SS``              str (scene-local wall clock)
time_interval  list of two such strings             tuple[str, str]
duration       seconds                              float
position       ``[x, y, z]`` metres                 tuple[float, float, float]
=============  ===================================  =========================================

The modality may also be written ``time`` (the paper's name for time points), ``interval``,
``nodes`` or ``bool``. A bad file raises one ``EggError`` naming the file and the line.
"""

from __future__ import annotations

import ast
import csv
import io
import json
import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from eggraph.clock import parse_wall
from eggraph.errors import EggError
from eggraph.reason.base import Modality

MODALITY_ALIASES = {
    "time": Modality.TIME_POINT,
    "interval": Modality.TIME_INTERVAL,
    "nodes": Modality.NODE,
    "bool": Modality.BINARY,
}
_TRUE = {"1", "true", "yes"}
_FALSE = {"0", "false", "no"}
CSV_HEADER = ("query", "modality", "answer")


@dataclass(frozen=True)
class QARecord:
    """One question with its gold answer, in the modality's Python form.

    Attributes:
        index: position in the file, from 0 (stable id of the question in every report).
        question: the question text.
        modality: the answer form asked for.
        answer: the gold answer (see the module table).
        now: when the question is asked — ns, a scene-local wall-clock string, or None (then the
            runner's ``now`` applies).
        intent: the generator's question family (JSONL only), e.g. "last_room_of_object".
        facts: the truth facts behind the answer (JSONL only), as written.
        answerable: False when the robot's observations alone do not give the gold (truth)
            answer; such a question is scored but kept out of the paper's metrics.
        seed: the generator's seed (JSONL only).
        line: the 1-based line of the file it came from.
    """

    index: int
    question: str
    modality: Modality
    answer: Any
    now: int | str | None = None
    intent: str | None = None
    facts: Any = field(default=None, compare=False)
    answerable: bool = True
    seed: int | None = None
    line: int = 0


def parse_modality(text: str) -> Modality:
    """Return the modality named ``text``, accepting the aliases of the module docstring."""
    alias = MODALITY_ALIASES.get(text.strip().lower())
    return alias if alias is not None else Modality.parse(text)


def load_qa(path: str | Path) -> list[QARecord]:
    """Read a QA set: ``.jsonl`` as the simulator's records, anything else as the reference CSV."""
    file = Path(path)
    if not file.is_file():
        raise EggError("QA file not found", file=file)
    if file.suffix.lower() == ".jsonl":
        return read_jsonl(file)
    return read_csv(file)


def read_csv(path: str | Path) -> list[QARecord]:
    """Read a pipe-delimited ``query|modality|answer`` file (an optional header row is skipped)."""
    file = Path(path)
    records: list[QARecord] = []
    reader = csv.reader(io.StringIO(_read_text(file), newline=""), delimiter="|")
    for row in reader:
        number = reader.line_num
        if not row or all(not cell.strip() for cell in row):
            continue
        if not records and tuple(c.strip().lower() for c in row) == CSV_HEADER:
            continue
        if len(row) != 3:
            raise _bad(file, number, "row", f"expected 3 '|'-separated fields, got {len(row)}")
        question, modality_text, answer_text = (cell.strip() for cell in row)
        modality = _modality(file, number, modality_text)
        gold = _gold_from_csv(file, number, modality, answer_text)
        records.append(QARecord(len(records), question, modality, gold, line=number))
    if not records:
        raise EggError("no questions in QA file", file=file)
    return records


def read_jsonl(path: str | Path) -> list[QARecord]:
    """Read the simulator's JSONL: one JSON object per line with question, modality and answer."""
    file = Path(path)
    records: list[QARecord] = []
    for number, text in enumerate(_read_text(file).splitlines(), start=1):
        if not text.strip():
            continue
        try:
            doc = json.loads(text)
        except json.JSONDecodeError as err:
            raise _bad(file, number, "json", f"not JSON: {err.msg}") from None
        if not isinstance(doc, dict):
            raise _bad(file, number, "json", "expected a JSON object")
        records.append(_record_from_json(file, number, len(records), doc))
    if not records:
        raise EggError("no questions in QA file", file=file)
    return records


def _record_from_json(file: Path, number: int, index: int, doc: dict[str, Any]) -> QARecord:
    question = doc.get("question", doc.get("query"))
    if not isinstance(question, str) or not question.strip():
        raise _bad(file, number, "question", "missing or empty question")
    modality_text = doc.get("modality")
    if not isinstance(modality_text, str):
        raise _bad(file, number, "modality", "missing modality")
    modality = _modality(file, number, modality_text)
    answerable = doc.get("answerable", True)
    if not isinstance(answerable, bool):
        raise _bad(file, number, "answerable", f"expected true or false, got {answerable!r}")
    gold = _gold_from_json(file, number, modality, doc.get("answer"))
    now = doc.get("now")
    if now is not None and (isinstance(now, bool) or not isinstance(now, (int, str))):
        raise _bad(file, number, "now", f"expected ns or 'YYYY-MM-DD HH:MM:SS', got {now!r}")
    seed = doc.get("seed")
    if seed is not None and (isinstance(seed, bool) or not isinstance(seed, int)):
        raise _bad(file, number, "seed", f"expected an integer, got {seed!r}")
    intent = doc.get("intent")
    return QARecord(
        index=index,
        question=question.strip(),
        modality=modality,
        answer=gold,
        now=now,
        intent=str(intent) if intent is not None else None,
        facts=doc.get("facts"),
        answerable=answerable,
        seed=seed,
        line=number,
    )


# -- gold values ----------------------------------------------------------------------------------


def _gold_from_csv(file: Path, number: int, modality: Modality, text: str) -> Any:
    if modality is Modality.TEXT:
        return text
    if modality is Modality.BINARY:
        lowered = text.lower()
        if lowered in _TRUE or lowered in _FALSE:
            return lowered in _TRUE
        raise _bad(file, number, "answer", f"binary answer must be 0 or 1, got {text!r}")
    if modality is Modality.TIME_POINT:
        return _wall(file, number, text)
    if modality is Modality.DURATION:
        return _gold_from_json(file, number, modality, _number_text(file, number, text))
    try:
        value = ast.literal_eval(text)
    except (ValueError, SyntaxError):
        raise _bad(
            file, number, "answer", f"expected a list for {modality.value}, got {text!r}"
        ) from None
    return _gold_from_json(file, number, modality, value)


def _number_text(file: Path, number: int, text: str) -> float:
    try:
        return float(text)
    except ValueError:
        raise _bad(file, number, "answer", f"expected seconds, got {text!r}") from None


def _gold_from_json(file: Path, number: int, modality: Modality, value: Any) -> Any:
    if modality is Modality.TEXT:
        if not isinstance(value, str):
            raise _bad(file, number, "answer", f"text answer must be a string, got {value!r}")
        return value
    if modality is Modality.BINARY:
        if isinstance(value, bool):
            return value
        if value in (0, 1):
            return bool(value)
        raise _bad(file, number, "answer", f"binary answer must be true or false, got {value!r}")
    if modality is Modality.NODE:
        if not _is_list(value) or not all(isinstance(v, str) for v in value):
            raise _bad(
                file, number, "answer", f"node answer must be a list of names, got {value!r}"
            )
        return tuple(value)
    if modality is Modality.TIME_POINT:
        if not isinstance(value, str):
            raise _bad(file, number, "answer", f"time answer must be a string, got {value!r}")
        return _wall(file, number, value)
    if modality is Modality.TIME_INTERVAL:
        if not _is_list(value) or len(value) != 2 or not all(isinstance(v, str) for v in value):
            raise _bad(file, number, "answer", f"interval must be [start, end], got {value!r}")
        start, end = _wall(file, number, value[0]), _wall(file, number, value[1])
        if parse_wall(end, "UTC") < parse_wall(start, "UTC"):
            raise _bad(file, number, "answer", f"interval ends before it starts: {value!r}")
        return (start, end)
    if modality is Modality.DURATION:
        if not _is_number(value) or value < 0:
            raise _bad(file, number, "answer", f"duration must be seconds >= 0, got {value!r}")
        return float(value)
    if not _is_list(value) or len(value) != 3 or not all(_is_number(v) for v in value):
        raise _bad(file, number, "answer", f"position must be [x, y, z], got {value!r}")
    return (float(value[0]), float(value[1]), float(value[2]))


def _is_list(value: Any) -> bool:
    return isinstance(value, (list, tuple))


def _is_number(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)


def _wall(file: Path, number: int, text: str) -> str:
    """Return the stripped wall-clock string; its zone is the graph's, so check only the form."""
    stripped = text.strip()
    try:
        parse_wall(stripped, "UTC")
    except EggError:
        raise _bad(
            file, number, "answer", f"expected 'YYYY-MM-DD HH:MM:SS', got {text!r}"
        ) from None
    return stripped


def _modality(file: Path, number: int, text: str) -> Modality:
    try:
        return parse_modality(text)
    except EggError as err:
        raise _bad(file, number, "modality", err.message) from None


def _bad(file: Path, number: int, field_name: str, message: str) -> EggError:
    return EggError(message, file=file, field=f"line {number}: {field_name}")


def _read_text(file: Path) -> str:
    """Return the file's UTF-8 text; an OS or decoding error becomes one ``EggError``."""
    try:
        return file.read_text(encoding="utf-8")
    except OSError as err:
        raise EggError(f"cannot read QA file: {err.strerror}", file=file) from None
    except UnicodeDecodeError as err:
        line = file.read_bytes()[: err.start].count(b"\n") + 1
        raise EggError("not UTF-8 text", file=file, field=f"line {line}") from None


def activity_spans(truth_file: str | Path) -> dict[int, tuple[int, int]]:
    """Return observed activity id → (start, end) ns from the simulator's ``truth.json``.

    The JSONL's event facts name simulator activities; their spans find the graph events built
    from them (``eggraph.eval.report.evidence_nodes``). Unobserved activities have no event.
    """
    from eggraph.sim.truth import load_truth

    truth = load_truth(Path(truth_file))
    return {a.id: (a.start, a.end) for a in truth.activities if a.observed}


def modality_counts(records: Sequence[QARecord]) -> dict[str, int]:
    """Return how many questions each modality has, in ``Modality`` order (for headers)."""
    return {m.value: n for m in Modality if (n := sum(r.modality is m for r in records))}

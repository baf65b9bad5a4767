"""The paper's evaluation metrics (§VI-A, Tables I–II), exactly as defined there, plus our extras.

Per modality:

- **text** — S^text: a judge scores each answer 0..1 against the gold answer; the modality's score is
  the mean. The paper's judge is an LLM; ``LexicalJudge`` is the documented deterministic one used
  offline (an LLM judge plugs in through the ``Judge`` protocol).
- **binary** — F1^binary = 2TP / (2TP + FP + FN), True being the positive class, counted over the
  modality's questions. An unknown answer is a wrong prediction: a false negative when the gold
  answer is True, a false positive when it is False (abstaining never beats answering). When there
  is no positive at all (TP + FP + FN = 0: every gold answer False and every prediction a correct
  False) the F1 is 1.0 — nothing was missed and nothing was invented.
- **node** — F1^node: per-question set F1 between predicted and gold object names (case-insensitive),
  averaged over the questions; both sets empty scores 1.
- **time point** — A^time: correct when within 2 minutes of the gold time; exactly 120 s is correct.
- **time interval** (ours): correct when the intersection-over-union with the gold interval is ≥ 0.5.
- **duration** (ours): correct when within 10 % of the gold duration or within 1 minute, whichever
  is more lenient.
- **position** (ours): correct when within 0.5 m (Euclidean, map frame) of the gold position.

A^all is the mean over all questions of each question's score: the judge's score for text, the set
F1 for node, 0/1 correctness for every other modality. (With Table II's modality counts — 24 text,
28 binary, 18 node, 10 time — this weighting reproduces the paper's A^all to within 0.01.)

An unknown answer (``Answer.confidence == 0``, or the modality's unknown value) scores 0 in every
modality, even when the gold node list is empty.

A question the simulator marks ``answerable: false`` — the robot's observations alone do not give
its (truth) answer — is scored against that answer like any other, but kept out of A^all and of
its modality's metric: no memory of what the robot saw could earn it. Its mean score is reported
apart, as A^unanswerable. A predicted value that does not have the
modality's form (a malformed time string, a node "list" that is a number) also scores 0 and is
marked as a parse failure for the failure analysis.
"""

from __future__ import annotations

import math
from collections import Counter
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from typing import Any, NamedTuple, Protocol

from eggraph.clock import NS_PER_S, parse_wall
from eggraph.errors import EggError
from eggraph.eval.text import content_words, normalize, numerals
from eggraph.reason.base import Modality

TIME_TOLERANCE_S = 120.0
"""A^time: a time point is correct within this many seconds of the gold time (inclusive)."""
INTERVAL_MIN_IOU = 0.5
"""A time interval is correct when its IoU with the gold interval reaches this."""
DURATION_REL_TOLERANCE = 0.10
DURATION_ABS_TOLERANCE_S = 60.0
"""A duration is correct within 10 % of the gold one or within 60 s, whichever is larger."""
POSITION_TOLERANCE_M = 0.5
"""A position is correct within this Euclidean distance (m) of the gold position."""
PASS_SCORE = 0.5
"""A question counts as failed (for the failure analysis) when its score is below this."""

METRIC_OF_MODALITY: dict[Modality, str] = {
    Modality.TEXT: "S_text",
    Modality.BINARY: "F1_binary",
    Modality.NODE: "F1_node",
    Modality.TIME_POINT: "A_time",
    Modality.TIME_INTERVAL: "A_interval",
    Modality.DURATION: "A_duration",
    Modality.POSITION: "A_position",
}
"""The summary metric that each modality's questions feed (names as in Tables I–II)."""
METRICS: tuple[str, ...] = ("A_all", *METRIC_OF_MODALITY.values(), "A_unanswerable")
"""Every accuracy metric of a summary, A^all first."""


class Judge(Protocol):
    """Scores a text answer against the gold one, 0 (wrong) .. 1 (equivalent) (S^text, §VI-A)."""

    name: str

    def score(self, question: str, gold: str, answer: str) -> float:
        """Return the score in [0, 1] of ``answer`` to ``question`` given the ``gold`` answer."""
        ...


class LexicalJudge:
    """The deterministic S^text judge: normalised match of the key entity, numbers, token F1.

    Both texts go through ``eggraph.eval.text`` (lower-case, number words as digits, underscores
    split identifiers, stop words dropped, lemmas). Then, in order:

    1. an empty answer, or one that normalises to "unknown", scores 0;
    2. when the gold answer has no content word (e.g. "yes"), the score is 1 if the normalised
       word sequences are equal, else 0;
    3. every standalone numeral of the gold answer must appear in the answer, else 0 — "2 mugs"
       is not a partial match for "3 mugs";
    4. when every content word of the gold answer occurs in the answer, the key entity is there:
       score 1 ("the office" for gold "office"; "red_mug_0 on the table" for gold "red_mug_0");
    5. otherwise the bag-of-words F1 of the two content-word multisets (the SQuAD-style token F1).

    Known limits: containment rewards an answer that lists many candidates, and a negation
    counts as one word among others; the LLM judge is the one for nuance.
    """

    name = "lexical"

    def score(self, question: str, gold: str, answer: str) -> float:
        """Return the score of ``answer`` against ``gold`` by the rules above (``question`` unused)."""
        del question  # the deterministic judge compares answers only
        said = content_words(answer)
        if not answer.strip() or said == ["unknown"]:
            return 0.0
        wanted = content_words(gold)
        if not wanted:
            return 1.0 if _plain_words(gold) == _plain_words(answer) else 0.0
        if not numerals(gold) <= numerals(answer):
            return 0.0
        if set(wanted) <= set(said):
            return 1.0
        return token_f1(wanted, said)


JUDGES: dict[str, Callable[[], Judge]] = {"lexical": LexicalJudge}
"""S^text judges by name, for ``--judge`` (the LLM judge registers itself here)."""


def get_judge(name: str) -> Judge:
    """Return the judge called ``name``; raise ``EggError`` listing the known ones."""
    factory = JUDGES.get(name)
    if factory is None:
        raise EggError(
            f"unknown judge {name!r}; expected one of {', '.join(JUDGES)}", field="--judge"
        )
    return factory()


def _plain_words(text: str) -> list[str]:
    return normalize(text).split()


def token_f1(gold: Sequence[str], predicted: Sequence[str]) -> float:
    """Return the F1 of two word multisets (0 when either is empty)."""
    common = sum((Counter(gold) & Counter(predicted)).values())
    if common == 0:
        return 0.0
    precision = common / len(predicted)
    recall = common / len(gold)
    return 2 * precision * recall / (precision + recall)


# -- binary -------------------------------------------------------------------------------------


@dataclass(frozen=True)
class BinaryCounts:
    """Confusion counts for the binary modality, True being the positive class."""

    tp: int = 0
    fp: int = 0
    fn: int = 0
    tn: int = 0

    @classmethod
    def of(cls, pairs: Iterable[tuple[bool, bool | None]]) -> BinaryCounts:
        """Count (gold, predicted) pairs; a None prediction (unknown) is FN on True, FP on False."""
        tp = fp = fn = tn = 0
        for gold, predicted in pairs:
            if gold:
                tp, fn = (tp + 1, fn) if predicted is True else (tp, fn + 1)
            else:
                tn, fp = (tn + 1, fp) if predicted is False else (tn, fp + 1)
        return cls(tp, fp, fn, tn)

    def f1(self) -> float:
        """Return 2TP / (2TP + FP + FN); 1.0 when TP + FP + FN = 0 (no positive, none invented)."""
        denominator = 2 * self.tp + self.fp + self.fn
        return 1.0 if denominator == 0 else 2 * self.tp / denominator


def binary_f1(pairs: Iterable[tuple[bool, bool | None]]) -> float | None:
    """Return F1^binary over (gold, predicted) pairs, or None when there is no question."""
    listed = list(pairs)
    return BinaryCounts.of(listed).f1() if listed else None


# -- node ---------------------------------------------------------------------------------------


def node_f1(gold: Iterable[str], predicted: Iterable[str] | None) -> float:
    """Return the set F1 of predicted vs gold object names (case-insensitive).

    Both empty → 1.0; one empty → 0.0; ``predicted`` None (unknown) → 0.0.
    """
    if predicted is None:
        return 0.0
    wanted = {name.strip().lower() for name in gold}
    said = {name.strip().lower() for name in predicted}
    if not wanted and not said:
        return 1.0
    common = len(wanted & said)
    if common == 0:
        return 0.0
    return 2 * common / (len(wanted) + len(said))


# -- times, durations, positions -------------------------------------------------------------


def time_point_correct(gold_ns: int, predicted_ns: int) -> bool:
    """Return whether the prediction lies within 2 minutes of the gold time (120 s inclusive)."""
    return abs(predicted_ns - gold_ns) <= TIME_TOLERANCE_S * NS_PER_S


def interval_iou(gold: tuple[int, int], predicted: tuple[int, int]) -> float:
    """Return |gold ∩ predicted| / |gold ∪ predicted| for two [start, end] intervals (ns).

    Two instants (zero-length intervals) have IoU 1 when equal and 0 otherwise.
    """
    g0, g1 = sorted(gold)
    p0, p1 = sorted(predicted)
    union = max(g1, p1) - min(g0, p0)
    if union == 0:
        return 1.0
    intersection = max(0, min(g1, p1) - max(g0, p0))
    return intersection / union


def duration_correct(gold_s: float, predicted_s: float) -> bool:
    """Return whether the duration is within 10 % of the gold one or within 60 s."""
    tolerance = max(DURATION_REL_TOLERANCE * abs(gold_s), DURATION_ABS_TOLERANCE_S)
    return abs(predicted_s - gold_s) <= tolerance


def position_correct(gold: Sequence[float], predicted: Sequence[float]) -> bool:
    """Return whether the position is within 0.5 m (Euclidean) of the gold one."""
    return math.dist(gold, predicted) <= POSITION_TOLERANCE_M


# -- one question -------------------------------------------------------------------------------


@dataclass(frozen=True)
class Scored:
    """One question's score (0..1), whether it passed, and whether the answer could be read."""

    score: float
    unknown: bool
    parsed: bool = True

    @property
    def passed(self) -> bool:
        """Return whether the score reaches ``PASS_SCORE``."""
        return self.score >= PASS_SCORE


def is_unknown(modality: Modality, value: Any, confidence: float) -> bool:
    """Return whether an answer means "I don't know" (confidence 0, or the unknown value)."""
    if confidence <= 0 or value is None:
        return True
    return (
        modality is Modality.TEXT
        and isinstance(value, str)
        and (not value.strip() or value.strip().lower() == "unknown")
    )


def score_answer(
    modality: Modality,
    gold: Any,
    value: Any,
    *,
    confidence: float = 1.0,
    question: str = "",
    judge: Judge | None = None,
    timezone: str = "UTC",
) -> Scored:
    """Score one answer ``value`` against the ``gold`` answer of a question in ``modality``.

    ``gold`` has the modality's form as read by ``eggraph.eval.qa`` (times as wall-clock strings in
    the scene ``timezone``); ``value`` is ``Answer.value``. ``judge`` scores text (default
    ``LexicalJudge``). Unknown answers and unreadable values score 0.
    """
    if is_unknown(modality, value, confidence):
        return Scored(0.0, unknown=True)
    if modality is Modality.TEXT:
        if not isinstance(value, str):
            return Scored(0.0, unknown=False, parsed=False)
        score = float((judge or LexicalJudge()).score(question, str(gold), value))
        return Scored(min(1.0, max(0.0, score)), unknown=False)
    try:
        return Scored(_score_form(modality, gold, value, timezone), unknown=False)
    except (EggError, TypeError, ValueError):
        return Scored(0.0, unknown=False, parsed=False)


def _score_form(modality: Modality, gold: Any, value: Any, timezone: str) -> float:
    """Score a non-text answer; raise TypeError/ValueError/EggError when it has the wrong form."""
    if modality is Modality.BINARY:
        if not isinstance(value, bool):
            raise TypeError("binary answer is not a bool")
        return float(value == gold)
    if modality is Modality.NODE:
        return node_f1(gold, _names(value))
    if modality is Modality.TIME_POINT:
        return float(time_point_correct(as_ns(gold, timezone), as_ns(value, timezone)))
    if modality is Modality.TIME_INTERVAL:
        iou = interval_iou(as_interval(gold, timezone), as_interval(value, timezone))
        return float(iou >= INTERVAL_MIN_IOU)
    if modality is Modality.DURATION:
        return float(duration_correct(float(gold), _number(value)))
    return float(position_correct(as_position(gold), as_position(value)))


def _names(value: Any) -> list[str]:
    if isinstance(value, str) or not isinstance(value, (list, tuple, set, frozenset)):
        raise TypeError("node answer is not a list of names")
    if not all(isinstance(v, str) for v in value):
        raise TypeError("node answer holds a non-string")
    return list(value)


def _number(value: Any) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise TypeError("expected a number")
    if not math.isfinite(value):
        raise ValueError("expected a finite number")
    return float(value)


def as_ns(value: Any, timezone: str) -> int:
    """Return ns for a wall-clock string in ``timezone`` or an int ns; raise on anything else."""
    if isinstance(value, bool):
        raise TypeError("expected a time")
    if isinstance(value, int):
        return value
    if isinstance(value, str):
        return parse_wall(value, timezone)
    raise TypeError("expected a time")


def as_interval(value: Any, timezone: str) -> tuple[int, int]:
    """Return (start, end) ns for a two-item [start, end] of times."""
    if isinstance(value, str) or not isinstance(value, (list, tuple)) or len(value) != 2:
        raise TypeError("expected [start, end]")
    return as_ns(value[0], timezone), as_ns(value[1], timezone)


def as_position(value: Any) -> tuple[float, float, float]:
    """Return (x, y, z) for a three-number sequence."""
    if isinstance(value, str) or not isinstance(value, (list, tuple)) or len(value) != 3:
        raise TypeError("expected [x, y, z]")
    x, y, z = (_number(v) for v in value)
    return x, y, z


# -- a set of questions ---------------------------------------------------------------------------


class ScoredRow(NamedTuple):
    """One scored question as ``summarize`` reads it."""

    modality: Modality
    gold: Any
    value: Any
    scored: Scored
    answerable: bool = True


def summarize(rows: Iterable[ScoredRow]) -> dict[str, float | None]:
    """Return every metric of ``METRICS`` over scored rows.

    A metric with no question gets None (the paper's ✗). F1^binary is the corpus-level F1 of the
    binary rows, not a mean of per-question scores. Unanswerable rows feed only A^unanswerable.
    """
    listed = list(rows)
    answerable = [r for r in listed if r.answerable]
    summary: dict[str, float | None] = {"A_all": _mean([r.scored.score for r in answerable])}
    for modality, metric in METRIC_OF_MODALITY.items():
        mine = [r for r in answerable if r.modality is modality]
        if modality is Modality.BINARY:
            summary[metric] = binary_f1((bool(r.gold), _binary_prediction(r)) for r in mine)
        else:
            summary[metric] = _mean([r.scored.score for r in mine])
    summary["A_unanswerable"] = _mean([r.scored.score for r in listed if not r.answerable])
    return summary


def _mean(values: Sequence[float]) -> float | None:
    return sum(values) / len(values) if values else None


def _binary_prediction(row: ScoredRow) -> bool | None:
    if row.scored.unknown or not row.scored.parsed:
        return None
    return bool(row.value)

"""The evaluation runner: every question × strategy × trial, scored, sized and timed (§VI).

For each strategy and trial, each question is answered as the paper's pipeline does: the strategy
retrieves what the reasoner is shown (G_Q, or captions), the reasoner's answerer (or the
strategy's own) answers in the question's modality, and the answer is scored by
``eggraph.eval.metrics``. Each result also records the size of what was shown (characters of its
JSON, the compression against the full graph's JSON, and its GPT-4o tokens together with the
question's), the wall-clock latency of retrieval + answer, and, for a failed answer, whether the
evidence its truth facts name was still in G_Q (``eggraph.eval.report.classify_failure``).

When a question is asked: its own ``now`` (the simulator's JSONL gives one), else the runner's
``now``, else the graph's last observation. Everything but the latency is deterministic for
deterministic reasoners: same inputs, same results.
"""

from __future__ import annotations

import platform
import time
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import asdict, dataclass, field
from importlib import metadata
from typing import Any

from eggraph.clock import coerce_time, format_wall
from eggraph.errors import EggError
from eggraph.eval.metrics import Judge, LexicalJudge, score_answer
from eggraph.eval.qa import QARecord, modality_counts
from eggraph.eval.report import classify_failure, evidence_nodes, view_holds
from eggraph.eval.strategies import STRATEGIES, Strategy, get_strategy, whole_graph_json
from eggraph.eval.tokens import compression, count_tokens
from eggraph.graph import EventGroundingGraph
from eggraph.reason.base import Modality
from eggraph.reason.registry import Reasoner

DEFAULT_STRATEGIES: tuple[str, ...] = tuple(STRATEGIES)
"""Every registered strategy: Table II's rows (EGG and its ablations), then Table I's baselines."""


@dataclass(frozen=True)
class QuestionResult:
    """One answered question of one strategy and trial, as a line of ``questions.jsonl``.

    Sizes: ``context_chars`` is |json(shown)|, ``compression`` is 1 − that / |json(G)|,
    ``tokens`` counts o200k_base tokens of the question plus the JSON shown, ``compact_tokens``
    the same with the compact prompt text of that view (what the LLM answerer sends; None for a
    strategy whose context is not a graph). ``needed`` are the
    node ids the truth facts name, ``missing`` those of them not in G_Q; ``failure`` is None for
    a passed question, else "parse", "pruning", "reasoning" or "unclassified".
    """

    strategy: str
    reasoner: str
    trial: int
    index: int
    question: str
    modality: Modality
    intent: str | None
    answerable: bool
    now: str
    gold: Any
    answer: Any
    confidence: float
    explanation: str
    evidence: tuple[int, ...]
    score: float
    unknown: bool
    parsed: bool
    failure: str | None
    needed: tuple[int, ...]
    missing: tuple[int, ...]
    context_chars: int
    compression: float
    tokens: int
    compact_tokens: int | None
    latency_s: float
    usage: dict[str, int] = field(default_factory=dict)

    def to_json(self) -> dict[str, Any]:
        """Return the JSON-ready record (the modality by name; tuples serialize as lists)."""
        return {**asdict(self), "modality": self.modality.value}


@dataclass
class Evaluation:
    """All results of one run, with the reproducibility header every output carries."""

    header: dict[str, Any]
    rows: list[QuestionResult]
    skipped: dict[str, int]
    """Questions not scored per strategy (modalities it cannot answer by construction)."""


def evaluate(
    graph: EventGroundingGraph,
    records: Sequence[QARecord],
    reasoner: Reasoner,
    *,
    strategies: Iterable[str | Strategy] = DEFAULT_STRATEGIES,
    trials: int = 1,
    now: int | None = None,
    judge: Judge | None = None,
    header: dict[str, Any] | None = None,
    activity_spans: Mapping[int, tuple[int, int]] | None = None,
    on_question: Callable[[], None] | None = None,
) -> Evaluation:
    """Answer and score every question with every strategy, ``trials`` times each.

    Args:
        graph: the EGG G to ask.
        records: the QA set.
        reasoner: planner + answerer (``get_reasoner``).
        strategies: names (``eggraph.eval.strategies.STRATEGIES``) or strategy objects.
        trials: repetitions (the paper averages 5 trials of its LLM runs).
        now: when questions without their own ``now`` are asked (ns); default: the graph's
            last observation.
        judge: the S^text judge (default ``LexicalJudge``).
        header: extra reproducibility facts to record (dataset, QA file, ...).
        activity_spans: the simulator's activity id → (start, end) ns, to map event facts to
            graph events (``eggraph.eval.qa.activity_spans``).
        on_question: called after each answered or skipped question (progress bars).
    """
    if trials < 1:
        raise EggError(f"trials must be at least 1, got {trials}", field="--trials")
    chosen = [get_strategy(s) if isinstance(s, str) else s for s in strategies]
    if not chosen:
        raise EggError("no strategy to evaluate", field="--strategy")
    names = [s.name for s in chosen]
    if len(set(names)) != len(names):
        raise EggError(f"a strategy is named twice in {names}", field="--strategy")
    text_judge = judge or LexicalJudge()
    default_now = now if now is not None else (graph.last_observation() or 0)
    full_chars = len(whole_graph_json(graph)[1])
    needed_of = [evidence_nodes(r.facts, graph, activity_spans) for r in records]
    asked_at = [_when(r, graph, default_now) for r in records]
    rows: list[QuestionResult] = []
    skipped: dict[str, int] = {}
    for strategy in chosen:
        skipped[strategy.name] = 0
        for trial in range(trials):
            for record, needed, when in zip(records, needed_of, asked_at, strict=True):
                if record.modality in strategy.skips:
                    skipped[strategy.name] += 1
                else:
                    rows.append(
                        _ask(
                            graph,
                            record,
                            strategy,
                            reasoner,
                            trial,
                            when,
                            text_judge,
                            full_chars,
                            needed,
                        )
                    )
                if on_question is not None:
                    on_question()
    run_header = make_header(
        graph,
        records,
        reasoner=reasoner.name,
        strategies=names,
        trials=trials,
        now=default_now,
        judge=text_judge.name,
        extra=header,
    )
    return Evaluation(run_header, rows, skipped)


def _when(record: QARecord, graph: EventGroundingGraph, default: int) -> int:
    if record.now is None:
        return default
    return coerce_time(record.now, graph.timezone, field=f"line {record.line}: now")


def _ask(
    graph: EventGroundingGraph,
    record: QARecord,
    strategy: Strategy,
    reasoner: Reasoner,
    trial: int,
    now: int,
    judge: Judge,
    full_chars: int,
    needed: frozenset[int],
) -> QuestionResult:
    began = time.perf_counter()
    shown = strategy.retrieve(graph, record.question, reasoner.planner, now)
    answerer = shown.answerer or reasoner.answerer
    answer = answerer.answer(record.question, record.modality, shown.view, now)
    latency = time.perf_counter() - began
    scored = score_answer(
        record.modality,
        record.answer,
        answer.value,
        confidence=answer.confidence,
        question=record.question,
        judge=judge,
        timezone=graph.timezone,
    )
    size = shown.measured()
    asked = count_tokens(record.question)
    return QuestionResult(
        strategy=strategy.name,
        reasoner=reasoner.name,
        trial=trial,
        index=record.index,
        question=record.question,
        modality=record.modality,
        intent=record.intent,
        answerable=record.answerable,
        now=format_wall(now, graph.timezone),
        gold=record.answer,
        answer=answer.value,
        confidence=answer.confidence,
        explanation=answer.explanation,
        evidence=tuple(answer.evidence),
        score=scored.score,
        unknown=scored.unknown,
        parsed=scored.parsed,
        failure=None
        if scored.passed
        else classify_failure(needed, shown.view, parsed=scored.parsed),
        needed=tuple(sorted(needed)),
        missing=tuple(sorted(n for n in needed if not view_holds(shown.view, n))),
        context_chars=size.chars,
        compression=compression(size.chars, full_chars),
        tokens=asked + size.tokens,
        compact_tokens=asked + size.compact_tokens if size.compact_tokens is not None else None,
        latency_s=latency,
        usage=dict(answer.usage),
    )


VERSIONED_PACKAGES = ("eggraph", "numpy", "quicktok-v1", "lemminflect", "matplotlib")


def make_header(
    graph: EventGroundingGraph,
    records: Sequence[QARecord],
    *,
    reasoner: str,
    strategies: Sequence[str],
    trials: int,
    now: int,
    judge: str,
    extra: dict[str, Any] | None = None,
) -> dict[str, Any]:
    """Return the reproducibility header: seed, versions, strategies, reasoner, now, the data."""
    seeds = sorted({r.seed for r in records if r.seed is not None})
    versions = {"python": platform.python_version()}
    for package in VERSIONED_PACKAGES:
        try:
            versions[package] = metadata.version(package)
        except metadata.PackageNotFoundError:
            versions[package] = "not installed"
    return {
        "seed": seeds[0] if len(seeds) == 1 else (seeds or None),
        "versions": versions,
        "strategies": list(strategies),
        "reasoner": reasoner,
        "judge": judge,
        "trials": trials,
        "now": format_wall(now, graph.timezone),
        "timezone": graph.timezone,
        "graph": {
            "rooms": len(graph.rooms),
            "objects": len(graph.objects),
            "events": len(graph.events),
        },
        "questions": len(records),
        "modalities": modality_counts(records),
        **(extra or {}),
    }

"""Reports of an evaluation: per-question JSONL, the summary table, plots, and failure analysis.

Outputs, each carrying the run's reproducibility header (seed, package versions, strategies,
reasoner, judge, trials, now, graph and QA sizes):

- ``questions.jsonl`` — a ``{"header": ...}`` line, then one line per answered question;
- ``summary.md`` / ``summary.csv`` / ``summary.json`` — one row per strategy, as Tables I–II:
  the accuracy metrics averaged over trials, prompt tokens per question, compression, latency;
- ``failures.md`` — the failure analysis of §VI-D: each failed answer (score < 0.5) classified as
  a parse failure (the value does not have the modality's form), a pruning failure (evidence the
  truth facts name is missing from G_Q — a retrieval failure, for the baselines), a reasoning
  failure (the evidence was all there) or unclassified (the record names no evidence we can map
  to graph nodes, e.g. a CSV question); then the worst examples;
- ``scores.png`` — score per modality per strategy (grouped bars); ``tokens.png`` — prompt tokens
  vs A^all, one point per strategy. The header is in each figure's subtitle and PNG metadata.
"""

from __future__ import annotations

import csv
import io
import json
import statistics
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from rich import box
from rich.console import Console
from rich.table import Table

from eggraph.errors import EggError, LookupFailed
from eggraph.eval.metrics import METRICS, Scored, ScoredRow, as_ns, summarize
from eggraph.fileio import write_atomic
from eggraph.graph import EventGroundingGraph, View

if TYPE_CHECKING:
    from eggraph.eval.runner import Evaluation, QuestionResult

FAILURE_KINDS: tuple[str, ...] = ("pruning", "reasoning", "parse", "unclassified")
WORST_PER_STRATEGY = 5


# -- evidence and failure classes -----------------------------------------------------------------


def evidence_nodes(
    facts: Any,
    graph: EventGroundingGraph,
    activity_spans: Mapping[int, tuple[int, int]] | None = None,
) -> frozenset[int]:
    """Return the ids of the graph nodes that a question's truth facts name.

    Facts are walked as JSON: a string equal to an object's or a room's name names that node
    (the simulator's ``{"kind": "object", "name": ...}``); a mapping with ``start`` and ``end``
    (ns, or wall-clock strings in the scene timezone) names the graph event that overlaps that
    interval most; a mapping ``{"kind": "event", "id": n}`` does the same with the span of
    activity ``n`` from ``activity_spans`` (``eggraph.eval.qa.activity_spans``), since graph
    event ids are the builder's, not the simulator's. Anything else names nothing.
    """
    found: set[int] = set()
    stack = [facts]
    while stack:
        item = stack.pop()
        if isinstance(item, str):
            node = _named(graph, item)
            if node is not None:
                found.add(node)
        elif isinstance(item, dict):
            start, end = item.get("start"), item.get("end")
            activity = item.get("id") if item.get("kind") == "event" else None
            if activity_spans and isinstance(activity, int) and activity in activity_spans:
                start, end = activity_spans[activity]
            event = _event_of_span(graph, start, end)
            if event is not None:
                found.add(event)
            stack.extend(item.values())
        elif isinstance(item, (list, tuple)):
            stack.extend(item)
    return frozenset(found)


def _named(graph: EventGroundingGraph, name: str) -> int | None:
    """Return the id of the object, else the room, called ``name``; None when neither exists."""
    for lookup in (graph.object_named, graph.room_named):
        try:
            return lookup(name).id
        except LookupFailed:
            continue
    return None


def _event_of_span(graph: EventGroundingGraph, start: Any, end: Any) -> int | None:
    bounds = [_as_time(v, graph.timezone) for v in (start, end)]
    if bounds[0] is None or bounds[1] is None or bounds[1] < bounds[0]:
        return None
    lo, hi = bounds[0], bounds[1]
    best: tuple[int, int] | None = None
    for event_id in graph.events_overlapping(lo, hi):
        ev = graph.events[event_id]
        overlap = min(hi, ev.end) - max(lo, ev.start)
        if best is None or overlap > best[0]:
            best = (overlap, event_id)
    return best[1] if best is not None else None


def _as_time(value: Any, timezone: str) -> int | None:
    try:
        return as_ns(value, timezone)
    except (EggError, TypeError):
        return None


def view_holds(view: View, node: int) -> bool:
    """Return whether G_Q = ``view`` holds node ``node`` (spatial or event)."""
    return node in view.spatial or node in view.events


def classify_failure(needed: Iterable[int | str], view: View, *, parsed: bool = True) -> str:
    """Return why an answer failed: "parse", "pruning", "reasoning" or "unclassified" (§VI-D).

    ``needed`` is the evidence the question's truth facts name, as graph node ids (as
    ``evidence_nodes`` maps them) or object/room names (resolved in ``view.graph``; names it
    lacks are ignored). An unreadable answer is a parse failure whatever the evidence; otherwise
    the failure is pruning's when some needed node is not in G_Q = ``view``, the reasoner's when
    all are, and unclassified when no evidence is known.
    """
    if not parsed:
        return "parse"
    ids: set[int] = set()
    for ref in needed:
        node = _named(view.graph, ref) if isinstance(ref, str) else ref
        if node is not None:
            ids.add(node)
    if not ids:
        return "unclassified"
    return "reasoning" if all(view_holds(view, n) for n in ids) else "pruning"


# -- summaries ------------------------------------------------------------------------------------


@dataclass(frozen=True)
class StrategySummary:
    """One strategy's row of Tables I–II.

    ``questions`` counts the questions answered per trial, ``unanswerable`` how many of them the
    observations cannot answer (kept out of the paper's metrics), ``skipped`` those the strategy
    cannot answer by construction. ``metrics`` are the trial means of each trial's metrics and
    ``spread`` their sample standard deviation (None with one trial); sizes and latency are
    per-question means over all trials — ``tokens`` as counted here (question + JSON shown),
    ``compact_tokens`` with the compact prompt text instead of the JSON (None without a graph),
    ``reported_tokens`` the prompt tokens an LLM reasoner reported for all its calls (None
    offline); ``failures`` counts the failed answerable questions by class over all trials.
    """

    strategy: str
    questions: int
    unanswerable: int
    skipped: int
    trials: int
    metrics: dict[str, float | None]
    spread: dict[str, float | None]
    tokens: float
    compact_tokens: float | None
    reported_tokens: float | None
    context_chars: float
    compression: float
    latency_s: float
    failures: dict[str, int]

    def to_json(self) -> dict[str, Any]:
        """Return the JSON-ready summary."""
        return asdict(self)


def summarize_evaluation(evaluation: Evaluation) -> list[StrategySummary]:
    """Return one summary per strategy, in the order they were run."""
    trials = int(evaluation.header["trials"])
    summaries = []
    for name in evaluation.header["strategies"]:
        mine = [r for r in evaluation.rows if r.strategy == name]
        per_trial = [summarize(_scored(r for r in mine if r.trial == t)) for t in range(trials)]
        metrics = {m: _mean_or_none([s[m] for s in per_trial]) for m in METRICS}
        spread = {m: _stdev_or_none([s[m] for s in per_trial]) for m in METRICS}
        failures = {
            kind: sum(r.failure == kind for r in mine if r.answerable) for kind in FAILURE_KINDS
        }
        reported = [r.usage["prompt_tokens"] for r in mine if "prompt_tokens" in r.usage]
        compact = [r.compact_tokens for r in mine if r.compact_tokens is not None]
        summaries.append(
            StrategySummary(
                strategy=name,
                questions=len(mine) // trials,
                unanswerable=sum(not r.answerable for r in mine) // trials,
                skipped=evaluation.skipped.get(name, 0) // trials,
                trials=trials,
                metrics=metrics,
                spread=spread,
                tokens=_mean([r.tokens for r in mine]),
                compact_tokens=_mean(compact) if compact else None,
                reported_tokens=_mean(reported) if reported else None,
                context_chars=_mean([r.context_chars for r in mine]),
                compression=_mean([r.compression for r in mine]),
                latency_s=_mean([r.latency_s for r in mine]),
                failures=failures,
            )
        )
    return summaries


def _scored(rows: Iterable[QuestionResult]) -> list[ScoredRow]:
    return [
        ScoredRow(r.modality, r.gold, r.answer, Scored(r.score, r.unknown, r.parsed), r.answerable)
        for r in rows
    ]


def _mean(values: Sequence[float]) -> float:
    return sum(values) / len(values) if values else 0.0


def _mean_or_none(values: Sequence[float | None]) -> float | None:
    known = [v for v in values if v is not None]
    return sum(known) / len(known) if known else None


def _stdev_or_none(values: Sequence[float | None]) -> float | None:
    known = [v for v in values if v is not None]
    return statistics.stdev(known) if len(known) > 1 else None


# -- the table ------------------------------------------------------------------------------------


def shown_metrics(summaries: Sequence[StrategySummary]) -> list[str]:
    """Return the metrics that some strategy has a value for (empty modalities are left out)."""
    return [m for m in METRICS if any(s.metrics[m] is not None for s in summaries)]


def table_rows(summaries: Sequence[StrategySummary]) -> tuple[list[str], list[list[str]]]:
    """Return the summary table's column names and formatted rows (paper-style, 2 decimals).

    ``n`` counts the answerable questions the metrics are computed over, ``unans.`` the others;
    "LLM tokens" (the prompt tokens an LLM reported) appears when some strategy has them.
    """
    metrics = shown_metrics(summaries)
    reported = any(s.reported_tokens is not None for s in summaries)
    columns = ["Strategy", "n", "unans.", *metrics, "Tokens", "Compact"]
    columns += ["LLM tokens"] if reported else []
    columns += ["Compression", "Latency (ms)"]
    rows = []
    for s in summaries:
        row = [s.strategy, str(s.questions - s.unanswerable), str(s.unanswerable)]
        row += [_fmt(s.metrics[m]) for m in metrics]
        row.append(f"{s.tokens:.0f}")
        row.append("n/a" if s.compact_tokens is None else f"{s.compact_tokens:.0f}")
        if reported:
            row.append("n/a" if s.reported_tokens is None else f"{s.reported_tokens:.0f}")
        row += [f"{100 * s.compression:.2f} %", f"{1000 * s.latency_s:.1f}"]
        rows.append(row)
    return columns, rows


def _fmt(value: float | None) -> str:
    return "n/a" if value is None else f"{value:.2f}"


def header_lines(header: dict[str, Any]) -> list[str]:
    """Return the header as ``key: value`` lines (values as compact JSON)."""
    return [f"{key}: {json.dumps(value, ensure_ascii=False)}" for key, value in header.items()]


def summary_markdown(evaluation: Evaluation, summaries: Sequence[StrategySummary]) -> str:
    """Return ``summary.md``: the header, then the table of Tables I–II."""
    columns, rows = table_rows(summaries)
    lines = ["# EGG evaluation", "", *(f"- {line}" for line in header_lines(evaluation.header))]
    lines += ["", _markdown_table(columns, rows), ""]
    lines.append(
        "Metrics averaged over trials (§VI-A): S_text judge score, F1_binary (True positive), "
        "F1_node per-question set F1, A_time within 2 min; tokens are o200k_base tokens of the "
        "question plus the JSON shown, per question (Compact: with the compact prompt text that the "
        "LLM answerer sends instead); compression = 1 − |json(G_Q)| / |json(G)|."
    )
    return "\n".join(lines) + "\n"


def summary_csv(evaluation: Evaluation, summaries: Sequence[StrategySummary]) -> str:
    """Return ``summary.csv``: ``#`` header lines, then one unformatted row per strategy."""
    buffer = io.StringIO()
    for line in header_lines(evaluation.header):
        buffer.write(f"# {line}\n")
    writer = csv.writer(buffer, lineterminator="\n")
    metrics = list(METRICS)
    writer.writerow(
        [
            "strategy",
            "questions",
            "unanswerable",
            "skipped",
            "trials",
            *metrics,
            "tokens",
            "compact_tokens",
            "reported_tokens",
            "context_chars",
            "compression",
            "latency_s",
        ]
    )
    for s in summaries:
        writer.writerow(
            [
                s.strategy,
                s.questions,
                s.unanswerable,
                s.skipped,
                s.trials,
                *("" if s.metrics[m] is None else repr(s.metrics[m]) for m in metrics),
                repr(s.tokens),
                "" if s.compact_tokens is None else repr(s.compact_tokens),
                "" if s.reported_tokens is None else repr(s.reported_tokens),
                repr(s.context_chars),
                repr(s.compression),
                repr(s.latency_s),
            ]
        )
    return buffer.getvalue()


def _markdown_table(columns: Sequence[str], rows: Sequence[Sequence[str]]) -> str:
    def line(cells: Sequence[str]) -> str:
        return "| " + " | ".join(c.replace("|", "\\|").replace("\n", " ") for c in cells) + " |"

    return "\n".join([line(columns), line(["---"] * len(columns)), *(line(r) for r in rows)])


SHORT_LABELS = {
    "F1_binary": "F1_bin",
    "A_interval": "A_int",
    "A_duration": "A_dur",
    "A_position": "A_pos",
    "A_unanswerable": "A_unans",
}
"""Terminal column labels, so that every metric fits 80 columns (the files keep full names)."""


def print_summary(summaries: Sequence[StrategySummary], console: Console | None = None) -> None:
    """Print the summary with rich as two tables, accuracy then the rest, to fit a terminal."""
    columns, rows = table_rows(summaries)
    accuracy = [c for c in columns if c in METRICS and c != "A_unanswerable"]
    rest = [c for c in columns[1:] if c not in accuracy]
    out = console or Console()
    for title, picked in (
        ("EGG evaluation: accuracy (§VI, Tables I–II)", accuracy),
        ("EGG evaluation: questions, prompt size and latency", rest),
    ):
        table = Table(title=title, box=box.SIMPLE_HEAD, collapse_padding=True, pad_edge=False)
        table.add_column(columns[0], no_wrap=True)
        for name in picked:
            table.add_column(SHORT_LABELS.get(name, name), justify="right", no_wrap=True)
        where = [columns.index(name) for name in picked]
        for row in rows:
            table.add_row(row[0], *(row[n] for n in where))
        out.print(table)


# -- failure analysis -----------------------------------------------------------------------------


def failures_markdown(evaluation: Evaluation, summaries: Sequence[StrategySummary]) -> str:
    """Return ``failures.md``: failed answers by class per strategy, then the worst examples."""
    trials = evaluation.header["trials"]
    lines = ["# Failure analysis", "", *(f"- {line}" for line in header_lines(evaluation.header))]
    lines += [
        "",
        f"Failed answerable questions (score < 0.5) by class, over {trials} trial(s):",
        "",
    ]
    columns = ["Strategy", "failed", *FAILURE_KINDS]
    rows = [
        [s.strategy, str(sum(s.failures.values())), *(str(s.failures[k]) for k in FAILURE_KINDS)]
        for s in summaries
    ]
    lines += [_markdown_table(columns, rows), ""]
    lines += ["## Worst examples", ""]
    worst_columns = [
        "Strategy",
        "#",
        "Modality",
        "Question",
        "Gold",
        "Answer",
        "Score",
        "Class",
        "Missing",
    ]
    lines += [_markdown_table(worst_columns, _worst_rows(evaluation.rows)), ""]
    return "\n".join(lines)


def _worst_rows(rows: Sequence[QuestionResult]) -> list[list[str]]:
    seen: set[tuple[str, int]] = set()
    picked: dict[str, int] = {}
    out = []
    failed = (r for r in rows if r.failure and r.answerable)
    for r in sorted(failed, key=lambda r: (r.score, r.trial, r.index)):
        key = (r.strategy, r.index)
        if key in seen or picked.get(r.strategy, 0) >= WORST_PER_STRATEGY:
            continue
        seen.add(key)
        picked[r.strategy] = picked.get(r.strategy, 0) + 1
        out.append(
            [
                r.strategy,
                str(r.index),
                r.modality.value,
                r.question,
                _short(r.gold),
                _short(r.answer),
                f"{r.score:.2f}",
                str(r.failure),
                _short(list(r.missing)),
            ]
        )
    order = {name: n for n, name in enumerate(dict.fromkeys(r.strategy for r in rows))}
    return sorted(out, key=lambda row: (order[row[0]], float(row[6]), int(row[1])))


def _short(value: Any, limit: int = 80) -> str:
    text = value if isinstance(value, str) else json.dumps(value, ensure_ascii=False)
    return text if len(text) <= limit else text[: limit - 1] + "…"


# -- plots ----------------------------------------------------------------------------------------


def plot_scores(evaluation: Evaluation, summaries: Sequence[StrategySummary], path: Path) -> None:
    """Write grouped bars: each shown metric on the x axis, one bar per strategy."""
    from matplotlib.figure import Figure

    metrics = shown_metrics(summaries)
    fig = Figure(figsize=(max(6.0, 1.3 * len(metrics) + 2), 4.2), layout="constrained")
    ax = fig.add_subplot()
    width = 0.8 / max(1, len(summaries))
    for n, s in enumerate(summaries):
        xs = [i + (n - (len(summaries) - 1) / 2) * width for i in range(len(metrics))]
        ys = [s.metrics[m] or 0.0 for m in metrics]
        ax.bar(xs, ys, width=width, label=s.strategy)
    ax.set_xticks(range(len(metrics)), metrics)
    ax.set_ylim(0, 1.05)
    ax.set_ylabel("score")
    fig.legend(loc="outside right upper", fontsize="small")
    fig.suptitle("Score per modality and strategy")
    _save(fig, evaluation.header, path)


def plot_tokens(evaluation: Evaluation, summaries: Sequence[StrategySummary], path: Path) -> None:
    """Write a scatter of prompt tokens per question vs A^all, one labelled point per strategy."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=(6.0, 4.2), layout="constrained")
    ax = fig.add_subplot()
    for s in summaries:
        accuracy = s.metrics["A_all"] or 0.0
        ax.scatter([s.tokens], [accuracy], s=40)
        ax.annotate(s.strategy, (s.tokens, accuracy), textcoords="offset points", xytext=(5, 4))
    ax.set_xlabel("prompt tokens per question (o200k_base)")
    ax.set_ylabel("A_all")
    ax.set_ylim(0, 1.05)
    ax.set_xlim(left=0)
    fig.suptitle("Prompt tokens vs accuracy")
    _save(fig, evaluation.header, path)


def _save(fig: Any, header: dict[str, Any], path: Path) -> None:
    """Write the figure atomically, the header in a subtitle and in the PNG metadata."""
    subtitle = (
        f"seed {header.get('seed')} · reasoner {header.get('reasoner')} · judge "
        f"{header.get('judge')} · now {header.get('now')} · trials {header.get('trials')} · "
        f"eggraph {header.get('versions', {}).get('eggraph')}"
    )
    fig.axes[0].set_title(subtitle, fontsize=7, color="0.4", loc="left")
    png = io.BytesIO()
    fig.savefig(png, format="png", dpi=120, metadata={"Description": json.dumps(header)})
    write_atomic(path, png.getvalue())


# -- everything -----------------------------------------------------------------------------------


def write_reports(evaluation: Evaluation, out_dir: str | Path) -> list[StrategySummary]:
    """Write every output of the module docstring into ``out_dir``; return the summaries."""
    out = Path(out_dir)
    summaries = summarize_evaluation(evaluation)
    lines = [json.dumps({"header": evaluation.header}, ensure_ascii=False)]
    lines += [json.dumps(r.to_json(), ensure_ascii=False) for r in evaluation.rows]
    write_atomic(out / "questions.jsonl", "\n".join(lines) + "\n")
    document = {"header": evaluation.header, "summaries": [s.to_json() for s in summaries]}
    write_atomic(out / "summary.json", json.dumps(document, indent=2, ensure_ascii=False) + "\n")
    write_atomic(out / "summary.csv", summary_csv(evaluation, summaries))
    write_atomic(out / "summary.md", summary_markdown(evaluation, summaries))
    write_atomic(out / "failures.md", failures_markdown(evaluation, summaries))
    plot_scores(evaluation, summaries, out / "scores.png")
    plot_tokens(evaluation, summaries, out / "tokens.png")
    return summaries

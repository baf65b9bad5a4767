"""Evaluation (§VI): QA sets, the paper's metrics, strategies and baselines, runner, reports."""

from eggraph.eval.metrics import (
    JUDGES,
    METRICS,
    BinaryCounts,
    Judge,
    LexicalJudge,
    Scored,
    ScoredRow,
    binary_f1,
    get_judge,
    node_f1,
    score_answer,
    summarize,
)
from eggraph.eval.qa import QARecord, load_qa, read_csv, read_jsonl
from eggraph.eval.report import (
    StrategySummary,
    classify_failure,
    evidence_nodes,
    print_summary,
    summarize_evaluation,
    write_reports,
)
from eggraph.eval.runner import (
    DEFAULT_STRATEGIES,
    Evaluation,
    QuestionResult,
    evaluate,
)
from eggraph.eval.strategies import (
    STRATEGIES,
    Retrieval,
    Strategy,
    get_strategy,
    restricted_copy,
)
from eggraph.eval.tokens import compression, count_tokens

__all__ = [
    "DEFAULT_STRATEGIES",
    "JUDGES",
    "METRICS",
    "STRATEGIES",
    "BinaryCounts",
    "Evaluation",
    "Judge",
    "LexicalJudge",
    "QARecord",
    "QuestionResult",
    "Retrieval",
    "Scored",
    "ScoredRow",
    "Strategy",
    "StrategySummary",
    "binary_f1",
    "classify_failure",
    "compression",
    "count_tokens",
    "evaluate",
    "evidence_nodes",
    "get_judge",
    "get_strategy",
    "load_qa",
    "node_f1",
    "print_summary",
    "read_csv",
    "read_jsonl",
    "restricted_copy",
    "score_answer",
    "summarize",
    "summarize_evaluation",
    "write_reports",
]

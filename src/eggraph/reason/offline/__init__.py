"""The offline reasoner: planner and answerer that need no model, no key and no network (§V-B)."""

from eggraph.reason.offline.answerer import OfflineAnswerer
from eggraph.reason.offline.engine import OfflineEngine
from eggraph.reason.offline.grounding import GraphIndex
from eggraph.reason.offline.intent import Analysis, Analyzer, Focus, detect_modality
from eggraph.reason.offline.planner import OfflinePlanner
from eggraph.reason.offline.timeparse import TimeExpr, parse_time

__all__ = [
    "Analysis",
    "Analyzer",
    "Focus",
    "GraphIndex",
    "OfflineAnswerer",
    "OfflineEngine",
    "OfflinePlanner",
    "TimeExpr",
    "detect_modality",
    "parse_time",
]

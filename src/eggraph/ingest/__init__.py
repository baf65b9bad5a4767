"""Building an EGG from robot observations: EGG-layout datasets and simulator records (§V-A)."""

from eggraph.ingest.builder import build_graph
from eggraph.ingest.observe import EventObservation, Sighting
from eggraph.ingest.report import BuildReport, SightingRecord, Skipped
from eggraph.ingest.scoring import BuildScore, score_build

__all__ = [
    "BuildReport",
    "BuildScore",
    "EventObservation",
    "Sighting",
    "SightingRecord",
    "Skipped",
    "build_graph",
    "score_build",
]

"""Simulated days built into a graph, for tests of what sits above the events (the levels)."""

from __future__ import annotations

from pathlib import Path

from eggraph.graph import EventGroundingGraph
from eggraph.ingest.builder import build_graph
from eggraph.sim import simulate


def simulated_days(root: Path, *, seed: int, days: int) -> EventGroundingGraph:
    """Return the graph of ``days`` simulated days (``seed``), built from the simulator's
    records (no rendering) in ``root``."""
    simulate(root, seed=seed, days=days, render=False, progress=False, questions=0)
    return build_graph(root, progress=False).graph

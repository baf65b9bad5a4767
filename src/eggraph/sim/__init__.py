"""Simulated robot observations: a seeded world written as EGG-layout RGB-D datasets with truth.

The simulator is the ground truth the graph builder and the question answerers are measured
against, so it imports nothing from ingest, graph building, pruning, reasoning or perception.
See ``eggraph.sim.dataset`` for the folder layout and ``eggraph.sim.camera`` for the frames.
"""

from __future__ import annotations

from eggraph.sim.camera import CameraSpec, RobotPose
from eggraph.sim.check import CheckReport, MaskError, check_dataset
from eggraph.sim.dataset import SimSummary, simulate
from eggraph.sim.questions import MODALITIES, Question, QuestionSet, generate
from eggraph.sim.truth import Activity, Involvement, Placement, TruthLog, TruthObject, load_truth
from eggraph.sim.world import World, build_world

__all__ = [
    "MODALITIES",
    "Activity",
    "CameraSpec",
    "CheckReport",
    "Involvement",
    "MaskError",
    "Placement",
    "Question",
    "QuestionSet",
    "RobotPose",
    "SimSummary",
    "TruthLog",
    "TruthObject",
    "World",
    "build_world",
    "check_dataset",
    "generate",
    "load_truth",
    "simulate",
]

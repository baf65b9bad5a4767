"""Pruning G to G_Q: the five operators (§IV-B) and the three-stage strategy (§V-B)."""

from eggraph.prune.operators import (
    LocationRule,
    TimeWindow,
    event_prune,
    history_expand,
    location_prune,
    object_prune,
    robot_prune,
    time_prune,
)
from eggraph.prune.staged import (
    ExplicitPlanner,
    Planner,
    Selection,
    StagedOptions,
    StagedResult,
    merge_selection,
    plan_and_prune,
    stage1_prune,
    staged_prune,
)

__all__ = [
    "ExplicitPlanner",
    "LocationRule",
    "Planner",
    "Selection",
    "StagedOptions",
    "StagedResult",
    "TimeWindow",
    "event_prune",
    "history_expand",
    "location_prune",
    "merge_selection",
    "object_prune",
    "plan_and_prune",
    "robot_prune",
    "stage1_prune",
    "staged_prune",
    "time_prune",
]

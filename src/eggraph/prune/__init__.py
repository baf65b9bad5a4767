"""Pruning G to G_Q: the five operators (§IV-B), the three-stage strategy (§V-B), and their
extension to the levels above the events (``prune.levels``)."""

from eggraph.prune.levels import (
    Drilled,
    activity_prune,
    drill_down,
    episode_prune,
    period_prune,
)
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
    "Drilled",
    "ExplicitPlanner",
    "LocationRule",
    "Planner",
    "Selection",
    "StagedOptions",
    "StagedResult",
    "TimeWindow",
    "activity_prune",
    "drill_down",
    "episode_prune",
    "event_prune",
    "history_expand",
    "location_prune",
    "merge_selection",
    "object_prune",
    "period_prune",
    "plan_and_prune",
    "robot_prune",
    "stage1_prune",
    "staged_prune",
    "time_prune",
]

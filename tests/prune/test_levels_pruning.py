"""Pruning through the levels (``eggraph.prune.levels``) against the operators they extend."""

from __future__ import annotations

import pytest

from eggraph.graph import EventGroundingGraph, levels_of
from eggraph.graph.levels import activity_key
from eggraph.prune import (
    TimeWindow,
    activity_prune,
    drill_down,
    episode_prune,
    event_prune,
    period_prune,
    time_prune,
)
from tests.sim_days import simulated_days


@pytest.fixture(scope="module")
def week(tmp_path_factory: pytest.TempPathFactory) -> EventGroundingGraph:
    """Seven simulated days (seed 7)."""
    return simulated_days(tmp_path_factory.mktemp("sim") / "week", seed=7, days=7)


def test_period_pruning_keeps_the_events_starting_in_the_chosen_parts_of_days(
    week: EventGroundingGraph,
) -> None:
    levels = levels_of(week)
    mornings = [p for p in levels.periods_within(None, None) if p.part == "morning"]
    kept = period_prune(week.view(), mornings[:2])
    assert kept.events == {
        ev for ev, e in week.events.items() if any(p.start <= e.start < p.end for p in mornings[:2])
    }
    assert len(kept.events) == sum(p.totals.total.count for p in mornings[:2])
    # like F^T's, the spatial nodes are those the kept events reach
    assert kept.spatial == event_prune(week.view(), kept.events).spatial


def test_episode_and_activity_pruning_are_event_pruning_of_their_events(
    week: EventGroundingGraph,
) -> None:
    levels = levels_of(week)
    chosen = [e for e in levels.episodes if len(e.events) > 1][:3]
    union = {ev for e in chosen for ev in e.events}
    assert episode_prune(week.view(), chosen) == event_prune(week.view(), union)
    first = next(iter(week.events.values()))
    key = activity_key(week, first)
    by_activity = activity_prune(week.view(), [key])
    assert first.id in by_activity.events
    assert by_activity.events == {
        ev for ev, e in week.events.items() if activity_key(week, e) == key
    }
    # within a pruned view only its events are candidates
    window = time_prune(week.view(), TimeWindow(first.start, first.start + 86_400 * 10**9))
    assert activity_prune(window, [key]).events <= window.events


def test_drill_down_shows_each_activitys_first_and_last_and_aggregates_everything(
    week: EventGroundingGraph,
) -> None:
    levels = levels_of(week)
    drilled = drill_down(week.view(), levels, 20)
    assert len(drilled.shown.events) == 20
    assert drilled.left_out == len(week.events) - 20
    assert drilled.totals.total.count == len(week.events)
    top = max(drilled.totals.activities.values(), key=lambda t: t.count)
    assert top.first_event in drilled.shown.events
    latest = max(week.events.values(), key=lambda e: (e.start, e.id))
    assert latest.id in drilled.shown.events
    assert [e.id for e in drilled.episodes] == sorted(e.id for e in levels.episodes)
    whole = drill_down(week.view(), levels, len(week.events))
    assert whole.shown.events == week.view().events and whole.left_out == 0

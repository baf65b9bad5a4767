"""Pruning through the levels above the events: periods, episodes, activities (issue 14).

The operators of §IV-B select events by time (F^T), room (F^L), object (F^O) or by naming them
(F^E), one event at a time. Over a year (10^5 events) a selection like "every coffee" names
thousands, and a planner can only name them after reading them. These operators extend
§IV-B by selecting at a level above the events and then drilling down to the events inside —
the rule for edges stays the paper's (all edges between kept nodes, ``View``):

- ``period_prune`` extends F^T: T_Q is a union of days or parts of days (``Period``), and an
  event is kept when it *starts* in one — the rule the periods' aggregates count by, so a count
  read from them and a count of the kept events agree (F^T keeps T ⊆ T_Q instead);
- ``episode_prune`` and ``activity_prune`` extend F^E: E_Q is the union of the events of the
  chosen episodes (``Episode``), or of the events of G' of the chosen activities
  (``eggraph.graph.levels.activity_key``);
- ``drill_down`` chooses which of a large G' 's events to show one by one: where a question
  needs single events — the first and the last of each activity (first/last/when questions),
  then the latest — up to a budget; everything else is stood for by ``Levels.aggregate`` of
  G' (counts and time spent per activity, object and room), which is exact for all of them.

All are O(size of what they read): the periods' and episodes' own event lists, or G'.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

from eggraph.graph import Aggregate, Episode, Levels, Period, View
from eggraph.graph.levels import activity_key


def _linked(view: View, events: set[int]) -> set[int]:
    graph, kept = view.graph, view.spatial
    return {e.node for ev in events for e in graph.edges_of_event(ev) if e.node in kept}


def period_prune(view: View, periods: Iterable[Period]) -> View:
    """F^T over periods: N^E* = {n^E_T ∈ N^E' | start(T) ∈ some chosen period};
    N^S* = the spatial nodes of N^S' linked to them (as F^T's)."""
    graph = view.graph
    events: set[int] = set()
    for period in periods:
        for ev in graph.events_overlapping(period.start, period.end - 1):
            if period.start <= graph.events[ev].start < period.end and ev in view.events:
                events.add(ev)
    return view.with_nodes(_linked(view, events), events)


def episode_prune(view: View, episodes: Iterable[Episode]) -> View:
    """F^E with E_Q = ∪ events(episode): N^E* = that union ∩ N^E'; N^S* linked, as F^E's."""
    events = {ev for episode in episodes for ev in episode.events if ev in view.events}
    return view.with_nodes(_linked(view, events), events)


def activity_prune(view: View, activities: Iterable[str]) -> View:
    """F^E with E_Q = {n^E_T ∈ N^E' | activity(n^E_T) ∈ chosen}; N^S* linked, as F^E's."""
    wanted = set(activities)
    graph = view.graph
    events = {ev for ev in view.events if activity_key(graph, graph.events[ev]) in wanted}
    return view.with_nodes(_linked(view, events), events)


@dataclass(frozen=True)
class Drilled:
    """A large G' as levels and a few events: what a prompt can carry of it.

    Attributes:
        shown: G' with only the events shown one by one (all its spatial nodes).
        totals: the aggregate of *every* event of G'.
        episodes: the episodes with events in G', in time order.
        left_out: how many events of G' are stood for by ``totals`` only.
    """

    shown: View
    totals: Aggregate
    episodes: tuple[Episode, ...]
    left_out: int


def drill_down(view: View, levels: Levels, max_events: int) -> Drilled:
    """Return G' = ``view`` with at most ``max_events`` of its events shown, the rest aggregated.

    Shown first: the first and the last event of each activity of G' (its aggregate's tallies
    name them), most frequent activities first; then the latest events, until ``max_events``.
    G' with no more than ``max_events`` events is shown whole.
    """
    graph = view.graph
    totals = levels.aggregate(view.events)
    ordered = sorted(view.events, key=lambda ev: (graph.events[ev].start, ev))
    if len(ordered) <= max_events:
        chosen = set(ordered)
    else:
        latest: dict[str, int] = {}
        for ev in ordered:
            latest[activity_key(graph, graph.events[ev])] = ev
        chosen = set()
        ranked = sorted(totals.activities.items(), key=lambda kv: (-kv[1].count, kv[1].first))
        for key, tally in ranked:
            for ev in (tally.first_event, latest[key]):
                if len(chosen) < max_events:
                    chosen.add(ev)
        for ev in reversed(ordered):
            if len(chosen) >= max_events:
                break
            chosen.add(ev)
    index = {ep.id: ep for ev in view.events if (ep := levels.episode_of(ev)) is not None}
    shown = View(graph, view.spatial, frozenset(chosen))
    return Drilled(
        shown,
        totals,
        tuple(index[i] for i in sorted(index)),
        len(view.events) - len(chosen),
    )

"""The paper's three-stage pruning strategy (§V-B) and the ``Planner`` seam that feeds it.

Stage 1: G^(1) = F^L(F^T(G, T_Q), L_Q), with T_Q and L_Q chosen from the question alone.
Stage 2: the planner picks O_Q and E_Q from G^(1); when both are non-empty they are merged —
    O*_Q = {n_i ∈ O_Q | ∃ n_T ∈ E_Q: e^E_Ti ∈ E^E(1)}, E*_Q = {n_T ∈ E_Q | ∃ n_i ∈ O_Q: e^E_Ti ∈ E^E(1)}
    — and G^(2) is F^E(F^O(G^(1), O*_Q), E*_Q), F^O(G^(1), O_Q), F^E(G^(1), E_Q) or ∅ by case.
Stage 3: when O_Q ≠ ∅, G_Q = F^T(F^H(G, G^(2), O*_Q or O_Q), T_Q); otherwise G_Q = G^(2).

The reference implementation differs in three places, each offered as an option for comparison
(``StagedOptions``) while the default follows the paper: its location pruning keeps the objects
of the room's events (``location=REFERENCE``), its second stage restarts from the full graph
instead of G^(1) (``stage2_from_full=True``), and its merge keeps every event of the merged
objects instead of only E*_Q (``reference_merge=True``).
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Protocol

from eggraph.graph import EventGroundingGraph, View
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


@dataclass(frozen=True)
class Selection:
    """I_Q = (T_Q, L_Q, O_Q, E_Q): ids of rooms, objects and events; None = not restricted."""

    time: TimeWindow | None = None
    rooms: frozenset[int] | None = None
    objects: frozenset[int] = frozenset()
    events: frozenset[int] = frozenset()


@dataclass(frozen=True)
class StagedOptions:
    """Switches between the paper's strategy (all defaults) and the reference code's."""

    location: LocationRule = LocationRule.PAPER
    stage2_from_full: bool = False
    reference_merge: bool = False


@dataclass(frozen=True)
class StagedResult:
    """G_Q and what led to it: the stage views, the selection, and the merged sets."""

    view: View
    stage1: View
    stage2: View
    selection: Selection
    objects_star: frozenset[int] = field(default_factory=frozenset)
    events_star: frozenset[int] = field(default_factory=frozenset)
    case: str = ""


def merge_selection(
    stage1: View, objects: frozenset[int], events: frozenset[int]
) -> tuple[frozenset[int], frozenset[int]]:
    """Return (O*_Q, E*_Q): the selected objects and events linked by an edge of E^E(1) (§V-B)."""
    graph, kept_spatial, kept_events = stage1.graph, stage1.spatial, stage1.events
    objects_star: set[int] = set()
    events_star: set[int] = set()
    for ev in events:
        if ev not in kept_events:
            continue
        for edge in graph.edges_of_event(ev):
            if edge.node in objects and edge.node in kept_spatial:
                objects_star.add(edge.node)
                events_star.add(ev)
    return frozenset(objects_star), frozenset(events_star)


def staged_prune(
    graph: EventGroundingGraph,
    selection: Selection,
    options: StagedOptions | None = None,
    *,
    stage1: View | None = None,
) -> StagedResult:
    """Apply the three-stage strategy of §V-B to a given selection I_Q.

    ``stage1`` may pass an already computed G^(1) (a planner that looked at it to choose O_Q and
    E_Q) so that it is not recomputed.
    """
    opts = options or StagedOptions()
    full = graph.view()
    g1 = (
        stage1 if stage1 is not None else stage1_prune(graph, selection.time, selection.rooms, opts)
    )
    base = full if opts.stage2_from_full else g1
    objects, events = selection.objects, selection.events
    objects_star: frozenset[int] = frozenset()
    events_star: frozenset[int] = frozenset()
    if objects and events:
        objects_star, events_star = merge_selection(base, objects, events)
        g2 = object_prune(base, objects_star)
        if not opts.reference_merge:
            g2 = event_prune(g2, events_star)
        case = "objects+events"
    elif objects:
        g2 = object_prune(base, objects)
        case = "objects"
    elif events:
        g2 = event_prune(base, events)
        case = "events"
    else:
        g2 = View.empty(graph)
        case = "none"
    if objects:
        expanded = history_expand(graph, g2, objects_star if events else objects)
        gq = time_prune(expanded, selection.time)
    else:
        gq = g2
    return StagedResult(gq, g1, g2, selection, objects_star, events_star, case)


def stage1_prune(
    graph: EventGroundingGraph,
    window: TimeWindow | None,
    rooms: frozenset[int] | None,
    options: StagedOptions | None = None,
) -> View:
    """Return G^(1) = F^L(F^T(G, T_Q), L_Q) (§V-B, stage 1)."""
    rule = (options or StagedOptions()).location
    return location_prune(time_prune(graph.view(), window), rooms, rule=rule)


class Planner(Protocol):
    """Chooses I_Q in the paper's two selection stages (§V-B); offline, LLM or explicit."""

    def stage1(
        self, question: str, graph: EventGroundingGraph, now: int
    ) -> tuple[TimeWindow | None, frozenset[int] | None]:
        """Return (T_Q, L_Q) from the question, the room list, ``now`` (ns) and the timezone."""
        ...

    def stage2(
        self, question: str, graph: EventGroundingGraph, view: View, now: int
    ) -> tuple[frozenset[int], frozenset[int]]:
        """Return (O_Q, E_Q), chosen among the objects and events of G^(1) = ``view``."""
        ...


@dataclass(frozen=True)
class ExplicitPlanner:
    """A ``Planner`` that returns a selection given up front (tests, ``egg prune --staged``)."""

    selection: Selection

    def stage1(
        self, question: str, graph: EventGroundingGraph, now: int
    ) -> tuple[TimeWindow | None, frozenset[int] | None]:
        """Return the given T_Q and L_Q."""
        return self.selection.time, self.selection.rooms

    def stage2(
        self, question: str, graph: EventGroundingGraph, view: View, now: int
    ) -> tuple[frozenset[int], frozenset[int]]:
        """Return the given O_Q and E_Q."""
        return self.selection.objects, self.selection.events


def plan_and_prune(
    graph: EventGroundingGraph,
    question: str,
    planner: Planner,
    now: int,
    options: StagedOptions | None = None,
    *,
    robots: frozenset[str] | None = None,
) -> StagedResult:
    """Run the planner's two selection stages and the three pruning stages for ``question``.

    ``robots`` (a fleet's question that names robots) keeps only their events, with F^R
    (``robot_prune``) applied to G^(1) before stage 2 and again to G_Q, since F^H brings back
    every event of the chosen objects whoever saw it.
    """
    window, rooms = planner.stage1(question, graph, now)
    g1 = stage1_prune(graph, window, rooms, options)
    if robots:
        g1 = robot_prune(g1, robots)
    objects, events = planner.stage2(question, graph, g1, now)
    selection = Selection(window, rooms, frozenset(objects), frozenset(events))
    result = staged_prune(graph, selection, options, stage1=g1)
    if not robots:
        return result
    return replace(result, view=robot_prune(result.view, robots))

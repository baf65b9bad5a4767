"""The paper's five graph-manipulation functions (§IV-B), as view → view operations.

Each operator takes a subgraph G' = (N^S', E^S', N^E', E^E') — a ``View`` — and part of
I_Q = (T_Q, L_Q, O_Q, E_Q), and returns G* ⊆ G'. Following §IV-B, an operator selects the node
sets N^S*, N^E* by its rule; the edges are then *all* edges between kept nodes,
E^S* = {e^S_ij | n_i, n_j ∈ N^S*} and E^E* = {e^E_Ti | n_i ∈ N^S*, n_T ∈ N^E*}, which ``View``
derives from the node sets. Nothing is copied; each operator costs O(size of its input view or
of the index range it reads), never O(|G|).

Conventions (where the paper is silent):
- ``None`` for T_Q or L_Q means "not restricted": the operator is the identity. An empty room set
  is a real selection and keeps nothing.
- Arguments are intersected with the input view, since the paper requires L_Q, O_Q ⊆ N^S' and
  E_Q ⊆ N^E', and with their layer: L_Q holds room-layer nodes, O_Q objects.
- Rooms reach events through the event's *location* edge e^E_Tl (the formula of F^L reads it).
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from enum import Enum

from eggraph.errors import GraphError
from eggraph.graph import ROBOT, EventGroundingGraph, View


@dataclass(frozen=True, slots=True)
class TimeWindow:
    """T_Q = [start, end] in ns; ``None`` leaves that side unbounded."""

    start: int | None = None
    end: int | None = None

    def __post_init__(self) -> None:
        if self.start is not None and self.end is not None and self.end < self.start:
            raise GraphError(
                f"time window ends ({self.end}) before it starts ({self.start})", field="time"
            )

    def contains_interval(self, start: int, end: int) -> bool:
        """Return whether [start, end] ⊆ T_Q."""
        return (self.start is None or start >= self.start) and (self.end is None or end <= self.end)


class LocationRule(str, Enum):
    """How F^L picks the room's objects.

    ``PAPER`` (§IV-B): L_Q plus the objects the rooms contain through spatial edges of G'.
    ``REFERENCE``: the reference implementation's behaviour — L_Q plus only the objects of the
    room's events. Offered for comparison; the paper's rule is the default.
    """

    PAPER = "paper"
    REFERENCE = "reference"


def _spatial_linked(view: View, event_ids: Iterable[int]) -> set[int]:
    """Return {n ∈ N^S' | ∃ n_T ∈ event_ids: e^E_Tn ∈ E^E'}: spatial nodes of those events."""
    graph, kept = view.graph, view.spatial
    return {e.node for ev in event_ids for e in graph.edges_of_event(ev) if e.node in kept}


def time_prune(view: View, window: TimeWindow | None) -> View:
    """F^T(G', T_Q), time pruning (§IV-B).

    N^E* = {n^E_T ∈ N^E' | T ⊆ T_Q};
    N^S* = {n^S_i ∈ N^S' | ∃ e^E_Ti ∈ E^E' with T ⊆ T_Q} — the spatial nodes (objects, and rooms
    through location edges) linked to at least one event inside the window.
    ``window`` None is the identity.
    """
    if window is None:
        return view
    graph = view.graph
    if view.is_whole_graph or len(view.events) > graph.count_starting_within(
        window.start, window.end
    ):
        candidates = graph.events_within(window.start, window.end)
        events = {ev for ev in candidates if ev in view.events}
    else:
        events = {
            ev
            for ev in view.events
            if window.contains_interval(graph.events[ev].start, graph.events[ev].end)
        }
    return view.with_nodes(_spatial_linked(view, events), events)


def location_prune(
    view: View, rooms: Iterable[int] | None, *, rule: LocationRule = LocationRule.PAPER
) -> View:
    """F^L(G', L_Q), location pruning (§IV-B).

    N^S* = L_Q ∪ {n^S_i ∈ N^S' | ∃ n^S_l ∈ L_Q: e^S_li ∈ E^S'};
    N^E* = {n^E_T ∈ N^E' | ∃ n^S_l ∈ L_Q: e^E_Tl ∈ E^E'} — the events located in those rooms.
    With ``rule=REFERENCE`` the objects are instead those of the kept events (the reference
    implementation's reading). ``rooms`` None is the identity.
    """
    if rooms is None:
        return view
    graph, kept = view.graph, view.spatial
    chosen = {r for r in rooms if r in kept and r in graph.rooms}
    in_room_events = sum(len(graph.edges_of_node(r)) for r in chosen)
    if len(view.events) <= in_room_events:
        events = {ev for ev in view.events if graph.events[ev].room in chosen}
    else:
        events = {ev for r in chosen for ev in graph.events_in_room(r) if ev in view.events}
    spatial: set[int] = set(chosen)
    if rule is LocationRule.REFERENCE:
        spatial |= _spatial_linked(view, events)
    elif len(kept) <= sum(len(graph.children_edges(r)) for r in chosen):
        spatial |= {n for n in kept if any(e.parent in chosen for e in graph.parent_edges(n))}
    else:
        spatial |= {e.child for r in chosen for e in graph.children_edges(r) if e.child in kept}
    return view.with_nodes(spatial, events)


def object_prune(view: View, objects: Iterable[int]) -> View:
    """F^O(G', O_Q), object pruning (§IV-B).

    N^E* = {n^E_T ∈ N^E' | ∃ n^S_i ∈ O_Q: e^E_Ti ∈ E^E'};
    N^S* = {n^S_i ∈ N^S' | ∃ n^E_T ∈ N^E*: e^E_Ti ∈ E^E'} — every spatial node of those events
    (an object of O_Q with no event in G' is not kept, as the formula says).
    """
    graph, kept = view.graph, view.spatial
    chosen = [o for o in objects if o in kept and o in graph.objects]
    events = {ev for o in chosen for ev in graph.events_of(o) if ev in view.events}
    return view.with_nodes(_spatial_linked(view, events), events)


def event_prune(view: View, events: Iterable[int]) -> View:
    """F^E(G', E_Q), event pruning (§IV-B).

    N^E* = E_Q; N^S* = {n^S_i ∈ N^S' | ∃ n^E_T ∈ E_Q: e^E_Ti ∈ E^E'}.
    """
    chosen = {ev for ev in events if ev in view.events}
    return view.with_nodes(_spatial_linked(view, chosen), chosen)


def history_expand(graph: EventGroundingGraph, view: View, objects: Iterable[int]) -> View:
    """F^H(G, G', O_Q), history expansion (§IV-B).

    N^E* = {n^E_T ∈ N^E | ∃ n^S_i ∈ O_Q: e^E_Ti ∈ E^E} — every event of the objects in the
    *full* graph G, at any location; N^S* = O_Q ∪ {n^S_i ∈ N^S | ∃ n^E_T ∈ N^E*: e^E_Ti ∈ E^E}.
    O_Q is taken within G' (the paper's O_Q ⊆ N^S'); the result is read from G, not G'.
    """
    chosen = {o for o in objects if o in view.spatial and o in graph.objects}
    events = {ev for o in chosen for ev in graph.events_of(o)}
    spatial = chosen | {e.node for ev in events for e in graph.edges_of_event(ev)}
    return View(graph, frozenset(spatial), frozenset(events))


def robot_prune(view: View, robots: Iterable[str]) -> View:
    """F^R(G', R): keep the events that robots R observed; not one of the paper's operators.

    N^E* = {n^E_T ∈ N^E' | robot(n^E_T) ∈ R}, robot() being the event's ``robot`` attribute
    (``eggraph.graph.ROBOT``: set for events ingested through a store); N^S* = N^S' — which
    robot saw what restricts what happened, not the world it happened in. O(|N^E'|).

    For a fleet's questions that name a robot ("what did r2 see in the kitchen?"):
    ``Memory.ask`` reads the names (``eggraph.reason.robots``) and ``plan_and_prune`` applies
    this to G^(1) and to G_Q.
    """
    wanted = set(robots)
    graph = view.graph
    kept = {
        ev
        for ev in view.events
        if graph.events[ev].has_attributes and graph.events[ev].attributes.get(ROBOT) in wanted
    }
    return view.with_nodes(view.spatial, kept)

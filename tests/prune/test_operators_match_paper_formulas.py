"""Every operator and the staged strategy against a brute-force reading of the paper's sets.

The brute force below evaluates §IV-B's and §V-B's set formulas literally over explicit edge
lists — no indexes, no shortcuts — so any disagreement is a bug in the indexed implementation.
"""

from __future__ import annotations

from dataclasses import dataclass

from hypothesis import given, settings
from hypothesis import strategies as st

from eggraph.graph import EventGroundingGraph, View
from eggraph.prune import (
    LocationRule,
    Selection,
    TimeWindow,
    event_prune,
    history_expand,
    location_prune,
    object_prune,
    staged_prune,
    time_prune,
)
from tests.graph.random_graphs import S, graphs


@dataclass(frozen=True)
class Sub:
    """A subgraph as explicit node and edge sets: (N^S, N^E, E^S, E^E)."""

    ns: frozenset[int]
    ne: frozenset[int]
    es: frozenset[tuple[int, int, int]]  # (edge id, parent, child)
    ee: frozenset[tuple[int, int, int]]  # (edge id, event, node)


def full(g: EventGroundingGraph) -> Sub:
    return Sub(
        frozenset(g.objects) | frozenset(g.rooms),
        frozenset(g.events),
        frozenset((e.id, e.parent, e.child) for e in g.spatial_edges.values()),
        frozenset((e.id, e.event, e.node) for e in g.event_edges.values()),
    )


def close(g: Sub, ns: set[int], ne: set[int]) -> Sub:
    """G* with the paper's edge rule over the parent's edges (G* ⊆ G')."""
    return Sub(
        frozenset(ns),
        frozenset(ne),
        frozenset(e for e in g.es if e[1] in ns and e[2] in ns),
        frozenset(e for e in g.ee if e[1] in ne and e[2] in ns),
    )


def bf_time(graph: EventGroundingGraph, g: Sub, w: TimeWindow) -> Sub:
    inside = {t for t in g.ne if w.contains_interval(graph.events[t].start, graph.events[t].end)}
    ns = {i for i in g.ns if any(e[2] == i and e[1] in inside for e in g.ee)}
    return close(g, ns, inside)


def bf_location(g: Sub, rooms: set[int], rule: LocationRule, room_ids: set[int]) -> Sub:
    lq = rooms & g.ns & room_ids
    ne = {t for t in g.ne if any(e[1] == t and e[2] in lq for e in g.ee)}
    if rule is LocationRule.PAPER:
        ns = lq | {i for i in g.ns if any(e[1] in lq and e[2] == i for e in g.es)}
    else:
        ns = lq | {i for i in g.ns if any(e[1] in ne and e[2] == i for e in g.ee)}
    return close(g, ns, ne)


def bf_object(g: Sub, oq: set[int], object_ids: set[int]) -> Sub:
    ne = {t for t in g.ne if any(e[1] == t and e[2] in oq & g.ns & object_ids for e in g.ee)}
    ns = {i for i in g.ns if any(e[1] in ne and e[2] == i for e in g.ee)}
    return close(g, ns, ne)


def bf_event(g: Sub, eq: set[int]) -> Sub:
    ne = eq & g.ne
    ns = {i for i in g.ns if any(e[1] in ne and e[2] == i for e in g.ee)}
    return close(g, ns, ne)


def bf_history(whole: Sub, g: Sub, oq: set[int], object_ids: set[int]) -> Sub:
    chosen = oq & g.ns & object_ids
    ne = {t for t in whole.ne if any(e[1] == t and e[2] in chosen for e in whole.ee)}
    ns = chosen | {i for i in whole.ns if any(e[1] in ne and e[2] == i for e in whole.ee)}
    return close(whole, ns, ne)


def as_sub(view: View) -> Sub:
    return Sub(
        frozenset(view.spatial),
        frozenset(view.events),
        frozenset((e.id, e.parent, e.child) for e in view.spatial_edge_list()),
        frozenset((e.id, e.event, e.node) for e in view.event_edge_list()),
    )


def window_for(graph: EventGroundingGraph, a: int, b: int) -> TimeWindow:
    base = 1_750_000_000 * S
    lo, hi = sorted((a, b))
    return TimeWindow(base + lo * S, base + hi * S)


choices = st.lists(st.integers(0, 40), max_size=6).map(set)


@settings(max_examples=150, deadline=None)
@given(
    graph=graphs,
    a=st.integers(-10, 800),
    b=st.integers(-10, 800),
    pick=choices,
    rule=st.sampled_from(LocationRule),
)
def test_each_operator_matches_the_paper_formula_on_random_graphs(
    graph: EventGroundingGraph, a: int, b: int, pick: set[int], rule: LocationRule
) -> None:
    whole = full(graph)
    window = window_for(graph, a, b)
    # operators from the full graph
    assert as_sub(time_prune(graph.view(), window)) == bf_time(graph, whole, window)
    assert as_sub(location_prune(graph.view(), pick, rule=rule)) == bf_location(
        whole, pick, rule, set(graph.rooms)
    )
    assert as_sub(object_prune(graph.view(), pick)) == bf_object(whole, pick, set(graph.objects))
    assert as_sub(event_prune(graph.view(), pick)) == bf_event(whole, pick)
    objects = set(graph.objects)
    assert as_sub(history_expand(graph, graph.view(), pick)) == bf_history(
        whole, whole, pick, objects
    )
    # and composed, from a pruned view
    g1 = time_prune(graph.view(), window)
    s1 = bf_time(graph, whole, window)
    assert as_sub(location_prune(g1, pick, rule=rule)) == bf_location(
        s1, pick, rule, set(graph.rooms)
    )
    assert as_sub(object_prune(g1, pick)) == bf_object(s1, pick, set(graph.objects))
    assert as_sub(event_prune(g1, pick)) == bf_event(s1, pick)
    assert as_sub(history_expand(graph, g1, pick)) == bf_history(whole, s1, pick, objects)
    assert as_sub(time_prune(object_prune(g1, pick), window)) == bf_time(
        graph, bf_object(s1, pick, set(graph.objects)), window
    )


def bf_staged(graph: EventGroundingGraph, sel: Selection) -> Sub:
    """§V-B's three stages, literally."""
    whole = full(graph)
    g1 = whole if sel.time is None else bf_time(graph, whole, sel.time)
    g1 = (
        g1
        if sel.rooms is None
        else bf_location(g1, set(sel.rooms), LocationRule.PAPER, set(graph.rooms))
    )
    oq, eq = set(sel.objects), set(sel.events)
    if oq and eq:
        o_star = {i for i in oq if any(e[2] == i and e[1] in eq for e in g1.ee)}
        e_star = {t for t in eq if any(e[1] == t and e[2] in oq for e in g1.ee)}
        g2 = bf_event(bf_object(g1, o_star, set(graph.objects)), e_star)
    elif oq:
        g2 = bf_object(g1, oq, set(graph.objects))
    elif eq:
        g2 = bf_event(g1, eq)
    else:
        return Sub(frozenset(), frozenset(), frozenset(), frozenset())
    if not oq:
        return g2
    g3 = bf_history(whole, g2, o_star if eq else oq, set(graph.objects))
    return g3 if sel.time is None else bf_time(graph, g3, sel.time)


@settings(max_examples=150, deadline=None)
@given(
    graph=graphs,
    a=st.integers(-10, 800),
    b=st.integers(-10, 800),
    use_time=st.booleans(),
    rooms=st.none() | choices,
    objects=choices,
    events=choices,
)
def test_staged_strategy_matches_the_paper_on_random_selections(
    graph: EventGroundingGraph,
    a: int,
    b: int,
    use_time: bool,
    rooms: set[int] | None,
    objects: set[int],
    events: set[int],
) -> None:
    sel = Selection(
        window_for(graph, a, b) if use_time else None,
        frozenset(rooms) if rooms is not None else None,
        frozenset(objects),
        frozenset(events),
    )
    assert as_sub(staged_prune(graph, sel).view) == bf_staged(graph, sel)

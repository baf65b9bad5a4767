"""Adding records to a graph updates its indexes in place, to what one build would give."""

from __future__ import annotations

import gc

import pytest

from eggraph.graph import EventEdge, EventGroundingGraph, EventNode
from eggraph.store.collection import BULK_THRESHOLD, fewer_collections
from tests.graph.random_graphs import S, make_graph

BASE = 1_750_000_000 * S


def index_of(graph: EventGroundingGraph) -> tuple[object, ...]:
    """Return what the graph's indexes answer, for comparing two graphs."""
    nodes = [*graph.rooms, *graph.objects]
    return (
        graph.events_in_order(),
        [graph.count_starting_within(BASE + k * S, BASE + (k + 90) * S) for k in range(0, 900, 50)],
        [sorted(graph.events_overlapping(BASE + k * S, BASE + (k + 30) * S)) for k in (0, 300)],
        {n: [e.id for e in graph.edges_of_node(n)] for n in nodes},
        {e: [d.id for d in graph.edges_of_event(e)] for e in graph.events},
        graph.time_span(),
        graph.last_observation(),
    )


def records_of(
    graph: EventGroundingGraph, ids: list[int]
) -> tuple[list[EventNode], list[EventEdge]]:
    """Return fresh copies of some events of ``graph`` and their edges, as a reader makes them."""
    events = [
        EventNode(e.id, e.start, e.end, e.summary, e.room, e.poses, e.position)
        for e in map(graph.events.__getitem__, ids)
    ]
    edges = [d for i in ids for d in graph.edges_of_event(i)]
    return events, edges


@pytest.mark.parametrize("added", [1, 3, 20])
def test_add_records_indexes_new_events_in_place(added: int) -> None:
    whole = make_graph(5, events=40)
    ids = list(whole.events)  # insertion order, which is not start order
    kept, new = ids[: len(ids) - added], ids[len(ids) - added :]
    part = EventGroundingGraph(whole.timezone)
    _copy_spatial(whole, part)
    part.add_records(events=records_of(whole, kept)[0], event_edges=records_of(whole, kept)[1])
    starts, order, by_node = part._starts, part._start_order, part._edges_of_node
    events, edges = records_of(whole, new)
    part.add_records(events=events, event_edges=edges)
    # the same lists, grown (one new event of 40 is inserted, twenty are merged)
    assert part._starts is starts and part._start_order is order and part._edges_of_node is by_node
    fresh = EventGroundingGraph(whole.timezone)
    _copy_spatial(whole, fresh)
    fresh.add_records(events=records_of(whole, ids)[0], event_edges=records_of(whole, ids)[1])
    assert index_of(part) == index_of(fresh)


def _copy_spatial(source: EventGroundingGraph, into: EventGroundingGraph) -> None:
    for room in source.rooms.values():
        into.add_room(room.name, room.position, id=room.id)
    for obj in source.objects.values():
        copy = into.add_object(obj.name, obj.object_class, id=obj.id)
        copy.positions = list(obj.positions)


def test_the_latest_end_follows_added_events() -> None:
    graph = make_graph(2, events=10)
    before = graph.time_span()
    assert before is not None
    late = graph.add_event(before[1] + 5 * S, before[1] + 9 * S, "late")
    early = graph.add_event(before[0] - 5 * S, before[0] - S, "early")
    assert graph.time_span() == (early.start, late.end)
    assert graph.last_observation() == max(
        [late.end, *(o.positions[-1].t for o in graph.objects.values() if o.positions)]
    )


def test_fewer_collections_restores_the_threshold_even_on_error() -> None:
    before = gc.get_threshold()
    with pytest.raises(RuntimeError), fewer_collections():
        assert gc.get_threshold()[0] == max(before[0], BULK_THRESHOLD)
        raise RuntimeError("boom")
    assert gc.get_threshold() == before

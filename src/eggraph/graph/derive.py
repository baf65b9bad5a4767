"""Facts derived from events when a source has no spatial edges (e.g. the reference JSON).

§V-A: an object is in a room from when it is observed there until it is observed elsewhere.
Each event observes its objects in the event's room at the event's start.
"""

from __future__ import annotations

from eggraph.graph.graph import EventGroundingGraph


def derive_room_inclusion(graph: EventGroundingGraph) -> int:
    """Add room→object inclusion edges from the located events, in time order; return how many.

    Consecutive observations in the same room extend one edge; an observation elsewhere closes
    the open edge at that time and opens a new one. The last edge of each object stays open.
    """
    open_edge: dict[int, int] = {}
    added = 0
    for event_id in graph.events_in_order():
        event = graph.events[event_id]
        if event.room is None:
            continue
        for obj in graph.objects_of_event(event_id):
            current = open_edge.get(obj)
            if current is not None:
                if graph.spatial_edges[current].parent == event.room:
                    continue
                graph.close_spatial_edge(current, event.start)
            open_edge[obj] = graph.add_spatial_edge(event.room, obj, event.start).id
            added += 1
    return added

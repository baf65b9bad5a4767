"""``View``: a subgraph G' ⊆ G held as node-id sets over the one graph (§IV-B).

The paper's operators select nodes and then keep "all edges connected to the selected nodes":
E^S* = {e^S_ij | n_i, n_j ∈ N^S*} and E^E* = {e^E_Ti | n_i ∈ N^S*, n_T ∈ N^E*}. A view therefore
stores only the node sets; its edge sets are derived from them by that rule, on demand, from
the graph's edge indexes. Nothing is ever copied.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator, Mapping, Set
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from eggraph.graph.graph import EventGroundingGraph
    from eggraph.graph.model import EventEdge, EventNode, ObjectNode, RoomNode, SpatialEdge


class LiveIds(Set[int]):
    """The keys of one or more of the graph's node tables, as a set, without copying them.

    The full graph's view must cost O(1) to make: pruning at 10^6 events starts from G, and a
    frozenset of every id would cost O(n) per question. Membership and size are O(1).
    """

    __slots__ = ("_tables",)

    def __init__(self, *tables: Mapping[int, Any]) -> None:
        self._tables = tables

    def __contains__(self, item: object) -> bool:
        return any(item in table for table in self._tables)

    def __iter__(self) -> Iterator[int]:
        for table in self._tables:
            yield from table

    def __len__(self) -> int:
        return sum(len(table) for table in self._tables)

    def __hash__(self) -> int:
        return self._hash()


@dataclass(frozen=True)
class View:
    """G' = (N^S', N^E', E^S', E^E') over ``graph``: spatial node ids and event node ids.

    ``spatial`` holds rooms and objects (and any further spatial layer); ``events`` holds event
    ids. Equality compares the node sets only.
    """

    graph: EventGroundingGraph = field(compare=False, repr=False)
    spatial: Set[int]
    events: Set[int]

    @classmethod
    def of_graph(cls, graph: EventGroundingGraph) -> View:
        """Return the view holding every node of ``graph`` — O(1), over the live tables."""
        return cls(graph, LiveIds(graph.objects, graph.rooms), LiveIds(graph.events))

    @property
    def is_whole_graph(self) -> bool:
        """Return whether this view is the graph's own O(1) full view (see ``LiveIds``)."""
        return isinstance(self.events, LiveIds)

    @classmethod
    def empty(cls, graph: EventGroundingGraph) -> View:
        """Return the empty view over ``graph`` (the paper's ∅)."""
        return cls(graph, frozenset(), frozenset())

    def with_nodes(self, spatial: Iterable[int], events: Iterable[int]) -> View:
        """Return a view over the same graph with the given node sets."""
        return View(self.graph, frozenset(spatial), frozenset(events))

    # -- node sets by kind -----------------------------------------------------------------

    @property
    def object_ids(self) -> frozenset[int]:
        """Return the ids of the view's object nodes."""
        objects = self.graph.objects
        if self.is_whole_graph:
            return frozenset(objects)
        return frozenset(i for i in self.spatial if i in objects)

    @property
    def room_ids(self) -> frozenset[int]:
        """Return the ids of the view's room-layer nodes."""
        rooms = self.graph.rooms
        if self.is_whole_graph:
            return frozenset(rooms)
        return frozenset(i for i in self.spatial if i in rooms)

    def objects(self) -> list[ObjectNode]:
        """Return the view's object nodes, sorted by id."""
        return [self.graph.objects[i] for i in sorted(self.object_ids)]

    def rooms(self) -> list[RoomNode]:
        """Return the view's room nodes, sorted by id."""
        return [self.graph.rooms[i] for i in sorted(self.room_ids)]

    def event_nodes(self) -> list[EventNode]:
        """Return the view's event nodes, sorted by start time then id."""
        events = self.graph.events
        return sorted((events[i] for i in self.events), key=lambda e: (e.start, e.id))

    # -- edges by the paper's rule ---------------------------------------------------------

    def spatial_edge_list(self) -> list[SpatialEdge]:
        """Return E^S' = the spatial edges with both ends in N^S', sorted by id."""
        kept = self.spatial
        edges = self.graph
        found = [e for node in kept for e in edges.children_edges(node) if e.child in kept]
        return sorted(found, key=lambda e: e.id)

    def event_edge_list(self) -> list[EventEdge]:
        """Return E^E' = the event edges from an event in N^E' to a node in N^S', sorted by id."""
        kept = self.spatial
        found = [e for ev in self.events for e in self.graph.edges_of_event(ev) if e.node in kept]
        return sorted(found, key=lambda e: e.id)

    def is_empty(self) -> bool:
        """Return whether the view holds no node."""
        return not self.spatial and not self.events

    def summary(self) -> dict[str, list[int]]:
        """Return the kept ids by kind, the shape ``egg prune --json`` prints."""
        return {
            "objects": sorted(self.object_ids),
            "rooms": sorted(self.room_ids),
            "events": sorted(self.events),
            "spatial_edges": [e.id for e in self.spatial_edge_list()],
            "event_edges": [e.id for e in self.event_edge_list()],
        }

    def __len__(self) -> int:
        return len(self.spatial) + len(self.events)

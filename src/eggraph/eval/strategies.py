"""Retrieval strategies: the rows of Tables I and II (§VI-B, §VI-C), looked up by name.

Each strategy turns (graph, question, planner, now) into what the reasoner is shown:

- ``egg`` — the paper's method: staged pruning (§V-B) through ``eggraph.prune.plan_and_prune``;
- ``egg-no-edges`` — the same G_Q, pruned on the original graph, with its event→object (role)
  edges withheld from the reasoner ("w.o edges", Table II). The event's location stays (the
  reference JSON writes it as the event's ``location`` field);
- ``egg-full`` — no pruning, G itself ("w.o pruning", Table II);
- ``spatial-only`` — the Hydra-like baseline of Table I: G without event nodes and event edges;
- ``event-only`` — event nodes only, no object and no edge to one (events keep their room);
- ``caption-memory`` — the ReMEmbR-like baseline of Table I (``eggraph.eval.captions``): its own
  memory and its own answerer; it skips node questions, as the paper does.

What a strategy removes must be out of the reasoner's reach, not only out of its view: an
answerer may follow the graph's own indexes from a node it was shown. So the ablations and the
graph baselines show their view over ``restricted_copy(G, ...)``, a copy of G with the same ids
that holds only what the representation has (made once per graph).

The reasoner reads ``Retrieval.view``; ``Retrieval.context`` is the JSON it is shown, which sizes
the prompt (characters for compression, tokens). Graph strategies are shown the reference JSON
of their view (``eggraph.formats.reference.view_to_reference_dict``).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, Protocol
from weakref import WeakKeyDictionary

from eggraph.errors import EggError
from eggraph.eval.captions import CaptionAnswerer, CaptionMemory
from eggraph.eval.tokens import count_tokens, json_text
from eggraph.formats.compact import view_to_compact
from eggraph.formats.reference import is_reference, view_to_reference_dict
from eggraph.graph import EventGroundingGraph, View
from eggraph.prune import Planner, StagedResult, plan_and_prune
from eggraph.reason.base import Answerer, Modality


def restricted_copy(
    graph: EventGroundingGraph, *, objects: bool = True, events: bool = True, roles: bool = True
) -> EventGroundingGraph:
    """Return a copy of ``graph`` with the same ids, without what the flags turn off.

    Rooms are always kept (events keep their location). ``objects=False`` drops object nodes and
    every edge to them; ``events=False`` drops event nodes and every event edge; ``roles=False``
    drops only the event→object role edges. Histories and attribute records are shared, not
    copied (the reasoner only reads them).
    """
    copy = EventGroundingGraph(graph.timezone)
    copy.attributes.update(graph.attributes)
    for room in graph.rooms.values():
        copy.add_room(
            room.name,
            room.position,
            bounds=room.bounds,
            layer=room.layer,
            attributes=room.attributes,
            id=room.id,
        )
    for obj in graph.objects.values() if objects else ():
        node = copy.add_object(
            obj.name, obj.object_class, obj.caption, attributes=obj.attributes, id=obj.id
        )
        node.positions = list(obj.positions)
        node.states = list(obj.states)
    for inclusion in graph.spatial_edges.values():
        if copy.has_node(inclusion.parent) and copy.has_node(inclusion.child):
            copy.add_spatial_edge(
                inclusion.parent,
                inclusion.child,
                inclusion.start,
                inclusion.end,
                relation=inclusion.relation,
                id=inclusion.id,
            )
    for event_id in graph.events_in_order() if events else ():
        ev = graph.events[event_id]
        copy.add_event(
            ev.start,
            ev.end,
            ev.summary,
            poses=ev.poses,
            position=ev.position,
            attributes=ev.attributes,
            id=ev.id,
        )
        copy.events[ev.id].room = ev.room
        for edge in graph.edges_of_event(ev.id):
            if copy.has_node(edge.node) and (roles or edge.kind != "role"):
                copy.add_event_edge(ev.id, edge.node, edge.role, kind=edge.kind, id=edge.id)
    return copy


@dataclass
class _Restricted:
    """The ``restricted_copy`` of the last graph a strategy was given, made once per graph."""

    objects: bool = True
    events: bool = True
    roles: bool = True
    _made: tuple[EventGroundingGraph, EventGroundingGraph] | None = field(
        default=None, repr=False, compare=False
    )

    def of(self, graph: EventGroundingGraph) -> EventGroundingGraph:
        """Return the restricted copy of ``graph``."""
        if self._made is None or self._made[0] is not graph:
            copy = restricted_copy(
                graph, objects=self.objects, events=self.events, roles=self.roles
            )
            self._made = (graph, copy)
        return self._made[1]


@dataclass(frozen=True)
class ContextSize:
    """The size of what a strategy shows: characters and o200k_base tokens of its JSON, and the
    tokens of the compact prompt text of its view (None when the context is not a graph)."""

    chars: int
    tokens: int
    compact_tokens: int | None

    @classmethod
    def of(cls, context: dict[str, Any], view: View) -> ContextSize:
        """Measure ``context`` (the JSON shown) and ``view``'s compact text."""
        text = json_text(context)
        compact = count_tokens(view_to_compact(view)) if is_reference(context) else None
        return cls(len(text), count_tokens(text), compact)


@dataclass(frozen=True)
class Retrieval:
    """What a strategy shows the reasoner for one question.

    Attributes:
        view: G_Q, the subgraph the answerer reads.
        context: the JSON-ready text form of it that a prompt carries (sizes and tokens).
        answerer: the strategy's own answerer, or None for the reasoner's.
        staged: the staged-pruning record (selection, stage views) when the strategy prunes.
        size: the context's size when the strategy knows it already (a context that is the
            same for every question is measured once per graph); None: measure it.
    """

    view: View
    context: dict[str, Any]
    answerer: Answerer | None = None
    staged: StagedResult | None = None
    size: ContextSize | None = None

    def measured(self) -> ContextSize:
        """Return ``size``, measuring the context if the strategy did not."""
        return self.size if self.size is not None else ContextSize.of(self.context, self.view)


_WHOLE: WeakKeyDictionary[EventGroundingGraph, tuple[dict[str, Any], str]] = WeakKeyDictionary()


def whole_graph_json(graph: EventGroundingGraph) -> tuple[dict[str, Any], str]:
    """Return the reference JSON of all of ``graph`` and its text, made once per graph.

    Every strategy's compression is measured against its length and ``egg-full`` shows it; at
    a year of events it is 120 MB, which takes minutes to write on a loaded 2-core machine.
    """
    found = _WHOLE.get(graph)
    if found is None:
        context = view_to_reference_dict(graph.view())
        found = _WHOLE[graph] = (context, json_text(context))
    return found


@dataclass
class _Shown:
    """The ``Retrieval`` of a view that no question changes (G, or a restricted copy's view),
    made once per graph: its reference JSON over 10^5 events takes seconds to write and
    tokenize, and ``egg eval`` asks it 100 questions."""

    _made: tuple[EventGroundingGraph, Retrieval] | None = field(
        default=None, repr=False, compare=False
    )

    def of(self, graph: EventGroundingGraph, view: Callable[[], View]) -> Retrieval:
        """Return the retrieval of ``view()`` for ``graph``, made on first use."""
        if self._made is None or self._made[0] is not graph:
            shown = view()
            context = view_to_reference_dict(shown)
            self._made = (graph, Retrieval(shown, context, size=ContextSize.of(context, shown)))
        return self._made[1]


class Strategy(Protocol):
    """Turns a question into the reasoner's input (§VI: one row of Table I or II)."""

    name: str
    skips: frozenset[Modality]
    """Modalities the strategy cannot answer by construction; their questions are not scored."""

    def retrieve(
        self, graph: EventGroundingGraph, question: str, planner: Planner, now: int
    ) -> Retrieval:
        """Return what the reasoner is shown for ``question`` asked at ``now`` (ns)."""
        ...


@dataclass
class StagedEgg:
    """``egg`` and ``egg-no-edges``: the paper's staged pruning (§V-B), edges optional."""

    name: str = "egg"
    edges: bool = True
    skips: frozenset[Modality] = frozenset()
    _edgeless: _Restricted = field(default_factory=lambda: _Restricted(roles=False), repr=False)

    def retrieve(
        self, graph: EventGroundingGraph, question: str, planner: Planner, now: int
    ) -> Retrieval:
        """Plan I_Q with ``planner`` and prune G to G_Q; withhold role edges when ``edges`` is off."""
        staged = plan_and_prune(graph, question, planner, now)
        view = staged.view
        if not self.edges:
            view = View(self._edgeless.of(graph), view.spatial, view.events)
        return Retrieval(view, view_to_reference_dict(view), staged=staged)


@dataclass
class FullGraph:
    """``egg-full``: no pruning, the reasoner sees all of G ("w.o pruning", Table II)."""

    name: str = "egg-full"
    skips: frozenset[Modality] = frozenset()
    _made: tuple[EventGroundingGraph, Retrieval] | None = field(
        default=None, repr=False, compare=False
    )

    def retrieve(
        self, graph: EventGroundingGraph, question: str, planner: Planner, now: int
    ) -> Retrieval:
        """Return G itself (its JSON and size made once per graph)."""
        if self._made is None or self._made[0] is not graph:
            context, text = whole_graph_json(graph)
            view = graph.view()
            size = ContextSize(len(text), count_tokens(text), count_tokens(view_to_compact(view)))
            self._made = (graph, Retrieval(view, context, size=size))
        return self._made[1]


@dataclass
class SpatialOnly:
    """``spatial-only``: Hydra-like, G without event nodes and event edges (Table I)."""

    name: str = "spatial-only"
    skips: frozenset[Modality] = frozenset()
    _memory: _Restricted = field(default_factory=lambda: _Restricted(events=False), repr=False)
    _shown: _Shown = field(default_factory=_Shown, repr=False)

    def retrieve(
        self, graph: EventGroundingGraph, question: str, planner: Planner, now: int
    ) -> Retrieval:
        """Return every spatial node of G and no event."""
        return self._shown.of(graph, lambda: self._memory.of(graph).view())


@dataclass
class EventOnly:
    """``event-only``: the event nodes of G, no spatial node in view and no object behind it."""

    name: str = "event-only"
    skips: frozenset[Modality] = frozenset()
    _memory: _Restricted = field(default_factory=lambda: _Restricted(objects=False), repr=False)
    _shown: _Shown = field(default_factory=_Shown, repr=False)

    def retrieve(
        self, graph: EventGroundingGraph, question: str, planner: Planner, now: int
    ) -> Retrieval:
        """Return every event of G and no spatial node."""

        def events_only() -> View:
            memory = self._memory.of(graph)
            return View(memory, frozenset(), memory.view().events)

        return self._shown.of(graph, events_only)


@dataclass
class CaptionMemoryStrategy:
    """``caption-memory``: the ReMEmbR-like baseline (``eggraph.eval.captions``, Table I).

    The memory is built once per graph. The planner is asked only for its first stage (T_Q and
    L_Q, from the question alone); rooms become positions to retrieve near.
    """

    name: str = "caption-memory"
    skips: frozenset[Modality] = frozenset({Modality.NODE})
    _memory: CaptionMemory | None = field(default=None, repr=False, compare=False)

    def memory(self, graph: EventGroundingGraph) -> CaptionMemory:
        """Return the caption memory of ``graph``, building it on first use."""
        if self._memory is None or self._memory.graph is not graph:
            self._memory = CaptionMemory(graph)
        return self._memory

    def retrieve(
        self, graph: EventGroundingGraph, question: str, planner: Planner, now: int
    ) -> Retrieval:
        """Return the retrieved captions as an events-only view, with the caption answerer."""
        memory = self.memory(graph)
        window, rooms = planner.stage1(question, graph, now)
        span = (window.start, window.end) if window is not None else None
        places = [graph.rooms[r].position for r in sorted(rooms or ()) if r in graph.rooms]
        chosen = memory.retrieve(question, window=span, places=places)
        view = View(graph, frozenset(), frozenset(chosen))
        return Retrieval(view, memory.context(chosen), answerer=CaptionAnswerer(memory))


STRATEGIES: dict[str, Callable[[], Strategy]] = {
    "egg": StagedEgg,
    "egg-no-edges": lambda: StagedEgg(name="egg-no-edges", edges=False),
    "egg-full": FullGraph,
    "spatial-only": SpatialOnly,
    "event-only": EventOnly,
    "caption-memory": CaptionMemoryStrategy,
}
"""Strategy factories by name: Table II's ablations, then Table I's baselines."""


def get_strategy(name: str) -> Strategy:
    """Return a new strategy called ``name``; raise ``EggError`` listing the known ones."""
    factory = STRATEGIES.get(name)
    if factory is None:
        known = ", ".join(STRATEGIES)
        raise EggError(f"unknown strategy {name!r}; expected one of {known}", field="--strategy")
    return factory()

"""Retrieval strategies: the rows of Tables I and II (§VI-B, §VI-C), looked up by name.

Each strategy turns (graph, question, planner, now) into what the reasoner is shown:

- ``egg`` — the paper's method: staged pruning (§V-B) through ``eggraph.prune.plan_and_prune``;
- ``egg-no-edges`` — the same G_Q with its event→object edges withheld from the reasoner
  ("w.o edges", Table II): an ``EdgelessView``, whose ``event_edge_list`` omits role edges, so
  the serializer and any answerer reading edges through the view never see them. The event's
  location stays (the reference JSON writes it as the event's ``location`` field, not an edge);
- ``egg-full`` — no pruning, G itself ("w.o pruning", Table II);
- ``spatial-only`` — the Hydra-like baseline of Table I: G without event nodes and event edges;
- ``event-only`` — event nodes only, no spatial node (and hence no edge);
- ``caption-memory`` — the ReMEmbR-like baseline of Table I (``eggraph.eval.captions``): its own
  memory and its own answerer; it skips node questions, as the paper does.

The reasoner reads ``Retrieval.view``; ``Retrieval.context`` is the JSON it is shown, which sizes
the prompt (characters for compression, tokens). Graph strategies are shown the reference JSON
of their view (``eggraph.formats.reference.view_to_reference_dict``).
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from typing import Any, Protocol

from eggraph.errors import EggError
from eggraph.eval.captions import CaptionAnswerer, CaptionMemory
from eggraph.formats.reference import view_to_reference_dict
from eggraph.graph import EventEdge, EventGroundingGraph, View
from eggraph.prune import Planner, StagedResult, plan_and_prune
from eggraph.reason.base import Answerer, Modality


@dataclass(frozen=True)
class EdgelessView(View):
    """G_Q with its event→object (role) edges hidden: the "w.o edges" ablation (Table II).

    Node sets are those of the pruned view; only ``event_edge_list`` differs, and views derived
    from it with ``with_nodes`` stay edgeless.
    """

    @classmethod
    def of(cls, view: View) -> EdgelessView:
        """Return ``view`` with its role edges hidden."""
        return cls(view.graph, view.spatial, view.events)

    def with_nodes(self, spatial: Iterable[int], events: Iterable[int]) -> View:
        """Return an edgeless view over the same graph with the given node sets."""
        return EdgelessView(self.graph, frozenset(spatial), frozenset(events))

    def event_edge_list(self) -> list[EventEdge]:
        """Return E^E' without its role edges (location edges stay)."""
        return [e for e in super().event_edge_list() if e.kind != "role"]


@dataclass(frozen=True)
class Retrieval:
    """What a strategy shows the reasoner for one question.

    Attributes:
        view: G_Q, the subgraph the answerer reads.
        context: the JSON-ready text form of it that a prompt carries (sizes and tokens).
        answerer: the strategy's own answerer, or None for the reasoner's.
        staged: the staged-pruning record (selection, stage views) when the strategy prunes.
    """

    view: View
    context: dict[str, Any]
    answerer: Answerer | None = None
    staged: StagedResult | None = None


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


def _shown(view: View) -> Retrieval:
    return Retrieval(view, view_to_reference_dict(view))


@dataclass
class StagedEgg:
    """``egg`` and ``egg-no-edges``: the paper's staged pruning (§V-B), edges optional."""

    name: str = "egg"
    edges: bool = True
    skips: frozenset[Modality] = frozenset()

    def retrieve(
        self, graph: EventGroundingGraph, question: str, planner: Planner, now: int
    ) -> Retrieval:
        """Plan I_Q with ``planner`` and prune G to G_Q; hide role edges when ``edges`` is off."""
        staged = plan_and_prune(graph, question, planner, now)
        view = staged.view if self.edges else EdgelessView.of(staged.view)
        return Retrieval(view, view_to_reference_dict(view), staged=staged)


@dataclass
class FullGraph:
    """``egg-full``: no pruning, the reasoner sees all of G ("w.o pruning", Table II)."""

    name: str = "egg-full"
    skips: frozenset[Modality] = frozenset()

    def retrieve(
        self, graph: EventGroundingGraph, question: str, planner: Planner, now: int
    ) -> Retrieval:
        """Return G itself."""
        return _shown(graph.view())


@dataclass
class SpatialOnly:
    """``spatial-only``: Hydra-like, G without event nodes and event edges (Table I)."""

    name: str = "spatial-only"
    skips: frozenset[Modality] = frozenset()

    def retrieve(
        self, graph: EventGroundingGraph, question: str, planner: Planner, now: int
    ) -> Retrieval:
        """Return every spatial node and no event."""
        return _shown(View(graph, graph.view().spatial, frozenset()))


@dataclass
class EventOnly:
    """``event-only``: the event nodes of G with no spatial node, hence no edge."""

    name: str = "event-only"
    skips: frozenset[Modality] = frozenset()

    def retrieve(
        self, graph: EventGroundingGraph, question: str, planner: Planner, now: int
    ) -> Retrieval:
        """Return every event and no spatial node."""
        return _shown(View(graph, frozenset(), graph.view().events))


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

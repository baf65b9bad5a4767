"""The state the offline planner and answerer share: one index per graph, one reading per question.

The planner reads a question in stage 1 and stage 2 of §V-B, and the answerer reads it again over
G_Q. Reading it three times would triple the cost and could, in principle, disagree; the engine
reads it once per (graph, question, now) and hands the same ``Analysis`` to all three. The
``GraphIndex`` is built on first use and rebuilt only when the graph has changed.
"""

from __future__ import annotations

from collections import OrderedDict

from eggraph.errors import ReasonerError
from eggraph.graph import EventGroundingGraph
from eggraph.reason.offline.grounding import GraphIndex
from eggraph.reason.offline.intent import Analysis, Analyzer
from eggraph.reason.offline.program import Program, compile_program
from eggraph.reason.offline.semantic import SemanticMatcher, default_matcher


class OfflineEngine:
    """Caches a ``GraphIndex`` per graph and the last analyses of questions.

    Args:
        cache_size: how many analyses to keep (a planner and an answerer need one each time).
        semantic: the optional embedding fallback: "auto" (used when the ``semantic`` extra is
            installed), a ``SemanticMatcher``, or None (lexical only).
    """

    def __init__(
        self, cache_size: int = 64, semantic: SemanticMatcher | str | None = "auto"
    ) -> None:
        if isinstance(semantic, str):
            if semantic != "auto":
                raise ReasonerError(f"semantic must be a matcher, None or 'auto', not {semantic!r}")
            semantic = default_matcher()
        self.semantic: SemanticMatcher | None = semantic
        self._indexes: dict[int, GraphIndex] = {}
        self._analyses: OrderedDict[tuple[int, str, int], Analysis] = OrderedDict()
        self._cache_size = cache_size

    def index(self, graph: EventGroundingGraph) -> GraphIndex:
        """Return the (possibly cached) index of ``graph``, brought up to date if the graph
        grew (new events are added in place: ``GraphIndex.refresh``)."""
        found = self._indexes.get(id(graph))
        if found is None or found.graph is not graph:
            found = GraphIndex(graph, self.semantic)
            self._indexes[id(graph)] = found
            self._analyses.clear()
        elif found.stale(graph):
            found.refresh(graph)
            self._analyses.clear()
        return found

    def analysis(self, graph: EventGroundingGraph, question: str, now: int) -> Analysis:
        """Return the ``Analysis`` of ``question`` at ``now`` (ns) over ``graph`` (cached)."""
        index = self.index(graph)
        key = (id(graph), question, now)
        found = self._analyses.get(key)
        if found is not None:
            self._analyses.move_to_end(key)
            return found
        result = Analyzer(index).analyze(question, now)
        self._analyses[key] = result
        if len(self._analyses) > self._cache_size:
            self._analyses.popitem(last=False)
        return result

    def program(self, graph: EventGroundingGraph, question: str, now: int) -> Program:
        """Return the ``Program`` of ``question`` at ``now`` as read (before an answer's modality
        may refocus it): what the planner derives I_Q from."""
        return compile_program(self.analysis(graph, question, now), graph.timezone)

"""``Memory``: ask an Event-Grounding Graph questions, with a pluggable reasoner (§V-B).

One call runs the paper's whole reasoning pipeline: the planner picks T_Q and L_Q (stage 1) and
O_Q and E_Q (stage 2), the staged strategy prunes G to G_Q (``eggraph.prune.plan_and_prune``), and
the answerer answers over G_Q in the requested modality. Reasoners are looked up by name in a
registry (``"offline"`` is built in; the LLM reasoners register ``"llm"`` and ``"agent"``), or
passed in directly. A question never raises: whatever goes wrong becomes the modality's unknown
value with confidence 0 and the reason.
"""

from __future__ import annotations

import logging
from collections.abc import Callable
from dataclasses import replace
from datetime import datetime
from pathlib import Path
from time import time_ns
from typing import TYPE_CHECKING, Any

from eggraph.clock import coerce_time
from eggraph.errors import EggError
from eggraph.graph import EventGroundingGraph, View
from eggraph.prune import Planner, StagedOptions, StagedResult, plan_and_prune
from eggraph.reason.base import Answer, Answerer, Modality
from eggraph.reason.registry import REASONERS, Reasoner, get_reasoner, register_reasoner
from eggraph.reason.robots import read_robots, robot_ids

if TYPE_CHECKING:
    from eggraph.store.memory import StoredMemory

log = logging.getLogger(__name__)

__all__ = ["REASONERS", "Memory", "Reasoner", "register_reasoner"]


class Memory:
    """A robot's memory: an ``EventGroundingGraph`` that answers questions.

    Args:
        graph: the graph to ask.
        reasoner: the name of a registered reasoner (default "offline").
        planner, answerer: override the reasoner's planner or answerer.
        options: switches of the staged strategy (the paper's by default).

    Example:
        >>> memory = Memory(graph)
        >>> memory.ask("Where is the red mug?").value
        'kitchen'
    """

    def __init__(
        self,
        graph: EventGroundingGraph,
        *,
        reasoner: str = "offline",
        planner: Planner | None = None,
        answerer: Answerer | None = None,
        options: StagedOptions | None = None,
    ) -> None:
        base = get_reasoner(reasoner, graph)
        self.graph = graph
        self.reasoner = reasoner
        self.planner: Planner = planner or base.planner
        self.answerer: Answerer = answerer or base.answerer
        self._detect = base.modality_detector or _default_detector()
        self.options = options
        self.last_result: StagedResult | None = None
        self._last_seen: tuple[tuple[int, int, int], int | None] | None = None

    @classmethod
    def open(cls, location: str | Path, **kwargs: Any) -> StoredMemory:
        """Return the memory kept in a store: a SQLite file (made if new) or a PostgreSQL URL.

        The memory grows with ``observe``/``observe_many`` while it answers (``eggraph.store``,
        imported only here: a memory over a graph file needs no database).
        """
        from eggraph.store.memory import open_memory

        return open_memory(location, **kwargs)

    def now_of(self, now: int | str | datetime | None) -> int:
        """Return ``now`` in ns: as given, or the graph's last observation, or the clock."""
        if now is None:
            graph = self.graph
            key = (len(graph.events), len(graph.objects), len(graph.event_edges))
            if self._last_seen is None or self._last_seen[0] != key:
                self._last_seen = (key, graph.last_observation())
            last = self._last_seen[1]
            return last if last is not None else time_ns()
        return coerce_time(now, self.graph.timezone, field="now")

    def detect_modality(self, question: str) -> Modality:
        """Return the modality ``question`` asks for when the caller names none."""
        try:
            return self._detect(question)
        except Exception:
            log.exception("modality detection failed for %r", question)
            return Modality.TEXT

    def ask(
        self,
        question: str,
        modality: Modality | str | None = None,
        now: int | str | datetime | None = None,
    ) -> Answer:
        """Answer ``question`` in ``modality`` (detected when None) as of ``now``.

        ``now`` is ns, an aware datetime, or ``"YYYY-MM-DD HH:MM:SS"`` in the scene timezone; it
        defaults to the graph's last observation. Never raises for a question: a bad ``now`` or
        modality, an unanswerable or unparseable question all give the unknown value.
        """
        wanted = Modality.TEXT
        try:
            if isinstance(modality, str):
                modality = Modality.parse(modality)
            wanted = modality if modality is not None else self.detect_modality(question)
            if not question or not question.strip():
                return Answer.unknown(wanted, "empty question")
            moment = self.now_of(now)
            robots, question = read_robots(question, robot_ids(self.graph))
            result = plan_and_prune(
                self.graph, question, self.planner, moment, self.options, robots=robots
            )
            self.last_result = result
            answer = self.answerer.answer(question, wanted, result.view, moment)
            return _scoped(answer, robots, result.view) if robots else answer
        except EggError as err:
            return Answer.unknown(wanted, err.one_line())
        except Exception as err:
            log.exception("answering %r failed", question)
            return Answer.unknown(wanted, f"internal error: {type(err).__name__}: {err}")


def _scoped(answer: Answer, robots: frozenset[str], view: View) -> Answer:
    """Return a robot-scoped question's answer, saying which robots' events it rests on.

    Positions, supports, states and rooms are the fleet's shared world, not tagged by robot: an
    answer read from them (where an object was, what a room holds) or resting on none of the
    named robots' events may come from another robot's sighting, so it is not given with more
    than ``_UNSCOPED``.
    """
    names = ", ".join(sorted(robots))
    projection = answer.program.partition("(")[0]
    shared = projection in _SHARED_WORLD or answer.modality is Modality.POSITION
    if answer.confidence > 0 and (shared or view.events.isdisjoint(answer.evidence)):
        return replace(
            answer,
            confidence=min(answer.confidence, _UNSCOPED),
            explanation=f"from the fleet's shared map, not only what {names} saw: "
            + answer.explanation,
        )
    return replace(answer, explanation=f"only events seen by {names}: " + answer.explanation)


_UNSCOPED = 0.5
_SHARED_WORLD = frozenset({"location", "state", "appearance"})
"""Projections of a question program that read the shared world rather than events."""


def _default_detector() -> Callable[[str], Modality]:
    from eggraph.reason.offline import detect_modality

    return detect_modality

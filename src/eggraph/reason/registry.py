"""The one registry of reasoners, shared by ``Memory``, ``egg ask``, ``egg eval`` and ``egg demo``.

A reasoner is a planner (stages 1–2 of §V-B: it chooses I_Q) and an answerer (phase 3: it
answers over G_Q) that may share state. ``"offline"`` is built in; ``"llm"`` and ``"agent"`` are
registered by ``eggraph.reason.llm`` — on first use with the settings of the environment, or
explicitly with ``eggraph.reason.llm.register(LLMSettings(...))``.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, replace

from eggraph.errors import ReasonerError
from eggraph.graph import EventGroundingGraph
from eggraph.prune import Planner
from eggraph.reason.base import Answerer, Modality


@dataclass(frozen=True)
class Reasoner:
    """A planner and an answerer under one name; ``modality_detector`` reads a question's modality."""

    planner: Planner
    answerer: Answerer
    modality_detector: Callable[[str], Modality] | None = None
    name: str = ""


ReasonerFactory = Callable[[EventGroundingGraph], Reasoner]
REASONERS: dict[str, ReasonerFactory] = {}
"""Reasoner factories by name; ``register_reasoner`` adds one."""

LLM_REASONERS = ("llm", "agent")
"""Names the LLM package provides; asking for one registers it with the environment's settings."""


def register_reasoner(name: str, factory: ReasonerFactory) -> None:
    """Make ``factory`` available under ``name`` (replacing one of the same name)."""
    REASONERS[name] = factory


def require_reasoner(name: str) -> None:
    """Raise ``ReasonerError`` listing the known reasoners unless ``name`` is one (checks early)."""
    if name not in REASONERS and name not in LLM_REASONERS:
        names = ", ".join(sorted({*REASONERS, *LLM_REASONERS}))
        raise ReasonerError(
            f"unknown reasoner {name!r}; expected one of {names}", field="--reasoner"
        )


def get_reasoner(name: str, graph: EventGroundingGraph) -> Reasoner:
    """Return the reasoner ``name`` made for ``graph``; raise ``ReasonerError`` listing the known ones."""
    require_reasoner(name)
    if name not in REASONERS:
        from eggraph.reason.llm.plugins import register_reasoners

        register_reasoners()
    return replace(REASONERS[name](graph), name=name)


def _offline(graph: EventGroundingGraph) -> Reasoner:
    """The offline reasoner: planner and answerer sharing one engine (one reading per question)."""
    from eggraph.reason.offline import (
        OfflineAnswerer,
        OfflineEngine,
        OfflinePlanner,
        detect_modality,
    )

    engine = OfflineEngine()
    return Reasoner(OfflinePlanner(engine), OfflineAnswerer(engine), detect_modality)


register_reasoner("offline", _offline)

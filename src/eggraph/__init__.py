"""eggraph: the Event-Grounding Graph, a robot's spatio-temporal memory.

Public API: ``load``/``save`` graph files, build ``EventGroundingGraph``s, prune them with the
paper's operators (``eggraph.prune``), and ask questions with ``Memory``.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from eggraph.errors import EggError
from eggraph.formats import load, save
from eggraph.graph import EventGroundingGraph, View
from eggraph.reason.base import Answer, Modality

if TYPE_CHECKING:
    from eggraph.reason.memory import Memory

__all__ = [
    "Answer",
    "EggError",
    "EventGroundingGraph",
    "Memory",
    "Modality",
    "View",
    "load",
    "save",
]


def __getattr__(name: str) -> Any:
    """Import ``Memory`` lazily: the reasoners load language data that plain graph use skips."""
    if name == "Memory":
        from eggraph.reason.memory import Memory

        return Memory
    raise AttributeError(name)

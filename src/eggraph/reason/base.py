"""The reasoning seams: answer modalities, the ``Answer`` record, and the ``Answerer`` protocol.

A question is answered in a *modality* (paper §VI: text, binary, node list, time point; we add
time interval, duration and position). Every reasoner — offline or LLM — returns an ``Answer``
whose ``value`` has the modality's Python type, the ids of the nodes and edges it used as
evidence, and a one-sentence explanation that cites them.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import Enum
from typing import TYPE_CHECKING, Any, Protocol

if TYPE_CHECKING:
    from eggraph.graph.view import View


class Modality(str, Enum):
    """The answer forms a question can ask for, with the type ``Answer.value`` takes."""

    TEXT = "text"  # str
    BINARY = "binary"  # bool (None when unknown)
    NODE = "node"  # list[str] of object names
    TIME_POINT = "time_point"  # "YYYY-MM-DD HH:MM:SS" in the scene timezone
    TIME_INTERVAL = "time_interval"  # [start, end] as two such strings
    DURATION = "duration"  # float seconds
    POSITION = "position"  # [x, y, z] metres, map frame

    @classmethod
    def parse(cls, text: str) -> Modality:
        """Return the modality named ``text`` (case-insensitive); raise ``EggError`` otherwise."""
        from eggraph.errors import EggError

        try:
            return cls(text.strip().lower())
        except ValueError as err:
            names = ", ".join(m.value for m in cls)
            raise EggError(
                f"unknown modality {text!r}; expected one of {names}", field="modality"
            ) from err


def unknown_value(modality: Modality) -> Any:
    """Return the value that means "unknown" in ``modality``."""
    return {
        Modality.TEXT: "unknown",
        Modality.BINARY: None,
        Modality.NODE: [],
        Modality.TIME_POINT: None,
        Modality.TIME_INTERVAL: None,
        Modality.DURATION: None,
        Modality.POSITION: None,
    }[modality]


@dataclass(frozen=True)
class Answer:
    """A reasoner's answer.

    Attributes:
        value: the answer in the modality's type (see ``Modality``).
        modality: the modality it answers in.
        confidence: 0..1; 0 means the reasoner could not answer (value is the unknown value).
        evidence: ids of the nodes and edges the answer rests on.
        evidence_nodes, evidence_edges: the same ids sorted into nodes and edges (node and edge
            ids are separate spaces), where the reasoner knows which is which; empty otherwise.
        explanation: one sentence citing the evidence ids.
        usage: token counts and other accounting (LLM reasoners fill it; empty offline).
        program: the question program the offline reasoner ran (``reason.offline.program``),
            printed; empty for reasoners that run none.
        trace: one line per program node evaluated, with the ids it produced, in order.
    """

    value: Any
    modality: Modality
    confidence: float
    evidence: tuple[int, ...] = ()
    explanation: str = ""
    usage: dict[str, int] = field(default_factory=dict)
    program: str = ""
    trace: tuple[str, ...] = ()
    evidence_nodes: tuple[int, ...] = ()
    evidence_edges: tuple[int, ...] = ()

    @classmethod
    def unknown(cls, modality: Modality, reason: str) -> Answer:
        """Return the modality's "unknown" answer with confidence 0 and the reason."""
        return cls(unknown_value(modality), modality, 0.0, (), reason)

    def to_json(self) -> dict[str, Any]:
        """Return a JSON-ready dict of the answer."""
        return {
            "value": self.value,
            "modality": self.modality.value,
            "confidence": self.confidence,
            "evidence": list(self.evidence),
            "explanation": self.explanation,
            "usage": dict(self.usage),
            "program": self.program,
            "trace": list(self.trace),
            "evidence_nodes": list(self.evidence_nodes),
            "evidence_edges": list(self.evidence_edges),
        }


class Answerer(Protocol):
    """Phase 3 of the paper's reasoning (§V-B): answer ``question`` over the pruned graph G_Q."""

    def answer(self, question: str, modality: Modality, view: View, now: int) -> Answer:
        """Return the answer to ``question`` in ``modality`` over ``view``; ``now`` in ns."""
        ...

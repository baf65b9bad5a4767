"""The reply schemas of the three LLM steps (§V-B) — the schema is the prompt.

Each pydantic model is sent as the ``json_schema`` response format (or written into the prompt),
so its docstring and field descriptions tell the model what to return. Every model puts its
free-text reasoning first: a model that writes why before what answers better, and the text is
kept as the planner's note or the answer's explanation.

- ``Stage1Reply``: T_Q and L_Q from the question alone (stage 1);
- ``Stage2Reply``: O_Q and E_Q among G^(1)'s objects and events, or its activities and
  episodes when the events are too many to list (stage 2);
- one answer model per ``Modality`` (phase 3), all with ``confidence``, ``evidence`` (node ids)
  and an ``explanation`` citing them; ``ANSWER_MODELS`` maps a modality to its model.
"""

from __future__ import annotations

from datetime import datetime
from typing import Any

from pydantic import BaseModel, ConfigDict, Field, field_validator, model_validator

from eggraph.clock import WALL_FORMAT
from eggraph.reason.base import Modality

WALL = "'YYYY-MM-DD HH:MM:SS' in the scene's local time"


def wall_text(value: str) -> str:
    """Return ``value`` as ``YYYY-MM-DD HH:MM:SS`` (an ISO ``T`` is accepted); raise otherwise."""
    text = value.strip().replace("T", " ")
    datetime.strptime(text, WALL_FORMAT)  # raises ValueError, which pydantic reports
    return text


class _Reply(BaseModel):
    model_config = ConfigDict(extra="ignore")


class WindowReply(_Reply):
    """A time interval; either side may be open (null)."""

    start: str | None = Field(
        description=f"first moment to consider, {WALL}; null = no lower bound"
    )
    end: str | None = Field(description=f"last moment to consider, {WALL}; null = no upper bound")

    @field_validator("start", "end")
    @classmethod
    def _wall(cls, value: str | None) -> str | None:
        return None if value is None else wall_text(value)

    @model_validator(mode="after")
    def _ordered(self) -> WindowReply:
        if self.start is not None and self.end is not None and self.end < self.start:
            msg = "end is before start"
            raise ValueError(msg)
        return self


class Stage1Reply(_Reply):
    """Where and when to look in the robot's memory for the question (stage 1)."""

    reasoning: str = Field(
        description="one or two sentences: which time and which places the question is about"
    )
    time_window: WindowReply | None = Field(
        description="the time interval the question is about; null when it names no time or "
        "asks about the whole history"
    )
    rooms: list[int] | None = Field(
        description="ids of the rooms the question restricts itself to; null when it names no place"
    )


class Stage2Reply(_Reply):
    """The objects and events of the candidate lists that the question is about (stage 2)."""

    reasoning: str = Field(
        description="one or two sentences: which objects and activities the question refers to"
    )
    objects: list[int] = Field(
        description="ids of every candidate object the question could refer to or needs the "
        "history of; [] if none"
    )
    events: list[int] = Field(
        description="ids of the candidate events whose activity the question refers to; [] if none"
    )
    activities: list[int] = Field(
        default_factory=list,
        description="numbers of the listed activities (a3 -> 3) the question refers to; [] if "
        "none or none listed",
    )
    episodes: list[int] = Field(
        default_factory=list,
        description="numbers of the listed episodes (e12 -> 12) the question refers to; [] if "
        "none or none listed",
    )


class AnswerReply(_Reply):
    explanation: str = Field(
        description="one or two sentences justifying the answer from the graph, citing node ids, "
        "e.g. 'event 12 shows ...'"
    )
    evidence: list[int] = Field(
        description="ids of the graph nodes (objects, events, rooms) the answer rests on"
    )
    confidence: float = Field(
        ge=0.0, le=1.0, description="0..1; 0 when the graph does not contain the answer"
    )

    def value(self) -> Any:
        """Return the answer in ``Answer.value``'s type for the modality; None = unknown."""
        raise NotImplementedError


class TextAnswer(AnswerReply):
    """A short natural-language answer (a phrase or one sentence)."""

    answer: str = Field(
        description="the answer in a few words or one sentence; 'unknown' if the graph does not "
        "tell"
    )

    def value(self) -> Any:
        text = self.answer.strip()
        return None if text.lower() in {"", "unknown", "n/a", "none"} else text


class BinaryAnswer(AnswerReply):
    """A yes/no answer."""

    answer: bool | None = Field(description="true or false; null only if the graph cannot decide")

    def value(self) -> Any:
        return self.answer


class NodeAnswer(AnswerReply):
    """The objects that answer the question."""

    answer: list[str] = Field(
        description="names of the objects exactly as written in the graph (e.g. 'red_mug_0'); "
        "[] if none"
    )

    def value(self) -> Any:
        return list(self.answer)


class TimePointAnswer(AnswerReply):
    """A moment in time."""

    answer: str | None = Field(description=f"the moment, {WALL}; null if the graph does not tell")

    @field_validator("answer")
    @classmethod
    def _wall(cls, value: str | None) -> str | None:
        return None if value is None else wall_text(value)

    def value(self) -> Any:
        return self.answer


class TimeIntervalAnswer(AnswerReply):
    """A time interval."""

    answer: WindowReply | None = Field(
        description="the interval with both ends given; null if the graph does not tell"
    )

    def value(self) -> Any:
        if self.answer is None or self.answer.start is None or self.answer.end is None:
            return None
        return [self.answer.start, self.answer.end]


class DurationAnswer(AnswerReply):
    """A length of time."""

    answer: float | None = Field(
        description="the duration in seconds; null if the graph does not tell"
    )

    def value(self) -> Any:
        return self.answer


class Point(_Reply):
    """A position in the map frame."""

    x: float = Field(description="metres")
    y: float = Field(description="metres")
    z: float = Field(description="metres")


class PositionAnswer(AnswerReply):
    """A position."""

    answer: Point | None = Field(
        description="x y z in metres, map frame; null if the graph does not tell"
    )

    def value(self) -> Any:
        return None if self.answer is None else [self.answer.x, self.answer.y, self.answer.z]


ANSWER_MODELS: dict[Modality, type[AnswerReply]] = {
    Modality.TEXT: TextAnswer,
    Modality.BINARY: BinaryAnswer,
    Modality.NODE: NodeAnswer,
    Modality.TIME_POINT: TimePointAnswer,
    Modality.TIME_INTERVAL: TimeIntervalAnswer,
    Modality.DURATION: DurationAnswer,
    Modality.POSITION: PositionAnswer,
}

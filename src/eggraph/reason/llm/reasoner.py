"""The LLM ``Planner`` (stages 1 and 2) and ``Answerer`` (phase 3) of the paper's strategy (§V-B).

``LLMPlanner.stage1`` asks for T_Q and L_Q given the room list, the current time and the scene
timezone; ``stage2`` asks for O_Q and E_Q given G^(1)'s objects (name, class, caption) and events
(start, summary). ``LLMAnswerer`` asks for the answer over the serialized G_Q in the modality's
schema. The pruning itself is ``eggraph.prune``'s, unchanged: the LLM only chooses I_Q.

What the model returns is checked against the graph before use — unknown room, object and
event ids, and object names that are not in the graph, are dropped (the paper's failure
analysis names hallucinated nodes as a main error source, §VI-D) — and a model that cannot be
reached or gives no valid reply even after the repair round is replaced, for that step, by the
fallback reasoner (the offline one), with a warning on the ``eggraph.llm`` logger.
"""

from __future__ import annotations

import dataclasses
import logging

from eggraph.clock import format_wall, parse_wall
from eggraph.errors import EggError, ReasonerError
from eggraph.graph import EventGroundingGraph, View
from eggraph.prune import Planner, TimeWindow, activity_prune, episode_prune
from eggraph.reason.base import Answer, Answerer, Modality, unknown_value
from eggraph.reason.llm.client import LLMClient, Usage
from eggraph.reason.llm.graphtext import graph_text, levelled_text, needs_levels
from eggraph.reason.llm.prompts import (
    LIST_EVENTS,
    answer_messages,
    candidate_lines,
    stage1_messages,
    stage1_totals,
    stage2_messages,
)
from eggraph.reason.llm.schemas import ANSWER_MODELS, AnswerReply, Stage1Reply, Stage2Reply
from eggraph.reason.llm.structured import ask_structured

log = logging.getLogger("eggraph.llm")


def fell_back(client: LLMClient, step: str, err: EggError) -> None:
    """Count and announce that ``step`` used the fallback reasoner because of ``err``."""
    client.add_usage(Usage(fallbacks=1))
    log.warning("LLM %s failed, using the offline reasoner for it: %s", step, err.one_line())


class UsageMeter:
    """A client's usage since the previous reading: one question's planner and answer calls."""

    def __init__(self, client: LLMClient) -> None:
        self.client = client
        self._mark = client.usage

    def take(self) -> dict[str, int]:
        """Return the usage since the last call as ``Answer.usage`` holds it, and restart."""
        current = self.client.usage
        delta, self._mark = current - self._mark, current
        return delta.as_dict()


def _window_text(window: TimeWindow | None, tz: str) -> str:
    if window is None or (window.start is None and window.end is None):
        return "the whole history"
    start = format_wall(window.start, tz) if window.start is not None else "the beginning"
    end = format_wall(window.end, tz) if window.end is not None else "now"
    return f"{start} to {end}"


class LLMPlanner:
    """A ``Planner`` that asks the model for I_Q in the paper's two selection stages.

    Args:
        client: the model endpoint.
        fallback: the planner used for a stage the model fails (None: raise the error).
        list_events: the most events stage 2 lists one by one; a larger G^(1) is shown as its
            levels — activities with counts and time spent, the latest days and episodes with
            summaries — whose selection selects all their events, so none is left out.

    Attributes:
        notes: the model's reasoning for the last question's stages, for ``--explain``.
    """

    def __init__(
        self, client: LLMClient, *, fallback: Planner | None = None, list_events: int = LIST_EVENTS
    ) -> None:
        self.client = client
        self.fallback = fallback
        self.list_events = list_events
        self.notes: list[str] = []
        self._narrowed = ("", "")  # (question, what stage 1 chose for it), for stage 2's prompt
        self._stage1: tuple[str, TimeWindow | None, frozenset[int] | None] = ("", None, None)

    def stage1(
        self, question: str, graph: EventGroundingGraph, now: int
    ) -> tuple[TimeWindow | None, frozenset[int] | None]:
        """Return (T_Q, L_Q): the model's time window and rooms (§V-B, stage 1)."""
        self.notes = []
        try:
            reply = ask_structured(
                self.client, stage1_messages(question, graph, now), Stage1Reply, name="stage1"
            ).value
            window = self._window(reply, graph)
        except ReasonerError as err:
            if self.fallback is None:
                raise
            fell_back(self.client, "stage 1 (time and rooms)", err)
            window, rooms = self.fallback.stage1(question, graph, now)
        else:
            self.notes.append(reply.reasoning)
            known = {r for r in reply.rooms or () if r in graph.rooms}
            # [] or only unknown ids: the question happens somewhere, so do not restrict
            rooms = frozenset(known) if known else None
        names = sorted(graph.rooms[r].name for r in rooms) if rooms is not None else []
        chosen = f"{_window_text(window, graph.timezone)}; {', '.join(names) or 'all rooms'}"
        self._narrowed = (question, chosen)
        self._stage1 = (question, window, rooms)
        return window, rooms

    @staticmethod
    def _window(reply: Stage1Reply, graph: EventGroundingGraph) -> TimeWindow | None:
        chosen = reply.time_window
        if chosen is None or (chosen.start is None and chosen.end is None):
            return None
        tz = graph.timezone
        try:
            return TimeWindow(
                parse_wall(chosen.start, tz) if chosen.start is not None else None,
                parse_wall(chosen.end, tz) if chosen.end is not None else None,
            )
        except EggError as err:
            raise ReasonerError(f"stage 1 gave an unusable time window: {err.message}") from err

    def stage2(
        self, question: str, graph: EventGroundingGraph, view: View, now: int
    ) -> tuple[frozenset[int], frozenset[int]]:
        """Return (O_Q, E_Q) among ``view``'s (G^(1)'s) objects and events (§V-B, stage 2)."""
        if not view.object_ids and not view.events:
            return frozenset(), frozenset()
        asked, window, rooms = self._stage1
        totals = None
        if asked == question and rooms is None and len(view.events) > self.list_events:
            # G^(1) = F^T(G, T_Q): its counts are the periods' (no event is walked)
            totals = stage1_totals(graph, window)
        candidates = candidate_lines(view, list_events=self.list_events, totals=totals)
        asked, chosen = self._narrowed
        narrowed = chosen if asked == question else "the time and rooms chosen for the question"
        messages = stage2_messages(question, graph, candidates.text, narrowed, now)
        try:
            reply = ask_structured(self.client, messages, Stage2Reply, name="stage2").value
        except ReasonerError as err:
            if self.fallback is None:
                raise
            fell_back(self.client, "stage 2 (objects and events)", err)
            return self.fallback.stage2(question, graph, view, now)
        self.notes.append(reply.reasoning)
        objects = frozenset(o for o in reply.objects if o in view.object_ids)
        events = {e for e in reply.events if e in view.events}
        # activities are numbered by position (a3), episodes by id (e12); others are dropped
        listed = candidates.activities
        activities = {listed[i] for i in reply.activities if 0 <= i < len(listed)}
        if activities:
            events |= activity_prune(view, activities).events
        by_id = {e.id: e for e in candidates.episodes}
        episodes = [by_id[i] for i in sorted(set(reply.episodes)) if i in by_id]
        if episodes:
            events |= episode_prune(view, episodes).events
        return objects, frozenset(events)


def resolve_names(names: list[str], graph: EventGroundingGraph) -> tuple[list[str], list[str]]:
    """Return (object names of the graph, rejected items) for a node answer.

    Accepts a name in any case, or an object id written as ``12`` or ``#12``.
    """
    by_lower = {o.name.lower(): o.name for o in graph.objects.values()}
    kept: list[str] = []
    rejected: list[str] = []
    for item in names:
        text = item.strip()
        digits = text.lstrip("#")
        if digits.isdigit() and int(digits) in graph.objects:
            name: str | None = graph.objects[int(digits)].name
        else:
            name = by_lower.get(text.lower())
        if name is None:
            rejected.append(item)
        elif name not in kept:
            kept.append(name)
    return kept, rejected


ANSWER_EVENTS = 14
"""The events a levelled answer prompt lists in full (with roles, ~60 tokens each)."""


class LLMAnswerer:
    """An ``Answerer`` that asks the model over the serialized G_Q (§V-B, phase 3).

    Args:
        client: the model endpoint.
        fallback: the answerer used when the model fails (None: raise the error).
        graph_format: ``compact`` (default) or ``reference`` (the paper's JSON, for ablations).
        histories: include position and observation-pose histories in the graph text.
        list_events: the most events of G_Q written whole; a larger G_Q (or one with long
            histories) is written as its levels and ``ANSWER_EVENTS`` events
            (``levelled_text``), whatever the format.

    ``Answer.usage`` holds the client's usage since the previous answer: with a planner on the
    same client, the question's stage-1, stage-2 and answer calls.
    """

    def __init__(
        self,
        client: LLMClient,
        *,
        fallback: Answerer | None = None,
        graph_format: str = "compact",
        histories: bool = True,
        list_events: int = LIST_EVENTS,
    ) -> None:
        self.client = client
        self.fallback = fallback
        self.graph_format = graph_format
        self.histories = histories
        self.list_events = list_events
        self.meter = UsageMeter(client)

    def answer(self, question: str, modality: Modality, view: View, now: int) -> Answer:
        """Return the model's answer to ``question`` in ``modality`` over ``view``."""
        graph = view.graph
        if needs_levels(view, self.list_events):
            text = levelled_text(view, ANSWER_EVENTS)
        else:
            text = graph_text(view, self.graph_format, histories=self.histories)
        messages = answer_messages(question, modality, graph, text, now)
        model = ANSWER_MODELS[modality]
        try:
            reply = ask_structured(
                self.client, messages, model, name=f"answer_{modality.value}"
            ).value
        except ReasonerError as err:
            if self.fallback is None:
                raise
            fell_back(self.client, "answer", err)
            answer = self.fallback.answer(question, modality, view, now)
            return dataclasses.replace(answer, usage={**answer.usage, **self.meter.take()})
        return to_answer(reply, modality, view, self.meter.take())


def to_answer(reply: AnswerReply, modality: Modality, view: View, usage: dict[str, int]) -> Answer:
    """Return the ``Answer`` of a validated reply, checked against ``view``'s graph.

    Evidence keeps only ids of nodes in ``view``; a node answer keeps only objects of the graph;
    an unknown value (null, 'unknown') gets confidence 0, as ``Answer`` defines.
    """
    kept_nodes = view.spatial | view.events
    evidence = tuple(dict.fromkeys(i for i in reply.evidence if i in kept_nodes))
    explanation = reply.explanation.strip()
    value = reply.value()
    if modality is Modality.NODE:
        value, rejected = resolve_names(value, view.graph)
        if rejected:
            explanation += f" (not in the graph, left out: {', '.join(rejected)})"
    if value is None:
        return Answer(unknown_value(modality), modality, 0.0, evidence, explanation, usage)
    return Answer(value, modality, float(reply.confidence), evidence, explanation, usage)

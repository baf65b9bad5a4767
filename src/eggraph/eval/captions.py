"""The ReMEmbR-like baseline of Table I: a memory of captions with times and robot positions.

ReMEmbR (Anwar et al., 2025) stores what the robot saw as captions, each with the time and the
robot's position, and answers by retrieving captions by text similarity, nearest position and
nearest time. It has no scene graph, so no object grounding (paper §VI-B: it "can only rely on
video captions"). This module builds that memory from a graph's events — summary s_T, interval T
and the mean observation position p_T, and nothing else — and answers from it alone:

- retrieval (``CaptionMemory.retrieve``) returns the union of the top-k captions by text
  similarity to the question, the top-k nearest in time to the question's time window, and the
  top-k nearest in position to the question's rooms; the window and the rooms come from the
  planner's first stage (T_Q, L_Q, chosen from the question alone, §V-B), as the ReMEmbR agent
  chooses its own time and position queries. Objects and events (stage 2) are never used;
- the answerer (``CaptionAnswerer``) reads only the retrieved captions' text, times and positions.

Text similarity is the cosine of TF-IDF vectors over the content words of ``eggraph.eval.text``,
with idf(w) = ln((1 + N) / (1 + df(w))) + 1 over the N captions, so a question word no caption
uses still weighs in the question's norm.
"""

from __future__ import annotations

import math
from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass

from eggraph.clock import NS_PER_S, format_wall
from eggraph.eval.text import content_words, words
from eggraph.graph import EventGroundingGraph, Vec3, View
from eggraph.reason.base import Answer, Modality

TOP_K = 6
"""Captions each retrieval tool returns (text, time, position)."""
MATCH_RATIO = 0.5
"""A retrieved caption "matches" when its similarity is at least this share of the best one."""
BINARY_COVERAGE = 0.6
"""A yes/no question is answered True when the best caption covers this share of its idf mass."""
FIRST_WORDS = frozenset({"first", "earliest"})
LAST_WORDS = frozenset({"last", "latest", "recent", "recently"})
END_WORDS = frozenset({"end", "finish", "stop"})


@dataclass(frozen=True)
class Caption:
    """One memory entry: the event's caption, its time span (ns) and the robot's position (m)."""

    event: int
    text: str
    start: int
    end: int
    position: Vec3 | None


class CaptionMemory:
    """A caption memory built from a graph's events, with TF-IDF text retrieval (module doc)."""

    def __init__(self, graph: EventGroundingGraph) -> None:
        self.graph = graph
        self.captions: dict[int, Caption] = {}
        for event_id in graph.events_in_order():
            ev = graph.events[event_id]
            self.captions[event_id] = Caption(event_id, ev.summary, ev.start, ev.end, ev.position)
        bags = {i: Counter(content_words(c.text)) for i, c in self.captions.items()}
        df: Counter[str] = Counter()
        for bag in bags.values():
            df.update(bag.keys())
        n = len(bags)
        self._idf_unseen = math.log(1 + n) + 1
        self._idf = {w: math.log((1 + n) / (1 + k)) + 1 for w, k in df.items()}
        self._vectors = {i: self._weigh(bag) for i, bag in bags.items()}

    def idf(self, word: str) -> float:
        """Return the smoothed idf of ``word`` (the largest value for a word no caption has)."""
        return self._idf.get(word, self._idf_unseen)

    def _weigh(self, bag: Counter[str]) -> dict[str, float]:
        vector = {w: k * self.idf(w) for w, k in bag.items()}
        norm = math.sqrt(sum(v * v for v in vector.values()))
        return {w: v / norm for w, v in vector.items()} if norm else {}

    def similarities(self, question: str) -> dict[int, float]:
        """Return the cosine similarity of every caption to ``question``, by event id."""
        query = self._weigh(Counter(content_words(question)))
        return {
            i: sum(weight * vector.get(w, 0.0) for w, weight in query.items())
            for i, vector in self._vectors.items()
        }

    def coverage(self, question: str, event: int) -> float:
        """Return the share of the question's idf mass whose words the caption of ``event`` has."""
        wanted = set(content_words(question))
        total = sum(self.idf(w) for w in wanted)
        if not total:
            return 0.0
        have = self._vectors[event]
        return sum(self.idf(w) for w in wanted if w in have) / total

    def retrieve(
        self,
        question: str,
        *,
        window: tuple[int | None, int | None] | None = None,
        places: Sequence[Vec3] = (),
        k: int = TOP_K,
    ) -> list[int]:
        """Return the retrieved event ids, in time order (module doc: text ∪ time ∪ position)."""
        sims = self.similarities(question)
        order = {i: n for n, i in enumerate(self.captions)}

        def best(key: dict[int, float]) -> list[int]:
            ranked = sorted(key, key=lambda i: (key[i], -sims[i], order[i]))
            return ranked[:k]

        chosen = set(best({i: -s for i, s in sims.items() if s > 0}))
        if window is not None:
            chosen.update(best({i: _gap(c, window) for i, c in self.captions.items()}))
        if places:
            chosen.update(
                best(
                    {
                        i: min(math.dist(c.position, p) for p in places)
                        for i, c in self.captions.items()
                        if c.position is not None
                    }
                )
            )
        return sorted(chosen, key=order.__getitem__)

    def context(self, event_ids: Sequence[int]) -> dict[str, list[dict[str, object]]]:
        """Return the JSON the reasoner is shown for these captions (for size and token counts)."""
        tz = self.graph.timezone
        entries: list[dict[str, object]] = []
        for i in event_ids:
            c = self.captions[i]
            entry: dict[str, object] = {
                "id": c.event,
                "caption": c.text,
                "start": format_wall(c.start, tz),
                "end": format_wall(c.end, tz),
                "position": [round(v, 3) for v in c.position] if c.position is not None else None,
            }
            entries.append(entry)
        return {"captions": entries}


def _gap(caption: Caption, window: tuple[int | None, int | None]) -> float:
    """Return the time (ns) between a caption's span and the window; 0 when they overlap."""
    start, end = window
    if end is not None and caption.start > end:
        return float(caption.start - end)
    if start is not None and caption.end < start:
        return float(start - caption.end)
    return 0.0


@dataclass(frozen=True)
class CaptionAnswerer:
    """Answers from retrieved captions only: their text, times and robot positions.

    The events of the ``view`` are the retrieved captions (it holds no spatial node). The
    answer rests on the *chosen* caption: among the captions whose similarity is at least
    ``MATCH_RATIO`` of the best, the earliest when the question says "first"/"earliest", the
    latest when it says "last"/"latest"/"recent", else the most similar (the latest on a tie).

    - text: the chosen caption; binary: True when it covers ``BINARY_COVERAGE`` of the
      question's idf mass; time point: its start (its end when the question says
      "end"/"finish"/"stop"); time interval: its span; duration: its length (s); position: the
      robot's position when it was seen. Node questions have no answer: the memory holds no
      object nodes (the paper leaves ReMEmbR out of F1^node).
    """

    memory: CaptionMemory

    def answer(self, question: str, modality: Modality, view: View, now: int) -> Answer:
        """Return the answer to ``question`` from the captions of ``view`` (``now`` unused)."""
        del now  # caption times are absolute; retrieval already used the question's window
        if modality is Modality.NODE:
            return Answer.unknown(modality, "a caption memory has no object nodes")
        sims = self.memory.similarities(question)
        retrieved = [i for i in view.events if i in self.memory.captions and sims[i] > 0]
        if not retrieved:
            return Answer.unknown(modality, "no retrieved caption matches the question")
        chosen = self._choose(question, retrieved, sims)
        caption = self.memory.captions[chosen]
        confidence = min(1.0, sims[chosen])
        why = f"caption of event {chosen}: {caption.text!r}"
        tz = self.memory.graph.timezone
        if modality is Modality.TEXT:
            return Answer(caption.text, modality, confidence, (chosen,), why)
        if modality is Modality.BINARY:
            covered = self.memory.coverage(question, chosen)
            return Answer(covered >= BINARY_COVERAGE, modality, confidence, (chosen,), why)
        if modality is Modality.TIME_POINT:
            at = caption.end if END_WORDS & set(words(question)) else caption.start
            return Answer(format_wall(at, tz), modality, confidence, (chosen,), why)
        if modality is Modality.TIME_INTERVAL:
            span = [format_wall(caption.start, tz), format_wall(caption.end, tz)]
            return Answer(span, modality, confidence, (chosen,), why)
        if modality is Modality.DURATION:
            seconds = (caption.end - caption.start) / NS_PER_S
            return Answer(seconds, modality, confidence, (chosen,), why)
        if caption.position is None:
            return Answer.unknown(modality, f"event {chosen} has no recorded robot position")
        return Answer(list(caption.position), modality, confidence, (chosen,), why)

    def _choose(self, question: str, retrieved: list[int], sims: dict[int, float]) -> int:
        top = max(sims[i] for i in retrieved)
        captions = self.memory.captions
        matching = sorted(
            (i for i in retrieved if sims[i] >= MATCH_RATIO * top),
            key=lambda i: (captions[i].start, i),
        )
        said = set(words(question))
        if said & FIRST_WORDS:
            return matching[0]
        if said & LAST_WORDS:
            return matching[-1]
        return max(reversed(matching), key=lambda i: sims[i])

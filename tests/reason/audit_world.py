"""Audit worlds: a graph and its questions in one JSON file that a person can write by hand.

The blind audits of the offline reasoner (``tests/reason/audits/``) are written by people who see
neither the code nor the simulator's templates, so they cannot write Python against the graph
API. They write this instead::

    {"title": "...", "style": "action-steps", "timezone": "UTC", "now": "2025-03-02 20:00:00",
     "rooms": [{"name": "kitchen", "center": [0, 0, 0]}],
     "objects": [{"name": "knife_0", "class": "knife", "caption": "a chef's knife",
                  "attributes": {"color": "black"},
                  "placements": [{"from": "2025-03-01 07:00:00", "room": "kitchen",
                                  "on": "counter_0", "relation": "on", "position": [1, 0, 0.9]}],
                  "positions": [{"at": "...", "position": [x, y, z]}],
                  "states": [{"at": "...", "state": "on"}]}],
     "events": [{"start": "...", "end": "...", "room": "kitchen",
                 "summary": "The person picks up the knife with hand2.",
                 "objects": {"knife_0": "picked up"}, "position": [x, y, z]}],
     "questions": [{"question": "...", "modality": "node", "answer": ["knife_0"],
                    "now": "...", "note": "how the gold answer was worked out"}]}

A placement holds from its ``from`` until the next placement of the same object; it becomes a
room inclusion edge, and, with ``on``, a support (``on``) or containment (``in``) edge to that
object. ``rests_on`` (``[{"from", "until", "on", "relation"}]``) gives support edges of their
own, as a builder derives them. Times are wall clock in the world's timezone. ``dump_world`` writes a graph in the same
form, so a simulated graph can be handed to an auditor as a file to read.
"""

from __future__ import annotations

import json
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from eggraph.clock import format_wall, parse_wall
from eggraph.eval.metrics import is_unknown, score_answer
from eggraph.graph import EventGroundingGraph
from eggraph.reason.base import Modality
from eggraph.reason.memory import Memory


def load_world(path: Path) -> tuple[EventGroundingGraph, dict[str, Any]]:
    """Return the graph an audit world describes, and the world's JSON (questions included)."""
    world = json.loads(path.read_text(encoding="utf-8"))
    tz = world.get("timezone", "UTC")
    g = EventGroundingGraph(tz)

    def t(text: str) -> int:
        return parse_wall(text, tz)

    centres: dict[int, tuple[float, float, float]] = {}
    for room in world["rooms"]:
        centre = tuple(float(c) for c in room.get("center", (0.0, 0.0, 0.0)))
        bounds = room.get("bounds")
        node = g.add_room(
            room["name"],
            centre,  # type: ignore[arg-type]
            bounds=tuple(tuple(float(c) for c in b) for b in bounds) if bounds else None,  # type: ignore[arg-type]
            layer=room.get("layer", "room"),
        )
        centres[node.id] = centre  # type: ignore[assignment]
    for spec in world["objects"]:
        g.add_object(
            spec["name"], spec["class"], spec.get("caption", ""), attributes=spec.get("attributes")
        )
    for k, spec in enumerate(world["objects"]):
        obj = g.object_named(spec["name"])
        placements = spec.get("placements", [])
        for i, place in enumerate(placements):
            start = t(place["from"])
            end = t(placements[i + 1]["from"]) if i + 1 < len(placements) else None
            room = g.room_named(place["room"]).id
            g.add_spatial_edge(room, obj.id, start, end)
            if place.get("on"):
                support = g.object_named(place["on"]).id
                relation = place.get("relation", "on")
                g.add_spatial_edge(support, obj.id, start, end, relation=relation)
            position = place.get("position")
            if position is None and "positions" in spec:
                continue
            if position is None:
                x, y, z = centres[room]
                position = (x + 0.05 * (k % 10), y + 0.05 * (k // 10), z)
            obj.add_position(start, tuple(float(c) for c in position))  # type: ignore[arg-type]
        for rest in spec.get("rests_on", []):
            g.add_spatial_edge(
                g.object_named(rest["on"]).id,
                obj.id,
                t(rest["from"]),
                t(rest["until"]) if rest.get("until") else None,
                relation=rest.get("relation", "on"),
            )
        for sample in spec.get("positions", []):
            obj.add_position(t(sample["at"]), tuple(float(c) for c in sample["position"]))  # type: ignore[arg-type]
        for sample in spec.get("states", []):
            obj.add_state(t(sample["at"]), sample["state"])
    for spec in world["events"]:
        room = g.room_named(spec["room"]).id if spec.get("room") else None
        roles = {g.object_named(n).id: role for n, role in spec.get("objects", {}).items()}
        position = spec.get("position")
        if position is None and room is not None:
            position = centres[room]
        g.add_event(
            t(spec["start"]),
            t(spec["end"]),
            spec["summary"],
            room=room,
            roles=roles,
            position=tuple(float(c) for c in position) if position is not None else None,  # type: ignore[arg-type]
        )
    return g, world


def dump_world(graph: EventGroundingGraph, *, title: str, style: str) -> dict[str, Any]:
    """Return ``graph`` as an audit world without questions (rooms, objects, events)."""
    tz = graph.timezone

    def wall(ns: int) -> str:
        return format_wall(ns, tz)

    def xyz(p: Any) -> list[float]:
        return [round(float(c), 3) for c in p]

    rooms = [
        {"name": r.name, "center": xyz(r.position)}
        for r in graph.rooms.values()
        if r.layer == "room"
    ]
    objects = []
    for obj in graph.objects.values():
        stays = sorted(
            (e for e in graph.parent_edges(obj.id) if e.parent in graph.rooms),
            key=lambda e: e.start,
        )
        objects.append(
            {
                "name": obj.name,
                "class": obj.object_class,
                "caption": obj.caption,
                **({"attributes": obj.attributes} if obj.attributes else {}),
                "placements": [
                    {"from": wall(e.start), "room": graph.rooms[e.parent].name} for e in stays
                ],
                "positions": [
                    {"at": wall(s.t), "position": xyz(s.position)} for s in obj.positions
                ],
                **(
                    {
                        "rests_on": [
                            {
                                "from": wall(e.start),
                                "until": wall(e.end) if e.end is not None else None,
                                "on": graph.objects[e.parent].name,
                                "relation": e.relation,
                            }
                            for e in rests
                        ]
                    }
                    if (rests := _rests(graph, obj.id))
                    else {}
                ),
                **(
                    {"states": [{"at": wall(s.t), "state": s.state} for s in obj.states]}
                    if obj.states
                    else {}
                ),
            }
        )
    events = []
    for eid in graph.events_in_order():
        event = graph.events[eid]
        roles = {
            graph.objects[e.node].name: e.role
            for e in graph.edges_of_event(eid)
            if e.node in graph.objects
        }
        events.append(
            {
                "start": wall(event.start),
                "end": wall(event.end),
                "room": graph.rooms[event.room].name if event.room is not None else None,
                "summary": event.summary,
                "objects": roles,
                **({"position": xyz(event.position)} if event.position is not None else {}),
            }
        )
    return {
        "title": title,
        "style": style,
        "timezone": tz,
        "rooms": rooms,
        "objects": objects,
        "events": events,
    }


def _rests(graph: EventGroundingGraph, oid: int) -> list[Any]:
    """Return the support and containment edges of an object, oldest first."""
    return sorted(
        (
            e
            for e in graph.parent_edges(oid)
            if e.parent in graph.objects and e.relation in ("on", "in")
        ),
        key=lambda e: e.start,
    )


# -- scoring ------------------------------------------------------------------------------------

RIGHT = 0.5
"""A question counts as answered right when its score is at least this (text scores are graded)."""


@dataclass(frozen=True)
class AuditRow:
    """One audit question, answered and scored."""

    question: str
    modality: Modality
    gold: Any
    value: Any
    confidence: float
    score: float
    answerable: bool
    explanation: str

    @property
    def right(self) -> bool:
        """Return whether the answer is right: scored ≥ ``RIGHT``, or an honest "unknown" to a
        question the world cannot answer."""
        if not self.answerable:
            return is_unknown(self.modality, self.value, self.confidence) or self.confidence < RIGHT
        return self.score >= RIGHT


def score_world(
    path: Path, memory_factory: Callable[[EventGroundingGraph], Memory] = Memory
) -> list[AuditRow]:
    """Answer every question of the audit world at ``path`` and score it with the paper's metrics."""
    graph, world = load_world(path)
    memory = memory_factory(graph)
    rows = []
    for q in world["questions"]:
        modality = Modality.parse(q["modality"])
        answer = memory.ask(q["question"], modality, now=q.get("now", world.get("now")))
        answerable = bool(q.get("answerable", True)) and q.get("answer") is not None
        score = (
            score_answer(
                modality,
                q["answer"],
                answer.value,
                confidence=answer.confidence,
                question=q["question"],
                timezone=graph.timezone,
            ).score
            if answerable
            else 0.0
        )
        rows.append(
            AuditRow(
                q["question"],
                modality,
                q.get("answer"),
                answer.value,
                answer.confidence,
                score,
                answerable,
                answer.explanation,
            )
        )
    return rows


def calibration(rows: Sequence[AuditRow], threshold: float = 0.8) -> dict[str, float | None]:
    """Return accuracy and coverage at ``threshold`` and the AUROC of confidence for rightness.

    AUROC is the probability that a right answer carries a higher confidence than a wrong one
    (ties count half): 0.5 is a confidence that says nothing, 1.0 one that separates them.
    """
    confident = [r for r in rows if r.confidence >= threshold]
    right = [r.confidence for r in rows if r.right]
    wrong = [r.confidence for r in rows if not r.right]
    pairs = len(right) * len(wrong)
    auroc = sum((a > b) + 0.5 * (a == b) for a in right for b in wrong) / pairs if pairs else None
    return {
        "accuracy_at": sum(r.right for r in confident) / len(confident) if confident else None,
        "coverage_at": len(confident) / len(rows) if rows else None,
        "auroc": auroc,
    }

"""A tiny hand-made scene, an explicit planner, and answerers defined for the evaluation tests.

Kitchen and office; three events on one morning. The answerers are deliberately trivial and read
only the view they are given, so each strategy's effect on what the reasoner sees shows up in the
scores: ``TableAnswerer`` knows each question's answer but says "unknown" unless every evidence
node it needs is in G_Q; ``RoleAnswerer`` lists the objects with role edges in G_Q, so it fails
when the edges are withheld.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from eggraph.clock import parse_wall
from eggraph.graph import EventGroundingGraph, View
from eggraph.graph.derive import derive_room_inclusion
from eggraph.prune import Selection, TimeWindow
from eggraph.reason.base import Answer, Modality

TZ = "Europe/Helsinki"


def at(text: str) -> int:
    """Return ns for a wall-clock time of the scene."""
    return parse_wall(text, TZ)


def tiny_scene() -> EventGroundingGraph:
    """Return the scene: ids 0–1 rooms, 2–5 objects, 10–12 events."""
    g = EventGroundingGraph(TZ)
    kitchen = g.add_room("kitchen", (0.0, 0.0, 0.0), id=0)
    office = g.add_room("office", (10.0, 0.0, 0.0), id=1)
    red = g.add_object("red_mug_0", "mug", "A red ceramic mug.", id=2)
    blue = g.add_object("blue_mug_0", "mug", "A blue mug with a chipped rim.", id=3)
    kettle = g.add_object("kettle_0", "kettle", "A steel kettle.", id=4)
    laptop = g.add_object("laptop_0", "laptop", "A silver laptop.", id=5)
    for obj, xyz in ((red, (0.5, 0.2, 0.9)), (blue, (0.7, 0.1, 0.9)), (kettle, (0.2, 0.4, 0.9))):
        obj.add_position(at("2025-07-12 08:00:00"), xyz)
    laptop.add_position(at("2025-07-12 08:00:00"), (10.2, 0.3, 0.8))
    g.add_event(
        at("2025-07-12 09:00:00"),
        at("2025-07-12 09:05:00"),
        "The person makes coffee with the kettle and pours it into the red mug.",
        room=kitchen.id,
        roles={red.id: "filled with coffee", kettle.id: "boiled water"},
        position=(0.4, -0.5, 1.2),
        id=10,
    )
    red.add_position(at("2025-07-12 10:00:00"), (10.4, 0.1, 0.8))
    g.add_event(
        at("2025-07-12 10:00:00"),
        at("2025-07-12 10:10:00"),
        "The person works on the laptop and drinks from the red mug.",
        room=office.id,
        roles={laptop.id: "typed on", red.id: "drunk from"},
        position=(9.5, -0.5, 1.2),
        id=11,
    )
    g.add_event(
        at("2025-07-12 11:00:00"),
        at("2025-07-12 11:03:00"),
        "The person washes the blue mug in the sink.",
        room=kitchen.id,
        roles={blue.id: "washed"},
        position=(0.6, -0.4, 1.2),
        id=12,
    )
    derive_room_inclusion(g)
    return g


@dataclass(frozen=True)
class TablePlanner:
    """A planner with one explicit selection per question (and ``default`` for the others)."""

    selections: dict[str, Selection] = field(default_factory=dict)
    default: Selection = field(default_factory=Selection)

    def stage1(
        self, question: str, graph: EventGroundingGraph, now: int
    ) -> tuple[TimeWindow | None, frozenset[int] | None]:
        """Return the question's T_Q and L_Q."""
        chosen = self.selections.get(question, self.default)
        return chosen.time, chosen.rooms

    def stage2(
        self, question: str, graph: EventGroundingGraph, view: View, now: int
    ) -> tuple[frozenset[int], frozenset[int]]:
        """Return the question's O_Q and E_Q."""
        chosen = self.selections.get(question, self.default)
        return chosen.objects, chosen.events


@dataclass(frozen=True)
class TableAnswerer:
    """Knows each question's (value, needed node ids); unknown when a needed node is pruned away."""

    answers: dict[str, tuple[Any, tuple[int, ...]]]

    def answer(self, question: str, modality: Modality, view: View, now: int) -> Answer:
        """Return the known value when G_Q holds its evidence, else "unknown"."""
        value, needed = self.answers[question]
        if not all(n in view.spatial or n in view.events for n in needed):
            return Answer.unknown(modality, "evidence pruned away")
        return Answer(value, modality, 1.0, needed, "from the table")


@dataclass(frozen=True)
class RoleAnswerer:
    """Answers node questions with the objects that have a role edge in G_Q."""

    def answer(self, question: str, modality: Modality, view: View, now: int) -> Answer:
        """Return the sorted names of the objects linked to an event by a role edge."""
        graph = view.graph
        names = sorted(
            {graph.objects[e.node].name for e in view.event_edge_list() if e.kind == "role"}
        )
        return Answer(names, modality, 1.0, (), "objects with role edges")

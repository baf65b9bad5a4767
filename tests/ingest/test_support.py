"""Support edges: what each object rests on or in, from roles and from geometry (where = place + room)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest
from test_records import T0, S, mug, record, write

from eggraph.formats import load, save
from eggraph.graph import EventGroundingGraph
from eggraph.ingest import build_graph
from eggraph.ingest.scoring import score_build
from eggraph.ingest.support import place_from_roles, place_kind

sim = pytest.importorskip("eggraph.sim")


def fixture(cls: str, position: list[float], start: int, role: str = "") -> dict[str, Any]:
    return {
        "object_class": cls,
        "description": role,
        "first_position": position,
        "last_position": position,
        "first_timestamp": start,
        "last_timestamp": start + 20 * S,
    }


def supports(graph: EventGroundingGraph, name: str) -> list[tuple[str, str, int, int | None]]:
    obj = graph.object_named(name)
    return [
        (graph.objects[e.parent].name, e.relation, e.start, e.end)
        for e in graph.parent_edges(obj.id)
        if e.parent in graph.objects
    ]


def test_an_object_on_a_table_top_rests_on_it_until_it_is_seen_elsewhere(tmp_path: Path) -> None:
    t1, t2 = T0, T0 + 3600 * S
    table = fixture("table", [3.0, 2.0, 0.375], t1)
    write(
        tmp_path,
        [
            record(
                1, t1, "office", {"t": table, "red_mug_0": mug([1, 1, 1.0], [3.4, 2.2, 0.8], t1)}
            ),
            record(2, t2, "office", {"red_mug_0": mug([3.4, 2.2, 0.8], [1, 1, 1.0], t2)}),
        ],
    )
    graph = build_graph(tmp_path, progress=False).graph
    # On the table from the end of event 1 until just before the frame that shows it in hand.
    assert supports(graph, "red_mug_0") == [("t", "on", t1 + 20 * S, t2 + 20 * S - 1)]
    assert graph.room_of_object_at(graph.object_named("red_mug_0").id, t2) is not None


def test_a_role_puts_an_object_on_a_place_of_its_event_and_a_held_one_on_nothing(
    tmp_path: Path,
) -> None:
    t1 = T0
    carried = {**mug([5, 5, 1.0], [5, 5, 1.0], t1), "description": "left on the table"}
    write(
        tmp_path,
        [record(1, t1, "office", {"t": fixture("table", [1.0, 1.0, 0.375], t1), "m": carried})],
    )
    graph = build_graph(tmp_path, progress=False).graph
    assert supports(graph, "m") == [("t", "on", t1 + 20 * S, None)]


def test_roles_name_the_place_or_the_thing_it_holds() -> None:
    graph = EventGroundingGraph()
    fridge = graph.add_object("fridge_0", "fridge")
    desk = graph.add_object("desk_0", "desk")
    milk = graph.add_object("milk_0", "milk")
    laptop = graph.add_object("laptop_0", "laptop")
    assert place_from_roles(milk, {milk.id: "placed in the fridge", fridge.id: ""}, graph) == (
        fridge,
        "in",
    )
    held = {laptop.id: "opened and typed on", desk.id: "the laptop sits on it"}
    assert place_from_roles(laptop, held, graph) == (desk, "on")
    assert place_from_roles(laptop, {laptop.id: "talked on the phone", desk.id: ""}, graph) is None
    assert (place_kind("table"), place_kind("shelf"), place_kind("fridge"), place_kind("mug")) == (
        "surface",
        "rack",
        "container",
        None,
    )


def test_support_edges_survive_append_and_both_formats(tmp_path: Path) -> None:
    t1, t2 = T0, T0 + 3600 * S
    one = record(
        1,
        t1,
        "office",
        {"t": fixture("desk", [3, 2, 0.375], t1), "m": mug([1, 1, 1], [3, 2, 0.8], t1)},
    )
    write(tmp_path, [one])
    graph = build_graph(tmp_path, progress=False).graph
    save(graph, tmp_path / "g.json")
    graph = load(tmp_path / "g.json")
    write(tmp_path, [one, record(2, t2, "office", {"m": mug([3, 2, 0.8], [9, 9, 1], t2)})])
    graph = build_graph(tmp_path, graph=graph, progress=False).graph
    expected = [("t", "on", t1 + 20 * S, t2 + 20 * S - 1)]
    assert supports(graph, "m") == expected
    save(graph, tmp_path / "g.ref.json", format="reference")
    back = load(tmp_path / "g.ref.json", timezone=graph.timezone)
    # The reference stamps wall-clock seconds.
    assert [(p, r, s // S, e // S) for p, r, s, e in supports(back, "m") if e] == [
        (p, r, s // S, e // S) for p, r, s, e in expected if e
    ]


def test_simulated_supports_are_scored_against_the_truth_log(tmp_path: Path) -> None:
    root = tmp_path / "records"
    sim.simulate(root, seed=1, days=2, render=False, progress=False, questions=0)
    truth = sim.load_truth(root)
    assert truth.supports and all(s["relation"] == "on" for s in truth.supports.values())
    score = score_build(build_graph(root, progress=False), root)
    assert score.support_stated > 10 and score.support_precision >= 0.95
    # Counters and shelves are never an event's object, so the graph cannot name them.
    reachable = score.support_true - score.support_unseen
    assert score.support_recall * score.support_true >= 0.85 * reachable

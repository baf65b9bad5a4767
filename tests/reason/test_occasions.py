"""Matching and counting occasions of an activity whose summaries name its object differently.

A small hand-built day: three phone calls worded three ways (the lexicon's "talk on the phone"
must match "talks on the black smartphone"), three coffees in two mugs, and three washes of
two mugs, so that counting occasions and counting objects give different numbers. The
questions count the occasions of a plural activity noun ("phone calls", "coffees", "mug
washes") and, for contrast, the objects of a plural object noun ("mugs").
"""

from __future__ import annotations

import pytest

from eggraph.graph import EventGroundingGraph
from eggraph.reason.memory import Memory

from .conftest import TZ, t

NOW = "2025-07-15 12:00:00"
DAY = "2025-07-14"


def build_phone_graph() -> EventGroundingGraph:
    """Return the day described in the module docstring (Monday 2025-07-14)."""
    g = EventGroundingGraph(TZ)
    office = g.add_room("office", (0.0, 0.0, 0.0), bounds=((-3.0, -3.0, 0.0), (3.0, 3.0, 3.0)))
    spot = (0.5, 0.5, 0.8)

    def obj(name: str, cls: str, caption: str) -> int:
        node = g.add_object(name, cls, caption)
        g.add_spatial_edge(office.id, node.id, t(f"{DAY} 08:00"), None)
        g.objects[node.id].add_position(t(f"{DAY} 08:00"), spot)
        return node.id

    phone = obj("black_phone_0", "phone", "a black smartphone with a glass screen")
    red = obj("red_mug_0", "mug", "a red ceramic mug")
    blue = obj("blue_mug_0", "mug", "a blue ceramic mug")
    machine = obj("coffee_machine_0", "coffee machine", "a black espresso machine")
    sink = obj("sink_0", "sink", "a steel sink")

    def event(start: str, end: str, summary: str, roles: dict[int, str]) -> None:
        g.add_event(
            t(f"{DAY} {start}"),
            t(f"{DAY} {end}"),
            summary,
            room=office.id,
            roles=roles,
            position=spot,
        )

    event(
        "09:00",
        "09:10",
        "The person answers the glass phone and has a conversation.",
        {phone: "answered and put down afterwards"},
    )
    event("10:00", "10:05", "Someone takes a phone call on the phone.", {phone: "used for a call"})
    event(
        "11:00",
        "11:20",
        "The person talks on the black smartphone in the office.",
        {phone: "the person talks on it"},
    )
    event(
        "08:30",
        "08:35",
        "The person brews coffee into the red mug.",
        {machine: "brews the coffee", red: "filled with coffee"},
    )
    event(
        "13:00",
        "13:05",
        "The person brews coffee into the blue mug.",
        {machine: "brews the coffee", blue: "filled with coffee"},
    )
    event(
        "16:00",
        "16:05",
        "The person brews coffee into the red mug.",
        {machine: "brews the coffee", red: "filled with coffee"},
    )
    event("14:00", "14:05", "The person washes the red mug in the sink.", {red: "washed", sink: ""})
    event("17:00", "17:05", "The person washes the red mug in the sink.", {red: "washed", sink: ""})
    event(
        "15:00", "15:05", "The person washes the blue mug in the sink.", {blue: "washed", sink: ""}
    )
    return g


@pytest.fixture(scope="module")
def memory() -> Memory:
    """Return a memory over the phone graph."""
    return Memory(build_phone_graph())


CALLS_S = (10 + 5 + 20) * 60.0


@pytest.mark.parametrize(
    "question",
    [
        "For how long was the person taking a phone call yesterday?",
        "How long did the person talk on the phone yesterday?",
        "How much time did I spend on phone calls yesterday?",
        "How long was I on the phone yesterday?",
    ],
)
def test_every_call_counts_whatever_the_phone_is_called(memory: Memory, question: str) -> None:
    answer = memory.ask(question, now=NOW)
    assert answer.value == pytest.approx(CALLS_S), answer.explanation


@pytest.mark.parametrize(
    ("question", "gold"),
    [
        ("How many phone calls were there yesterday?", 3),
        ("How many phone calls did the person take yesterday?", 3),
        ("How many times did the person talk on the phone yesterday?", 3),
        ("How many coffees did I brew yesterday?", 3),
        ("How many mug washes were there yesterday?", 3),
    ],
)
def test_a_plural_activity_noun_counts_occasions(memory: Memory, question: str, gold: int) -> None:
    answer = memory.ask(question, now=NOW)
    assert str(answer.value) == str(gold), answer.explanation


@pytest.mark.parametrize(
    ("question", "gold"),
    [
        ("How many mugs did I wash yesterday?", 2),
        ("How many phones did the person talk on yesterday?", 1),
        ("How many mugs were filled with coffee yesterday?", 2),
    ],
)
def test_a_plural_object_noun_counts_objects(memory: Memory, question: str, gold: int) -> None:
    answer = memory.ask(question, now=NOW)
    assert str(answer.value) == str(gold), answer.explanation

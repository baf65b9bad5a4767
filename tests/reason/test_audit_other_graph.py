"""An audit on a graph from another kind of source: terse action sequences and captioner text.

The office graph of ``conftest`` has full-sentence summaries. Many real memories are built
from action recognisers and captioners instead: "open fridge", "take milk from fridge", short
roles ("opened"), captions such as "a tall silver refrigerator", states from a device log.
This weekend at home (UTC; Saturday 2025-03-01 and Sunday 2025-03-02; now Sunday 20:00) was
written by hand, and the gold answers worked out from it before the reasoner was run. The
first run's score is kept in ``FIRST_RUN``; questions that still fail after general fixes
stay as strict xfails with their reason.
"""

from __future__ import annotations

from typing import Any

import pytest

from eggraph.clock import parse_wall
from eggraph.eval.metrics import score_answer
from eggraph.graph import EventGroundingGraph
from eggraph.reason.base import Modality
from eggraph.reason.memory import Memory

TZ = "UTC"
NOW = "2025-03-02 20:00:00"
KITCHEN, LIVING, BEDROOM = (1.0, 0.5, 0.9), (10.5, 0.2, 0.5), (20.0, 0.0, 0.5)


def _t(text: str) -> int:
    """Return ns for "Sat HH:MM" or "Sun HH:MM"."""
    day, clock = text.split()
    return parse_wall(f"2025-03-0{1 if day == 'Sat' else 2} {clock}:00", TZ)


def build_home_graph() -> EventGroundingGraph:
    """Return the weekend described in the module docstring."""
    g = EventGroundingGraph(TZ)
    kitchen = g.add_room("kitchen", (0.0, 0.0, 0.0), bounds=((-4, -4, 0), (4, 4, 3)))
    living = g.add_room("living room", (10.0, 0.0, 0.0), bounds=((6, -4, 0), (14, 4, 3)))
    bedroom = g.add_room("bedroom", (20.0, 0.0, 0.0), bounds=((16, -4, 0), (24, 4, 3)))
    spot = {kitchen.id: KITCHEN, living.id: LIVING, bedroom.id: BEDROOM}

    def obj(name: str, cls: str, caption: str, stays: list[tuple[int, str, str | None]]) -> int:
        node = g.add_object(name, cls, caption)
        for k, (room, start, end) in enumerate(stays):
            g.add_spatial_edge(room, node.id, _t(start), _t(end) if end else None)
            x, y, z = spot[room]
            g.objects[node.id].add_position(_t(start), (x + 0.1 * k, y, z))
        return node.id

    cup = obj(
        "cup_0",
        "cup",
        "a white cup",
        [(kitchen.id, "Sat 07:00", "Sun 19:00"), (living.id, "Sun 19:00", None)],
    )
    fridge = obj(
        "fridge_0", "fridge", "a tall silver refrigerator", [(kitchen.id, "Sat 07:00", None)]
    )
    milk = obj("milk_0", "milk carton", "a carton of milk", [(kitchen.id, "Sat 07:00", None)])
    pan = obj("pan_0", "pan", "a black frying pan", [(kitchen.id, "Sat 07:00", None)])
    eggs = obj("egg_box_0", "egg box", "a cardboard box of eggs", [(kitchen.id, "Sat 07:00", None)])
    tv = obj("tv_0", "tv", "a flat screen television", [(living.id, "Sat 07:00", None)])
    remote = obj("remote_0", "remote control", "a black remote", [(living.id, "Sat 07:00", None)])
    sofa = obj("sofa_0", "sofa", "a grey fabric couch", [(living.id, "Sat 07:00", None)])
    book = obj(
        "book_0",
        "book",
        "a paperback novel with a blue cover",
        [(bedroom.id, "Sat 07:00", "Sun 14:00"), (living.id, "Sun 14:00", None)],
    )
    for when, state in (
        ("Sat 07:00", "off"),
        ("Sat 20:01", "on"),
        ("Sat 22:30", "off"),
        ("Sun 19:05", "on"),
    ):
        g.objects[tv].add_state(_t(when), state)
    for when, state in (
        ("Sat 07:00", "closed"),
        ("Sat 07:30", "open"),
        ("Sat 07:34", "closed"),
        ("Sun 09:00", "open"),
        ("Sun 09:02", "closed"),
    ):
        g.objects[fridge].add_state(_t(when), state)

    def event(start: str, end: str, summary: str, room: int, roles: dict[int, str]) -> None:
        g.add_event(_t(start), _t(end), summary, room=room, roles=roles, position=spot[room])

    event("Sat 07:30", "Sat 07:31", "open fridge", kitchen.id, {fridge: "opened"})
    event(
        "Sat 07:31",
        "Sat 07:32",
        "take milk from fridge",
        kitchen.id,
        {milk: "taken out", fridge: "source"},
    )
    event(
        "Sat 07:32",
        "Sat 07:34",
        "pour milk into cup",
        kitchen.id,
        {milk: "poured", cup: "receives milk"},
    )
    event("Sat 07:34", "Sat 07:35", "close fridge", kitchen.id, {fridge: "closed"})
    event(
        "Sat 12:00",
        "Sat 12:20",
        "fry eggs in pan",
        kitchen.id,
        {pan: "used for frying", eggs: "eggs taken from it"},
    )
    event("Sat 20:00", "Sat 20:01", "pick up remote", living.id, {remote: "picked up"})
    event("Sat 20:01", "Sat 20:02", "turn on tv", living.id, {tv: "switched on", remote: "used"})
    event("Sat 20:05", "Sat 22:30", "watch tv on sofa", living.id, {tv: "watched", sofa: "sat on"})
    event("Sun 09:00", "Sun 09:01", "open fridge", kitchen.id, {fridge: "opened"})
    event("Sun 09:01", "Sun 09:02", "take egg box", kitchen.id, {eggs: "taken"})
    event(
        "Sun 09:05",
        "Sun 09:25",
        "fry eggs in pan",
        kitchen.id,
        {pan: "used for frying", eggs: "eggs taken from it"},
    )
    event(
        "Sun 14:00",
        "Sun 14:02",
        "bring book from bedroom to living room",
        living.id,
        {book: "carried"},
    )
    event("Sun 14:05", "Sun 15:35", "read book on sofa", living.id, {book: "read", sofa: "sat on"})
    event("Sun 19:00", "Sun 19:01", "carry cup to living room", living.id, {cup: "carried"})
    event(
        "Sun 19:05",
        "Sun 19:06",
        "turn on tv with remote",
        living.id,
        {tv: "switched on", remote: "pressed"},
    )
    return g


B, T, N = Modality.BINARY, Modality.TEXT, Modality.NODE
P, IV, D, X = Modality.TIME_POINT, Modality.TIME_INTERVAL, Modality.DURATION, Modality.POSITION

CASES: list[tuple[str, Modality, Any]] = [
    # (question, modality expected, gold)
    ("Where is the cup now?", T, "living room"),
    ("cup?", T, "living room"),
    ("Is the telly on?", B, True),
    ("How many times was the fridge opened?", T, "2"),
    ("When did I last open the refrigerator?", P, "2025-03-02 09:00:00"),
    ("What did I pour the milk into?", N, ["cup_0"]),
    ("What was taken out of the fridge?", N, ["milk_0"]),
    ("How long did I watch television yesterday?", D, 8700.0),
    ("How long was the tv on yesterday?", D, 8940.0),
    ("Did I cook breakfast today?", B, True),
    ("When did I fry eggs this morning?", P, "2025-03-02 09:05:00"),
    ("Which room did I read in?", T, "living room"),
    ("Where did the book come from?", T, "bedroom"),
    ("What was I doing at 21:00 yesterday?", T, "watch tv on sofa"),
    ("Which piece of furniture did I sit on?", N, ["sofa_0"]),
    ("How many times did I use the pan?", T, "2"),
    ("Duration of the reading?", D, 5400.0),
    ("Period during which I read the book?", IV, ["2025-03-02 14:05:00", "2025-03-02 15:35:00"]),
    ("At what position is the sofa?", X, list(LIVING)),
    ("Where exactly was the remote picked up?", X, list(LIVING)),
    ("Was the fridge left open?", B, False),
    ("What did I do right before turning on the TV on Saturday?", T, "pick up remote"),
    ("Which appliance did I switch on yesterday?", N, ["tv_0"]),
    ("When did the cup get moved to the living room?", P, "2025-03-02 19:00:00"),
    (
        "Things in the kitchen right now?",
        N,
        ["egg_box_0", "fridge_0", "milk_0", "pan_0"],
    ),
    ("How many objects are in the living room?", T, "5"),
    ("What colour is the couch?", T, "grey"),
    ("Was the TV off at 21:00 on Saturday?", B, False),
    ("How long ago did I close the fridge?", D, 39480.0),
]

XFAIL: dict[str, str] = {}
"""Questions that still fail after the general fixes, with the reason (strict xfails)."""

FIRST_RUN: dict[str, tuple[int, int]] = {
    "binary": (4, 4),
    "text": (9, 10),
    "node": (2, 5),
    "time_point": (3, 3),
    "time_interval": (0, 1),
    "duration": (3, 4),
    "position": (2, 2),
}
"""Right answers per modality on the first run (23/29), after the fixes prompted by the office
graph's audit and before any prompted by this graph."""


@pytest.fixture(scope="module")
def memory() -> Memory:
    """One memory of the weekend (its index is built once)."""
    return Memory(build_home_graph())


def _score(memory: Memory, question: str, expected: Modality, gold: Any) -> float:
    answer = memory.ask(question, now=NOW)
    assert answer.modality is expected, f"{question!r}: modality {answer.modality} != {expected}"
    return score_answer(
        expected, gold, answer.value, confidence=answer.confidence, question=question, timezone=TZ
    ).score


@pytest.mark.parametrize(
    ("question", "expected", "gold"),
    [
        pytest.param(
            *case,
            id=case[0][:60],
            marks=[pytest.mark.xfail(reason=XFAIL[case[0]], strict=True)]
            if case[0] in XFAIL
            else [],
        )
        for case in CASES
    ],
)
def test_home_question_is_answered_correctly(
    memory: Memory, question: str, expected: Modality, gold: Any
) -> None:
    """Every question over the action-sequence graph gets its gold answer."""
    assert _score(memory, question, expected, gold) >= 0.99


def test_first_run_record_matches_the_set() -> None:
    """The recorded first-run score counts exactly the questions of each modality."""
    for modality in Modality:
        assert FIRST_RUN[modality.value][1] == sum(c[1] is modality for c in CASES)

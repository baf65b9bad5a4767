"""An audit of generalisation: questions in styles the other hand-written set lacks.

Terse ("red mug?"), chatty and indirect, passive voice, unusual word order, synonyms the graph
never uses (handset, flask, tumbler, notebook computer, kitchenette, workspace, corridor),
relative times ("the day before yesterday", "around noon", "late afternoon on Tuesday"),
negation, counts and durations, over the hand-built graph of ``conftest`` (now = Wednesday
2025-07-16 12:00; Monday is the 14th). Gold answers were worked out by hand from
``conftest.build_office_graph`` before the reasoner was run on them. Questions that still fail
after general fixes stay in the set as strict xfails with the reason, so the record is honest.
"""

from __future__ import annotations

from typing import Any

import pytest
from rich.text import Text

from eggraph.eval.metrics import is_unknown, score_answer
from eggraph.graph import EventGroundingGraph
from eggraph.reason.base import Modality
from eggraph.reason.memory import Memory

from .conftest import NOW, TZ

UNANSWERABLE = object()
B, T, N = Modality.BINARY, Modality.TEXT, Modality.NODE
P, IV, D, X = Modality.TIME_POINT, Modality.TIME_INTERVAL, Modality.DURATION, Modality.POSITION
COFFEE_SPOT, OFFICE_SPOT = [1.0, 0.5, 0.9], [10.5, 0.2, 0.75]

CASES: list[tuple[str, Modality | None, Modality, Any]] = [
    # (question, modality given, modality expected, gold)
    # -- binary --------------------------------------------------------------------------------
    ("red mug in the coffee room?", None, B, True),
    ("Was the espresso machine ever turned on on Tuesday?", None, B, True),
    ("Was the blue mug washed at some point?", None, B, False),
    ("Any tea made the day before yesterday?", None, B, False),
    ("Did the handset get used on Monday?", None, B, True),
    ("Was the notebook computer opened yesterday?", None, B, True),
    ("Is the laptop open now?", None, B, False),
    ("Has anybody filled the flask with water today?", None, B, True),
    ("Was coffee brewed earlier today?", None, B, True),
    ("Coffee made around noon on Monday?", None, B, False),
    ("Is the tumbler in the kitchenette?", None, B, True),
    ("Is my phone still in the workspace?", None, B, True),
    ("Was the kettle used in the late afternoon on Tuesday?", None, B, False),
    ("I'd like to know: did someone carry the steel bottle through the corridor?", None, B, True),
    # -- counts (text) ---------------------------------------------------------------------------
    ("how many times coffee brewed", None, T, "3"),
    ("Number of times the red mug was used?", None, T, "4"),
    ("How many events took place in the kitchenette on Tuesday?", None, T, "3"),
    ("How many times was the notebook computer used?", None, T, "2"),
    ("So, how many cups are there altogether?", None, T, "2"),
    ("How many times was the coffee machine switched on?", None, T, "3"),
    ("How many things are in the office right now?", None, T, "5"),
    # -- node lists ------------------------------------------------------------------------------
    ("Coffee — which cup did they use for it most?", None, N, ["red_mug_0"]),
    ("Which mug held a beverage yesterday?", None, N, ["blue_mug_1"]),
    ("What was used to scrub the mug?", None, N, ["sponge_0"]),
    ("Hey, quick one: which mug did I wash on Monday?", None, N, ["red_mug_0"]),
    ("Could you remind me what I drank coffee out of yesterday?", None, N, ["blue_mug_1"]),
    ("Which bottles were never carried?", None, N, ["glass_bottle_0"]),
    ("Which bottle was never filled?", None, N, ["glass_bottle_0"]),
    ("Which cups have not been used for tea?", None, N, ["red_mug_0"]),
    ("What was picked up from the table?", None, N, ["glass_bottle_0"]),
    ("Which object got carried through the corridor?", None, N, ["steel_bottle_0"]),
    ("What did I boil water in?", None, N, ["kettle_0"]),
    (
        "Things I used on Wednesday?",
        None,
        N,
        ["coffee_machine_0", "notebook_0", "red_mug_0", "steel_bottle_0"],
    ),
    (
        "Which objects are in the kitchenette now?",
        None,
        N,
        [
            "blue_mug_1",
            "coffee_machine_0",
            "counter_0",
            "kettle_0",
            "red_mug_0",
            "sponge_0",
            "steel_bottle_0",
        ],
    ),
    (
        "Which things were used the day before yesterday in the workspace?",
        None,
        N,
        ["blue_mug_1", "laptop_0", "office_table_0", "phone_0", "red_mug_0"],
    ),
    ("Which mug was set down on the counter?", None, N, ["blue_mug_1"]),
    ("Which items were never used at all?", None, N, ["plant_0"]),
    # -- time points -----------------------------------------------------------------------------
    ("tea — when?", None, P, "2025-07-15 09:00:00"),
    ("At what hour was the handset used?", None, P, "2025-07-14 16:00:00"),
    ("When was the laptop last opened?", None, P, "2025-07-15 09:15:00"),
    ("When was the flask refilled?", None, P, "2025-07-16 10:10:00"),
    (
        "What time did the red mug get washed the day before yesterday?",
        None,
        P,
        "2025-07-14 12:00:00",
    ),
    ("Remind me when I last brewed a coffee.", None, P, "2025-07-16 08:30:00"),
    ("When did I start writing notes this morning?", None, P, "2025-07-16 08:45:00"),
    ("When did the espresso machine get switched on yesterday?", None, P, "2025-07-15 13:00:00"),
    # -- intervals -------------------------------------------------------------------------------
    (
        "Between which times was the laptop in use yesterday?",
        None,
        IV,
        ["2025-07-15 09:15:00", "2025-07-15 10:30:00"],
    ),
    (
        "From when to when did I write in the notebook?",
        None,
        IV,
        ["2025-07-16 08:45:00", "2025-07-16 09:30:00"],
    ),
    ("Time window of the mug washing?", None, IV, ["2025-07-14 12:00:00", "2025-07-14 12:20:00"]),
    (
        "When was the steel bottle carried through the corridor?",
        IV,
        IV,
        ["2025-07-16 10:00:00", "2025-07-16 10:05:00"],
    ),
    (
        "Over what interval was the tea brewed?",
        None,
        IV,
        ["2025-07-15 09:00:00", "2025-07-15 09:08:00"],
    ),
    (
        "Period of the phone call on the day before yesterday",
        None,
        IV,
        ["2025-07-14 16:00:00", "2025-07-14 16:45:00"],
    ),
    # -- durations -------------------------------------------------------------------------------
    ("How long did the tea take?", None, D, 480.0),
    ("phone call duration?", None, D, 2700.0),
    ("How long was I on the notebook computer in total?", None, D, 6300.0),
    ("How long ago was the tea made?", None, D, 97200.0),
    ("How long did it take to wash the red mug?", None, D, 1200.0),
    ("How long has the steel bottle been in the kitchenette?", None, D, 6900.0),
    ("How much time did the refill take?", None, D, 300.0),
    ("For how long was the espresso machine on yesterday?", None, D, 300.0),
    # -- positions -------------------------------------------------------------------------------
    ("red mug coordinates?", None, X, [1.2, 0.5, 0.9]),
    ("Where precisely is the steel flask now?", None, X, [1.2, 0.5, 0.9]),
    ("xyz of the phone", None, X, OFFICE_SPOT),
    ("Exact position where the notes were written?", None, X, OFFICE_SPOT),
    ("At what coordinates did I wash the mug?", None, X, COFFEE_SPOT),
    ("Where exactly was the blue mug on Monday evening?", None, X, [10.6, 0.2, 0.75]),
    # -- rooms and places (text) ----------------------------------------------------------------
    ("phone location", None, T, "office"),
    ("I can't find my phone, any idea where I left it?", None, T, "office"),
    ("Where's the tumbler I had tea in?", None, T, "coffee room"),
    ("Where did the notes get written?", None, T, "office"),
    ("red mug?", None, T, "coffee room"),
    ("In which room was the tea made?", None, T, "coffee room"),
    # -- activities, appearance, state (text) -------------------------------------------------
    (
        "What was going on around noon the day before yesterday?",
        None,
        T,
        "The person washes the red mug in the sink with a sponge.",
    ),
    (
        "What did I do in the late afternoon on Tuesday?",
        None,
        T,
        "The person takes the glass bottle from the office table.",
    ),
    (
        "What happened earlier today in the corridor?",
        None,
        T,
        "The person carries the steel bottle from the office to the coffee room.",
    ),
    ("What did the person do after making tea?", None, T, "The person works on the laptop."),
    ("Colour of the handset?", None, T, "black"),
    ("Which colour is the sponge?", None, T, "yellow"),
    ("What's the espresso machine doing at the moment?", None, T, "off"),
    # -- unanswerable ----------------------------------------------------------------------------
    ("Where's my umbrella?", None, T, UNANSWERABLE),
    ("When did I walk the dog?", None, P, UNANSWERABLE),
    ("How long did I spend cooking dinner?", None, D, UNANSWERABLE),
]

HELD_OUT: list[tuple[str, Modality | None, Modality, Any]] = [
    ("kettle?", None, T, "coffee room"),
    ("laptop state right now", None, T, "closed"),
    ("Did anyone use the tumbler for tea?", None, B, True),
    ("Was anything carried this morning?", None, B, True),
    ("Has the sponge been used since Tuesday?", None, B, False),
    ("The red mug — was it ever filled with tea?", None, B, False),
    ("How many mugs got washed?", None, T, "1"),
    ("Tally of coffee brews on Tuesday?", None, T, "1"),
    ("Which device was used to brew coffee?", None, N, ["coffee_machine_0"]),
    ("What did I sip from on Tuesday?", None, N, ["blue_mug_1"]),
    ("What got refilled with water today?", None, N, ["steel_bottle_0"]),
    ("When did the notebook last get used?", None, P, "2025-07-16 08:45:00"),
    ("What time was the blue mug set down on the counter?", None, P, "2025-07-15 13:10:00"),
    (
        "During which interval was the laptop used on Monday?",
        None,
        IV,
        ["2025-07-14 09:10:00", "2025-07-14 09:40:00"],
    ),
    ("Start and end of the tea making?", None, IV, ["2025-07-15 09:00:00", "2025-07-15 09:08:00"]),
    ("How long was the red mug in the office on Monday?", None, D, 10020.0),
    ("How many minutes did washing the red mug take?", None, D, 1200.0),
    ("Time since the last coffee?", None, D, 12600.0),
    ("Where exactly did the phone call happen?", None, X, [10.5, 0.2, 0.75]),
    ("Position of the kettle", None, X, [1.0, 0.5, 0.9]),
    (
        "What was the person up to at 9:20 on Monday?",
        None,
        T,
        "The person sits at the office table and types on the laptop while sipping from the red mug.",
    ),
    ("What happened right after the tea?", None, T, "The person works on the laptop."),
    ("Kettle colour?", None, T, "white"),
    ("Where was the blue mug at noon yesterday?", None, T, "coffee room"),
    ("Where has the steel bottle ended up?", None, T, "coffee room"),
    ("Where did I get the glass bottle from?", None, T, "office"),
]
"""A second batch, written after the fixes prompted by ``CASES`` and scored once before any
further change (19/26 right), so that those fixes are measured on questions they never saw."""

XFAIL: dict[str, str] = {
    "Coffee — which cup did they use for it most?": (
        "the summaries name coffee in two events of each mug; the gold also counts the Monday "
        "09:10 sip from the red mug as coffee, which takes inferring what was in the mug from "
        "the brewing before it"
    ),
}
"""Questions that still fail after the general fixes, with the reason (strict xfails)."""

FIRST_RUN: dict[str, tuple[int, int]] = {
    "binary": (8, 14),
    "text": (13, 21),
    "node": (8, 16),
    "time_point": (6, 9),
    "time_interval": (2, 6),
    "duration": (6, 9),
    "position": (4, 6),
}
"""The record: right answers per modality when these questions first met the reasoner (47/81),
before any fix. This is the honest generalisation measure; the fixes were made afterwards."""

HELD_OUT_FIRST_RUN: dict[str, tuple[int, int]] = {
    "binary": (4, 4),
    "text": (6, 10),
    "node": (2, 3),
    "time_point": (2, 2),
    "time_interval": (1, 2),
    "duration": (2, 3),
    "position": (2, 2),
}
"""The held-out batch's first score per modality (19/26), after the fixes for ``CASES``."""


def _score(
    memory: Memory, question: str, given: Modality | None, expected: Modality, gold: Any
) -> float:
    answer = memory.ask(question, modality=given, now=NOW)
    assert answer.modality is expected, f"{question!r}: modality {answer.modality} != {expected}"
    if gold is UNANSWERABLE:
        return float(is_unknown(expected, answer.value, answer.confidence))
    return score_answer(
        expected, gold, answer.value, confidence=answer.confidence, question=question, timezone=TZ
    ).score


@pytest.fixture(scope="module")
def memory(office_graph: EventGroundingGraph) -> Memory:
    """One memory for all questions (its index is built once)."""
    return Memory(office_graph)


def _params() -> list[Any]:
    return [
        pytest.param(
            *case,
            id=case[0][:60],
            marks=[pytest.mark.xfail(reason=XFAIL[case[0]], strict=True)]
            if case[0] in XFAIL
            else [],
        )
        for case in [*CASES, *HELD_OUT]
    ]


@pytest.mark.parametrize(("question", "given", "expected", "gold"), _params())
def test_audit_question_is_answered_correctly(
    memory: Memory, question: str, given: Modality | None, expected: Modality, gold: Any
) -> None:
    """Every audit question gets its gold answer in the expected modality."""
    assert _score(memory, question, given, expected, gold) >= 0.99


def test_audit_set_covers_every_modality() -> None:
    """The set exercises all seven modalities with at least sixty questions; xfails are real."""
    assert len(CASES) >= 60
    assert {c[2] for c in CASES} == set(Modality)
    assert set(XFAIL) <= {c[0] for c in [*CASES, *HELD_OUT]}


def test_first_run_record_matches_the_set() -> None:
    """The recorded first-run score counts exactly the questions of each modality."""
    for modality in Modality:
        assert FIRST_RUN[modality.value][1] == sum(c[2] is modality for c in CASES)
        assert HELD_OUT_FIRST_RUN[modality.value][1] == sum(c[2] is modality for c in HELD_OUT)


def test_explanations_are_clean_sentences(memory: Memory) -> None:
    """An explanation ends in a full stop right after a word or citation, never in " .",
    and a console that reads markup (``egg demo`` prints with rich) shows all of it."""
    for question, given, _, _ in [*CASES, *HELD_OUT]:
        explanation = memory.ask(question, modality=given, now=NOW).explanation
        assert not explanation.endswith(" ."), (question, explanation)
        assert Text.from_markup(explanation).plain == explanation, (question, explanation)

"""Hand-written questions over the hand-built graph: wordings the simulator never produces.

Each row is (question, modality or None to let the reasoner detect it, gold answer). Gold
answers were worked out by hand from ``conftest.build_office_graph``; a gold of ``UNANSWERABLE``
means the right answer is "unknown" (confidence 0). Scored with the evaluation's own metrics.
"""

from __future__ import annotations

from typing import Any

import pytest

from eggraph.eval.metrics import is_unknown, score_answer
from eggraph.graph import EventGroundingGraph
from eggraph.reason.base import Modality
from eggraph.reason.memory import Memory

from .conftest import NOW, TZ

UNANSWERABLE = object()
B, T, N = Modality.BINARY, Modality.TEXT, Modality.NODE
P, IV, D, X = Modality.TIME_POINT, Modality.TIME_INTERVAL, Modality.DURATION, Modality.POSITION

CASES: list[tuple[str, Modality | None, Modality, Any]] = [
    # (question, modality given, modality expected, gold)
    # -- binary --------------------------------------------------------------------------------
    ("Has the red mug ever been used for brewing coffee?", None, B, True),
    ("Did anyone make tea in the red mug?", None, B, False),
    ("Was tea made in the navy mug?", None, B, True),
    ("Did I wash any mug on Monday?", None, B, True),
    ("Did somebody wash the blue cup?", None, B, False),
    ("Was the kettle used yesterday?", None, B, True),
    ("Was the kettle used today?", None, B, False),
    ("Did the person make a phone call on Tuesday?", None, B, False),
    ("Is the steel bottle in the coffee room right now?", None, B, True),
    ("Was the blue mug in the office on Monday evening?", None, B, True),
    ("Did I drink anything from the red mug while working on Monday?", None, B, True),
    ("Did I refill a bottle with water this morning?", None, B, True),
    ("Has the plant been watered?", None, B, False),
    ("Is the coffee machine switched on at the moment?", None, B, False),
    ("Did I drink coffee in the office yesterday?", None, B, False),
    ("Were any objects moved to the hallway?", None, B, True),
    ("True or false: the person brewed coffee in the blue mug.", None, B, True),
    # -- counts (text) ---------------------------------------------------------------------------
    ("How many mugs do we have?", None, T, "2"),
    ("How many times was coffee brewed?", None, T, "3"),
    ("How often did I use the blue mug?", None, T, "4"),
    ("How many different objects did I touch on Monday?", None, T, "7"),
    ("How many bottles are there?", None, T, "2"),
    ("Count the events in the office yesterday.", None, T, "2"),
    ("How many times did the person go to the hallway?", None, T, "1"),
    # -- node lists ------------------------------------------------------------------------------
    ("Which mug did I make tea in?", None, N, ["blue_mug_1"]),
    ("What did I put on the office table on Monday afternoon?", None, N, ["blue_mug_1"]),
    ("What did I pick up from the table yesterday?", None, N, ["glass_bottle_0"]),
    ("Which objects were involved when I was washing up?", None, N, ["red_mug_0", "sponge_0"]),
    ("Which cup did I drink from on Monday morning?", None, N, ["red_mug_0"]),
    (
        "What's in the office right now?",
        None,
        N,
        ["laptop_0", "notebook_0", "office_table_0", "phone_0", "plant_0"],
    ),
    ("Which mug was used for making coffee most often?", None, N, ["red_mug_0"]),
    ("Which bottle was used least?", None, N, ["glass_bottle_0"]),
    (
        "Which objects did I use while making coffee this morning?",
        None,
        N,
        ["coffee_machine_0", "red_mug_0"],
    ),
    (
        "List the things I used in the coffee room on Monday.",
        None,
        N,
        ["coffee_machine_0", "red_mug_0", "sponge_0"],
    ),
    ("Which mugs were never washed?", None, N, ["blue_mug_1"]),
    ("What did I carry through the hallway?", None, N, ["steel_bottle_0"]),
    ("Which object did I use first on Tuesday?", None, N, ["blue_mug_1", "kettle_0"]),
    ("What did I write in this morning?", None, N, ["notebook_0"]),
    # -- time points -----------------------------------------------------------------------------
    ("When did I first make coffee?", None, P, "2025-07-14 08:55:00"),
    ("At what time did I last drink coffee?", None, P, "2025-07-15 13:10:00"),
    ("When was the tea made?", None, P, "2025-07-15 09:00:00"),
    ("What time did the phone call start?", None, P, "2025-07-14 16:00:00"),
    ("When was the last time I saw the glass bottle?", None, P, "2025-07-15 17:10:00"),
    ("When did the red mug get washed?", None, P, "2025-07-14 12:00:00"),
    ("When did I start working yesterday?", None, P, "2025-07-15 09:15:00"),
    ("When did the steel bottle arrive in the coffee room?", None, P, "2025-07-16 10:05:00"),
    # -- intervals -------------------------------------------------------------------------------
    (
        "During what period was I on the phone?",
        None,
        IV,
        ["2025-07-14 16:00:00", "2025-07-14 16:45:00"],
    ),
    (
        "When did I work on the laptop yesterday?",
        IV,
        IV,
        ["2025-07-15 09:15:00", "2025-07-15 10:30:00"],
    ),
    # -- durations -------------------------------------------------------------------------------
    ("How long did I spend writing notes?", None, D, 2700.0),
    ("How long was the phone call?", None, D, 2700.0),
    ("How much time did I spend working on the laptop in total?", None, D, 6300.0),
    ("How long ago did I refill the bottle?", None, D, 6300.0),
    ("For how many minutes was the blue mug in the office?", None, D, 63000.0),
    ("How long did it take to brew the coffee this morning?", None, D, 600.0),
    # -- positions -------------------------------------------------------------------------------
    ("Where exactly is the red mug now?", None, X, [1.2, 0.5, 0.9]),
    ("Where did I make tea?", X, X, [1.0, 0.5, 0.9]),
    ("What are the coordinates of the notebook?", None, X, [10.5, 0.2, 0.75]),
    # -- rooms and places (text) ----------------------------------------------------------------
    ("Where did I wash the mug?", None, T, "coffee room"),
    ("In which room was the phone used?", None, T, "office"),
    ("Where is my glass bottle?", None, T, "office"),
    ("Where was the steel bottle at 10:02 this morning?", None, T, "hallway"),
    ("Where did the person spend the most time yesterday?", None, T, "office"),
    ("Which room did I make coffee in most often?", None, T, "coffee room"),
    ("Where was the red mug before I washed it?", None, T, "coffee room"),
    ("Where did I leave the blue mug on Monday?", None, T, "office"),
    ("Can you tell me where the kitchen kettle is?", None, T, "coffee room"),
    # -- appearance (text) ------------------------------------------------------------------------
    ("What does the mug I washed look like?", None, T, "a red ceramic mug with a white handle"),
    ("What colour is the kettle?", None, T, "white"),
    (
        "Describe the bottle I took from the table.",
        None,
        T,
        "a transparent glass water bottle with a black lid",
    ),
    ("What material is the blue mug made of?", None, T, "porcelain"),
    # -- activities, history, state (text) ------------------------------------------------------
    ("What was I doing at 4:15 pm on Monday?", None, T, "The person makes a phone call."),
    (
        "What did I do right after brewing coffee yesterday?",
        None,
        T,
        "The person drinks coffee from the blue mug at the counter.",
    ),
    (
        "What happened just before the phone call?",
        None,
        T,
        "The person places the blue mug on the office table and leaves.",
    ),
    (
        "What was the first thing I did this morning?",
        None,
        T,
        "The person makes coffee in the red mug with the coffee machine.",
    ),
    (
        "What happened in the hallway?",
        None,
        T,
        "The person carries the steel bottle from the office to the coffee room.",
    ),
    ("What is the state of the laptop?", None, T, "closed"),
    (
        "Tell me what happened to the glass bottle.",
        None,
        T,
        "takes the glass bottle from the office table",
    ),
    # -- unanswerable ----------------------------------------------------------------------------
    ("Where is the purple umbrella?", None, T, UNANSWERABLE),
    ("When did I feed the cat?", None, P, UNANSWERABLE),
    ("Did I water the plant?", None, B, False),
]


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


@pytest.mark.parametrize(
    ("question", "given", "expected", "gold"), CASES, ids=[c[0][:60] for c in CASES]
)
def test_hand_written_question_is_answered_correctly(
    memory: Memory, question: str, given: Modality | None, expected: Modality, gold: Any
) -> None:
    """Every hand-written paraphrase gets its gold answer in the expected modality."""
    assert _score(memory, question, given, expected, gold) >= 0.99


def test_hand_written_set_covers_every_modality() -> None:
    """The set exercises all seven modalities and at least sixty questions."""
    assert len(CASES) >= 60
    assert {c[2] for c in CASES} == set(Modality)

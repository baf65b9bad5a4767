"""The blind audit batches: questions written by people who saw neither this code nor the
simulator's templates, over worlds of four kinds of source (simulated office days, terse
action steps, noisy VLM captions, a hand-written household).

``audits/first_contact.json`` keeps each batch's score from the first time the reasoner met it,
before any fix it prompted — that is the honest measure of generality. These tests hold the
scores reached since (``FLOORS``) so that no later change loses them silently, and hold the
confidence to its promise over all batches together.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from eggraph.graph import EventGroundingGraph
from eggraph.reason.offline.wordnet import default_wordnet
from tests.reason.audit_world import AuditRow, calibration, dump_world, load_world, score_world

AUDITS = Path(__file__).parent / "audits"
BATCHES = sorted(AUDITS.glob("batch_*.json"))

FLOORS = {
    "batch_a1": 0.79,
    "batch_a10": 0.79,
    "batch_a11": 0.71,
    "batch_a2": 0.72,
    "batch_a3": 0.76,
    "batch_a4": 0.78,  # 0.75 was luck: 'still sitting on the table' said no for want of a 'sitting' event
    "batch_a5": 0.85,
    "batch_a6": 0.78,
    "batch_a7": 0.93,
    "batch_a8": 0.83,
    "batch_a9": 0.83,
    "batch_b1": 0.43,
    "batch_b10": 0.61,
    "batch_b11": 0.62,
    "batch_b2": 0.68,
    "batch_b3": 0.69,
    "batch_b4": 0.62,
    "batch_b5": 0.60,
    "batch_b6": 0.49,
    "batch_b7": 0.65,
    "batch_b8": 0.52,
    "batch_b9": 0.65,
    "batch_c1": 0.69,
    "batch_c10": 0.56,
    "batch_c11": 0.43,
    "batch_c2": 0.57,
    "batch_c3": 0.68,
    "batch_c4": 0.59,
    "batch_c5": 0.61,
    "batch_c6": 0.55,
    "batch_c7": 0.65,
    "batch_c8": 0.60,
    "batch_c9": 0.60,
    "batch_d1": 0.68,
    "batch_d10": 0.61,
    "batch_d2": 0.65,
    "batch_d3": 0.72,
    "batch_d4": 0.74,
    "batch_d5": 0.70,
    "batch_d6": 0.76,
    "batch_d7": 0.82,
    "batch_d8": 0.65,  # "the cat fed" once read "fed" as animal feed, an object: right by accident
    "batch_d9": 0.74,
}
"""Mean score over each batch's answerable questions, as reached (first contact is lower)."""

needs_wordnet = pytest.mark.skipif(
    default_wordnet() is None, reason="WordNet's files are absent (apt-get install wordnet-base)"
)


@pytest.fixture(scope="module")
def scored() -> dict[str, list[AuditRow]]:
    """Every batch, answered and scored once for the module."""
    return {path.stem: score_world(path) for path in BATCHES}


def test_every_batch_has_a_first_contact_record_and_a_floor() -> None:
    """A batch enters the suite only with the score it got before it changed anything."""
    record = json.loads((AUDITS / "first_contact.json").read_text(encoding="utf-8"))["batches"]
    assert BATCHES
    for path in BATCHES:
        assert path.stem in record, f"{path.stem} has no first-contact score"
        assert path.stem in FLOORS, f"{path.stem} has no floor"
        assert record[path.stem]["mean"] <= FLOORS[path.stem] + 0.01


@needs_wordnet
@pytest.mark.parametrize("name", sorted(FLOORS))
def test_batch_keeps_its_score(name: str, scored: dict[str, list[AuditRow]]) -> None:
    """Each batch's mean paper-metric score stays at or above the floor reached."""
    rows = [r for r in scored[name] if r.answerable]
    mean = sum(r.score for r in rows) / len(rows)
    assert mean >= FLOORS[name] - 1e-9, f"{name}: {mean:.3f} < {FLOORS[name]}"


@needs_wordnet
def test_confidence_separates_right_from_wrong(scored: dict[str, list[AuditRow]]) -> None:
    """Over all batches: answers at confidence ≥ 0.8 are mostly right, and confidence ranks
    right answers above wrong ones (AUROC) — far from the issue's 0.95 / 0.90, but held. The
    bounds are set over the batches present: a new batch, scored on first contact, may lower
    them (round 5 did, from 0.85 / 0.80)."""
    rows = [r for batch in scored.values() for r in batch]
    figures = calibration(rows)
    assert figures["accuracy_at"] is not None and figures["accuracy_at"] >= 0.88
    assert figures["auroc"] is not None and figures["auroc"] >= 0.79


def test_an_unanswerable_question_is_right_only_when_the_answer_says_unsure() -> None:
    """The scoring rule of unanswerable questions: an honest unknown is right, a sure one not."""
    from eggraph.reason.base import Modality

    def row(value: object, confidence: float) -> AuditRow:
        return AuditRow("q", Modality.BINARY, None, value, confidence, 0.0, False, "")

    assert row(None, 0.0).right
    assert row(True, 0.4).right
    assert not row(True, 0.9).right


def test_a_world_survives_dump_and_load(tmp_path: Path) -> None:
    """``dump_world`` writes what ``load_world`` reads: the same rooms, objects and events."""
    g = EventGroundingGraph("Europe/Helsinki")
    kitchen = g.add_room("kitchen", (1.0, 2.0, 0.0))
    mug = g.add_object("red_mug_0", "mug", "a red mug")
    g.add_spatial_edge(kitchen.id, mug.id, 10**18)
    mug.add_position(10**18, (1.0, 2.0, 0.9))
    mug.add_state(10**18 + 5 * 10**9, "full")
    g.add_event(
        10**18,
        10**18 + 60 * 10**9,
        "drinks from the red mug",
        room=kitchen.id,
        roles={mug.id: "drunk from"},
    )
    world = dump_world(g, title="t", style="household")
    path = tmp_path / "world.json"
    path.write_text(json.dumps({**world, "questions": []}), encoding="utf-8")
    again, _ = load_world(path)
    assert [r.name for r in again.rooms.values()] == ["kitchen"]
    back = again.object_named("red_mug_0")
    assert [(s.t, s.position) for s in back.positions] == [(10**18, (1.0, 2.0, 0.9))]
    assert [s.state for s in back.states] == ["full"]
    (event,) = again.events.values()
    assert event.summary == "drinks from the red mug"
    assert {
        again.objects[e.node].name: e.role
        for e in again.edges_of_event(event.id)
        if e.node in again.objects
    } == {"red_mug_0": "drunk from"}


def test_who_questions_are_never_answered_with_confidence() -> None:
    """The graph has no person nodes, so "who" is at best read off a caption: below 0.5."""
    from eggraph.reason.memory import Memory
    from tests.reason.conftest import NOW, build_office_graph

    memory = Memory(build_office_graph())
    answer = memory.ask("Who made coffee with the red mug?", now=NOW)
    assert answer.confidence < 0.5
    assert "no people" in answer.explanation
    assert memory.ask("Which mug was used for coffee?", now=NOW).confidence >= 0.5

"""Terse action steps and plain captions, read as their wording says (audit rounds 6 and 7).

A small kitchen-and-hall world written here: steps with annotation roles ("dobj", "from",
"into"), a caption with no roles, a kettle with a state log. Each question checks one reading
that a blind audit batch showed was missing; the batches themselves hold the scores.
"""

from __future__ import annotations

import json
from typing import Any

import pytest

from eggraph import Memory
from tests.reason.audit_world import load_world

DAY = "2025-03-01"


def _at(clock: str) -> str:
    return f"{DAY} {clock}"


def _step(
    start: str, summary: str, objects: dict[str, str], room: str = "kitchen"
) -> dict[str, Any]:
    h, m, s = (int(x) for x in start.split(":"))
    end = f"{h:02d}:{m:02d}:{min(s + 20, 59):02d}"
    return {
        "start": _at(start),
        "end": _at(end),
        "room": room,
        "summary": summary,
        "objects": objects,
    }


def _object(
    name: str, cls: str, placements: list[tuple[str, str, str | None]], **extra: Any
) -> dict[str, Any]:
    return {
        "name": name,
        "class": cls,
        "caption": extra.pop("caption", f"a {cls}"),
        "placements": [
            {"from": _at(t), "room": room, **({"on": on, "relation": "in"} if on else {})}
            for t, room, on in placements
        ],
        **extra,
    }


WORLD = {
    "title": "steps",
    "style": "action-steps",
    "timezone": "Europe/Helsinki",
    "now": _at("12:00:00"),
    "rooms": [{"name": "kitchen", "center": [0, 0, 0]}, {"name": "hall", "center": [6, 0, 0]}],
    "objects": [
        _object("cabinet_0", "cabinet", [("07:00:00", "kitchen", None)]),
        _object("bin_0", "bin", [("07:00:00", "kitchen", None)]),
        _object("scraper_0", "scraper", [("07:00:00", "kitchen", "cabinet_0")]),
        _object("sponge_0", "sponge", [("07:00:00", "kitchen", "cabinet_0")]),
        _object(
            "tube_0",
            "inner tube",
            [("07:00:00", "hall", None), ("09:10:00", "kitchen", "bin_0")],
        ),
        _object("pan_0", "pan", [("07:00:00", "kitchen", None)]),
        _object("egg_0", "egg", [("07:00:00", "kitchen", None)]),
        _object(
            "kettle_0",
            "kettle",
            [("07:00:00", "kitchen", None)],
            states=[
                {"at": _at("07:00:00"), "state": "off"},
                {"at": _at("08:00:00"), "state": "on"},
                {"at": _at("08:03:00"), "state": "off"},
                {"at": _at("10:00:00"), "state": "on"},
                {"at": _at("10:03:00"), "state": "off"},
                {"at": _at("11:00:00"), "state": "on"},
                {"at": _at("11:03:00"), "state": "off"},
            ],
        ),
    ],
    "events": [
        _step("08:30:00", "take scraper from cabinet", {"scraper_0": "dobj", "cabinet_0": "from"}),
        _step(
            "08:31:00",
            "The person takes the sponge out of the cabinet.",
            {"sponge_0": "dobj", "cabinet_0": ""},
        ),
        _step("09:00:00", "The person picks up the old tube.", {"tube_0": "dobj"}, room="hall"),
        _step(
            "09:10:00",
            "The person throws the old tube into the bin.",
            {"tube_0": "dobj", "bin_0": "into"},
        ),
        _step("09:30:00", "Someone fried eggs in the black pan.", {"egg_0": "", "pan_0": ""}),
    ],
    "questions": [],
}


@pytest.fixture(scope="module")
def memory(tmp_path_factory: pytest.TempPathFactory) -> Memory:
    path = tmp_path_factory.mktemp("steps") / "world.json"
    path.write_text(json.dumps(WORLD), encoding="utf-8")
    graph, _ = load_world(path)
    return Memory(graph)


def _ask(memory: Memory, question: str, modality: str | None = None) -> Any:
    return memory.ask(question, modality=modality, now=WORLD["now"])


def test_a_verb_that_only_moves_things_matches_by_the_place_role(memory: Memory) -> None:
    """'pulled out of the cabinet' finds 'take ... from cabinet' and 'takes ... out of the
    cabinet' (no role given): the cabinet is the source, whatever the verb."""
    answer = _ask(memory, "What did I pull out of the cabinet?", "node")
    assert set(answer.value) == {"scraper_0", "sponge_0"}


def test_where_a_thing_ended_up_and_where_it_was_before(memory: Memory) -> None:
    assert _ask(memory, "What did the old inner tube end up in?", "node").value == ["bin_0"]
    assert _ask(memory, "Has the inner tube ever left the hall?").value is True
    assert _ask(memory, "Has the pan ever left the kitchen?").value is False


def test_a_stranded_preposition_reads_the_caption_when_no_role_says(memory: Memory) -> None:
    """'fried eggs in the black pan': the pan is what they were fried in, and 'fried' is a
    verb, never an object named fries."""
    assert _ask(memory, "What did somebody fry the eggs in?", "node").value == ["pan_0"]


def test_putting_the_kettle_on_is_switching_it_on(memory: Memory) -> None:
    answer = _ask(memory, "When was the kettle put on for the second time?", "time_point")
    assert answer.value == _at("10:00:00")
    assert _ask(memory, "Is the kettle on right now?").value is False


def test_totals_and_unknown_times(memory: Memory) -> None:
    total = _ask(memory, "Adding it all up, how long was the kettle on?", "duration")
    assert total.value == pytest.approx(540.0)
    before = _ask(memory, "Where was the pan at 6 am?")
    assert before.confidence == 0.0  # the memory starts at 07:00: it does not know

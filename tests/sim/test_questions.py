"""Question answers come from the truth log, and ``answerable`` says whether observations suffice.

A hand-made history of five activities over two days: the red mug is used for coffee (seen), then
carried to the office table for a drink (not seen); the white mug makes coffee the next morning
(seen); the phone is left on the office table (seen) and later taken to a phone call in the
coffee room (not seen). Every generated question of the checked intents is compared with the
answer worked out by hand.
"""

from __future__ import annotations

import re

import pytest

from eggraph.clock import NS_PER_S, format_wall, parse_wall
from eggraph.sim.phrasing import KINDS
from eggraph.sim.questions import (
    CATEGORIES,
    INFINITIVES,
    Question,
    csv_text,
    generate,
    jsonl_text,
)
from eggraph.sim.script import ScriptOptions, run_script
from eggraph.sim.truth import Activity, Change, Involvement, Placement, TruthLog, TruthObject
from eggraph.sim.world import build_world

TZ = "Europe/Helsinki"
COUNTER, TABLE, SHELF = "grey_counter_0", "wooden_table_0", "white_shelf_0:0"


def t(text: str) -> int:
    return parse_wall(text, TZ)


def _obj(
    name: str, cls: str, colour: str, material: str, portable: bool, *history: Placement
) -> TruthObject:
    return TruthObject(
        name, cls, colour, material, "plain", None, f"A {colour} {cls}.", portable, list(history)
    )


def _inv(
    name: str,
    role: str,
    before: Change,
    after: Change,
    first: tuple[float, float, float],
    last: tuple[float, float, float],
    carried: bool = False,
) -> Involvement:
    return Involvement(name, role, "role", before, after, first, last, carried)


def _activity(
    number: int, kind: str, start: str, end: str, room: str, observed: bool, *involved: Involvement
) -> Activity:
    day = 0 if start.startswith("2025-07-21") else 1
    return Activity(
        number,
        kind,
        day,
        t(start),
        t(end),
        room,
        f"caption {number}",
        f"did {kind}",
        (0.0, 0.0, 0.0),
        (0.0, 0.0, 0.0),
        involved,
        observed,
        {"batch": f"batch_{day + 1}", "event": f"event_{number:04d}"} if observed else None,
    )


@pytest.fixture(scope="module")
def log() -> TruthLog:
    t0 = t("2025-07-21 00:00:00")
    shelf, counter, table, hand, other = (
        (0.2, 1.0, 0.95),
        (1.0, 3.0, 0.95),
        (8.0, 1.5, 0.8),
        (7.8, 2.0, 1.0),
        (1.4, 3.0, 0.95),
    )
    red = Change("coffee_room", SHELF, "clean")
    activities = [
        _activity(
            1,
            "make_coffee",
            "2025-07-21 09:00:00",
            "2025-07-21 09:03:00",
            "coffee_room",
            True,
            _inv(
                "red_mug_0",
                "vessel",
                red,
                Change("coffee_room", COUNTER, "full of coffee"),
                shelf,
                counter,
            ),
            _inv(
                "black_coffee_machine_0",
                "machine",
                Change("coffee_room", None, "off"),
                Change("coffee_room", None, "off"),
                (0.5, 3.5, 1.1),
                (0.5, 3.5, 1.1),
            ),
        ),
        _activity(
            2,
            "drink_coffee",
            "2025-07-21 09:10:00",
            "2025-07-21 09:25:00",
            "office",
            False,
            _inv(
                "red_mug_0",
                "vessel",
                Change("coffee_room", COUNTER, "full of coffee"),
                Change("office", TABLE, "used"),
                hand,
                table,
                carried=True,
            ),
            _inv(
                TABLE,
                "furniture",
                Change("office", None, "idle"),
                Change("office", None, "idle"),
                (8.0, 1.5, 0.4),
                (8.0, 1.5, 0.4),
            ),
        ),
        _activity(
            3,
            "make_coffee",
            "2025-07-22 10:00:00",
            "2025-07-22 10:02:00",
            "coffee_room",
            True,
            _inv(
                "white_mug_0",
                "vessel",
                Change("coffee_room", SHELF, "clean"),
                Change("coffee_room", COUNTER, "full of coffee"),
                (0.2, 1.3, 0.95),
                other,
            ),
            _inv(
                "black_coffee_machine_0",
                "machine",
                Change("coffee_room", None, "off"),
                Change("coffee_room", None, "off"),
                (0.5, 3.5, 1.1),
                (0.5, 3.5, 1.1),
            ),
        ),
        _activity(
            4,
            "leave_on_table",
            "2025-07-22 15:40:00",
            "2025-07-22 15:41:00",
            "office",
            True,
            _inv(
                "black_phone_0",
                "item",
                Change("office", "white_desk_0", "idle"),
                Change("office", TABLE, "idle"),
                (7.0, 4.0, 0.76),
                (8.1, 1.6, 0.755),
            ),
            _inv(
                TABLE,
                "table",
                Change("office", None, "idle"),
                Change("office", None, "idle"),
                (8.0, 1.5, 0.4),
                (8.0, 1.5, 0.4),
            ),
        ),
        _activity(
            5,
            "phone_call",
            "2025-07-22 16:00:00",
            "2025-07-22 16:10:00",
            "coffee_room",
            False,
            _inv(
                "black_phone_0",
                "phone",
                Change("office", TABLE, "idle"),
                Change("coffee_room", COUNTER, "idle"),
                (1.2, 2.0, 1.0),
                (1.8, 3.0, 0.905),
                carried=True,
            ),
        ),
    ]
    a = {x.id: x for x in activities}
    objects = {
        "red_mug_0": _obj(
            "red_mug_0",
            "mug",
            "red",
            "ceramic",
            True,
            Placement(t0, "coffee_room", SHELF, shelf, "clean"),
            Placement(a[1].end, "coffee_room", COUNTER, counter, "full of coffee", False, 1),
            Placement(a[2].start, "office", None, hand, "full of coffee", True, 2),
            Placement(a[2].end, "office", TABLE, table, "used", False, 2),
        ),
        "white_mug_0": _obj(
            "white_mug_0",
            "mug",
            "white",
            "ceramic",
            True,
            Placement(t0, "coffee_room", SHELF, (0.2, 1.3, 0.95), "clean"),
            Placement(a[3].end, "coffee_room", COUNTER, other, "full of coffee", False, 3),
        ),
        "black_phone_0": _obj(
            "black_phone_0",
            "phone",
            "black",
            "glass",
            True,
            Placement(t0, "office", "white_desk_0", (7.0, 4.0, 0.76), "idle"),
            Placement(a[4].end, "office", TABLE, (8.1, 1.6, 0.755), "idle", False, 4),
            Placement(a[5].start, "coffee_room", None, (1.2, 2.0, 1.0), "idle", True, 5),
            Placement(a[5].end, "coffee_room", COUNTER, (1.8, 3.0, 0.905), "idle", False, 5),
        ),
        "black_coffee_machine_0": _obj(
            "black_coffee_machine_0",
            "coffee_machine",
            "black",
            "plastic",
            False,
            Placement(t0, "coffee_room", None, (0.5, 3.5, 1.1), "off"),
        ),
        TABLE: _obj(
            TABLE,
            "table",
            "wooden",
            "wood",
            False,
            Placement(t0, "office", None, (8.0, 1.5, 0.4), "idle"),
        ),
        COUNTER: _obj(
            COUNTER,
            "counter",
            "grey",
            "laminate",
            False,
            Placement(t0, "coffee_room", None, (1.9, 3.7, 0.45), "idle"),
        ),
        "white_desk_0": _obj(
            "white_desk_0",
            "desk",
            "white",
            "laminate",
            False,
            Placement(t0, "office", None, (7.0, 4.5, 0.4), "idle"),
        ),
        "white_shelf_0": _obj(
            "white_shelf_0",
            "shelf",
            "white",
            "laminate",
            False,
            Placement(t0, "coffee_room", None, (0.2, 1.5, 0.9), "idle"),
        ),
    }
    rooms = {"coffee_room": {"kind": "coffee_room"}, "office": {"kind": "office"}}
    return TruthLog(
        7, TZ, "2025-07-21", 2, t("2025-07-22 19:00:00"), {}, rooms, objects, activities
    )


@pytest.fixture(scope="module")
def questions(log: TruthLog) -> list[Question]:
    return list(generate(log, seed=11, count=400, unanswerable_share=1.0))


def _kind_in(text: str, kinds: list[str]) -> str:
    words = {k: KINDS[k].purposes + KINDS[k].gerunds + INFINITIVES.get(k, ()) for k in kinds}
    found = [k for k in kinds if any(p in text for p in words[k])]
    assert len(found) == 1, (text, found)
    return found[0]


def _object(question: Question) -> str:
    names = [v for k, v in question.facts if k == "object"]
    assert len(names) == 1, question
    return str(names[0])


def _of(questions: list[Question], intent: str) -> list[Question]:
    found = [q for q in questions if q.intent == intent]
    assert found, f"no {intent} question was generated"
    return found


def test_ever_used_for_is_the_truth_and_answerable_only_when_seen(
    questions: list[Question],
) -> None:
    used = {
        ("red_mug_0", "make_coffee"): True,
        ("white_mug_0", "make_coffee"): True,
        ("red_mug_0", "drink_coffee"): False,
        ("black_phone_0", "phone_call"): False,
    }
    for q in _of(questions, "ever_used_for"):
        name = _object(q)
        kinds = [k for k in KINDS if any(p in q.question for p in KINDS[k].purposes)]
        kind = max(kinds, key=lambda k: max(len(p) for p in KINDS[k].purposes if p in q.question))
        truth = (name, kind) in used
        assert q.answer is truth, q
        assert q.answerable is (used.get((name, kind), True)), q


def test_where_is_now_follows_unseen_moves_and_is_flagged(questions: list[Question]) -> None:
    expected = {
        "red_mug_0": ("On the table in the office.", False),
        "white_mug_0": ("On the counter in the coffee room.", True),
        "black_phone_0": ("On the counter in the coffee room.", False),
    }
    for q in _of(questions, "where_now"):
        assert (q.answer, q.answerable) == expected[_object(q)], q
    for q in _of(questions, "where_last_seen"):
        assert (
            q.answer
            == {
                "red_mug_0": "On the counter in the coffee room.",
                "white_mug_0": "On the counter in the coffee room.",
                "black_phone_0": "On the table in the office.",
            }[_object(q)]
        ), q


def test_last_used_room_reads_the_seen_or_the_true_history(questions: list[Question]) -> None:
    for q in _of(questions, "last_used_room"):
        seen = "seen" in q.question or "robot" in q.question
        name = _object(q)
        truth = {
            "red_mug_0": "office",
            "white_mug_0": "coffee room",
            "black_phone_0": "coffee room",
        }
        seen_room = {
            "red_mug_0": "coffee room",
            "white_mug_0": "coffee room",
            "black_phone_0": "office",
        }
        assert q.answer == (seen_room if seen else truth)[name], q
        assert q.answerable is (seen_room[name] == q.answer), q


def test_left_on_the_office_table_is_the_phone(questions: list[Question]) -> None:
    for q in _of(questions, "left_on"):
        assert "table in the office" in q.question
        assert q.answer == ["black_phone_0"] and q.answerable, q
        assert q.window is not None and q.window[0] <= t("2025-07-22 15:40:00")


def test_times_and_durations(questions: list[Question]) -> None:
    for q in _of(questions, "first_seen_doing"):
        kind = _kind_in(q.question, ["make_coffee", "leave_on_table"])
        if kind == "make_coffee" and q.window is None:
            assert q.answer == "2025-07-21 09:00:00"
    for q in [q for q in questions if q.intent == "last_time_doing"]:
        kind = _kind_in(
            q.question,
            [
                k
                for k in KINDS
                if k in {"make_coffee", "drink_coffee", "phone_call", "leave_on_table"}
            ],
        )
        expected = {
            "make_coffee": ("2025-07-22 10:00:00", True),
            "drink_coffee": ("2025-07-21 09:10:00", False),
            "phone_call": ("2025-07-22 16:00:00", False),
            "leave_on_table": ("2025-07-22 15:40:00", True),
        }
        assert (q.answer, q.answerable) == expected[kind], q
    spans = {1: 180.0, 2: 900.0, 3: 120.0, 4: 60.0, 5: 600.0}
    kinds = {
        1: "make_coffee",
        2: "drink_coffee",
        3: "make_coffee",
        4: "leave_on_table",
        5: "phone_call",
    }
    for q in _of(questions, "duration"):
        events = [v for k, v in q.facts if k == "event"]
        assert q.answer == sum(spans[int(e)] for e in events), q
        assert len({kinds[int(e)] for e in events}) == 1
        assert q.answerable is all(int(e) in (1, 3, 4) for e in events), q


def test_most_used_needs_a_clear_winner(questions: list[Question]) -> None:
    for q in [q for q in questions if q.intent == "describe_most_used"]:
        assert "coffee" not in q.question or "drink" in q.question, q  # coffee making is a tie
        if "drink" in q.question:
            assert q.answer == "A red mug." and not q.answerable


def test_relative_times_are_relative_to_the_stated_now(questions: list[Question]) -> None:
    for q in questions:
        if q.window is None:
            continue
        if "yesterday" in q.question:
            assert t("2025-07-21 00:00:00") <= q.window[0] < t("2025-07-22 00:00:00"), q
        if re.search(r"\b(today|this (morning|afternoon|evening))\b", q.question):
            assert q.window[0] >= t("2025-07-22 00:00:00"), q
        if "between" in q.question:
            assert (q.window[1] - q.window[0]) < 2 * 3600 * NS_PER_S


def test_csv_and_jsonl_render_each_modality(log: TruthLog) -> None:
    made = generate(log, seed=11, count=60, unanswerable_share=1.0)
    lines = csv_text(made).splitlines()
    assert lines[0] == "query|modality|answer" and len(lines) == len(made) + 1
    for line, q in zip(lines[1:], made, strict=True):
        answer = line.split("|")[2]
        if q.modality == "binary":
            assert answer == ("1" if q.answer else "0")
        if q.modality == "node":
            assert answer == repr(q.answer)
    assert jsonl_text(made).count("\n") == len(made)


def test_where_support_names_the_furniture_by_its_looks_and_its_room(
    questions: list[Question], log: TruthLog
) -> None:
    expected = {
        "red_mug_0": "On the wooden table in the office.",
        "white_mug_0": "On the grey counter in the coffee room.",
        "black_phone_0": "On the grey counter in the coffee room.",
    }
    seen = {n for a in log.activities if a.observed for n in a.names()}
    for q in _of(questions, "where_support"):
        name = next(str(v) for k, v in q.facts if k == "object" and v in expected)
        assert q.answer == expected[name], q
        # The counter is no event's object: no graph of the observations can name it.
        assert not q.answerable or COUNTER in seen
    for q in _of(questions, "what_on"):
        assert set(q.answer) <= set(expected), q


def test_quantifiers_hold_over_every_day_and_every_use(questions: list[Question]) -> None:
    for q in _of(questions, "every_day"):
        if _kind_in(q.question, list(INFINITIVES)) == "make_coffee":  # on both days
            assert q.answer is ("every day" in q.question), q
    for q in _of(questions, "always_used_for"):
        kind = _kind_in(q.question, ["make_coffee", "drink_coffee", "phone_call"])
        if kind == "make_coffee":  # the red mug, then the white one
            assert q.answer is False, q
    for q in _of(questions, "ever_in_room"):
        visits = {"red_mug_0": {"coffee_room", "office"}, "white_mug_0": {"coffee_room"}}
        name = _object(q)
        if name in visits:
            room = "office" if "office" in q.question else "coffee_room"
            assert q.answer is (room in visits[name]), q


def test_ordinals_and_categories(questions: list[Question], log: TruthLog) -> None:
    coffees = sorted(a.start for a in log.activities if a.kind == "make_coffee")
    for q in _of(questions, "nth_time"):
        if "coffee" in q.question and q.window is None:
            assert q.answer == "2025-07-22 10:00:00" == format_wall(coffees[1], TZ), q
    for q in _of(questions, "category_used"):
        category = next(c for c in CATEGORIES if c in q.question)
        assert q.answer and all(
            log.objects[n].object_class in CATEGORIES[category] for n in q.answer
        )


def test_used_between_lists_what_was_used_between_the_two_anchor_events() -> None:
    log = run_script(build_world(5), 5, ScriptOptions(days=3))
    made = list(generate(log, seed=5, count=400, unanswerable_share=1.0))
    found = _of(made, "used_between")
    events = {a.id: a for a in log.activities}
    for q in found:
        ids = [int(v) for k, v in q.facts if k == "event"]
        anchors = sorted((events[i] for i in ids), key=lambda a: a.start)
        first, last = anchors[0], anchors[-1]
        assert first.kind == last.kind
        inside = {n for a in anchors[1:-1] for n in a.names()}
        assert q.answer == sorted(inside), q

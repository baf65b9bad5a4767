"""Time expressions → windows, in the scene timezone, relative to a given now (§V-B stage 1)."""

from __future__ import annotations

import pytest

from eggraph.clock import format_wall, parse_wall
from eggraph.reason.offline.text import normalize
from eggraph.reason.offline.timeparse import parse_time

TZ = "Europe/Helsinki"
NOW = parse_wall("2025-07-16 14:00:00", TZ)  # a Wednesday


def _window(text: str) -> tuple[str | None, str | None, str | None]:
    found = parse_time(normalize(text), NOW, TZ)
    show = [
        None if v is None else format_wall(v, TZ) for v in (found.start, found.end, found.point)
    ]
    return show[0], show[1], show[2]


@pytest.mark.parametrize(
    ("text", "start", "end"),
    [
        ("what did I do yesterday afternoon", "2025-07-15 12:00:00", "2025-07-15 17:59:59"),
        ("this morning", "2025-07-16 05:00:00", "2025-07-16 11:59:59"),
        ("last Tuesday afternoon", "2025-07-15 12:00:00", "2025-07-15 17:59:59"),
        ("on Monday", "2025-07-14 00:00:00", "2025-07-14 23:59:59"),
        ("in the last hour", "2025-07-16 13:00:00", "2025-07-16 14:00:00"),
        ("over the past 2 days", "2025-07-14 14:00:00", "2025-07-16 14:00:00"),
        ("before 10am", "2025-07-16 00:00:00", "2025-07-16 09:59:59"),
        ("after 3 pm yesterday", "2025-07-15 15:00:00", "2025-07-15 23:59:59"),
        ("since Monday", "2025-07-14 00:00:00", "2025-07-16 14:00:00"),
        ("from 9 to 11 am", "2025-07-16 09:00:00", "2025-07-16 10:59:59"),
        ("between 3 and 5 pm on 2025-07-12", "2025-07-12 15:00:00", "2025-07-12 16:59:59"),
        ("on the 12th of July 2025", "2025-07-12 00:00:00", "2025-07-12 23:59:59"),
        ("July 12th", "2025-07-12 00:00:00", "2025-07-12 23:59:59"),
        ("three days ago", "2025-07-13 00:00:00", "2025-07-13 23:59:59"),
        ("the day before yesterday in the evening", "2025-07-14 18:00:00", "2025-07-14 23:59:59"),
        ("in the late afternoon on Tuesday", "2025-07-15 15:00:00", "2025-07-15 17:59:59"),
        ("early morning yesterday", "2025-07-15 05:00:00", "2025-07-15 08:29:59"),
        ("mid morning on Monday", "2025-07-14 06:45:00", "2025-07-14 10:14:59"),
        ("earlier today", "2025-07-16 00:00:00", "2025-07-16 14:00:00"),
        ("last night", "2025-07-15 18:00:00", "2025-07-16 06:00:00"),
    ],
)
def test_window_expressions_give_the_expected_window(text: str, start: str, end: str) -> None:
    """Days, parts of days, ranges, sliding windows and bounds become inclusive windows."""
    assert _window(text)[:2] == (start, end)


def test_clock_range_without_a_day_is_the_latest_one_not_after_now() -> None:
    """At 14:00, "between 15:30 and 16:16" can only be yesterday's."""
    assert _window("between 15:30:00 and 16:16:00") == (
        "2025-07-15 15:30:00",
        "2025-07-15 16:15:59",
        None,
    )


@pytest.mark.parametrize(
    ("text", "point"),
    [
        ("where was the mug at 16:00", "2025-07-15 16:00:00"),
        ("at 3pm", "2025-07-15 15:00:00"),
        ("at noon", "2025-07-16 12:00:00"),
        ("at half past three on Monday", "2025-07-14 15:30:00"),
        ("two hours ago", "2025-07-16 12:00:00"),
        ("on 2025-07-12 at 15:30", "2025-07-12 15:30:00"),
    ],
)
def test_instants_are_points_not_windows(text: str, point: str) -> None:
    """An instant is returned as the point asked about; the planner widens it."""
    start, end, found = _window(text)
    assert found == point
    assert start is None and end is None


def test_words_that_are_not_times_are_left_alone() -> None:
    """ "the last time I made coffee" and "right now" restrict nothing."""
    for text in ("the last time I made coffee", "where is it right now", "how many mugs"):
        found = parse_time(normalize(text), NOW, TZ)
        assert not found.bounded


def test_the_spans_cover_the_time_words_only() -> None:
    """The consumed spans let the reader take the time words out of the question."""
    text = normalize("Did I make coffee yesterday afternoon?")
    found = parse_time(text, NOW, TZ)
    assert [text[a:b] for a, b in found.spans] == ["yesterday", "afternoon"]

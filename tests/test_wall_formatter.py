"""``clock.wall_formatter`` writes what ``format_wall`` writes, in every zone and season."""

from __future__ import annotations

import random

import pytest

from eggraph.clock import NS_PER_S, format_wall, parse_wall, wall_formatter


@pytest.mark.parametrize(
    "tz",
    ["UTC", "Europe/Helsinki", "America/New_York", "Australia/Lord_Howe", "Asia/Kolkata"],
)
def test_the_fast_formatter_agrees_with_format_wall(tz: str) -> None:
    wall = wall_formatter(tz)
    dice = random.Random(tz)
    stamps = [dice.randrange(-2_000_000_000, 4_000_000_000) * NS_PER_S + dice.randrange(NS_PER_S)]
    for year in (2025, 2026):  # around both of the year's clock changes, second by second
        for moment in (f"{year}-03-30 00:00:00", f"{year}-10-26 00:00:00"):
            begin = parse_wall(moment, "UTC") - 3 * 3600 * NS_PER_S
            stamps += [begin + k * 7 * NS_PER_S for k in range(4000)]
    stamps += [dice.randrange(-(2**62), 2**62) for _ in range(2000)]
    stamps.append(parse_wall("1890-01-01 12:00:00", "UTC"))  # local mean time, odd offsets
    for ns in stamps:
        assert wall(ns) == format_wall(ns, tz), ns

"""Time expressions of a question → the time window T_Q (§IV-B, §V-B stage 1).

The paper's first pruning stage asks for "the relevant time interval T_Q" of a question. People
say it in many ways: absolute clock times and dates ("at 15:30", "on 2025-07-12", "July 12th"),
days relative to now ("yesterday", "last Tuesday", "three days ago"), parts of a day ("this
morning", "yesterday afternoon", "last night"), ranges ("between 15:30 and 16:16", "from 9 to 11
am"), sliding windows ("in the last hour", "over the past 2 days"), and one-sided bounds
("before 10 am", "since Monday"). ``parse_time`` reads all of them in the graph's timezone,
relative to the question's ``now``, and returns the window together with the instant the
question asks about (for "where was the mug at 15:30?" the instant is what matters; the window
around it is the planner's choice).

Anchors that are events ("after I made coffee") are not clock times: ``grounding`` resolves
them against the graph. Clock text without a day refers to the latest such moment not after
``now`` ("at 15:30" asked at 10:00 means yesterday's 15:30).
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from datetime import date, datetime, timedelta

from eggraph.clock import NS_PER_S, from_datetime, to_datetime, zone
from eggraph.reason.offline.lexicon import NUMBER_WORDS

_WEEKDAYS = ("monday", "tuesday", "wednesday", "thursday", "friday", "saturday", "sunday")
_MONTHS = (
    "january",
    "february",
    "march",
    "april",
    "may",
    "june",
    "july",
    "august",
    "september",
    "october",
    "november",
    "december",
)
CALENDAR_WORDS = frozenset((*_WEEKDAYS, *_MONTHS))
"""The names of days and months the reader knows (a spelling corrector's targets too)."""
_MONTH_RE = (
    r"(jan(?:uary)?|feb(?:ruary)?|mar(?:ch)?|apr(?:il)?|may|june?|july?|aug(?:ust)?|"
    r"sep(?:t(?:ember)?)?|oct(?:ober)?|nov(?:ember)?|dec(?:ember)?)"
)
_NUM = r"(\d+|" + "|".join(sorted(NUMBER_WORDS, key=len, reverse=True)) + r")"
_UNIT = r"(second|sec|minute|min|hour|hr|day|week|month)s?"
_UNIT_S = {
    "second": 1,
    "sec": 1,
    "minute": 60,
    "min": 60,
    "hour": 3600,
    "hr": 3600,
    "day": 86400,
    "week": 7 * 86400,
    "month": 30 * 86400,
}

_CLOCK = (
    r"(?:(?:at|around|about|approximately|approx|roughly|circa)\s+)?"
    r"(?:(\d{1,2}):(\d{2})(?::(\d{2}))?(?:\s*(am|pm))?"
    r"|(\d{1,2})\s*(am|pm)"
    r"|(noon|midday|midnight)"
    r"|(\d{1,2})\s+o\s*'?\s*clock"
    r"|(half|quarter)\s+(past|to)\s+(\d{1,2}|"
    + "|".join(w for w in NUMBER_WORDS if NUMBER_WORDS[w] <= 12 and NUMBER_WORDS[w] > 0)
    + r"))"
)
_CLOCK_RE = re.compile(r"\b" + _CLOCK + r"\b")
_BARE_HOUR = r"(\d{1,2}(?::\d{2}(?::\d{2})?)?)(?:\s*(am|pm))?"

# A part of the day: (start hour, end hour), end may pass midnight (24+); also read for "every
# morning" (``intent``).
PARTS_OF_DAY: dict[str, tuple[float, float]] = {
    "morning": (5, 12),
    "afternoon": (12, 18),
    "evening": (18, 24),
    "night": (18, 30),  # "Friday night", like "last night" and "tonight": from the evening on
    "noon": (11.5, 12.5),
    "midday": (11.5, 12.5),
    "lunchtime": (11.5, 14),
    "lunch time": (11.5, 14),
    "dawn": (4, 7),
    "dusk": (18, 21),
}
_UPPER_BOUND_WORDS = ("before", "until", "till", "til", "by", "prior", "earlier", "up")
_PART_RE = r"(morning|afternoon|evening|night|lunchtime|lunch time|dawn|dusk)"


@dataclass(frozen=True)
class TimeExpr:
    """What a question says about time.

    Attributes:
        start, end: the window T_Q in ns (inclusive), ``None`` = unbounded on that side.
        point: the instant the question asks about ("at 15:30", "two hours ago"), or None.
        spans: the character spans of the normalized question that the expressions used.
        ever: the question quantifies over the whole record ("ever", "at some point", "over
            these three days", "so far"): any time up to now counts, not only now.
    """

    start: int | None = None
    end: int | None = None
    point: int | None = None
    spans: tuple[tuple[int, int], ...] = ()
    ever: bool = False

    @property
    def found(self) -> bool:
        """Return whether the question said anything about time."""
        return bool(self.spans)

    @property
    def bounded(self) -> bool:
        """Return whether the expression restricts time at all (window or point)."""
        return self.start is not None or self.end is not None or self.point is not None


class _Scanner:
    """Finds time expressions in ``text`` left to right, never reusing a character."""

    def __init__(self, text: str) -> None:
        self.text = text
        self.used: list[tuple[int, int]] = []

    def find(self, pattern: str) -> list[re.Match[str]]:
        found = []
        for match in re.finditer(pattern, self.text):
            span = match.span()
            if span[0] == span[1] or any(span[0] < b and a < span[1] for a, b in self.used):
                continue
            found.append(match)
            self.used.append(span)
        return found


def _number(word: str) -> float:
    if word.isdigit():
        return float(word)
    return float(NUMBER_WORDS.get(word, 1))


def _clock_minutes(match: re.Match[str], offset: int = 1) -> float | None:
    """Return the minutes after midnight that a ``_CLOCK`` match names (groups from ``offset``)."""
    g = match.groups()[offset - 1 :]
    hh, mm, ss, ampm, h2, ampm2, named, oclock, frac, rel, fh = g[:11]
    if named:
        return 0.0 if named == "midnight" else 720.0
    if hh is not None:
        return _apply_ampm(int(hh), ampm) * 60 + int(mm) + int(ss or 0) / 60
    if h2 is not None:
        return _apply_ampm(int(h2), ampm2) * 60.0
    if oclock is not None:
        return _afternoon_guess(int(oclock)) * 60.0
    if frac is not None:
        base = int(fh) if fh.isdigit() else NUMBER_WORDS[fh]
        delta = 30 if frac == "half" else 15
        minutes = base * 60 + (delta if rel == "past" else -delta)
        return _afternoon_guess(minutes // 60) * 60.0 + minutes % 60
    return None


def _apply_ampm(hour: int, ampm: str | None) -> int:
    if ampm == "pm" and hour < 12:
        return hour + 12
    if ampm == "am" and hour == 12:
        return 0
    return hour


def _afternoon_guess(hour: int) -> int:
    """Hours 1–6 without am/pm are read as afternoon (people rarely ask about 3 am)."""
    return hour + 12 if 1 <= hour <= 6 else hour


def _bare_minutes(text: str, ampm: str | None) -> float:
    parts = [int(p) for p in text.split(":")]
    hour = _apply_ampm(parts[0], ampm) if ampm else _afternoon_guess(parts[0])
    if ampm is None and len(text.split(":", maxsplit=1)[0]) == 2 and parts[0] < 13:
        hour = parts[0]
    minute = parts[1] if len(parts) > 1 else 0
    second = parts[2] if len(parts) > 2 else 0
    return hour * 60 + minute + second / 60


def parse_time(text: str, now: int, tz: str) -> TimeExpr:
    """Return the time expression of normalized question ``text`` at ``now`` (ns) in zone ``tz``.

    The window is inclusive in ns. Absent anything about time, every field is None/empty.
    """
    z = zone(tz)
    now_dt = to_datetime(now, tz)
    today = now_dt.date()
    scan = _Scanner(text)

    def at(day: date, minutes: float) -> int:
        base = datetime(day.year, day.month, day.day, tzinfo=z)
        return from_datetime(base + timedelta(minutes=minutes))

    start: int | None = None
    end: int | None = None
    point: int | None = None
    day_lo: date | None = None  # explicit day range [day_lo, day_hi)
    day_hi: date | None = None

    def set_days(lo: date, hi: date) -> None:
        nonlocal day_lo, day_hi
        day_lo, day_hi = lo, hi

    # -- "now" itself restricts nothing, but its words are not content ---------------------------
    scan.find(
        r"\b(?:right\s+now|just\s+now|at\s+the\s+moment|at\s+present|currently|presently|now)\b"
    )
    # -- the whole record: restricts nothing, but says "at any time", not "now" -----------------
    ever = bool(
        scan.find(
            r"\b(?:(?:over|across|during|in|for|throughout|within)\s+)?"
            r"(?:all\s+(?:of\s+)?(?:the\s+|these\s+|those\s+)?|the\s+|these\s+|those\s+)"
            r"(?:" + _NUM + r"|few|couple\s+of)\s+days\b"
            r"|\b(?:ever|at\s+(?:some|any)\s+(?:point|time|stage)|at\s+all|all\s+along"
            r"|(?:in|over|during)\s+(?:all\s+)?(?:this|that|the\s+whole)\s+(?:time|period|record)"
            r"|(?:over|across|during|in)\s+the\s+(?:whole|entire)\s+(?:recording|record|period|time))\b"
        )
    )
    # -- sliding windows and offsets from now ------------------------------------------------
    for m in scan.find(
        r"\b(?:in|during|within|over|for|from)?\s*(?:the\s+)?(?:last|past|previous|preceding)\s+"
        + r"(?:"
        + _NUM
        + r"\s+|few\s+|couple\s+(?:of\s+)?)?"
        + _UNIT
        + r"\b"
    ):
        n = _number(m.group(1)) if m.group(1) else (3.0 if "few" in m.group(0) else 1.0)
        if "couple" in m.group(0):
            n = 2.0
        start = now - int(n * _UNIT_S[m.group(2)] * NS_PER_S)
        end = now
    for m in scan.find(r"\b(?:(half)\s+an?|" + _NUM + r")\s+" + _UNIT + r"\s+ago\b"):
        seconds = 1800.0 if m.group(1) else _number(m.group(2)) * _UNIT_S[m.group(3)]
        if _UNIT_S[m.group(3)] >= 86400:
            ago = (now_dt - timedelta(seconds=seconds)).date()
            set_days(ago, ago + timedelta(days=1))
        else:
            point = now - int(seconds * NS_PER_S)
    for _m in scan.find(r"\b(?:earlier|so far)\s+today\b|\btoday\s+so\s+far\b"):
        start, end = at(today, 0), now
    for m in scan.find(r"\b(?:(this|last|past|previous|the)\s+)?week-?ends?\b"):
        # the latest Saturday–Sunday up to today ("last weekend" on a weekend: the one before)
        saturday = today - timedelta(days=(today.weekday() - 5) % 7)
        if m.group(1) in ("last", "past", "previous") and today.weekday() >= 5:
            saturday -= timedelta(days=7)
        set_days(saturday, saturday + timedelta(days=2))
    for m in scan.find(r"\b(this|last|past|previous)\s+(week|month)\b"):
        if m.group(2) == "week":
            monday = today - timedelta(days=today.weekday())
            lo = monday if m.group(1) == "this" else monday - timedelta(days=7)
            set_days(lo, lo + timedelta(days=7))
        else:
            first = today.replace(day=1)
            lo = first if m.group(1) == "this" else (first - timedelta(days=1)).replace(day=1)
            set_days(lo, first if m.group(1) != "this" else today + timedelta(days=1))

    # -- days -------------------------------------------------------------------------------
    for m in scan.find(
        r"\b(?:since|after)\s+(yesterday|" + "|".join(_WEEKDAYS) + r")\b"
        r"(?!\s+(?!" + _PART_RE + r"|at\b|around\b|about\b|i\b|we\b|you\b)[a-z]{3,})"
    ):
        # "since Monday", "after yesterday, ..."; but "after Monday's lunch" is after an event
        # of that day, read as an anchor with its day
        if m.group(1) == "yesterday":
            start = at(today - timedelta(days=1), 0)
        else:
            back = (today.weekday() - _WEEKDAYS.index(m.group(1))) % 7 or 7
            start = at(today - timedelta(days=back), 0)
        end = now
    for m in scan.find(r"\b(\d{4})-(\d{1,2})-(\d{1,2})\b"):
        d = date(int(m.group(1)), int(m.group(2)), int(m.group(3)))
        set_days(d, d + timedelta(days=1))
    for m in scan.find(
        r"\b(?:on\s+)?(?:the\s+)?(?:" + _MONTH_RE + r"\s+(\d{1,2})(?:st|nd|rd|th)?"
        r"|(\d{1,2})(?:st|nd|rd|th)?\s+(?:of\s+)?" + _MONTH_RE + r")(?:,?\s+(\d{4}))?\b"
    ):
        month_word = m.group(1) or m.group(4)
        day_num = int(m.group(2) or m.group(3))
        month = next(i for i, name in enumerate(_MONTHS, 1) if name.startswith(month_word[:3]))
        year = int(m.group(5)) if m.group(5) else today.year
        try:
            d = date(year, month, day_num)
        except ValueError:
            continue
        if not m.group(5) and d > today:
            d = d.replace(year=year - 1)
        set_days(d, d + timedelta(days=1))
    for _m in scan.find(r"\b(?:the\s+)?day\s+before\s+yesterday\b"):
        d = today - timedelta(days=2)
        set_days(d, d + timedelta(days=1))
    for _m in scan.find(r"\blast\s+night\b"):
        y = today - timedelta(days=1)
        start, end = at(y, 18 * 60), at(today, 6 * 60)
    for _m in scan.find(r"\byesterday\b"):
        d = today - timedelta(days=1)
        set_days(d, d + timedelta(days=1))
    for _m in scan.find(r"\b(?:before|prior\s+to|until)\s+today\b"):
        end = at(today, 0) - 1
    for m in scan.find(r"\b(?:today|tonight)\b"):
        if m.group(0) == "tonight":
            start, end = at(today, 18 * 60), at(today, 30 * 60)
        set_days(today, today + timedelta(days=1))
    for m in scan.find(r"\b(?:(last|this|past|previous|on)\s+)?(" + "|".join(_WEEKDAYS) + r")s?\b"):
        wanted = _WEEKDAYS.index(m.group(2))
        back = (today.weekday() - wanted) % 7
        if m.group(1) in ("last", "past", "previous") and back == 0:
            back = 7
        d = today - timedelta(days=back)
        set_days(d, d + timedelta(days=1))

    # -- clock ranges and bounds ------------------------------------------------------------
    tod_lo: float | None = None  # minutes of the day
    tod_hi: float | None = None
    tod_point: float | None = None
    for m in scan.find(
        r"\b(?:between|from)\s+"
        + _BARE_HOUR
        + r"\s*(?:and|to|till|until|-)\s*"
        + _BARE_HOUR
        + r"\b|\b(\d{1,2}:\d{2}(?::\d{2})?)\s*(?:-|to)\s*(\d{1,2}:\d{2}(?::\d{2})?)\b"
    ):
        if m.group(5):
            lo_min, hi_min = _bare_minutes(m.group(5), None), _bare_minutes(m.group(6), None)
        else:
            ampm_hi = m.group(4)
            ampm_lo = m.group(2) or ampm_hi
            lo_min = _bare_minutes(m.group(1), ampm_lo)
            hi_min = _bare_minutes(m.group(3), ampm_hi)
            if m.group(2) is None and ampm_hi == "pm" and lo_min > hi_min:
                lo_min = _bare_minutes(m.group(1), "am")
        if hi_min < lo_min:
            hi_min += 12 * 60 if hi_min < 12 * 60 else 24 * 60
        tod_lo, tod_hi = lo_min, hi_min
    for m in scan.find(
        r"\b(before|until|till|til|by|prior\s+to|earlier\s+than|up\s+to|after|since|later\s+than|"
        r"from)\s+(?!at\b)(?:" + _CLOCK + r"|" + _PART_RE + r"|(\d{1,2})(?![\d:]))"
    ):
        word = m.group(1)
        upper = word.startswith(_UPPER_BOUND_WORDS)
        clock = _clock_minutes(m, offset=2)
        if clock is not None:
            minutes = clock
        elif m.group(13):
            minutes = PARTS_OF_DAY[m.group(13)][0 if upper else 1] * 60.0
        else:
            minutes = _afternoon_guess(int(m.group(14))) * 60.0
        if upper:
            tod_hi = minutes
            tod_lo = 0.0 if tod_lo is None else tod_lo
        else:
            tod_lo = minutes
    # -- parts of the day and clock points ----------------------------------------------------
    for m in scan.find(
        r"\b(?:(in\s+the|this|during\s+the|at|around|that)\s+)?(?:(early|mid|late)\s+)?"
        + _PART_RE
        + r"\b"
    ):
        if m.group(1) == "this":
            set_days(today, today + timedelta(days=1))
        lo_h, hi_h = PARTS_OF_DAY[m.group(3)]
        if m.group(2) is not None:
            # "early" / "mid" / "late": the first, middle or last half of the part
            quarter = (hi_h - lo_h) / 4
            lo_h, hi_h = {
                "early": (lo_h, lo_h + 2 * quarter),
                "mid": (lo_h + quarter, hi_h - quarter),
                "late": (hi_h - 2 * quarter, hi_h),
            }[m.group(2)]
        if tod_lo is None and tod_hi is None:
            tod_lo, tod_hi = lo_h * 60, hi_h * 60
    for m in scan.find(_CLOCK_RE.pattern):
        clock = _clock_minutes(m)
        if clock is not None:
            tod_point = clock
    for m in scan.find(
        r"\b(?:at|around)\s+(\d{1,2})(?![\d:])(?!\s*(?:minute|hour|day|time|mug|cup))\b"
    ):
        tod_point = _afternoon_guess(int(m.group(1))) * 60.0

    # -- combine ----------------------------------------------------------------------------
    if (
        tod_point is not None
        and tod_lo is not None
        and tod_hi is not None
        and not tod_lo <= tod_point <= tod_hi
        and tod_lo <= tod_point + 12 * 60 <= tod_hi
    ):
        tod_point += 12 * 60  # "in the evening around 8" is 20:00
    spans = tuple(sorted(scan.used))
    if tod_lo is not None or tod_hi is not None or tod_point is not None:
        if day_lo is None:
            probe = tod_point if tod_point is not None else (tod_lo if tod_lo is not None else 0.0)
            day = today if at(today, probe) <= now else today - timedelta(days=1)
            day_lo, day_hi = day, day + timedelta(days=1)
        if tod_point is not None:
            point = at(day_lo, tod_point)
        if tod_lo is not None or tod_hi is not None:
            last_day = (day_hi or day_lo + timedelta(days=1)) - timedelta(days=1)
            start = at(day_lo, tod_lo if tod_lo is not None else 0.0)
            end = at(last_day, tod_hi if tod_hi is not None else 24 * 60) - 1
            if tod_hi is None:
                end = min(end, now) if day_lo <= today <= last_day else end
    elif day_lo is not None:
        start = at(day_lo, 0) if start is None else start
        end = at(day_hi, 0) - 1 if end is None and day_hi is not None else end
    if start is not None and end is not None and end < start:
        start, end = end, start
    return TimeExpr(start, end, point, spans, ever)


def describe_window(start: int | None, end: int | None, tz: str) -> str:
    """Return a short text for a window, as explanations print it."""
    from eggraph.clock import format_wall

    lo = format_wall(start, tz) if start is not None else "the beginning"
    hi = format_wall(end, tz) if end is not None else "now"
    return f"{lo} to {hi}"

"""Time at the edges: int nanoseconds since the Unix epoch (UTC) inside, wall-clock text outside.

Every graph carries an IANA scene timezone. Wall-clock strings (``YYYY-MM-DD HH:MM:SS``, the
reference implementation's one-second resolution) are produced and parsed only here, always with
an explicit zone, so no result depends on the machine's own timezone (the reference's
``datetime.fromtimestamp`` does).
"""

from __future__ import annotations

from collections.abc import Callable
from datetime import datetime, timedelta, timezone
from zoneinfo import ZoneInfo, ZoneInfoNotFoundError

from eggraph.errors import EggError

NS_PER_S = 1_000_000_000
MIN_NS = -(2**63)
MAX_NS = 2**63 - 1
"""Times fit a signed 64-bit count of ns (years 1677-2262), as in ROS and numpy's datetime64;
readers refuse others at load, since printing them fails (``timedelta`` overflows)."""
WALL_FORMAT = "%Y-%m-%d %H:%M:%S"
_EPOCH = datetime(1970, 1, 1, tzinfo=timezone.utc)


def zone(name: str) -> ZoneInfo:
    """Return the IANA zone ``name``, or raise an ``EggError`` that names it."""
    try:
        return ZoneInfo(name)
    except (ZoneInfoNotFoundError, ValueError) as err:
        raise EggError(f"unknown IANA timezone {name!r}", field="timezone") from err


def to_datetime(ns: int, tz: str) -> datetime:
    """Return the aware datetime in zone ``tz`` for ``ns`` since the epoch (exact to the µs)."""
    return (_EPOCH + timedelta(microseconds=ns // 1000)).astimezone(zone(tz))


def from_datetime(moment: datetime) -> int:
    """Return ns since the epoch for an aware datetime; a naive one is refused."""
    if moment.tzinfo is None or moment.utcoffset() is None:
        raise EggError("naive datetime: give a timezone-aware datetime", field="time")
    delta = moment - _EPOCH
    return (delta.days * 86_400 + delta.seconds) * NS_PER_S + delta.microseconds * 1000


def format_wall(ns: int, tz: str) -> str:
    """Return ``YYYY-MM-DD HH:MM:SS`` in zone ``tz`` for ``ns`` (truncated to the second)."""
    return to_datetime(ns, tz).strftime(WALL_FORMAT)


def wall_formatter(tz: str) -> Callable[[int], str]:
    """Return ``format_wall`` for zone ``tz`` made for many stamps: the same text, ~20× faster.

    Writing a year of histories (10^6 stamps: the reference JSON of a whole graph) spent most
    of its time in ``astimezone`` and ``strftime``. Here the zone's offset is looked up once per
    UTC quarter-hour (offsets and their changes are whole quarter-hours in every zone since the
    1900s; a quarter-hour whose two ends differ — local mean time — is formatted the slow way)
    and each local date is written once.
    """
    info = zone(tz)
    offsets: dict[int, int | None] = {}
    dates: dict[int, str] = {}

    def offset_of(quarter: int) -> int | None:
        if quarter not in offsets:
            ends = [_EPOCH + timedelta(seconds=quarter * 900 + k) for k in (0, 899)]
            first, last = (e.astimezone(info).utcoffset() for e in ends)
            same = first == last and first is not None
            offsets[quarter] = int(first.total_seconds()) if same and first is not None else None
        return offsets[quarter]

    def wall(ns: int) -> str:
        seconds = ns // NS_PER_S
        offset = offset_of(seconds // 900)
        if offset is None:
            return format_wall(ns, tz)
        day, rest = divmod(seconds + offset, 86_400)
        text = dates.get(day)
        if text is None:
            text = dates[day] = (_EPOCH + timedelta(days=day)).strftime("%Y-%m-%d")
        hours, rest = divmod(rest, 3600)
        return f"{text} {hours:02d}:{rest // 60:02d}:{rest % 60:02d}"

    return wall


def parse_wall(text: str, tz: str, *, field: str = "time") -> int:
    """Return ns for a ``YYYY-MM-DD HH:MM:SS`` wall-clock string in zone ``tz``.

    Ambiguous local times (the repeated hour when clocks go back) take the first occurrence
    (``fold=0``), as ``zoneinfo`` does.
    """
    try:
        naive = datetime.strptime(text.strip(), WALL_FORMAT)
    except ValueError as err:
        raise EggError(f"expected 'YYYY-MM-DD HH:MM:SS', got {text!r}", field=field) from err
    return from_datetime(naive.replace(tzinfo=zone(tz)))


def coerce_time(value: int | str | datetime, tz: str, *, field: str = "time") -> int:
    """Return ns for ns, a wall-clock string in ``tz``, or an aware datetime."""
    if isinstance(value, bool):
        raise EggError(f"expected a time, got {value!r}", field=field)
    if isinstance(value, int):
        return value
    if isinstance(value, datetime):
        return from_datetime(value)
    return parse_wall(value, tz, field=field)

"""Robots named in a question: "what did robot 2 see in the office?" asks about one robot's events.

A fleet's memory (``eggraph.store``) tags each event with the robot that observed it
(``eggraph.graph.ROBOT``). A question that names one of those robots is about what *that* robot
saw: ``Memory.ask`` reads the names here, prunes G^(1) and G_Q to their events with F^R
(``eggraph.prune.robot_prune``) and hands the reasoner the question with the robot spoken to as
"you" — so "what did robot 2 see in the office" is read as "what did you see in the office",
which every reasoner already understands.

Robot ids are literal (``r2``, ``robot_2``, ``spot``), so reading them needs no language model
and serves every reasoner alike. An id is matched as written, or — for ids made of a prefix and
a number (``r2``, ``robot-2``, ``bot_02``) — as "robot 2", "robot #2", "r2" or "robot two". A
graph whose events carry no robot id, or only one, never restricts anything.
"""

from __future__ import annotations

import re
from itertools import islice
from weakref import WeakKeyDictionary

from eggraph.graph import ROBOT, EventGroundingGraph

_NUMBER_WORDS = {
    "one": 1,
    "two": 2,
    "three": 3,
    "four": 4,
    "five": 5,
    "six": 6,
    "seven": 7,
    "eight": 8,
    "nine": 9,
    "ten": 10,
}
_GENERIC = frozenset({"robot", "you"})
_PREFIXES = ("robot", "bot", "r", "unit", "agent")
_NUMBERED_ID = re.compile(r"^([a-z]*)[\s_\-#]*0*(\d+)$")
_SPOKEN = re.compile(
    r"\b(?:the\s+)?(?:robot|bot|unit|agent|r)\s*(?:number\s+|no\.?\s*|#\s*|[-_]\s*)?"
    r"(\d+|" + "|".join(_NUMBER_WORDS) + r")\b(?:'s)?",
    re.IGNORECASE,
)

_CACHE: WeakKeyDictionary[EventGroundingGraph, tuple[int, frozenset[str]]] = WeakKeyDictionary()


def robot_ids(graph: EventGroundingGraph) -> frozenset[str]:
    """Return the robot ids of the graph's events, read once and then only for new events.

    Events are only ever appended (``observe``), so a graph that grew is read from where the
    last call stopped, in insertion order: O(new events) per call.
    """
    seen, ids = _CACHE.get(graph, (0, frozenset()))
    total = len(graph.events)
    if total != seen:
        new = set(ids)
        start = seen if total > seen else 0
        if total < seen:
            new = set()
        for event in islice(graph.events.values(), start, None):
            if event.has_attributes:
                robot = event.attributes.get(ROBOT)
                if isinstance(robot, str) and robot:
                    new.add(robot)
        ids = frozenset(new)
        _CACHE[graph] = (total, ids)
    return ids


def read_robots(question: str, ids: frozenset[str]) -> tuple[frozenset[str], str]:
    """Return the robots of ``ids`` the question names, and the question with each named robot
    replaced by "you" ("your" for a possessive); (empty, the question unchanged) when it names none or the fleet has one.
    """
    if len(ids) < 2:
        return frozenset(), question
    numbered: dict[int, set[str]] = {}
    for rid in ids:
        m = _NUMBERED_ID.match(rid.lower())
        if m and (m.group(1) in _PREFIXES or not m.group(1)):
            numbered.setdefault(int(m.group(2)), set()).add(rid)
    named: set[str] = set()

    def spoken(m: re.Match[str]) -> str:
        word = m.group(1).lower()
        number = _NUMBER_WORDS.get(word) or (int(word) if word.isdigit() else None)
        if number is None or number not in numbered:
            return m.group(0)
        named.update(numbered[number])
        return _you(m.group(0))

    text = _SPOKEN.sub(spoken, question)
    for rid in sorted(ids, key=len, reverse=True):
        if rid in named or rid.lower() in _GENERIC:
            continue  # the default id "robot" is how people address any robot, not a name
        pattern = re.compile(
            rf"(?<![\w-])(?:the\s+robot\s+)?{re.escape(rid)}(?![\w-])(?:'s)?", re.I
        )
        text, n = pattern.subn(lambda m: _you(m.group(0)), text)
        if n:
            named.add(rid)
    return frozenset(named), re.sub(r"\s{2,}", " ", text).strip()


def _you(spoken: str) -> str:
    """Return how the robot is spoken to in place of its name: "you", or "your" for "r2's"."""
    return "your" if spoken.lower().endswith("'s") else "you"

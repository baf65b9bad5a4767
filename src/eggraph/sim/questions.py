"""Ground-truth questions about the simulated history, answered from the truth log only.

Each question has a modality (the paper's text, binary, node, time point — §VI-A — and also time
interval, duration and position), an answer computed from the truth log (never from an EGG), the
truth facts it needs, and ``answerable``: whether the robot's observations alone give the same
answer. That is decided by computing every answer twice, once over all activities and once over
the observed ones only; questions about what the robot *saw* use the observed ones both times.

Relative times ("this morning", "yesterday afternoon") are relative to one current time ``now``
for the whole set, the evening of the last day; morning is 06:00–12:00, afternoon 12:00–18:00,
evening 18:00–24:00 local time, and an activity is "in" a window when it starts and ends inside it
(the time pruning F^T of §IV-B keeps events with T ⊆ T_Q).

``questions.csv`` keeps exactly the reference's three pipe-separated columns ``query|modality|
answer`` (binary as 0/1, node lists as Python-style lists of names, times ``YYYY-MM-DD
HH:MM:SS`` in the scene timezone). ``questions.jsonl`` has one record per question::

    {"id": "q0001", "question": str, "modality": str, "answer": ..., "now": "YYYY-MM-DD HH:MM:SS",
     "intent": str, "facts": [{"kind": "event", "id": int} | {"kind": "object", "name": str}],
     "answerable": bool, "window": [start, end] | null, "seed": int}

Beyond the paper's kinds the intents cover anchored sequences (``used_between``: what was used
between two events of one kind), ordinals beyond first and last (``nth_time``,
``nth_time_object``), quantifiers (``every_day``, ``always_used_for``, ``ever_in_room``),
categories of the simulator's classes (``category_used``, ``CATEGORIES``) and support places
(``where_support``: "on the white desk in the office"; ``what_on``). A support-place question is
answerable only when the furniture was an object of an observed event: a graph of the
observations has no other node for it.

with ``answer`` a string (text), a bool (binary), a sorted list of object names (node), a time
string (time_point), [start, end] time strings (time_interval), seconds (duration) or [x, y, z]
metres in the map frame (position).
"""

from __future__ import annotations

import json
from bisect import bisect_left
from collections import Counter
from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass
from datetime import date, timedelta
from itertools import pairwise
from typing import Any

from eggraph.clock import NS_PER_S, format_wall, parse_wall, to_datetime
from eggraph.sim import phrasing
from eggraph.sim.dice import Dice
from eggraph.sim.truth import Activity, Involvement, Placement, TruthLog, TruthObject
from eggraph.sim.world import NOUNS

MODALITIES = ("text", "binary", "node", "time_point", "time_interval", "duration", "position")

#: Day parts: name → (start hour, end hour), local time.
DAY_PARTS = {"morning": (6, 12), "afternoon": (12, 18), "evening": (18, 24)}

#: Kinds an object can be "used for", with the role it plays and the classes that can play it.
USES: dict[str, tuple[str, tuple[str, ...]]] = {
    "make_coffee": ("vessel", ("mug", "paper_cup")),
    "make_tea": ("vessel", ("mug",)),
    "drink_coffee": ("vessel", ("mug", "paper_cup")),
    "wash_mug": ("vessel", ("mug",)),
    "fill_bottle": ("bottle", ("water_bottle",)),
    "phone_call": ("phone", ("phone",)),
    "work_on_laptop": ("laptop", ("laptop",)),
    "read_book": ("book", ("book",)),
    "water_plant": ("can", ("watering_can",)),
    "eat_lunch": ("box", ("lunch_box",)),
}

INFINITIVES: dict[str, tuple[str, ...]] = {
    "make_coffee": ("make coffee", "brew a coffee"),
    "drink_coffee": ("drink coffee", "have a coffee"),
    "wash_mug": ("wash a mug", "do the dishes"),
    "fill_bottle": ("fill a water bottle", "refill a bottle"),
    "make_tea": ("make tea", "brew some tea"),
    "work_on_laptop": ("work on the laptop", "work at the computer"),
    "phone_call": ("take a phone call", "talk on the phone"),
    "water_plant": ("water a plant", "water the plants"),
    "read_book": ("read a book",),
    "eat_lunch": ("have lunch", "eat lunch"),
    "move_object": ("move something to another room",),
    "leave_on_table": ("leave something on a table",),
    "take_out_of_view": ("take something away",),
    "throw_away": ("throw something away",),
}

#: Categories of the simulator's own classes (class → category facts the questions ask by).
CATEGORIES: dict[str, tuple[str, ...]] = {
    "kitchen appliances": ("coffee_machine", "kettle"),
    "electronic devices": ("phone", "laptop", "tv", "coffee_machine"),
    "drinking vessels": ("mug", "paper_cup", "water_bottle"),
    "pieces of furniture": ("table", "desk", "chair", "shelf", "counter", "bench", "sofa"),
}

_ORDINALS = ("first", "second", "third", "fourth")
_NUMBER_WORDS = ("zero", "one", "two", "three", "four", "five", "six")
_PLURALS = {
    "mug": "mugs",
    "paper_cup": "paper cups",
    "water_bottle": "water bottles",
    "phone": "phones",
    "laptop": "laptops",
    "book": "books",
    "lunch_box": "lunch boxes",
    "kettle": "kettles",
    "plant": "plants",
    "table": "tables",
    "chair": "chairs",
    "watering_can": "watering cans",
}


@dataclass(frozen=True)
class Question:
    """One generated question with its truth answer."""

    question: str
    modality: str
    answer: Any
    intent: str
    facts: tuple[tuple[str, str | int], ...]
    answerable: bool
    window: tuple[int, int] | None = None


@dataclass(frozen=True)
class QuestionSet:
    """The generated questions and what they share: the current time and the scene timezone."""

    questions: list[Question]
    now: int
    timezone: str
    seed: int

    def __len__(self) -> int:
        return len(self.questions)

    def __iter__(self) -> Iterator[Question]:
        return iter(self.questions)


class _Index:
    """Look-ups over the truth log: activities per object and kind, windows, references."""

    def __init__(self, log: TruthLog) -> None:
        self.log = log
        self.tz = log.timezone
        self.activities = sorted(log.activities, key=lambda a: (a.start, a.id))
        self.starts = [a.start for a in self.activities]
        self.position = {a.id: i for i, a in enumerate(self.activities)}
        self.by_object: dict[str, list[Activity]] = {name: [] for name in log.objects}
        self.by_kind: dict[str, list[Activity]] = {}
        for activity in self.activities:
            self.by_kind.setdefault(activity.kind, []).append(activity)
            for name in activity.names():
                self.by_object[name].append(activity)
        self.start_date = date.fromisoformat(log.start_date)
        self.today = self.day_of(log.now)
        self.references = {name: _unique_references(obj, log) for name, obj in log.objects.items()}

    def day_of(self, ns: int) -> int:
        return (to_datetime(ns, self.tz).date() - self.start_date).days

    def at(self, day: int, hour: int) -> int:
        moment = self.start_date + timedelta(days=day)
        if hour >= 24:
            moment += timedelta(days=1)
            hour -= 24
        return parse_wall(f"{moment.isoformat()} {hour:02d}:00:00", self.tz)

    def within(
        self, window: tuple[int, int], observed: bool, kind: str | None = None
    ) -> list[Activity]:
        """Return the activities that start and end inside ``window`` (observed ones if asked)."""
        start, end = window
        found = []
        for activity in self.activities[bisect_left(self.starts, start) :]:
            if activity.start >= end:
                break
            if (
                activity.end <= end
                and (kind is None or activity.kind == kind)
                and (activity.observed or not observed)
            ):
                found.append(activity)
        return found

    def wall(self, ns: int) -> str:
        return format_wall(ns, self.tz)

    def clock(self, ns: int) -> str:
        return format_wall(ns, self.tz)[11:16]

    def ref(self, name: str, dice: Dice) -> str:
        return dice.pick(self.references[name])

    def support_phrase(self, support: str | None) -> str:
        if support is None:
            return "somewhere unknown"
        owner = self.log.objects[support.split(":")[0]]
        room = owner.history[0].room or ""
        return f"the {NOUNS[owner.object_class][0]} in the {room.replace('_', ' ')}"

    def place_phrase(self, support: str) -> str:
        """Return "the white desk in the office": the furniture under a support, and its room."""
        owner = self.log.objects[self.log.owner_of(support) or support]
        room = (owner.history[0].room or "").replace("_", " ")
        return f"the {owner.colour} {NOUNS[owner.object_class][0]} in the {room}"

    def seen_objects(self) -> set[str]:
        """Return the objects of observed activities: the only ones a graph of them can name."""
        return {n for a in self.activities if a.observed for n in a.names()}

    def room_phrase(self, room: str | None) -> str:
        return (room or "nowhere").replace("_", " ")


def _unique_references(obj: TruthObject, log: TruthLog) -> list[str]:
    """Return the ways to refer to ``obj`` that no other object of its class fits."""
    noun = NOUNS[obj.object_class][0]
    same = [
        o for o in log.objects.values() if o.object_class == obj.object_class and o.name != obj.name
    ]
    pattern = {
        "striped": f" with {obj.accent} stripes",
        "dotted": f" with {obj.accent} dots",
        "checked": f" with a {obj.accent} check pattern",
    }.get(obj.pattern, "")
    material = "" if phrasing.redundant_material(obj.colour, obj.material, noun) else obj.material
    options: list[tuple[str, Callable[[TruthObject], bool]]] = [
        (f"the {noun}", lambda o: True),
        (f"the {obj.colour} {noun}", lambda o: o.colour == obj.colour),
        (
            f"the {obj.colour} {material} {noun}" if material else "",
            lambda o: o.colour == obj.colour and o.material == obj.material,
        ),
        (
            f"the {obj.colour} {material} {noun}{pattern}" if material and pattern else "",
            lambda o: (
                o.colour == obj.colour and o.material == obj.material and o.pattern == obj.pattern
            ),
        ),
        (
            f"the {obj.colour} {noun}{pattern}" if pattern else "",
            lambda o: o.colour == obj.colour and o.pattern == obj.pattern,
        ),
    ]
    if not obj.portable:
        room = obj.history[0].room or ""
        options.append(
            (
                f"the {noun} in the {room.replace('_', ' ')}",
                lambda o: (o.history[0].room or "") == room,
            )
        )
    found = [text for text, clash in options if text and not any(clash(o) for o in same)]
    return found or [f"the {noun} named {obj.name}"]


# --- time phrases ----------------------------------------------------------------------------


def _day_phrase(index: _Index, day: int, dice: Dice) -> str:
    back = index.today - day
    if back == 0:
        return "today"
    if back == 1:
        return "yesterday"
    moment = index.start_date + timedelta(days=day)
    if back < 7 and dice.chance(0.6):
        return f"on {moment.strftime('%A')}"
    if back < 7 and dice.chance(0.5):
        return f"{_NUMBER_WORDS[back]} days ago"
    return f"on {moment.isoformat()}"


def _window_for(index: _Index, activity: Activity, dice: Dice) -> tuple[str, tuple[int, int]]:
    """Return a time phrase and its window that contain ``activity`` (day part, day or clock)."""
    day = index.day_of(activity.start)
    style = dice.index(3)
    hour = to_datetime(activity.start, index.tz).hour
    part = next((p for p, (a, b) in DAY_PARTS.items() if a <= hour < b), None)
    if style == 0 and part is not None:
        a, b = DAY_PARTS[part]
        window = (index.at(day, a), index.at(day, b))
        if window[0] <= activity.start and activity.end <= window[1]:
            back = index.today - day
            if back == 0:
                return f"this {part}", window
            if back == 1:
                return (f"yesterday {part}" if part != "evening" else "yesterday evening"), window
            return f"{_day_phrase(index, day, dice)} in the {part}", window
    if style == 1:
        return _day_phrase(index, day, dice), (index.at(day, 0), index.at(day, 24))
    minute = 60 * NS_PER_S
    lead = int(dice.uniform(3, 40)) * minute
    trail = int(dice.uniform(3, 40)) * minute
    start = (activity.start - lead) // minute * minute
    end = -(-(activity.end + trail) // minute) * minute
    return f"between {index.clock(start)} and {index.clock(end)} {_day_phrase(index, day, dice)}", (
        start,
        end,
    )


# --- the intents -----------------------------------------------------------------------------


Maker = Callable[[_Index, Dice], Question | None]


def _facts(
    activities: Iterable[Activity], names: Iterable[str] = ()
) -> tuple[tuple[str, str | int], ...]:
    events = sorted({a.id for a in activities})
    return tuple([("event", e) for e in events] + [("object", n) for n in sorted(set(names))])


def _portable_names(index: _Index) -> list[str]:
    return [n for n, o in index.log.objects.items() if o.portable]


def _involvement(activity: Activity, name: str) -> Involvement:
    return next(i for i in activity.involved if i.name == name)


def _last(activities: list[Activity], observed: bool) -> Activity | None:
    for activity in reversed(activities):
        if activity.observed or not observed:
            return activity
    return None


def _where_text(index: _Index, placement: Placement, activity: Activity | None) -> str:
    if placement.room is None:
        room = index.room_phrase(activity.room if activity else None)
        return f"It is not in any room: the person took it out of the {room}."
    return f"On {index.support_phrase(placement.support)}."


def _where_last_seen(index: _Index, dice: Dice) -> Question | None:
    name = dice.pick(_portable_names(index))
    seen = _last(index.by_object[name], observed=True)
    if seen is None:
        return None
    after = _involvement(seen, name).after
    if after.room is None:
        answer = (
            f"In the {index.room_phrase(seen.room)}, in the person's hands as they left the room."
        )
    else:
        answer = f"On {index.support_phrase(after.support)}."
    ref = index.ref(name, dice)
    text = dice.pick(
        (
            f"Where was {ref} last seen?",
            f"Where did the robot last see {ref}?",
            f"Where was {ref} the last time the robot saw it?",
            f"Can you tell me where {ref} was last seen?",
        )
    )
    return Question(text, "text", answer, "where_last_seen", _facts([seen], [name]), True)


def _where_now(index: _Index, dice: Dice) -> Question | None:
    name = dice.pick(_portable_names(index))
    history = index.by_object[name]
    truth_act = _last(history, observed=False)
    truth = index.log.objects[name].at(index.log.now)
    seen = _last(history, observed=True)
    belief = _involvement(seen, name).after if seen else None
    answerable = belief is not None and (belief.room, belief.support) == (truth.room, truth.support)
    ref = index.ref(name, dice)
    text = dice.pick(
        (
            f"Where is {ref} now?",
            f"Where can I find {ref}?",
            f"Where is {ref} at the moment?",
            f"I am looking for {ref}. Where is it?",
            f"Where would I find {ref} right now?",
        )
    )
    facts = _facts([truth_act] if truth_act else [], [name])
    return Question(
        text, "text", _where_text(index, truth, truth_act), "where_now", facts, answerable
    )


def _position_last_seen(index: _Index, dice: Dice) -> Question | None:
    name = dice.pick(_portable_names(index))
    seen = _last(index.by_object[name], observed=True)
    if seen is None:
        return None
    position = [round(v, 3) for v in _involvement(seen, name).last_position]
    ref = index.ref(name, dice)
    text = dice.pick(
        (
            f"At what position (x, y, z) was {ref} last seen?",
            f"Give the coordinates of {ref} when the robot last saw it.",
            f"What were the map coordinates of {ref} the last time it was seen?",
        )
    )
    return Question(text, "position", position, "position_last_seen", _facts([seen], [name]), True)


def _position_now(index: _Index, dice: Dice) -> Question | None:
    name = dice.pick(_portable_names(index))
    truth = index.log.objects[name].at(index.log.now)
    if truth.position is None:
        return None
    history = index.by_object[name]
    seen = _last(history, observed=True)
    belief = _involvement(seen, name).resting_position if seen else None
    truth_act = _last(history, observed=False)
    ref = index.ref(name, dice)
    text = dice.pick(
        (
            f"Where exactly is {ref} right now? Give x, y and z.",
            f"What is the current position of {ref} in the map?",
            f"Give me the coordinates of {ref} as it is now.",
        )
    )
    facts = _facts([truth_act] if truth_act else [], [name])
    return Question(
        text,
        "position",
        [round(v, 3) for v in truth.position],
        "position_now",
        facts,
        belief == truth.position,
    )


def _last_used_room(index: _Index, dice: Dice) -> Question | None:
    name = dice.pick(_portable_names(index))
    history = index.by_object[name]
    seen_variant = dice.chance(0.5)
    truth = _last(history, observed=seen_variant)
    belief = _last(history, observed=True)
    if truth is None:
        return None
    ref = index.ref(name, dice)
    if seen_variant:
        text = dice.pick(
            (
                f"Which room was {ref} last seen used in?",
                f"In which room did the robot last see someone use {ref}?",
                f"Where was {ref} last seen in use? Name the room.",
            )
        )
    else:
        text = dice.pick(
            (
                f"Which room was {ref} last used in?",
                f"In which room was {ref} used most recently?",
                f"Name the room where {ref} was last used.",
            )
        )
    answerable = belief is not None and belief.room == truth.room
    return Question(
        text,
        "text",
        index.room_phrase(truth.room),
        "last_used_room",
        _facts([truth], [name]),
        answerable,
    )


def _ever_used_for(index: _Index, dice: Dice) -> Question | None:
    kind = dice.pick(list(USES))
    role, classes = USES[kind]
    names = [n for n, o in index.log.objects.items() if o.object_class in classes]
    if not names:
        return None
    name = dice.pick(names)
    uses = [
        a
        for a in index.by_kind.get(kind, [])
        if any(i.name == name and i.role == role for i in a.involved)
    ]
    truth = bool(uses)
    belief = any(a.observed for a in uses)
    ref = index.ref(name, dice)
    purpose = dice.pick(phrasing.KINDS[kind].purposes)
    text = dice.pick(
        (
            f"Was {ref} ever used {purpose}?",
            f"Has {ref} ever been used {purpose}?",
            f"Did anyone ever use {ref} {purpose}?",
            f"Has the person used {ref} {purpose} at some point?",
        )
    )
    return Question(text, "binary", truth, "ever_used_for", _facts(uses, [name]), truth == belief)


def _anchor(index: _Index, dice: Dice, kinds: Iterable[str]) -> Activity | None:
    pool = [a for k in kinds for a in index.by_kind.get(k, [])]
    if not pool:
        return None
    observed = [a for a in pool if a.observed]
    return dice.pick(observed if observed and dice.chance(0.8) else pool)


def _used_for_between(index: _Index, dice: Dice) -> Question | None:
    anchor = _anchor(index, dice, USES)
    if anchor is None:
        return None
    when, window = _window_for(index, anchor, dice)
    truth = index.within(window, observed=False, kind=anchor.kind)
    belief = index.within(window, observed=True, kind=anchor.kind)
    names = sorted({n for a in truth for n in a.names()})
    seen = sorted({n for a in belief for n in a.names()})
    words = phrasing.KINDS[anchor.kind]
    gerund, purpose = dice.pick(words.gerunds), dice.pick(words.purposes)
    text = dice.pick(
        (
            f"Which objects were used {purpose} {when}?",
            f"What did the person use for {gerund} {when}?",
            f"List the objects involved in {gerund} {when}.",
            f"Which things did the person use {purpose} {when}?",
        )
    )
    return Question(
        text, "node", names, "used_for_between", _facts(truth, names), names == seen, window
    )


def _which_object_for(index: _Index, dice: Dice) -> Question | None:
    anchor = _anchor(index, dice, USES)
    if anchor is None:
        return None
    role, classes = USES[anchor.kind]
    when, window = _window_for(index, anchor, dice)

    def pick(acts: list[Activity]) -> list[str]:
        return sorted({i.name for a in acts for i in a.involved if i.role == role})

    truth_acts = index.within(window, observed=False, kind=anchor.kind)
    names = pick(truth_acts)
    seen = pick(index.within(window, observed=True, kind=anchor.kind))
    cls = index.log.objects[names[0]].object_class if names else classes[0]
    noun = NOUNS[cls][0]
    purpose = dice.pick(phrasing.KINDS[anchor.kind].purposes)
    text = dice.pick(
        (
            f"Which {noun} did the person use {purpose} {when}?",
            f"Which {noun} was used {purpose} {when}?",
            f"What {noun} did someone use {purpose} {when}?",
        )
    )
    return Question(
        text, "node", names, "which_object_for", _facts(truth_acts, names), names == seen, window
    )


def _count_seen(index: _Index, dice: Dice) -> Question | None:
    classes = sorted(
        {o.object_class for o in index.log.objects.values() if o.object_class in _PLURALS}
    )
    cls = dice.pick(classes)
    if dice.chance(0.5):
        seen = sorted(
            {
                n
                for a in index.activities
                if a.observed
                for n in a.names()
                if index.log.objects[n].object_class == cls
            }
        )
        text = dice.pick(
            (
                f"How many different {_PLURALS[cls]} has the robot seen?",
                f"How many distinct {_PLURALS[cls]} were seen in use?",
                f"Count the different {_PLURALS[cls]} the robot has observed being used.",
            )
        )
        acts = [a for a in index.activities if a.observed and set(a.names()) & set(seen)]
        return Question(text, "text", str(len(seen)), "count_seen", _facts(acts[-20:], seen), True)
    kinds = [k for k, (_, classes) in USES.items() if cls in classes]
    if not kinds:
        return None
    kind = dice.pick(kinds)
    role = USES[kind][0]

    def used(observed: bool) -> list[str]:
        return sorted(
            {
                i.name
                for a in index.by_kind.get(kind, [])
                if a.observed or not observed
                for i in a.involved
                if i.role == role and index.log.objects[i.name].object_class == cls
            }
        )

    truth, belief = used(False), used(True)
    purpose = dice.pick(phrasing.KINDS[kind].purposes)
    text = dice.pick(
        (
            f"How many different {_PLURALS[cls]} were used {purpose}?",
            f"How many distinct {_PLURALS[cls]} has the person used {purpose}?",
        )
    )
    acts = [a for a in index.by_kind.get(kind, []) if set(a.names()) & set(truth)]
    return Question(
        text, "text", str(len(truth)), "count_used", _facts(acts[-20:], truth), truth == belief
    )


def _left_on(index: _Index, dice: Dice) -> Question | None:
    def drops(activity: Activity) -> list[str]:
        return [
            i.name
            for i in activity.involved
            if i.after.support is not None
            and i.after.support != i.before.support
            and index.log.objects[i.after.support.split(":")[0]].object_class in ("table", "desk")
        ]

    pool = index.by_kind.get("leave_on_table", [])
    if not pool:
        return None
    observed = [a for a in pool if a.observed]
    anchor = dice.pick(observed if observed and dice.chance(0.85) else pool)
    table = _involvement(anchor, drops(anchor)[0]).after.support if drops(anchor) else None
    if table is None:
        return None
    when, window = _window_for(index, anchor, dice)

    def left(observed: bool) -> tuple[list[str], list[Activity]]:
        names: set[str] = set()
        acts = []
        for a in index.within(window, observed):
            hits = [n for n in drops(a) if _involvement(a, n).after.support == table]
            if hits:
                names.update(hits)
                acts.append(a)
        return sorted(names), acts

    truth, acts = left(False)
    belief, _ = left(True)
    place = index.support_phrase(table)
    text = dice.pick(
        (
            f"The person left something on {place} {when}. What was it?",
            f"What was left on {place} {when}?",
            f"Which objects did the person put down on {place} {when}?",
            f"Someone left things on {place} {when}. Which objects?",
        )
    )
    return Question(text, "node", truth, "left_on", _facts(acts, truth), truth == belief, window)


def _first_seen_doing(index: _Index, dice: Dice) -> Question | None:
    kind = dice.pick(sorted(k for k in index.by_kind if k in INFINITIVES))
    acts = [a for a in index.by_kind[kind] if a.observed]
    if not acts:
        return None
    gerund = dice.pick(phrasing.KINDS[kind].gerunds)
    if dice.chance(0.5):
        first = acts[0]
        text = dice.pick(
            (
                f"What is the earliest time the person was seen {gerund}?",
                f"When was the person first seen {gerund}?",
                f"When did the robot first see the person {gerund}?",
            )
        )
        window = None
    else:
        chosen = dice.pick(acts)
        day = index.day_of(chosen.start)
        window = (index.at(day, 0), index.at(day, 24))
        first = next(a for a in acts if window[0] <= a.start < window[1])
        phrase = _day_phrase(index, day, dice)
        text = dice.pick(
            (
                f"When was the person first seen {gerund} {phrase}?",
                f"At what time {phrase} did the robot first see the person {gerund}?",
            )
        )
    return Question(
        text,
        "time_point",
        index.wall(first.start),
        "first_seen_doing",
        _facts([first]),
        True,
        window,
    )


def _last_time_doing(index: _Index, dice: Dice) -> Question | None:
    kind = dice.pick(sorted(k for k in index.by_kind if k in INFINITIVES))
    seen_variant = dice.chance(0.4)
    truth = _last(index.by_kind[kind], observed=seen_variant)
    belief = _last(index.by_kind[kind], observed=True)
    if truth is None:
        return None
    infinitive = dice.pick(INFINITIVES[kind])
    gerund = dice.pick(phrasing.KINDS[kind].gerunds)
    if seen_variant:
        text = dice.pick(
            (
                f"When was the person last seen {gerund}?",
                f"When did the robot last see the person {gerund}?",
            )
        )
    else:
        text = dice.pick(
            (
                f"When did the person last {infinitive}?",
                f"When was the last time the person was {gerund}?",
                f"What time did the person most recently {infinitive}?",
            )
        )
    return Question(
        text,
        "time_point",
        index.wall(truth.start),
        "last_time_doing",
        _facts([truth]),
        belief is truth,
    )


def _last_seen_time(index: _Index, dice: Dice) -> Question | None:
    name = dice.pick(_portable_names(index))
    seen = _last(index.by_object[name], observed=True)
    if seen is None:
        return None
    ref = index.ref(name, dice)
    text = dice.pick(
        (
            f"When was {ref} last seen?",
            f"At what time did the robot last see {ref}?",
            f"When did the robot see {ref} for the last time?",
        )
    )
    return Question(
        text, "time_point", index.wall(seen.end), "last_seen_time", _facts([seen], [name]), True
    )


def _duration(index: _Index, dice: Dice) -> Question | None:
    anchor = _anchor(index, dice, [k for k in index.by_kind if k in INFINITIVES])
    if anchor is None:
        return None
    when, window = _window_for(index, anchor, dice)
    truth = index.within(window, observed=False, kind=anchor.kind)
    belief = index.within(window, observed=True, kind=anchor.kind)
    total = round(sum(a.end - a.start for a in truth) / NS_PER_S, 1)
    gerund = dice.pick(phrasing.KINDS[anchor.kind].gerunds)
    text = dice.pick(
        (
            f"How long did the person spend {gerund} {when}?",
            f"For how long was the person {gerund} {when}?",
            f"What was the total time the person spent {gerund} {when}?",
        )
    )
    return Question(
        text, "duration", total, "duration", _facts(truth), len(belief) == len(truth), window
    )


def _interval(index: _Index, dice: Dice) -> Question | None:
    anchor = _anchor(index, dice, [k for k in index.by_kind if k in INFINITIVES])
    if anchor is None:
        return None
    when, window = _window_for(index, anchor, dice)
    truth = index.within(window, observed=False, kind=anchor.kind)
    if len(truth) != 1:
        return None
    infinitive = dice.pick(INFINITIVES[anchor.kind])
    text = dice.pick(
        (
            f"When did the person {infinitive} {when}? Give the start and end time.",
            f"From when to when did the person {infinitive} {when}?",
            f"During which time interval did the person {infinitive} {when}?",
        )
    )
    answer = [index.wall(anchor.start), index.wall(anchor.end)]
    return Question(
        text, "time_interval", answer, "interval", _facts(truth), anchor.observed, window
    )


def _describe_most_used(index: _Index, dice: Dice) -> Question | None:
    kind = dice.pick([k for k in USES if k in index.by_kind])
    role, _ = USES[kind]

    def winner(observed: bool) -> str | None:
        counts = Counter(
            i.name
            for a in index.by_kind[kind]
            if a.observed or not observed
            for i in a.involved
            if i.role == role
        )
        ranked = counts.most_common(2)
        if not ranked or (len(ranked) > 1 and ranked[0][1] == ranked[1][1]):
            return None
        return ranked[0][0]

    truth = winner(False)
    if truth is None:
        return None
    cls = index.log.objects[truth].object_class
    noun = NOUNS[cls][0]
    purpose = dice.pick(phrasing.KINDS[kind].purposes)
    text = dice.pick(
        (
            f"Describe the appearance of the {noun} used most often {purpose}.",
            f"What does the {noun} that is most frequently used {purpose} look like?",
            f"Which {noun} is used most often {purpose}? Describe how it looks.",
        )
    )
    acts = [a for a in index.by_kind[kind] if truth in a.names()]
    return Question(
        text,
        "text",
        index.log.objects[truth].caption,
        "describe_most_used",
        _facts(acts[-20:], [truth]),
        winner(True) == truth,
    )


def _what_happened(index: _Index, dice: Dice) -> Question | None:
    name = dice.pick(_portable_names(index))
    truth = _last(index.by_object[name], observed=False)
    if truth is None:
        return None
    belief = _last(index.by_object[name], observed=True)
    ref = index.ref(name, dice)
    text = dice.pick(
        (
            f"What happened to {ref}?",
            f"What was the last thing done with {ref}?",
            f"What did the person last do with {ref}?",
        )
    )
    answer = phrasing.capitalised(f"the person {truth.summary}.")
    return Question(text, "text", answer, "what_happened", _facts([truth], [name]), belief is truth)


def _before_after(index: _Index, dice: Dice) -> Question | None:
    anchor = _anchor(index, dice, [k for k in index.by_kind if k in INFINITIVES])
    if anchor is None:
        return None
    when, window = _window_for(index, anchor, dice)
    same = index.within(window, observed=False, kind=anchor.kind)
    if [a.id for a in same] != [anchor.id]:
        return None
    position = index.position[anchor.id]
    after = dice.chance(0.6)
    step = 1 if after else -1
    if not 0 <= position + step < len(index.activities):
        return None
    truth = index.activities[position + step]
    rest = index.activities[position + 1 :] if after else index.activities[position - 1 :: -1]
    belief = next((a for a in rest if a.observed), None)
    gerund = dice.pick(phrasing.KINDS[anchor.kind].gerunds)
    word = "after" if after else "before"
    text = dice.pick(
        (
            f"What did the person do right {word} {gerund} {when}?",
            f"What happened just {word} the person was {gerund} {when}?",
            f"What was the person doing {word} {gerund} {when}?",
        )
    )
    answer = phrasing.capitalised(f"the person {truth.summary}.")
    return Question(
        text,
        "text",
        answer,
        "before_after",
        _facts([anchor, truth]),
        anchor.observed and belief is truth,
        window,
    )


def _did_doing(index: _Index, dice: Dice) -> Question | None:
    anchor = _anchor(index, dice, [k for k in index.by_kind if k in INFINITIVES])
    if anchor is None:
        return None
    kind = anchor.kind
    if dice.chance(0.45):
        others = [k for k in index.by_kind if k in INFINITIVES and k != kind]
        if others:
            kind = dice.pick(others)
    when, window = _window_for(index, anchor, dice)
    truth = index.within(window, observed=False, kind=kind)
    belief = index.within(window, observed=True, kind=kind)
    gerund = dice.pick(phrasing.KINDS[kind].gerunds)
    infinitive = dice.pick(INFINITIVES[kind])
    if dice.chance(0.5):
        text = dice.pick(
            (
                f"Did the robot see the person {gerund} {when}?",
                f"Was the person seen {gerund} {when}?",
            )
        )
        return Question(text, "binary", bool(belief), "seen_doing", _facts(belief), True, window)
    text = dice.pick(
        (
            f"Did the person {infinitive} {when}?",
            f"Did someone {infinitive} {when}?",
            f"Was the person {gerund} at any point {when}?",
        )
    )
    return Question(
        text, "binary", bool(truth), "did_doing", _facts(truth), bool(truth) == bool(belief), window
    )


def _used_between(index: _Index, dice: Dice) -> Question | None:
    """Sequence anchored on two other events: "which objects were used between the two calls?"."""
    kind = dice.pick(sorted(k for k in index.by_kind if k in INFINITIVES))
    acts = index.by_kind[kind]
    pairs = [(a, b) for a, b in pairwise(acts) if index.day_of(a.start) == index.day_of(b.start)]
    if not pairs:
        return None
    first, second = dice.pick(pairs)
    day = index.day_of(first.start)
    window = (index.at(day, 0), index.at(day, 24))
    same_day = index.within(window, observed=False, kind=kind)
    seen_day = index.within(window, observed=True, kind=kind)
    k = same_day.index(first)

    def between(observed: bool) -> tuple[list[str], list[Activity]]:
        acts = [
            a
            for a in index.within((first.end, second.start), observed)
            if a.id not in (first.id, second.id)
        ]
        return sorted({n for a in acts for n in a.names()}), acts

    names, inside = between(False)
    seen, _ = between(True)
    if not names:
        return None
    gerund = dice.pick(phrasing.KINDS[kind].gerunds)
    phrase = _day_phrase(index, day, dice)
    if len(same_day) == 2:
        anchors = f"the two times the person was {gerund} {phrase}"
    else:
        anchors = (
            f"the {_ORDINALS[k]} and the {_ORDINALS[k + 1]} time the person was {gerund} {phrase}"
            if k + 1 < len(_ORDINALS)
            else ""
        )
    if not anchors:
        return None
    text = dice.pick(
        (
            f"Which objects were used between {anchors}?",
            f"What did the person use between {anchors}?",
        )
    )
    answerable = first.observed and second.observed and seen == names and seen_day == same_day
    facts = _facts([first, second, *inside], names)
    return Question(text, "node", names, "used_between", facts, answerable, window)


def _nth_time(index: _Index, dice: Dice) -> Question | None:
    """Ordinals beyond first and last: "when did the person make coffee for the second time?"."""
    kind = dice.pick(sorted(k for k in index.by_kind if k in INFINITIVES))
    if dice.chance(0.5):
        day = index.day_of(dice.pick(index.by_kind[kind]).start)
        window: tuple[int, int] | None = (index.at(day, 0), index.at(day, 24))
        phrase = " " + _day_phrase(index, day, dice)
    else:
        window, phrase = None, ""
    span = window or (index.activities[0].start, index.log.now + 1)
    truth = index.within(span, observed=False, kind=kind)
    seen = index.within(span, observed=True, kind=kind)
    if len(truth) < 2:
        return None
    n = dice.index(min(len(truth), len(_ORDINALS)) - 1) + 1
    target = truth[n]
    ordinal = _ORDINALS[n]
    answerable = len(seen) > n and seen[n] is target
    role = USES.get(kind)
    if role is not None and dice.chance(0.4):
        used = sorted(i.name for i in target.involved if i.role == role[0])
        noun = NOUNS[index.log.objects[used[0]].object_class][0] if used else "object"
        gerund = dice.pick(phrasing.KINDS[kind].gerunds)
        text = f"Which {noun} was used the {ordinal} time the person was {gerund}{phrase}?"
        facts = _facts([target], used)
        return Question(text, "node", used, "nth_time_object", facts, answerable, window)
    infinitive = dice.pick(INFINITIVES[kind])
    text = dice.pick(
        (
            f"When did the person {infinitive} for the {ordinal} time{phrase}?",
            f"At what time did the person {infinitive} for the {ordinal} time{phrase}?",
        )
    )
    wall = index.wall(target.start)
    return Question(text, "time_point", wall, "nth_time", _facts([target]), answerable, window)


def _every_day(index: _Index, dice: Dice) -> Question | None:
    """Quantifier over days: "did the person make coffee every day?"."""
    kind = dice.pick(sorted(k for k in index.by_kind if k in INFINITIVES))
    days = range(index.log.days)

    def daily(observed: bool) -> bool:
        found = {index.day_of(a.start) for a in index.by_kind[kind] if a.observed or not observed}
        return all(d in found for d in days)

    truth = daily(False)
    infinitive = dice.pick(INFINITIVES[kind])
    text = dice.pick(
        (
            f"Did the person {infinitive} every day?",
            f"Was there a day on which the person did not {infinitive}?",
        )
    )
    answer = truth if "every day" in text else not truth
    acts = index.by_kind[kind][-20:]
    return Question(text, "binary", answer, "every_day", _facts(acts), truth == daily(True))


def _always_used_for(index: _Index, dice: Dice) -> Question | None:
    """Universal quantifier over uses: "was the red mug always used for coffee?"."""
    kind = dice.pick([k for k in USES if k in index.by_kind])
    role, _ = USES[kind]
    used = sorted({i.name for a in index.by_kind[kind] for i in a.involved if i.role == role})
    if not used:
        return None
    name = dice.pick(used)

    def always(observed: bool) -> bool | None:
        acts = [a for a in index.by_kind[kind] if a.observed or not observed]
        if not acts:
            return None
        return all(any(i.name == name and i.role == role for i in a.involved) for a in acts)

    truth = always(False)
    ref = index.ref(name, dice)
    purpose = dice.pick(phrasing.KINDS[kind].purposes)
    gerund = dice.pick(phrasing.KINDS[kind].gerunds)
    text = dice.pick(
        (
            f"Was {ref} always the one used {purpose}?",
            f"Did the person always use {ref} {purpose}?",
            f"Was {ref} used every time the person was {gerund}?",
        )
    )
    acts = index.by_kind[kind][-20:]
    return Question(
        text, "binary", bool(truth), "always_used_for", _facts(acts, [name]), always(True) == truth
    )


def _ever_in_room(index: _Index, dice: Dice) -> Question | None:
    """Existential quantifier over an object's history: "was X ever in room Y?"."""
    name = dice.pick(_portable_names(index))
    history = index.log.objects[name].history
    rooms = sorted(index.log.rooms)
    visited = sorted({p.room for p in history if p.room is not None})
    room = dice.pick(visited if visited and dice.chance(0.5) else rooms)
    truth = room in visited
    seen = [a for a in index.by_object[name] if a.observed and a.room == room]
    ref = index.ref(name, dice)
    where = index.room_phrase(room)
    text = dice.pick((f"Was {ref} ever in the {where}?", f"Has {ref} ever been in the {where}?"))
    return Question(
        text, "binary", truth, "ever_in_room", _facts(seen[-20:], [name]), truth == bool(seen)
    )


def _category_used(index: _Index, dice: Dice) -> Question | None:
    """Categories: "which kitchen appliances were used this morning?" (``CATEGORIES``)."""
    category = dice.pick(sorted(CATEGORIES))
    classes = CATEGORIES[category]
    pool = [
        a
        for a in index.activities
        if any(index.log.objects[n].object_class in classes for n in a.names())
    ]
    if not pool:
        return None
    observed = [a for a in pool if a.observed]
    anchor = dice.pick(observed if observed and dice.chance(0.8) else pool)
    when, window = _window_for(index, anchor, dice)

    def used(observed: bool) -> tuple[list[str], list[Activity]]:
        acts = index.within(window, observed)
        names = {n for a in acts for n in a.names() if index.log.objects[n].object_class in classes}
        return sorted(names), [a for a in acts if set(a.names()) & names]

    names, acts = used(False)
    seen, _ = used(True)
    text = dice.pick(
        (f"Which {category} were used {when}?", f"What {category} did the person use {when}?")
    )
    return Question(
        text, "node", names, "category_used", _facts(acts, names), names == seen, window
    )


def _where_support(index: _Index, dice: Dice) -> Question | None:
    """Where = place + room: "where is the red mug?" → "On the white desk in the office."."""
    name = dice.pick(_portable_names(index))
    truth = index.log.objects[name].at(index.log.now)
    if truth.room is None or truth.support is None:
        return None
    history = index.by_object[name]
    seen = _last(history, observed=True)
    belief = _involvement(seen, name).after if seen else None
    owner = index.log.owner_of(truth.support)
    answerable = (
        belief is not None
        and (belief.room, index.log.owner_of(belief.support)) == (truth.room, owner)
        and owner in index.seen_objects()
    )
    ref = index.ref(name, dice)
    text = dice.pick(
        (
            f"Where is {ref}?",
            f"What is {ref} on, and in which room?",
            f"On which piece of furniture is {ref} now?",
        )
    )
    truth_act = _last(history, observed=False)
    facts = _facts([truth_act] if truth_act else [], [name, owner or name])
    answer = phrasing.capitalised(f"on {index.place_phrase(truth.support)}.")
    return Question(text, "text", answer, "where_support", facts, answerable)


def _what_on(index: _Index, dice: Dice) -> Question | None:
    """What rests on a piece of furniture now: "what is on the wooden table in the office?"."""
    now = index.log.now
    holders: dict[str, list[str]] = {}
    for name in _portable_names(index):
        placement = index.log.objects[name].at(now)
        owner = index.log.owner_of(placement.support) if placement.room is not None else None
        if owner is not None:
            holders.setdefault(owner, []).append(name)
    if not holders:
        return None
    owner = dice.pick(sorted(holders))
    truth = sorted(holders[owner])

    def believed(name: str) -> str | None:
        seen = _last(index.by_object[name], observed=True)
        after = _involvement(seen, name).after if seen else None
        return index.log.owner_of(after.support) if after and after.room else None

    belief = sorted(n for n in _portable_names(index) if believed(n) == owner)
    place = index.ref(owner, dice)
    if " named " in place:
        return None  # furniture people cannot tell apart by looks or room
    text = dice.pick((f"What is on {place} now?", f"Which objects are on {place} at the moment?"))
    answerable = belief == truth and owner in index.seen_objects()
    acts = [a for n in truth for a in index.by_object[n][-1:]]
    return Question(text, "node", truth, "what_on", _facts(acts, [*truth, owner]), answerable)


#: Each intent with its weight in the mix (roughly the paper's modality shares, then the new ones).
INTENTS: tuple[tuple[str, Maker, float], ...] = (
    ("where_last_seen", _where_last_seen, 1.0),
    ("where_now", _where_now, 0.8),
    ("last_used_room", _last_used_room, 1.0),
    ("count", _count_seen, 0.8),
    ("describe_most_used", _describe_most_used, 0.8),
    ("what_happened", _what_happened, 0.8),
    ("before_after", _before_after, 0.8),
    ("ever_used_for", _ever_used_for, 2.0),
    ("did_doing", _did_doing, 1.8),
    ("used_for_between", _used_for_between, 1.2),
    ("which_object_for", _which_object_for, 1.0),
    ("left_on", _left_on, 1.0),
    ("first_seen_doing", _first_seen_doing, 0.8),
    ("last_time_doing", _last_time_doing, 0.5),
    ("last_seen_time", _last_seen_time, 0.4),
    ("interval", _interval, 0.8),
    ("duration", _duration, 0.9),
    ("position_last_seen", _position_last_seen, 0.5),
    ("position_now", _position_now, 0.5),
    ("used_between", _used_between, 0.6),
    ("nth_time", _nth_time, 0.8),
    ("every_day", _every_day, 0.5),
    ("always_used_for", _always_used_for, 0.6),
    ("ever_in_room", _ever_in_room, 0.6),
    ("category_used", _category_used, 0.7),
    ("where_support", _where_support, 0.8),
    ("what_on", _what_on, 0.6),
)


def generate(
    log: TruthLog, seed: int, count: int = 100, unanswerable_share: float = 0.25
) -> QuestionSet:
    """Return ``count`` distinct questions about ``log`` (fewer if the history is too thin).

    Unanswerable questions are kept with probability ``unanswerable_share`` per draw, so most
    questions can be answered from what the robot saw and the rest are flagged.
    """
    dice = Dice(seed, "questions")
    index = _Index(log)
    made: list[Question] = []
    texts: set[str] = set()
    weights = [w for _, _, w in INTENTS]
    attempts = 0
    while len(made) < count and attempts < count * 40 and index.activities:
        attempts += 1
        _, maker, _ = INTENTS[dice.weighted(weights)]
        question = maker(index, dice)
        if question is None or question.question in texts:
            continue
        if not question.answerable and not dice.chance(unanswerable_share):
            continue
        texts.add(question.question)
        made.append(question)
    return QuestionSet(made, log.now, log.timezone, seed)


def csv_answer(question: Question) -> str:
    """Return the answer as the reference's CSV writes it (binary 0/1, lists Python-style)."""
    answer = question.answer
    if question.modality == "binary":
        return "1" if answer else "0"
    if question.modality in ("node", "time_interval", "position"):
        return repr(list(answer))
    return str(answer).replace("|", "/").replace("\n", " ")


def csv_text(questions: QuestionSet) -> str:
    """Return ``questions.csv``: header ``query|modality|answer`` and one line per question."""
    lines = ["query|modality|answer"]
    for q in questions:
        lines.append("|".join((q.question.replace("|", "/"), q.modality, csv_answer(q))))
    return "\n".join(lines) + "\n"


def jsonl_text(questions: QuestionSet) -> str:
    """Return ``questions.jsonl``: one JSON record per question (see the module docstring)."""
    now = format_wall(questions.now, questions.timezone)
    lines = []
    for number, q in enumerate(questions, start=1):
        record = {
            "id": f"q{number:04d}",
            "question": q.question,
            "modality": q.modality,
            "answer": q.answer,
            "now": now,
            "intent": q.intent,
            "facts": [
                {"kind": k, "id": v} if k == "event" else {"kind": k, "name": v} for k, v in q.facts
            ],
            "answerable": q.answerable,
            "window": [
                format_wall(q.window[0], questions.timezone),
                format_wall(q.window[1], questions.timezone),
            ]
            if q.window
            else None,
            "seed": questions.seed,
        }
        lines.append(json.dumps(record, sort_keys=True, ensure_ascii=False))
    return "".join(f"{line}\n" for line in lines)

"""Object mentions in free text: which nouns name objects, and what the sentence does with them.

Captioning models (VideoRefer in the EGG reference's memory, any VLM) describe a scene in
sentences; the EGG needs the objects an event touched and their roles (§IV-A: d^i_T). Without a
parser available offline, a mention is found against a vocabulary of household and office
objects (longest phrase first, plurals through lemminflect), and its role from the words before
it: a preposition (``from`` → source, ``into`` → destination, ``on`` → surface, ``with`` →
instrument) or a verb in -ing / present tense (``holding a mug`` → patient). The person — the
captioner's ``<object0>`` token, "a man", "he" — and what the person wears are never objects.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from functools import cache


def _set(text: str) -> frozenset[str]:
    """Return the words of ``text`` as a set (vocabularies read best as prose)."""
    return frozenset(text.split())


OBJECT_WORDS = _set(
    """
    apple backpack bag banana basket bin blender board book bookshelf bottle bowl box bread
    broom brush bucket cabinet can candle carton chair charger clock closet coffee_machine
    coffee_maker computer container counter countertop couch cup cupboard cushion cutting_board
    desk dish dish_soap dish_soap_bottle dishwasher door drawer dryer faucet file folder fork
    fridge frying_pan glass_jar hammer headphones jar jug kettle key keyboard knife ladle lamp
    laptop lid microwave mirror monitor mop mouse mug notebook oven paper paper_towel pan pen
    pencil phone picture pillow pitcher plant plate pot printer refrigerator remote rug scissors
    screen screwdriver shelf shoe sink soap sofa spatula sponge spoon stapler stool stove table
    tablet teapot television thermos toaster toilet towel trash_can tray tv umbrella vase wallet
    water_bottle whiteboard window wrench
    """
)
"""Object classes a caption may name (multi-word ones with ``_``)."""

PERSON_WORDS = _set(
    "person man woman men women people someone somebody individual guy lady boy girl he she "
    "they him her them his their user human"
)
"""Words for the person, who is the actor of every event, never one of its objects."""

WORN = _set(
    "shirt t-shirt tshirt glasses shorts pants jeans trousers jacket hoodie hat cap coat sweater "
    "dress skirt sleeve sleeves shoes socks hair beard watch"
)
"""What the person wears or has: described by captioners, never objects of the event."""

PERSON_TOKEN = re.compile(r"<object\d+>")
"""The captioner's token for the tracked person (``<object0>``)."""

_PREPOSITION_ROLES = {
    "from": "source",
    "off": "source",
    "out": "source",
    "into": "destination",
    "to": "destination",
    "onto": "surface",
    "on": "surface",
    "atop": "surface",
    "with": "instrument",
    "using": "instrument",
}
_SKIP = _set(
    "a an the this that his her their its my your some several two three other another of "
    "red blue green yellow black white grey gray silver brown orange pink purple small large "
    "big little empty full open closed dirty clean hot cold wooden metal glass plastic"
)
_NOT_ACTIONS = _set(
    "including wearing standing sitting looking facing containing during something nothing "
    "having being showing featuring"
)
"""-ing words before an object that do not act on it ("a counter including a mug")."""
_WORD = re.compile(r"[a-z]+(?:-[a-z]+)?|<object\d+>")


@dataclass(frozen=True, slots=True)
class Mention:
    """An object named in a text: its class, role, and the verb acting on it (if any)."""

    object_class: str
    role: str
    verb: str | None = None


@cache
def _singular(word: str) -> str:
    from lemminflect import getLemma

    if word in OBJECT_WORDS or word in WORN:
        return word
    lemmas = getLemma(word, upos="NOUN")
    return lemmas[0] if lemmas else word


def words(text: str) -> list[str]:
    """Return the lower-case words of ``text``; the person token is kept as one word."""
    return _WORD.findall(text.lower())


def mentions(text: str, vocabulary: frozenset[str] = OBJECT_WORDS) -> list[Mention]:
    """Return the objects ``text`` names, in order, once per class with its strongest role.

    A role from a verb or preposition beats a bare mention ("There is a sink" → ``seen``); the
    first such role wins.
    """
    tokens = words(text)
    found: dict[str, Mention] = {}
    i = 0
    while i < len(tokens):
        if PERSON_TOKEN.fullmatch(tokens[i]) or tokens[i] in PERSON_WORDS or tokens[i] in WORN:
            i += 1
            continue
        match = _longest(tokens, i, vocabulary)
        if match is None:
            i += 1
            continue
        object_class, width = match
        # "a water bottle ... the bottle": the short name refers back to the longer one.
        longer = [c for c in found if c.endswith("_" + object_class)]
        if longer:
            object_class = longer[0]
        role, verb = _role(tokens, i)
        current = found.get(object_class)
        if current is None or (current.role == "seen" and role != "seen"):
            found[object_class] = Mention(object_class, role, verb)
        i += width
    return list(found.values())


def _longest(tokens: list[str], i: int, vocabulary: frozenset[str]) -> tuple[str, int] | None:
    """Return the longest vocabulary phrase at ``tokens[i]`` (the last word singularized)."""
    for width in (3, 2, 1):
        if i + width > len(tokens):
            continue
        *head, last = tokens[i : i + width]
        phrase = "_".join([*head, _singular(last)])
        if phrase in vocabulary:
            return phrase, width
    return None


def _role(tokens: list[str], i: int) -> tuple[str, str | None]:
    """Return the role of the mention at ``tokens[i]`` from the words before it."""
    j = i - 1
    while j >= 0 and tokens[j] in _SKIP:
        j -= 1
    if j < 0:
        return "seen", None
    before = tokens[j]
    if before in _PREPOSITION_ROLES:
        if before == "using":
            return "instrument", "use"
        if before == "out" and j + 1 < len(tokens) and tokens[j + 1] == "of":
            return "source", None
        return _PREPOSITION_ROLES[before], None
    if before.endswith("ing") and len(before) > 4 and before not in _NOT_ACTIONS:
        return "patient", _verb(before)
    if before.endswith("s") and j > 0 and tokens[j - 1] in PERSON_WORDS | {"then", "and"}:
        return "patient", _verb(before)
    return "seen", None


@cache
def _verb(word: str) -> str:
    from lemminflect import getLemma

    lemmas = getLemma(word, upos="VERB")
    return lemmas[0] if lemmas else word

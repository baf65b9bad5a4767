"""How people word what happened: event captions, object roles, and references to objects.

The ground-truth event captions s_T and per-object role descriptions d_T (§III, §V-A) are phrased
with variety, as human annotators write them: several templates per activity, synonyms for the
object classes, and references that name colour, material or pattern or just the class. The
canonical ``summary`` of an activity is worded one fixed way and is what text answers quote.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from functools import cache
from string import Formatter

from eggraph.sim.dice import Dice
from eggraph.sim.world import NOUNS, WorldObject

PEOPLE = ("the person", "someone", "a person", "the user")


@dataclass(frozen=True)
class KindWords:
    """The words for one kind of activity.

    ``gerunds`` fill "when was the person seen ...", ``purposes`` fill "was X ever used ...",
    ``past`` fills canonical summaries ("made coffee"), ``captions`` are annotator templates with
    ``{p}`` (person), ``{room}`` and one slot per role, and ``roles`` the templates per role.
    """

    gerunds: tuple[str, ...]
    purposes: tuple[str, ...]
    past: str
    captions: tuple[str, ...]
    roles: dict[str, tuple[str, ...]]


KINDS: dict[str, KindWords] = {
    "make_coffee": KindWords(
        gerunds=("making coffee", "brewing coffee", "making a coffee"),
        purposes=("to make coffee", "for making coffee", "to brew coffee"),
        past="made coffee with {vessel} at {machine}",
        captions=(
            "{p} makes coffee with {vessel} at {machine}.",
            "{p} places {vessel} under {machine} and brews a coffee.",
            "{p} brews coffee into {vessel} using {machine}.",
            "Using {machine}, {p} fills {vessel} with fresh coffee.",
            "{p} prepares a coffee in {vessel} with {machine} in the {room}.",
        ),
        roles={
            "vessel": (
                "filled with coffee",
                "the cup the coffee is brewed into",
                "placed under the coffee machine and filled",
                "holds the freshly made coffee",
            ),
            "machine": (
                "brews the coffee",
                "used to make the coffee",
                "the appliance that makes the coffee",
                "switched on to brew a coffee",
            ),
        },
    ),
    "drink_coffee": KindWords(
        gerunds=("drinking coffee", "having a coffee", "having a coffee break"),
        purposes=("to drink coffee", "for drinking coffee"),
        past="drank from {vessel} at {furniture}",
        captions=(
            "{p} drinks coffee from {vessel} at {furniture}.",
            "{p} sits down at {furniture} and sips from {vessel}.",
            "{p} enjoys a hot drink from {vessel} at {furniture} in the {room}.",
            "{p} has a coffee break at {furniture}, drinking from {vessel}.",
        ),
        roles={
            "vessel": (
                "the person drinks from it",
                "used for drinking",
                "emptied while drinking",
                "put down after the drink",
            ),
            "furniture": (
                "where the person drinks",
                "the cup is set down on it",
                "the person sits at it",
            ),
        },
    ),
    "wash_mug": KindWords(
        gerunds=("washing a mug", "doing the dishes", "washing up"),
        purposes=("to wash the dishes", "for washing up", "to clean a mug"),
        past="washed {vessel} at {faucet}",
        captions=(
            "{p} washes {vessel} at the sink with {brush}.",
            "{p} rinses {vessel} under {faucet} and scrubs it with {brush}.",
            "{p} cleans {vessel} in the sink using {brush}.",
            "At the sink, {p} washes {vessel} under {faucet} and leaves it to dry.",
        ),
        roles={
            "vessel": (
                "being washed",
                "cleaned and left to dry",
                "scrubbed clean",
                "rinsed under the tap",
            ),
            "faucet": ("runs water for the washing", "turned on to rinse", "provides the water"),
            "brush": (
                "used to scrub the mug",
                "the brush the person cleans with",
                "scrubs the dishes",
            ),
        },
    ),
    "fill_bottle": KindWords(
        gerunds=("filling a water bottle", "refilling a bottle", "getting water"),
        purposes=("to get water", "for filling with water", "to carry water"),
        past="filled {bottle} at {faucet}",
        captions=(
            "{p} fills {bottle} with water from {faucet}.",
            "{p} refills {bottle} at the tap.",
            "{p} holds {bottle} under {faucet} until it is full.",
            "{p} gets some water into {bottle} at the sink.",
        ),
        roles={
            "bottle": ("filled with water", "refilled at the tap", "the bottle being filled"),
            "faucet": ("gives the water", "turned on to fill the bottle", "the tap used for water"),
        },
    ),
    "make_tea": KindWords(
        gerunds=("making tea", "brewing tea", "boiling water for tea"),
        purposes=("to make tea", "for making tea", "to boil water"),
        past="made tea with {kettle} in {vessel}",
        captions=(
            "{p} boils water in {kettle} and makes tea in {vessel}.",
            "{p} makes a cup of tea: {kettle} boils and the water goes into {vessel}.",
            "{p} pours hot water from {kettle} into {vessel} for tea.",
            "Using {kettle}, {p} brews tea in {vessel}.",
        ),
        roles={
            "kettle": ("boils the water", "used to heat water", "filled and switched on"),
            "vessel": ("filled with tea", "holds the tea", "the cup the tea is made in"),
            "faucet": ("fills the kettle", "provides the water for the kettle"),
        },
    ),
    "work_on_laptop": KindWords(
        gerunds=("working", "working on a laptop", "using the computer"),
        purposes=("to work", "for work", "to type"),
        past="worked on {laptop} at {desk}",
        captions=(
            "{p} works on {laptop} at {desk}.",
            "{p} opens {laptop} on {desk} and types for a while.",
            "{p} sits at {desk} working on {laptop}.",
            "{p} spends some time on {laptop} at {desk} in the {room}.",
        ),
        roles={
            "laptop": ("used for work", "opened and typed on", "the computer the person works on"),
            "desk": ("where the person works", "the laptop sits on it", "the workplace"),
        },
    ),
    "phone_call": KindWords(
        gerunds=("talking on the phone", "taking a phone call", "making a phone call"),
        purposes=("to make a call", "for a phone call", "to talk to someone"),
        past="took a phone call on {phone}",
        captions=(
            "{p} takes a phone call on {phone}.",
            "{p} talks on {phone} in the {room}.",
            "{p} answers {phone} and has a conversation.",
            "{p} makes a call with {phone} and then puts it down.",
        ),
        roles={
            "phone": (
                "used for a call",
                "the person talks on it",
                "answered and put down afterwards",
            ),
        },
    ),
    "water_plant": KindWords(
        gerunds=("watering the plant", "watering a plant", "looking after the plant"),
        purposes=("to water the plants", "for watering plants"),
        past="watered {plant} with {can}",
        captions=(
            "{p} waters {plant} with {can}.",
            "{p} gives {plant} some water from {can}.",
            "{p} tends to {plant}, pouring water from {can}.",
            "With {can} in hand, {p} waters {plant} in the {room}.",
        ),
        roles={
            "can": (
                "used to pour water",
                "the can the plant is watered with",
                "carried to the plant",
            ),
            "plant": ("gets watered", "receives water", "the plant being looked after"),
        },
    ),
    "move_object": KindWords(
        gerunds=("moving things around", "bringing something over", "carrying an object"),
        purposes=("to be moved to another room",),
        past="brought {item} to the {room}",
        captions=(
            "{p} brings {item} into the {room} and puts it on {support}.",
            "{p} carries {item} over and sets it down on {support}.",
            "{p} walks in with {item} and places it on {support}.",
            "{p} moves {item} here, onto {support}.",
        ),
        roles={
            "item": (
                "carried in and put down",
                "moved from another room",
                "brought over and placed",
            ),
        },
    ),
    "leave_on_table": KindWords(
        gerunds=("leaving things on the table", "putting something down"),
        purposes=("to be left on a table",),
        past="left {items} on {table}",
        captions=(
            "{p} leaves {items} on {table}.",
            "{p} puts {items} down on {table} and walks off.",
            "{p} sets {items} on {table}.",
            "{p} drops off {items} on {table} in the {room}.",
        ),
        roles={
            "item": ("left on the table", "put down and left behind", "placed on the table"),
            "table": ("where things are left", "something is put on it", "the table used"),
        },
    ),
    "take_out_of_view": KindWords(
        gerunds=("taking something away", "leaving with something"),
        purposes=("to be taken away",),
        past="took {items} out of the {room}",
        captions=(
            "{p} picks up {items} and takes {them} out of the room.",
            "{p} leaves the {room} carrying {items}.",
            "{p} grabs {items} and walks out.",
            "{p} takes {items} away.",
        ),
        roles={
            "item": ("taken out of the room", "carried away", "picked up and taken out of view"),
        },
    ),
    "throw_away": KindWords(
        gerunds=("throwing something away", "taking out the rubbish"),
        purposes=("to be thrown away",),
        past="threw away {cup}",
        captions=(
            "{p} throws away {cup}.",
            "{p} takes {cup} and disposes of it.",
            "{p} gets rid of {cup} after using it.",
        ),
        roles={"cup": ("thrown away", "disposed of after use", "taken to the bin")},
    ),
    "read_book": KindWords(
        gerunds=("reading", "reading a book"),
        purposes=("to read", "for reading"),
        past="read {book} at {furniture}",
        captions=(
            "{p} reads {book} at {furniture}.",
            "{p} sits at {furniture} with {book} and reads.",
            "{p} opens {book} on {furniture} and reads for a while.",
        ),
        roles={
            "book": ("read by the person", "opened and read", "the book being read"),
            "furniture": ("where the person reads", "the book lies on it"),
        },
    ),
    "eat_lunch": KindWords(
        gerunds=("eating lunch", "having lunch", "having a lunch break"),
        purposes=("to eat lunch", "for lunch"),
        past="ate lunch from {box} at {table}",
        captions=(
            "{p} eats lunch from {box} at {table}.",
            "{p} has lunch at {table}, eating from {box}.",
            "{p} opens {box} at {table} and eats.",
            "{p} takes a lunch break in the {room} with {box}.",
        ),
        roles={
            "box": ("holds the lunch", "opened and eaten from", "the person's lunch"),
            "table": ("where the person eats", "the lunch is eaten at it"),
        },
    ),
}


def reference(obj: WorldObject, dice: Dice, definite: bool = True) -> str:
    """Return a way an annotator might refer to ``obj`` ("the red ceramic mug", "a red cup")."""
    nouns = NOUNS[obj.object_class]
    noun = nouns[0] if dice.chance(0.6) else dice.pick(nouns)
    if not obj.portable and dice.chance(0.6):
        words = [noun]
    else:
        form = dice.index(5)
        colour = obj.colour
        material = "" if redundant_material(obj.colour, obj.material, noun) else obj.material
        if form == 0 or not material:
            words = [colour, noun]
        elif form == 1:
            words = [colour, material, noun]
        elif form == 2:
            words = [material, noun]
        elif form == 3:
            words = [noun]
        else:
            words = [colour, noun]
        if obj.pattern != "plain" and dice.chance(0.5):
            pattern_word = {"striped": "striped", "dotted": "dotted", "checked": "checked"}[
                obj.pattern
            ]
            words = [pattern_word, *words] if form != 3 else [obj.colour, pattern_word, noun]
    text = " ".join(words)
    if definite:
        return f"the {text}"
    return f"{'an' if text[0] in 'aeiou' else 'a'} {text}"


def redundant_material(colour: str, material: str, noun: str) -> bool:
    """Return whether naming ``material`` would repeat a word ("paper paper cup", "wooden wood")."""
    return (
        material in {"", colour, "wood" if colour == "wooden" else ""} or material in noun.split()
    )


def canonical(obj: WorldObject) -> str:
    """Return the fixed reference used in summaries and answers ("the black striped mug")."""
    pattern = {"striped": " striped", "dotted": " dotted", "checked": " checked"}.get(
        obj.pattern, ""
    )
    return f"the {obj.colour}{pattern} {obj.noun}"


def join_names(parts: Sequence[str]) -> str:
    """Return "a", "a and b" or "a, b and c"."""
    if len(parts) <= 1:
        return "".join(parts)
    return ", ".join(parts[:-1]) + " and " + parts[-1]


def capitalised(text: str) -> str:
    """Return ``text`` with its first letter upper-case."""
    return text[:1].upper() + text[1:]


def caption(kind: str, slots: dict[str, str], room: str, dice: Dice, plural: bool = False) -> str:
    """Return an annotator-style event caption for ``kind`` with the object references ``slots``."""
    fitting = [t for t in KINDS[kind].captions if _fields(t) <= {*slots, "p", "room", "them"}]
    template = dice.pick(fitting)
    person = dice.pick(PEOPLE)
    text = template.format(
        p=person, room=room.replace("_", " "), them="them" if plural else "it", **slots
    )
    return capitalised(text)


@cache
def _fields(template: str) -> frozenset[str]:
    return frozenset(name for _, name, _, _ in Formatter().parse(template) if name)


def role_description(kind: str, role: str, dice: Dice) -> str:
    """Return an annotator-style description of an object's role in the event."""
    return dice.pick(KINDS[kind].roles[role])


def summary(kind: str, slots: dict[str, str], room: str) -> str:
    """Return the canonical past-tense summary: "made coffee with the red mug at ... (coffee room)"."""
    text = KINDS[kind].past.format(room=room.replace("_", " "), **slots)
    return f"{text} in the {room.replace('_', ' ')}" if "{room}" not in KINDS[kind].past else text

"""Action-step logs (verb–object–preposition triplets per step) → EGG events with roles.

Egocentric action scene graphs annotate each step as triplets around a verb node::

    [["person", "verb", "pick-up"], ["pick-up", "dobj", "knife"],
     ["pick-up", "with", "hand2"], ["knife", "from", "drawer"]]

One JSON object per line (JSONL) holds a step: ``triplets``, its time (``start``/``end``, or
one ``time``: ns since the epoch or ``YYYY-MM-DD HH:MM:SS`` in the scene timezone), and
optionally ``location`` (a room name), ``id`` and ``summary``. Each step becomes an event node
(§IV-A) whose caption is composed from the triplets ("The person picks up the knife from the
drawer with hand2.") unless a summary is given, and whose objects carry their roles d^i_T:

- ``dobj`` → patient; ``with``/``using`` → instrument; ``from``/``off``/``out-of`` → source;
  ``to``/``into``/``in`` → destination; ``on``/``onto`` → surface; any other relation keeps its
  own name;
- hands (``hand``, ``hand1``, ``left-hand``, ...) are the manner of the action, kept in the
  event's ``manner`` attribute, never objects; neither is the person.

The same object word names the same object in every step; with a spatial layer (``graph``), a
word is first grounded to an existing object of that class (in the step's room when known).
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from eggraph.clock import parse_wall, zone
from eggraph.errors import EggError, LookupFailed, SourceError
from eggraph.graph import EventGroundingGraph, ObjectNode, RoomNode
from eggraph.importers.common import parse_json, read_text, rooms_of_object, slug, unique_name

ROLES = {
    "dobj": "patient",
    "obj": "patient",
    "with": "instrument",
    "using": "instrument",
    "from": "source",
    "off": "source",
    "out-of": "source",
    "out_of": "source",
    "to": "destination",
    "into": "destination",
    "in": "destination",
    "inside": "destination",
    "on": "surface",
    "onto": "surface",
    "on-top-of": "surface",
}
"""Triplet relation → role of the object it names (§IV-A's d^i_T)."""

ACTORS = frozenset({"person", "camera-wearer", "camera_wearer", "cw", "c", "human", "actor"})
"""Subjects of the verb triplet: the person acting, never an object."""

_HAND = re.compile(r"^(left[-_ ]?|right[-_ ]?)?hands?[-_ ]?\d*$")

MAX_NS = 2**63 - 1


@dataclass(frozen=True, slots=True)
class Step:
    """One parsed step: its line, time (ns), verb, objects by role, hands, room, caption."""

    line: int
    key: str
    start: int
    end: int
    verb: str
    objects: tuple[tuple[str, str, str], ...]
    """(object word, role, preposition) per object, in triplet order."""
    manner: tuple[str, ...]
    location: str | None
    summary: str


@dataclass
class ActionReport:
    """What an action-log import made."""

    source: Path
    events: int = 0
    objects_added: int = 0
    objects_grounded: int = 0
    rooms_added: list[str] = field(default_factory=list)

    def summary(self) -> str:
        """Return one line a person reads after the import."""
        return (
            f"{self.source}: {self.events} events, {self.objects_added} objects added, "
            f"{self.objects_grounded} grounded to existing objects, "
            f"{len(self.rooms_added)} rooms added"
        )


def is_hand(word: str) -> bool:
    """Return whether ``word`` names one of the person's hands (the manner, not an object)."""
    return bool(_HAND.match(word.lower()))


def read_steps(path: str | Path, timezone: str = "UTC") -> list[Step]:
    """Return the steps of an action log (JSONL), sorted by time; a bad line → ``SourceError``."""
    source = Path(path)
    steps = []
    for number, line in enumerate(read_text(source).splitlines(), start=1):
        if not line.strip():
            continue
        record = parse_json(line, source, line=number)
        steps.append(_step(record, source, number, timezone))
    if not steps:
        raise SourceError("no steps: expected one JSON object per line", file=source)
    steps.sort(key=lambda s: (s.start, s.line))
    return steps


def _step(record: Any, path: Path, number: int, timezone: str) -> Step:
    where = f"{path}:{number}"
    if not isinstance(record, dict):
        raise SourceError("expected a JSON object", file=where)
    triplets = record.get("triplets", record.get("graph"))
    if not isinstance(triplets, list) or not triplets:
        raise SourceError("expected a non-empty list of triplets", file=where, field="triplets")
    clean: list[tuple[str, str, str]] = []
    for i, triplet in enumerate(triplets):
        if (
            not isinstance(triplet, list)
            or len(triplet) != 3
            or not all(isinstance(t, str) and t.strip() for t in triplet)
        ):
            raise SourceError(
                f"expected [subject, relation, object] strings, got {triplet!r}"[:120],
                file=where,
                field=f"triplets[{i}]",
            )
        a, rel, b = (t.strip() for t in triplet)
        clean.append((a, rel.lower(), b))
    verbs = [b for a, rel, b in clean if rel == "verb"]
    if len(verbs) != 1:
        raise SourceError(
            f"expected one [actor, 'verb', verb] triplet, found {len(verbs)}",
            file=where,
            field="triplets",
        )
    verb = verbs[0]
    objects: list[tuple[str, str, str]] = []
    manner: list[str] = []
    for a, rel, b in clean:
        if rel == "verb" or b.lower() in ACTORS:
            continue
        if is_hand(b):
            manner.append(f"{rel} {b}")
            continue
        if a.lower() in ACTORS and rel != "dobj":
            continue
        role = ROLES.get(rel, slug(rel))
        if all(o[0] != b for o in objects):
            objects.append((b, role, rel))
    start, end = _times(record, where, timezone)
    location = record.get("location")
    if location is not None and (not isinstance(location, str) or not location.strip()):
        raise SourceError(
            f"expected a room name, got {location!r}"[:120], file=where, field="location"
        )
    summary = record.get("summary")
    if summary is not None and not isinstance(summary, str):
        raise SourceError(f"expected a string, got {summary!r}"[:120], file=where, field="summary")
    key = record.get("id", number)
    return Step(
        number,
        str(key),
        start,
        end,
        verb,
        tuple(objects),
        tuple(manner),
        location.strip() if location else None,
        summary or compose(verb, objects, manner),
    )


def _times(record: dict[str, Any], where: str, timezone: str) -> tuple[int, int]:
    if "start" in record:
        start = _time(record["start"], where, "start", timezone)
        end = _time(record.get("end", record["start"]), where, "end", timezone)
    elif "time" in record:
        start = end = _time(record["time"], where, "time", timezone)
    else:
        raise SourceError("missing key: start (or time)", file=where, field="start")
    if end < start:
        raise SourceError(f"end {end} is before start {start}", file=where, field="end")
    return start, end


def _time(value: Any, where: str, key: str, timezone: str) -> int:
    if isinstance(value, str):
        try:
            return parse_wall(value, timezone, field=key)
        except EggError as err:
            raise SourceError(err.message, file=where, field=key) from None
    if isinstance(value, bool) or not isinstance(value, int) or not 0 <= value <= MAX_NS:
        raise SourceError(
            f"expected ns since the epoch (64-bit) or 'YYYY-MM-DD HH:MM:SS', got {value!r}"[:140],
            file=where,
            field=key,
        )
    return value


def compose(verb: str, objects: list[tuple[str, str, str]], manner: list[str]) -> str:
    """Return the step as a sentence: "The person picks up the knife from the drawer with hand2."."""
    from lemminflect import getInflection

    head, *rest = _spoken(verb).split() or ["acts"]
    forms = getInflection(head, tag="VBZ")
    words = [forms[0] if forms else head + "s", *rest]
    phrases = []
    for word, role, relation in objects:
        noun = f"the {_spoken(word)}"
        if role == "patient":
            words.append(noun)
        else:
            phrases.append(f"{_spoken(relation)} {noun}")
    phrases += [_spoken(m) for m in manner]
    return "The person " + " ".join([*words, *phrases]) + "."


def _spoken(token: str) -> str:
    return token.replace("-", " ").replace("_", " ").strip()


def import_actions(
    path: str | Path,
    *,
    graph: EventGroundingGraph | None = None,
    timezone: str | None = None,
) -> tuple[EventGroundingGraph, ActionReport]:
    """Return ``graph`` (or a new one) with one event per step of the action log at ``path``."""
    source = Path(path)
    tz = timezone or (graph.timezone if graph is not None else "UTC")
    zone(tz)
    steps = read_steps(source, tz)
    if graph is None:
        graph = EventGroundingGraph(tz)
    elif timezone is not None:
        graph.timezone = timezone
    report = ActionReport(source)
    named: dict[str, int] = {}
    for step in steps:
        room = _room(graph, step.location, report)
        roles: dict[int, str] = {}
        for word, role, _ in step.objects:
            obj = _object(graph, word, room, step, named, report)
            roles.setdefault(obj.id, role)
        attributes: dict[str, Any] = {"source": f"{source.name}#{step.key}", "verb": step.verb}
        if step.manner:
            attributes["manner"] = list(step.manner)
        graph.add_event(
            step.start,
            step.end,
            step.summary,
            room=room.id if room is not None else None,
            roles=roles,
            attributes=attributes,
        )
        report.events += 1
    return graph, report


def _room(graph: EventGroundingGraph, name: str | None, report: ActionReport) -> RoomNode | None:
    if name is None:
        return None
    try:
        return graph.room_named(name)
    except LookupFailed:
        report.rooms_added.append(name)
        return graph.add_room(name)


def _object(
    graph: EventGroundingGraph,
    word: str,
    room: RoomNode | None,
    step: Step,
    named: dict[str, int],
    report: ActionReport,
) -> ObjectNode:
    """Return the object ``word`` names: the one it named before, an existing object of its
    class (in the step's room when known, the only one otherwise), or a new one."""
    known = named.get(word)
    if known is not None:
        return graph.objects[known]
    object_class = slug(re.sub(r"[-_ ]?\d+$", "", word))
    existing = [o for o in graph.objects.values() if o.object_class == object_class]
    if room is not None:
        existing = [o for o in existing if room.id in rooms_of_object(graph, o.id)]
    if len(existing) == 1:
        named[word] = existing[0].id
        report.objects_grounded += 1
        return existing[0]
    name = unique_name((o.name for o in graph.objects.values()), object_class)
    obj = graph.add_object(
        name,
        object_class,
        f"A {object_class.replace('_', ' ')} from the action log.",
        attributes={"source": f"actions:{report.source.name}"},
    )
    if room is not None:
        graph.add_spatial_edge(room.id, obj.id, step.start)
    named[word] = obj.id
    report.objects_added += 1
    return obj

"""The truth log: every object's true placement and state over time, and every activity.

It is what the simulator *knows*, observed by the robot or not, and the only source the question
answers are computed from (never an EGG). ``DIR/truth.json`` is its serialisation::

    {"format": "eggraph-sim-truth", "version": 1, "seed": int, "timezone": str,
     "start_date": "YYYY-MM-DD", "days": int, "now": ns, "options": {...},
     "rooms": {name: {"kind", "centre": [x, y, z], "bounds": [[x0, y0], [x1, y1]]}},
     "objects": {name: {"object_class", "colour", "material", "pattern", "accent", "caption",
                        "portable", "history": [Placement, ...]}},
     "activities": [Activity, ...],
     "supports": {name: {"owner", "kind", "room", "relation", "top", "rect": [x0, y0, x1, y1]}}}

``supports`` is the truth of where = place + room: each surface a placement's ``support`` names
(a table's top, one plank of a shelf: ``white_shelf_0:1``), the furniture object that owns it,
the relation an object resting there has to the owner (every simulated support is a surface:
"on") and its top height and footprint (m). A log written before it existed reads as empty.

A Placement ``{"time", "room", "support", "position", "state", "held", "activity"}`` holds from
``time`` (ns) until the next one; ``room``/``position`` are null while the object is away (out of
every room), ``held`` is true while the person carries it, ``activity`` is the activity that made
the change (null for the initial placement). An Activity ``{"id", "kind", "day", "start", "end",
"room", "caption", "summary", "person_start", "person_end", "involved", "observed",
"observation"}`` lists its objects as ``{"name", "role", "description", "before", "after",
"first_position", "last_position", "carried_in"}``: ``before``/``after`` are ``{"room",
"support", "state"}`` at the activity's start and end (room null: taken away), the positions are
those at the event's first and last frame (a carried object is in the person's hand). ``observation`` is null when the robot was not there, else
``{"batch", "event", "yaml", "from_frame", "to_frame", "objects": {name: {"first_frame",
"last_frame", "first_surface", "last_surface"}}, "unseen": [names]}``: the activity id → event
YAML mapping, and for rendered datasets the centroid of the exact surface points behind each
mask (its pixels with a depth return) in the first and last masked frame, which ``egg sim
--check`` compares back-projections against.
"""

from __future__ import annotations

import json
from bisect import bisect_right
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from eggraph.errors import DatasetError

Vec3 = tuple[float, float, float]
Pose2 = tuple[float, float, float]

TRUTH_FORMAT = "eggraph-sim-truth"
TRUTH_VERSION = 1


@dataclass(frozen=True, slots=True)
class Placement:
    """Where an object is and what state it is in, from ``time`` (ns) on."""

    time: int
    room: str | None
    support: str | None
    position: Vec3 | None
    state: str
    held: bool = False
    activity: int | None = None

    def to_json(self) -> dict[str, Any]:
        """Return the JSON mapping (positions as lists)."""
        return {
            "time": self.time,
            "room": self.room,
            "support": self.support,
            "position": list(self.position) if self.position is not None else None,
            "state": self.state,
            "held": self.held,
            "activity": self.activity,
        }

    @staticmethod
    def from_json(data: dict[str, Any]) -> Placement:
        """Read a mapping written by :meth:`to_json`."""
        position = data["position"]
        return Placement(
            time=int(data["time"]),
            room=data["room"],
            support=data["support"],
            position=(float(position[0]), float(position[1]), float(position[2]))
            if position is not None
            else None,
            state=str(data["state"]),
            held=bool(data["held"]),
            activity=data["activity"],
        )


@dataclass(frozen=True, slots=True)
class Change:
    """An object's room, support and state at one end of an activity (room None: away)."""

    room: str | None
    support: str | None
    state: str

    def to_json(self) -> dict[str, Any]:
        """Return the JSON mapping."""
        return {"room": self.room, "support": self.support, "state": self.state}

    @staticmethod
    def from_json(data: dict[str, Any]) -> Change:
        """Read a mapping written by :meth:`to_json`."""
        return Change(data["room"], data["support"], str(data["state"]))


@dataclass(frozen=True, slots=True)
class Involvement:
    """One object's part in an activity: its role and how it changed (§III: O_T, D_T).

    ``first_position``/``last_position`` are where it is at the event's first and last frame (in
    the person's hand if ``carried_in`` or taken away); ``before``/``after`` say where it rests
    and in what state when the activity starts and ends.
    """

    name: str
    role: str
    description: str
    before: Change
    after: Change
    first_position: Vec3
    last_position: Vec3
    carried_in: bool = False

    @property
    def moved(self) -> bool:
        """Return whether the object's position differs between the first and the last frame."""
        return self.first_position != self.last_position

    @property
    def resting_position(self) -> Vec3 | None:
        """Return where the object rests after the activity (None if it was taken away)."""
        return None if self.after.room is None else self.last_position

    def to_json(self) -> dict[str, Any]:
        """Return the JSON mapping."""
        return {
            "name": self.name,
            "role": self.role,
            "description": self.description,
            "before": self.before.to_json(),
            "after": self.after.to_json(),
            "first_position": list(self.first_position),
            "last_position": list(self.last_position),
            "carried_in": self.carried_in,
        }

    @staticmethod
    def from_json(data: dict[str, Any]) -> Involvement:
        """Read a mapping written by :meth:`to_json`."""
        return Involvement(
            name=data["name"],
            role=data["role"],
            description=data["description"],
            before=Change.from_json(data["before"]),
            after=Change.from_json(data["after"]),
            first_position=_vec(data["first_position"]),
            last_position=_vec(data["last_position"]),
            carried_in=bool(data["carried_in"]),
        )


@dataclass(slots=True)
class Activity:
    """A scripted activity of the person (an event E_T, §III), observed by the robot or not."""

    id: int
    kind: str
    day: int
    start: int
    end: int
    room: str
    caption: str
    summary: str
    person_start: Pose2
    person_end: Pose2
    involved: tuple[Involvement, ...]
    observed: bool
    observation: dict[str, Any] | None = None

    def names(self) -> list[str]:
        """Return the involved objects' names in role order."""
        return [inv.name for inv in self.involved]

    def to_json(self) -> dict[str, Any]:
        """Return the JSON mapping."""
        return {
            "id": self.id,
            "kind": self.kind,
            "day": self.day,
            "start": self.start,
            "end": self.end,
            "room": self.room,
            "caption": self.caption,
            "summary": self.summary,
            "person_start": list(self.person_start),
            "person_end": list(self.person_end),
            "involved": [inv.to_json() for inv in self.involved],
            "observed": self.observed,
            "observation": self.observation,
        }

    @staticmethod
    def from_json(data: dict[str, Any]) -> Activity:
        """Read a mapping written by :meth:`to_json`."""
        return Activity(
            id=int(data["id"]),
            kind=data["kind"],
            day=int(data["day"]),
            start=int(data["start"]),
            end=int(data["end"]),
            room=data["room"],
            caption=data["caption"],
            summary=data["summary"],
            person_start=_vec(data["person_start"]),
            person_end=_vec(data["person_end"]),
            involved=tuple(Involvement.from_json(i) for i in data["involved"]),
            observed=bool(data["observed"]),
            observation=data["observation"],
        )


@dataclass(frozen=True)
class TruthObject:
    """An object's time-invariant attributes and its placement history."""

    name: str
    object_class: str
    colour: str
    material: str
    pattern: str
    accent: str | None
    caption: str
    portable: bool
    history: list[Placement] = field(default_factory=list)

    def at(self, time: int) -> Placement:
        """Return the placement in force at ``time`` (the first one before the history starts)."""
        index = bisect_right(self.history, time, key=_placement_time)
        return self.history[max(0, index - 1)]

    def to_json(self) -> dict[str, Any]:
        """Return the JSON mapping."""
        return {
            "object_class": self.object_class,
            "colour": self.colour,
            "material": self.material,
            "pattern": self.pattern,
            "accent": self.accent,
            "caption": self.caption,
            "portable": self.portable,
            "history": [p.to_json() for p in self.history],
        }


@dataclass
class TruthLog:
    """Everything that truly happened in a simulated run."""

    seed: int
    timezone: str
    start_date: str
    days: int
    now: int
    options: dict[str, Any]
    rooms: dict[str, dict[str, Any]]
    objects: dict[str, TruthObject]
    activities: list[Activity]
    supports: dict[str, dict[str, Any]] = field(default_factory=dict)

    def owner_of(self, support: str | None) -> str | None:
        """Return the furniture object that owns the support named ``support`` (None: none)."""
        if support is None:
            return None
        found = self.supports.get(support)
        return str(found["owner"]) if found is not None else support.split(":")[0]

    def to_json(self) -> dict[str, Any]:
        """Return the ``truth.json`` mapping."""
        return {
            "format": TRUTH_FORMAT,
            "version": TRUTH_VERSION,
            "seed": self.seed,
            "timezone": self.timezone,
            "start_date": self.start_date,
            "days": self.days,
            "now": self.now,
            "options": self.options,
            "rooms": self.rooms,
            "objects": {name: obj.to_json() for name, obj in self.objects.items()},
            "activities": [a.to_json() for a in self.activities],
            "supports": self.supports,
        }

    @staticmethod
    def from_json(data: dict[str, Any], source: str | Path = "truth.json") -> TruthLog:
        """Read a ``truth.json`` mapping; a wrong format or version is a ``DatasetError``."""
        if data.get("format") != TRUTH_FORMAT or data.get("version") != TRUTH_VERSION:
            raise DatasetError(
                f"not a {TRUTH_FORMAT} v{TRUTH_VERSION} file", file=source, field="format"
            )
        try:
            objects = {
                name: TruthObject(
                    name=name,
                    object_class=o["object_class"],
                    colour=o["colour"],
                    material=o["material"],
                    pattern=o["pattern"],
                    accent=o["accent"],
                    caption=o["caption"],
                    portable=bool(o["portable"]),
                    history=[Placement.from_json(p) for p in o["history"]],
                )
                for name, o in data["objects"].items()
            }
            return TruthLog(
                seed=int(data["seed"]),
                timezone=data["timezone"],
                start_date=data["start_date"],
                days=int(data["days"]),
                now=int(data["now"]),
                options=data["options"],
                rooms=data["rooms"],
                objects=objects,
                activities=[Activity.from_json(a) for a in data["activities"]],
                supports=dict(data.get("supports") or {}),
            )
        except (KeyError, TypeError, ValueError, IndexError) as err:
            raise DatasetError(f"malformed truth log: {err!r}", file=source) from err


def load_truth(path: Path) -> TruthLog:
    """Read ``DIR/truth.json`` (or the file ``path``)."""
    file = path / "truth.json" if path.is_dir() else path
    try:
        data = json.loads(file.read_text(encoding="utf-8"))
    except (OSError, json.JSONDecodeError) as err:
        raise DatasetError(f"cannot read the truth log: {err}", file=file) from err
    return TruthLog.from_json(data, file)


def _placement_time(placement: Placement) -> int:
    return placement.time


def _vec(values: list[float]) -> Vec3:
    return (float(values[0]), float(values[1]), float(values[2]))

"""The person's days: habits and chance turned into activities that move and change objects.

Each activity is an event in the paper's sense (§III): it touches 1–5 objects and changes their
positions or states. Which activity comes next depends on the hour (coffee in the morning and
after lunch, lunch around noon, work in blocks), on the state of things (a coffee is drunk after
it is made, a used mug gets washed, a paper cup thrown away) and on habits (a favourite mug, the
person's own desk; objects with appeal 0 are never used). The robot is present for some
activities only, more often in the coffee room and the office. The result is the truth log.
"""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass, field
from datetime import date, datetime, time, timedelta
from typing import Any

from rich.progress import Progress

from eggraph.clock import NS_PER_S, from_datetime, zone
from eggraph.errors import EggError
from eggraph.sim import phrasing
from eggraph.sim.body import exit_pose, held_position, stand_at
from eggraph.sim.dice import Dice
from eggraph.sim.truth import Activity, Change, Involvement, Placement, TruthLog, TruthObject
from eggraph.sim.world import Support, World, WorldObject, slot_position

AWAY = "<away>"
DEFAULT_START_DATE = date(2025, 7, 21)
DEFAULT_TIMEZONE = "Europe/Helsinki"

#: Duration range of each kind, seconds.
DURATIONS: dict[str, tuple[float, float]] = {
    "make_coffee": (90, 240),
    "drink_coffee": (300, 1200),
    "wash_mug": (90, 240),
    "fill_bottle": (40, 120),
    "make_tea": (180, 360),
    "work_on_laptop": (1200, 4200),
    "phone_call": (90, 720),
    "water_plant": (90, 300),
    "move_object": (30, 90),
    "leave_on_table": (20, 80),
    "take_out_of_view": (20, 60),
    "throw_away": (15, 45),
    "read_book": (600, 1800),
    "eat_lunch": (900, 1800),
}
_MEAN_DURATION_S = 600.0

#: How much harder it is to catch the robot in a room: p(observed) = observe_fraction ** weight.
OBSERVE_WEIGHT: dict[str, float] = {
    "coffee_room": 0.6,
    "office": 0.6,
    "meeting_room": 1.3,
    "lounge": 1.3,
    "corridor": 1.6,
    "storage": 1.8,
}

_MOVABLE = (
    "mug",
    "paper_cup",
    "water_bottle",
    "phone",
    "laptop",
    "book",
    "lunch_box",
    "watering_can",
)
_TAKEABLE = ("mug", "water_bottle", "phone", "laptop", "book", "lunch_box")
_FULL = ("full of coffee", "full of tea")


@dataclass(frozen=True)
class ScriptOptions:
    """How long and how dense the simulated history is, and how often the robot watches."""

    days: int = 3
    activities_per_day: int | None = None
    observe_fraction: float = 0.55
    start_date: date = DEFAULT_START_DATE
    timezone: str = DEFAULT_TIMEZONE


@dataclass
class _Use:
    """One object in a plan: its role, where it ends up (a support, ``AWAY`` or None = stays)."""

    name: str
    role: str
    destination: str | None
    state: str | None = None


@dataclass
class _Plan:
    kind: str
    room: str
    support: Support | None
    point: tuple[float, float]
    uses: list[_Use]


@dataclass
class _Scene:
    """The mutable present: each object's placement, slot occupancy and history so far."""

    world: World
    now: dict[str, Placement] = field(default_factory=dict)
    slot_of: dict[str, tuple[str, int]] = field(default_factory=dict)
    occupant: dict[tuple[str, int], str] = field(default_factory=dict)
    history: dict[str, list[Placement]] = field(default_factory=dict)
    last_watered: dict[str, int] = field(default_factory=dict)
    day_flags: set[str] = field(default_factory=set)
    counts: Counter[tuple[str, str, bool]] = field(default_factory=Counter)
    _cache: dict[tuple[str, ...], Any] = field(default_factory=dict)

    def record(self, name: str, placement: Placement) -> None:
        """Make ``placement`` the object's present one, keep it in the history and the counts."""
        object_class = self.world.objects[name].object_class
        old = self.now.get(name)
        if old is not None:
            self.counts[(object_class, old.state, old.room is not None)] -= 1
        self.counts[(object_class, placement.state, placement.room is not None)] += 1
        self.now[name] = placement
        self.history[name].append(placement)

    def count(
        self, classes: tuple[str, ...], states: tuple[str, ...], present: bool | None = None
    ) -> int:
        """Return how many objects of ``classes`` are in one of ``states`` (present/away if given)."""
        where = (True, False) if present is None else (present,)
        return sum(self.counts[(c, s, p)] for c in classes for s in states for p in where)

    def supports_of(self, *kinds: str) -> list[Support]:
        """Return the supports of the given kinds in creation order (cached)."""
        key = ("supports", *kinds)
        if key not in self._cache:
            self._cache[key] = [s for s in self.world.supports.values() if s.kind in kinds]
        found: list[Support] = self._cache[key]
        return found

    def portable_of(self, classes: tuple[str, ...]) -> list[str]:
        """Return the portable objects of ``classes`` the person would ever use (appeal > 0)."""
        key = ("portable", *classes)
        if key not in self._cache:
            self._cache[key] = [
                n
                for n, o in self.world.objects.items()
                if o.portable and o.object_class in classes and o.appeal > 0
            ]
        found: list[str] = self._cache[key]
        return found

    def free(self, name: str) -> None:
        slot = self.slot_of.pop(name, None)
        if slot is not None:
            del self.occupant[slot]

    def take_slot(self, name: str, support: Support, point: tuple[float, float]) -> int | None:
        """Reserve the free slot of ``support`` nearest ``point`` for ``name``; None if full."""
        current = self.slot_of.get(name)
        if current is not None and current[0] == support.name:
            return current[1]
        free = [i for i in range(len(support.slots)) if (support.name, i) not in self.occupant]
        if not free:
            return None
        px, py = point
        best = min(
            free,
            key=lambda i: ((support.slots[i][0] - px) ** 2 + (support.slots[i][1] - py) ** 2, i),
        )
        self.free(name)
        self.slot_of[name] = (support.name, best)
        self.occupant[(support.name, best)] = name
        return best


def run_script(world: World, seed: int, options: ScriptOptions, progress: bool = False) -> TruthLog:
    """Return the truth log of ``options.days`` simulated days in ``world``."""
    if options.days < 1:
        raise EggError(f"days must be at least 1, got {options.days}", field="days")
    if options.activities_per_day is not None and not 1 <= options.activities_per_day <= 2000:
        raise EggError("activities per day must be between 1 and 2000", field="activities_per_day")
    if not 0.0 <= options.observe_fraction <= 1.0:
        raise EggError("observe fraction must be between 0 and 1", field="observe_fraction")
    tz = zone(options.timezone)
    day0 = datetime.combine(options.start_date, time(0, 0), tzinfo=tz)
    scene = _initial_scene(world, from_datetime(day0))
    activities: list[Activity] = []
    with Progress(disable=not progress, transient=True) as bar:
        task = bar.add_task("simulating days", total=options.days)
        for day in range(options.days):
            _simulate_day(scene, seed, options, day, activities)
            bar.advance(task)
    last = options.start_date + timedelta(days=options.days - 1)
    evening = from_datetime(datetime.combine(last, time(19, 0), tzinfo=tz))
    now = max(evening, (activities[-1].end + 600 * NS_PER_S) if activities else evening)
    objects = {
        name: TruthObject(
            name=name,
            object_class=o.object_class,
            colour=o.colour,
            material=o.material,
            pattern=o.pattern,
            accent=o.accent,
            caption=o.caption,
            portable=o.portable,
            history=scene.history[name],
        )
        for name, o in world.objects.items()
    }
    rooms = {
        r.name: {
            "kind": r.kind,
            "centre": list(r.centre),
            "bounds": [[r.rect[0], r.rect[1]], [r.rect[2], r.rect[3]]],
            "height": r.height,
        }
        for r in world.rooms.values()
    }
    return TruthLog(
        seed=seed,
        timezone=options.timezone,
        start_date=options.start_date.isoformat(),
        days=options.days,
        now=now,
        options={
            "activities_per_day": options.activities_per_day,
            "observe_fraction": options.observe_fraction,
        },
        rooms=rooms,
        objects=objects,
        activities=activities,
        supports={
            s.name: {
                "owner": s.owner,
                "kind": s.kind,
                "room": s.room,
                "relation": "on",
                "top": s.top,
                "rect": list(s.rect),
            }
            for s in world.supports.values()
        },
    )


def _initial_scene(world: World, t0: int) -> _Scene:
    scene = _Scene(world)
    for name, obj in world.objects.items():
        scene.history[name] = []
        if not obj.portable:
            scene.record(name, Placement(t0, obj.room, None, obj.position, obj.state))
            continue
        home = world.initial.get(name)
        if home is None:
            scene.record(name, Placement(t0, None, None, None, obj.state))
            continue
        support_name, slot = home
        support = world.supports[support_name]
        scene.slot_of[name] = home
        scene.occupant[home] = name
        position = slot_position(world, obj, support_name, slot)
        scene.record(name, Placement(t0, support.room, support_name, position, obj.state))
    return scene


def _simulate_day(
    scene: _Scene, seed: int, options: ScriptOptions, day: int, activities: list[Activity]
) -> None:
    dice = Dice(seed, "day", day)
    tz = zone(options.timezone)
    today = options.start_date + timedelta(days=day)
    midnight = from_datetime(datetime.combine(today, time(0, 0), tzinfo=tz))
    start = midnight + int((8 * 3600 + dice.uniform(-1200, 1800)) * NS_PER_S)
    end_of_day = midnight + int((17.5 * 3600 + dice.uniform(-1800, 1800)) * NS_PER_S)
    if options.activities_per_day is not None:
        count = options.activities_per_day
    else:
        count = dice.integer(13, 19)
        if today.weekday() >= 5:
            count = max(2, count // 3)
    window_s = (end_of_day - start) / NS_PER_S
    scale = min(1.0, 0.8 * window_s / (count * _MEAN_DURATION_S))
    scene.day_flags.clear()
    t = start
    events_today = 0
    for k in range(count):
        remaining = count - k
        free_s = (end_of_day - t) / NS_PER_S - remaining * _MEAN_DURATION_S * scale
        gap_s = max(5.0, free_s / remaining) * dice.uniform(0.3, 1.7)
        begin = t + int(gap_s * NS_PER_S)
        hour = (begin - midnight) / NS_PER_S / 3600
        plan = _choose_plan(scene, dice, hour, today.weekday(), begin)
        if plan is None:
            continue
        low, high = DURATIONS[plan.kind]
        duration_s = max(8.0, dice.uniform(low, high) * scale)
        finish = begin + int(duration_s * NS_PER_S)
        room_kind = scene.world.rooms[plan.room].kind
        observed = dice.chance(options.observe_fraction ** OBSERVE_WEIGHT.get(room_kind, 1.3))
        activity = _execute(scene, plan, len(activities) + 1, day, begin, finish, observed, dice)
        if observed:
            events_today += 1
            batch = f"batch_{day + 1}"
            event = f"event_{events_today:04d}"
            activity.observation = {
                "batch": batch,
                "event": event,
                "yaml": None,
                "from_frame": None,
                "to_frame": None,
                "objects": {},
                "unseen": [],
            }
        activities.append(activity)
        t = finish


# --- choosing what happens -------------------------------------------------------------------


def _weights(scene: _Scene, hour: float, weekday: int, time_ns: int) -> dict[str, float]:
    """Return the habit weight of each kind at ``hour`` given the state of things."""

    def peak(*windows: tuple[float, float, float]) -> float:
        return max([0.4, *(w for a, b, w in windows if a <= hour < b)])

    full = scene.count(("mug", "paper_cup"), _FULL) > 0
    used_mug = scene.count(("mug",), ("used",)) > 0
    used_cup = scene.count(("paper_cup",), ("used",), present=True) > 0
    box_out = scene.count(("lunch_box",), ("empty",), present=True) > 0
    plants = _fixtures(scene, "plant")
    days_dry = min(
        [(time_ns - scene.last_watered.get(n, 0)) / (86400 * NS_PER_S) for n in plants] or [0.0]
    )
    return {
        "make_coffee": 0.0 if full else peak((8.0, 9.6, 6.0), (12.4, 13.6, 3.0), (14.4, 15.6, 3.0)),
        "drink_coffee": 14.0 if full else 0.0,
        "wash_mug": (2.5 if hour >= 14 else 1.0) if used_mug else 0.0,
        "throw_away": 5.0 if used_cup else 0.0,
        "fill_bottle": peak((9.0, 10.0, 1.5), (13.0, 14.0, 1.5)) * 0.8,
        "make_tea": 0.0 if full else peak((10.0, 11.0, 1.2), (15.0, 16.0, 1.2)) * 0.6,
        "work_on_laptop": peak((9.0, 12.0, 3.0), (13.0, 17.0, 3.0)),
        "phone_call": 1.0,
        "water_plant": (1.5 if weekday in (0, 3) and hour < 12 else 0.3) if days_dry > 2 else 0.05,
        "move_object": 0.7,
        "leave_on_table": 0.7,
        "take_out_of_view": (4.0 if box_out and hour >= 15 else 0.4),
        "read_book": 0.5,
        "eat_lunch": 16.0 if 11.4 <= hour < 13.2 and "lunch" not in scene.day_flags else 0.0,
    }


def _choose_plan(
    scene: _Scene, dice: Dice, hour: float, weekday: int, time_ns: int
) -> _Plan | None:
    weights = _weights(scene, hour, weekday, time_ns)
    kinds = list(weights)
    for _ in range(len(kinds)):
        values = [weights[k] for k in kinds]
        if not any(v > 0 for v in values):
            return None
        kind = kinds[dice.weighted(values)]
        plan = _PLANNERS[kind](scene, dice)
        if plan is not None:
            return plan
        weights[kind] = 0.0
    return None


def _pick(scene: _Scene, dice: Dice, names: list[str]) -> str | None:
    """Return one of ``names`` drawn by appeal (habits); objects of appeal 0 are never drawn."""
    weights = [scene.world.objects[n].appeal for n in names]
    if not any(w > 0 for w in weights):
        return None
    return names[dice.weighted(weights)]


def _portable(
    scene: _Scene, classes: tuple[str, ...], states: tuple[str, ...] | None = None
) -> list[str]:
    now = scene.now
    return [
        n
        for n in scene.portable_of(classes)
        if now[n].state != "discarded" and (states is None or now[n].state in states)
    ]


def _fixtures(scene: _Scene, object_class: str) -> list[str]:
    key = ("fixtures", object_class)
    if key not in scene._cache:
        scene._cache[key] = [o.name for o in scene.world.of_class(object_class) if not o.portable]
    names: list[str] = scene._cache[key]
    return names


def _fixture(scene: _Scene, object_class: str) -> WorldObject | None:
    key = ("fixture", object_class)
    if key not in scene._cache:
        found = scene.world.of_class(object_class)
        scene._cache[key] = next((f for f in found if not f.portable), None)
    fixture: WorldObject | None = scene._cache[key]
    return fixture


def _support_under(scene: _Scene, fixture: WorldObject) -> Support | None:
    """Return the support (counter) a fixture stands on, by footprint."""
    key = ("under", fixture.name)
    if key not in scene._cache:
        assert fixture.position is not None and fixture.room is not None
        x, y, _ = fixture.position
        scene._cache[key] = next(
            (
                s
                for s in scene.world.supports_in(fixture.room)
                if s.rect[0] <= x <= s.rect[2] and s.rect[1] <= y <= s.rect[3]
            ),
            None,
        )
    support: Support | None = scene._cache[key]
    return support


def _front_of(fixture: WorldObject, support: Support) -> tuple[float, float]:
    assert fixture.position is not None
    return (fixture.position[0], support.rect[1] + 0.15)


def _own_desk(scene: _Scene) -> Support | None:
    desks = scene.supports_of("desk")
    return desks[0] if desks else None


def _centre(support: Support) -> tuple[float, float]:
    x0, y0, x1, y1 = support.rect
    return ((x0 + x1) / 2, (y0 + y1) / 2)


def _room_weight(scene: _Scene, support: Support) -> float:
    return {"office": 3.0, "coffee_room": 2.5}.get(scene.world.rooms[support.room].kind, 1.0)


def _plan_make_coffee(scene: _Scene, dice: Dice) -> _Plan | None:
    machine = _fixture(scene, "coffee_machine")
    vessels = scene.portable_of(("mug", "paper_cup"))
    if machine is None or machine.room is None or not vessels:
        return None
    favourite = max(vessels, key=lambda n: (scene.world.objects[n].appeal, n))
    if scene.now[favourite].state == "used" and dice.chance(0.75):
        return _wash_plan(scene, favourite)  # habit: wash the favourite mug before the coffee
    vessel = _pick(scene, dice, _portable(scene, ("mug", "paper_cup"), ("clean",)))
    counter = _support_under(scene, machine)
    if vessel is None or counter is None:
        return None
    return _Plan(
        "make_coffee",
        machine.room,
        counter,
        _front_of(machine, counter),
        [
            _Use(vessel, "vessel", counter.name, "full of coffee"),
            _Use(machine.name, "machine", None, "off"),
        ],
    )


def _plan_drink_coffee(scene: _Scene, dice: Dice) -> _Plan | None:
    full = [n for n in _portable(scene, ("mug", "paper_cup")) if scene.now[n].state in _FULL]
    if not full:
        return None
    vessel = max(full, key=lambda n: (scene.now[n].time, n))
    desk = _own_desk(scene)
    tables = scene.supports_of("table")
    options = ([desk] if desk else []) + tables
    if not options:
        return None
    weights = [5.0 if s is desk else _room_weight(scene, s) for s in options]
    support = options[dice.weighted(weights)]
    return _Plan(
        "drink_coffee",
        support.room,
        support,
        _centre(support),
        [_Use(vessel, "vessel", support.name, "used"), _Use(support.owner, "furniture", None)],
    )


def _plan_wash_mug(scene: _Scene, dice: Dice) -> _Plan | None:
    used = _portable(scene, ("mug",), ("used",))
    return _wash_plan(scene, dice.pick(used)) if used else None


def _wash_plan(scene: _Scene, vessel: str) -> _Plan | None:
    faucet = _fixture(scene, "faucet")
    if faucet is None or faucet.room is None:
        return None
    counter = _support_under(scene, faucet)
    if counter is None:
        return None
    uses = [_Use(vessel, "vessel", counter.name, "clean"), _Use(faucet.name, "faucet", None)]
    brushes = _portable(scene, ("dish_brush",))
    if brushes:
        uses.append(_Use(brushes[0], "brush", counter.name))
    return _Plan("wash_mug", faucet.room, counter, _front_of(faucet, counter), uses)


def _plan_throw_away(scene: _Scene, dice: Dice) -> _Plan | None:
    cups = [n for n in _portable(scene, ("paper_cup",), ("used",)) if scene.now[n].room is not None]
    if not cups:
        return None
    cup = dice.pick(cups)
    support_name = scene.now[cup].support
    support = scene.world.supports[support_name] if support_name else None
    room = scene.now[cup].room
    assert room is not None
    point = (scene.now[cup].position or (0.0, 0.0, 0.0))[:2]
    return _Plan(
        "throw_away", room, support, (point[0], point[1]), [_Use(cup, "cup", AWAY, "discarded")]
    )


def _plan_fill_bottle(scene: _Scene, dice: Dice) -> _Plan | None:
    faucet = _fixture(scene, "faucet")
    bottle = _pick(scene, dice, _portable(scene, ("water_bottle",)))
    if faucet is None or bottle is None or faucet.room is None:
        return None
    counter = _support_under(scene, faucet)
    if counter is None:
        return None
    return _Plan(
        "fill_bottle",
        faucet.room,
        counter,
        _front_of(faucet, counter),
        [_Use(bottle, "bottle", counter.name, "full of water"), _Use(faucet.name, "faucet", None)],
    )


def _plan_make_tea(scene: _Scene, dice: Dice) -> _Plan | None:
    kettle = _pick(scene, dice, _portable(scene, ("kettle",)))
    vessel = _pick(scene, dice, _portable(scene, ("mug",), ("clean",)))
    faucet = _fixture(scene, "faucet")
    if kettle is None or vessel is None or faucet is None or faucet.room is None:
        return None
    counter = _support_under(scene, faucet)
    if counter is None:
        return None
    return _Plan(
        "make_tea",
        faucet.room,
        counter,
        _front_of(faucet, counter),
        [
            _Use(kettle, "kettle", counter.name, "boiled"),
            _Use(vessel, "vessel", counter.name, "full of tea"),
            _Use(faucet.name, "faucet", None),
        ],
    )


def _plan_work(scene: _Scene, dice: Dice) -> _Plan | None:
    laptop = _pick(scene, dice, _portable(scene, ("laptop",)))
    desks = scene.supports_of("desk")
    if laptop is None or not desks:
        return None
    desk = desks[0] if dice.chance(0.85) else dice.pick(desks)
    return _Plan(
        "work_on_laptop",
        desk.room,
        desk,
        _centre(desk),
        [_Use(laptop, "laptop", desk.name, "closed"), _Use(desk.owner, "desk", None)],
    )


def _desk_or_table(scene: _Scene, dice: Dice) -> Support | None:
    """Return a desk or table, rooms weighted by the person's habits; None if there is none."""
    options = scene.supports_of("desk", "table")
    return options[dice.weighted([_room_weight(scene, s) for s in options])] if options else None


def _plan_phone(scene: _Scene, dice: Dice) -> _Plan | None:
    phone = _pick(scene, dice, _portable(scene, ("phone",)))
    support = _desk_or_table(scene, dice) if phone is not None else None
    if phone is None or support is None:
        return None
    return _Plan(
        "phone_call",
        support.room,
        support,
        _centre(support),
        [_Use(phone, "phone", support.name, "idle")],
    )


def _plan_water(scene: _Scene, dice: Dice) -> _Plan | None:
    can = _pick(scene, dice, _portable(scene, ("watering_can",)))
    plants = [scene.world.objects[n] for n in _fixtures(scene, "plant")]
    if can is None or not plants:
        return None
    driest = min(scene.last_watered.get(p.name, 0) for p in plants)
    plant = dice.pick([p for p in plants if scene.last_watered.get(p.name, 0) == driest])
    assert plant.room is not None and plant.position is not None
    supports = scene.world.supports_in(plant.room)
    if not supports:
        return None
    px, py, _ = plant.position
    near = min(
        supports, key=lambda s: ((_centre(s)[0] - px) ** 2 + (_centre(s)[1] - py) ** 2, s.name)
    )
    return _Plan(
        "water_plant",
        plant.room,
        None,
        (px, py),
        [_Use(can, "can", near.name, "empty"), _Use(plant.name, "plant", None, "watered")],
    )


def _plan_move(scene: _Scene, dice: Dice) -> _Plan | None:
    item = _pick(scene, dice, _portable(scene, _MOVABLE))
    if item is None:
        return None
    here = scene.now[item].room
    rooms = [r for r in scene.world.rooms if r != here and scene.world.supports_in(r)]
    if not rooms:
        return None
    room = dice.pick(rooms)
    support = dice.pick(scene.world.supports_in(room))
    return _Plan("move_object", room, support, _centre(support), [_Use(item, "item", support.name)])


def _plan_leave(scene: _Scene, dice: Dice) -> _Plan | None:
    tables = scene.supports_of("table")
    if not tables:
        return None
    table = tables[dice.weighted([_room_weight(scene, s) for s in tables])]
    candidates = [n for n in _portable(scene, _MOVABLE) if scene.now[n].support != table.name]
    first = _pick(scene, dice, candidates)
    if first is None:
        return None
    items = [first]
    rest = [n for n in candidates if n != first]
    if rest and dice.chance(0.3):
        second = _pick(scene, dice, rest)
        if second is not None:
            items.append(second)
    uses = [_Use(n, "item", table.name) for n in items] + [_Use(table.owner, "table", None)]
    return _Plan("leave_on_table", table.room, table, _centre(table), uses)


def _plan_take(scene: _Scene, dice: Dice) -> _Plan | None:
    present = [n for n in _portable(scene, _TAKEABLE) if scene.now[n].room is not None]
    boxes = [
        n
        for n in present
        if scene.world.objects[n].object_class == "lunch_box" and scene.now[n].state == "empty"
    ]
    first = dice.pick(boxes) if boxes else _pick(scene, dice, present)
    if first is None:
        return None
    room = scene.now[first].room
    assert room is not None
    items = [first]
    others = [n for n in present if n != first and scene.now[n].room == room]
    if others and dice.chance(0.25):
        second = _pick(scene, dice, others)
        if second is not None:
            items.append(second)
    position = scene.now[first].position or (0.0, 0.0, 0.0)
    support_name = scene.now[first].support
    support = scene.world.supports[support_name] if support_name else None
    return _Plan(
        "take_out_of_view",
        room,
        support,
        (position[0], position[1]),
        [_Use(n, "item", AWAY) for n in items],
    )


def _plan_read(scene: _Scene, dice: Dice) -> _Plan | None:
    book = _pick(scene, dice, _portable(scene, ("book",)))
    support = _desk_or_table(scene, dice) if book is not None else None
    if book is None or support is None:
        return None
    return _Plan(
        "read_book",
        support.room,
        support,
        _centre(support),
        [_Use(book, "book", support.name), _Use(support.owner, "furniture", None)],
    )


def _plan_lunch(scene: _Scene, dice: Dice) -> _Plan | None:
    box = _pick(scene, dice, _portable(scene, ("lunch_box",)))
    tables = scene.supports_of("table")
    if box is None or not tables:
        return None
    scene.day_flags.add("lunch")
    weights = [4.0 if scene.world.rooms[s.room].kind == "coffee_room" else 1.0 for s in tables]
    table = tables[dice.weighted(weights)]
    return _Plan(
        "eat_lunch",
        table.room,
        table,
        _centre(table),
        [_Use(box, "box", table.name, "empty"), _Use(table.owner, "table", None)],
    )


_PLANNERS = {
    "make_coffee": _plan_make_coffee,
    "drink_coffee": _plan_drink_coffee,
    "wash_mug": _plan_wash_mug,
    "throw_away": _plan_throw_away,
    "fill_bottle": _plan_fill_bottle,
    "make_tea": _plan_make_tea,
    "work_on_laptop": _plan_work,
    "phone_call": _plan_phone,
    "water_plant": _plan_water,
    "move_object": _plan_move,
    "leave_on_table": _plan_leave,
    "take_out_of_view": _plan_take,
    "read_book": _plan_read,
    "eat_lunch": _plan_lunch,
}


# --- carrying it out -------------------------------------------------------------------------


def _execute(
    scene: _Scene,
    plan: _Plan,
    activity_id: int,
    day: int,
    start: int,
    end: int,
    observed: bool,
    dice: Dice,
) -> Activity:
    """Apply ``plan`` to the scene and return the activity with its involvements and captions."""
    world = scene.world
    room = world.rooms[plan.room]
    person_start = stand_at(room, plan.support, plan.point)
    leaving = any(u.destination == AWAY for u in plan.uses)
    person_end = exit_pose(room) if leaving else person_start
    firsts: dict[str, tuple[float, float, float]] = {}
    befores: dict[str, Placement] = {}
    current_room: dict[str, str | None] = {}
    current_support: dict[str, str | None] = {}
    hand = 0
    for use in plan.uses:
        obj = world.objects[use.name]
        current = scene.now[use.name]
        current_room[use.name] = current.room
        current_support[use.name] = current.support
        if obj.portable and (current.room != plan.room or current.position is None):
            position = held_position(person_start, min(hand, 1), obj)
            hand += 1
            state = (
                "packed"
                if obj.object_class == "lunch_box" and current.room is None
                else current.state
            )
            scene.free(use.name)
            placement = Placement(start, plan.room, None, position, state, True, activity_id)
            scene.record(use.name, placement)
            befores[use.name] = placement
            firsts[use.name] = position
        else:
            assert current.position is not None
            befores[use.name] = current
            firsts[use.name] = current.position
    involvements: list[Involvement] = []
    carried_out = 0
    for use in plan.uses:
        obj = world.objects[use.name]
        before = befores[use.name]
        state = use.state if use.state is not None else before.state
        if use.destination == AWAY:
            last = held_position(person_end, min(carried_out, 1), obj)
            carried_out += 1
            scene.free(use.name)
            after = Placement(end, None, None, None, state, False, activity_id)
            scene.record(use.name, after)
        elif use.destination is not None:
            support = world.supports[use.destination]
            slot = scene.take_slot(use.name, support, plan.point)
            if slot is None:
                others = [s for s in world.supports_in(plan.room) if s is not support]
                for other in others:
                    slot = scene.take_slot(use.name, other, plan.point)
                    if slot is not None:
                        support = other
                        break
            if slot is None:
                last = held_position(person_end, min(carried_out, 1), obj)
                carried_out += 1
                scene.free(use.name)
                after = Placement(end, None, None, None, state, False, activity_id)
            else:
                last = slot_position(world, obj, support.name, slot)
                after = Placement(end, plan.room, support.name, last, state, False, activity_id)
            scene.record(use.name, after)
        else:
            last = firsts[use.name]
            after = Placement(
                end, before.room, before.support, before.position, state, False, activity_id
            )
            if state != before.state or before.held:
                scene.record(use.name, after)
        if obj.object_class == "plant":
            scene.last_watered[obj.name] = end
        involvements.append(
            Involvement(
                name=use.name,
                role=use.role,
                description=phrasing.role_description(plan.kind, use.role, dice),
                before=Change(current_room[use.name], current_support[use.name], before.state),
                after=Change(after.room, after.support, after.state),
                first_position=firsts[use.name],
                last_position=last,
                carried_in=before.held,
            )
        )
    caption, summary = _words(scene, plan, dice)
    return Activity(
        id=activity_id,
        kind=plan.kind,
        day=day,
        start=start,
        end=end,
        room=plan.room,
        caption=caption,
        summary=summary,
        person_start=person_start,
        person_end=person_end,
        involved=tuple(involvements),
        observed=observed,
    )


def _words(scene: _Scene, plan: _Plan, dice: Dice) -> tuple[str, str]:
    """Return (annotator caption, canonical summary) for the executed plan."""
    objects = scene.world.objects
    by_role: dict[str, list[WorldObject]] = {}
    for use in plan.uses:
        by_role.setdefault(use.role, []).append(objects[use.name])
    slots: dict[str, str] = {}
    canon: dict[str, str] = {}
    for role, found in by_role.items():
        slots[role] = phrasing.join_names([phrasing.reference(o, dice) for o in found])
        canon[role] = phrasing.join_names([phrasing.canonical(o) for o in found])
    if "item" in slots:
        slots["items"], canon["items"] = slots["item"], canon["item"]
    if plan.support is not None:
        owner = objects[plan.support.owner]
        slots.setdefault("support", phrasing.reference(owner, dice))
        canon.setdefault("support", phrasing.canonical(owner))
    plural = len(by_role.get("item", [])) > 1
    text = phrasing.caption(plan.kind, slots, plan.room, dice, plural)
    return text, phrasing.summary(plan.kind, canon, plan.room)

"""The simulated building: rooms, furniture and appliances (fixtures), and small portable objects.

Everything is made of two primitives the renderer can ray-cast in closed form — axis-aligned boxes
and vertical cylinders. Furniture and appliances are objects too (the paper's object layer holds
the coffee machine and the tables as well as the mugs, §V-A); they never move. Portable objects
rest in *slots* on the top of a *support* (a counter, a table, a desk, a shelf plank) or are held
by the person or are away (out of every room).

An object's *position* is the centre of its main body (for a mug the cylinder without the handle,
for a plant pot and foliage together, for a fixture the box around all its parts).
"""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass, field, replace

from eggraph.errors import EggError
from eggraph.sim.dice import Dice

Vec3 = tuple[float, float, float]
RGB = tuple[int, int, int]
Rect = tuple[float, float, float, float]

#: Colour names used in names, captions and questions, and the sRGB the renderer paints them in.
PALETTE: dict[str, RGB] = {
    "red": (190, 35, 40),
    "white": (236, 236, 232),
    "black": (28, 28, 30),
    "blue": (35, 75, 185),
    "green": (45, 140, 65),
    "yellow": (235, 195, 35),
    "silver": (192, 194, 200),
    "grey": (125, 127, 130),
    "brown": (115, 78, 45),
    "orange": (235, 125, 30),
    "pink": (230, 135, 175),
    "purple": (115, 60, 150),
    "wooden": (165, 118, 72),
    "steel": (170, 174, 178),
    "beige": (214, 200, 170),
    "navy": (30, 40, 95),
    "teal": (20, 130, 130),
    "terracotta": (190, 95, 60),
    "cream": (240, 230, 205),
}

#: Extra chance of a missing depth return per material (structured light fails on these).
MATERIAL_DROPOUT: dict[str, float] = {"glass": 0.3, "steel": 0.05, "aluminium": 0.04}

PATTERN_PHRASES: dict[str, str] = {
    "plain": "",
    "striped": " with {accent} stripes",
    "dotted": " with {accent} dots",
    "checked": " with a {accent} check pattern",
}

#: Words people use for each class (the first is the canonical one).
NOUNS: dict[str, tuple[str, ...]] = {
    "mug": ("mug", "coffee mug", "cup"),
    "paper_cup": ("paper cup", "disposable cup"),
    "water_bottle": ("water bottle", "bottle"),
    "phone": ("phone", "smartphone", "mobile phone"),
    "laptop": ("laptop", "notebook computer", "computer"),
    "kettle": ("kettle", "electric kettle"),
    "dish_brush": ("dish brush", "brush", "washing-up brush"),
    "watering_can": ("watering can",),
    "book": ("book",),
    "lunch_box": ("lunch box", "lunchbox", "food container"),
    "coffee_machine": ("coffee machine", "coffee maker"),
    "faucet": ("faucet", "tap"),
    "sink": ("sink",),
    "counter": ("counter", "kitchen counter", "worktop"),
    "table": ("table",),
    "desk": ("desk",),
    "chair": ("chair",),
    "shelf": ("shelf", "shelving unit"),
    "plant": ("plant", "potted plant"),
    "tv": ("screen", "TV"),
    "bench": ("bench",),
    "sofa": ("sofa", "couch"),
    "cardboard_box": ("cardboard box", "box"),
}


@dataclass(frozen=True, slots=True)
class Box:
    """An axis-aligned box from corner ``lo`` to corner ``hi`` (metres)."""

    lo: Vec3
    hi: Vec3


@dataclass(frozen=True, slots=True)
class Cylinder:
    """A vertical cylinder: axis at (cx, cy), from height z0 to z1, of ``radius``."""

    cx: float
    cy: float
    z0: float
    z1: float
    radius: float


Shape = Box | Cylinder


@dataclass(frozen=True, slots=True)
class Part:
    """One painted primitive: shape, base colour, pattern (with its accent colour) and material."""

    shape: Shape
    rgb: RGB
    material: str = "plastic"
    pattern: str = "plain"
    accent: RGB = (255, 255, 255)

    def moved(self, dx: float, dy: float, dz: float) -> Part:
        """Return this part translated by (dx, dy, dz)."""
        shape = self.shape
        if isinstance(shape, Box):
            lo = (shape.lo[0] + dx, shape.lo[1] + dy, shape.lo[2] + dz)
            hi = (shape.hi[0] + dx, shape.hi[1] + dy, shape.hi[2] + dz)
            return replace(self, shape=Box(lo, hi))
        return replace(
            self,
            shape=Cylinder(
                shape.cx + dx, shape.cy + dy, shape.z0 + dz, shape.z1 + dz, shape.radius
            ),
        )


def bounds_of(parts: tuple[Part, ...]) -> tuple[Vec3, Vec3]:
    """Return the (lo, hi) corners of the box around ``parts``."""
    los: list[Vec3] = []
    his: list[Vec3] = []
    for part in parts:
        s = part.shape
        if isinstance(s, Box):
            los.append(s.lo)
            his.append(s.hi)
        else:
            los.append((s.cx - s.radius, s.cy - s.radius, s.z0))
            his.append((s.cx + s.radius, s.cy + s.radius, s.z1))
    lo = (min(v[0] for v in los), min(v[1] for v in los), min(v[2] for v in los))
    hi = (max(v[0] for v in his), max(v[1] for v in his), max(v[2] for v in his))
    return lo, hi


@dataclass(frozen=True)
class WorldObject:
    """A tracked object: its time-invariant attributes (§III: name, class, appearance) and body.

    Portable objects keep ``parts`` in a local frame whose origin is their position; fixtures keep
    them in the map frame and have a fixed ``position`` and ``room``. ``appeal`` is how readily the
    person picks the object for an activity: habits make some objects used often, some rarely and
    some (appeal 0) never.
    """

    name: str
    object_class: str
    colour: str
    material: str
    pattern: str
    accent: str | None
    caption: str
    portable: bool
    parts: tuple[Part, ...]
    appeal: float = 1.0
    room: str | None = None
    position: Vec3 | None = None
    state: str = "idle"

    @property
    def noun(self) -> str:
        """Return the canonical noun of the class (``paper cup`` for ``paper_cup``)."""
        return NOUNS[self.object_class][0]

    @property
    def drop(self) -> float:
        """Return how far the lowest point of the body lies below the position (metres)."""
        return -min(p.shape.lo[2] if isinstance(p.shape, Box) else p.shape.z0 for p in self.parts)

    def parts_at(self, position: Vec3) -> tuple[Part, ...]:
        """Return the map-frame parts of a portable object whose position is ``position``."""
        return tuple(part.moved(*position) for part in self.parts)


@dataclass(frozen=True)
class Support:
    """A horizontal surface objects rest on: its top height, footprint, slots and access sides.

    ``access`` names the sides of the footprint a person can stand at ("-y" is the low-y edge).
    """

    name: str
    owner: str
    kind: str
    room: str
    top: float
    rect: Rect
    slots: tuple[tuple[float, float], ...]
    access: tuple[str, ...]


@dataclass(frozen=True)
class Room:
    """A rectangular room with walls, floor, ceiling and a door (the person's way in and out)."""

    name: str
    kind: str
    rect: Rect
    height: float
    wall_rgb: RGB
    floor_rgb: RGB
    ceiling_rgb: RGB
    door: tuple[float, float]
    parts: tuple[Part, ...]

    @property
    def centre(self) -> Vec3:
        """Return the centre of the floor (the room node's position)."""
        x0, y0, x1, y1 = self.rect
        return (round((x0 + x1) / 2, 3), round((y0 + y1) / 2, 3), 0.0)

    @property
    def display(self) -> str:
        """Return the room's name as people say it (``coffee room``)."""
        return self.name.replace("_", " ")

    def contains(self, x: float, y: float, margin: float = 0.0) -> bool:
        """Return whether (x, y) lies inside the room, ``margin`` away from the walls."""
        x0, y0, x1, y1 = self.rect
        return x0 + margin <= x <= x1 - margin and y0 + margin <= y <= y1 - margin


@dataclass
class World:
    """The whole static scene plus where each portable object starts."""

    rooms: dict[str, Room]
    objects: dict[str, WorldObject]
    supports: dict[str, Support]
    initial: dict[str, tuple[str, int] | None] = field(default_factory=dict)

    def fixtures_in(self, room: str) -> list[WorldObject]:
        """Return the fixtures of ``room`` in creation order."""
        return [o for o in self.objects.values() if not o.portable and o.room == room]

    def supports_in(self, room: str, kind: str | None = None) -> list[Support]:
        """Return the supports of ``room`` (of ``kind`` if given) in creation order."""
        return [
            s for s in self.supports.values() if s.room == room and (kind is None or s.kind == kind)
        ]

    def of_class(self, object_class: str) -> list[WorldObject]:
        """Return the objects of ``object_class`` in creation order."""
        return [o for o in self.objects.values() if o.object_class == object_class]


def appearance_caption(
    colour: str, material: str, noun: str, pattern: str, accent: str | None, detail: str = ""
) -> str:
    """Return a one-sentence appearance caption like a captioner's (§V-A: name, class, caption)."""
    redundant = (
        material in {"", colour, "wood" if colour == "wooden" else ""} or material in noun.split()
    )
    words = [colour] if redundant else [colour, material]
    text = " ".join([*words, noun])
    article = "An" if text[0] in "aeiou" else "A"
    phrase = PATTERN_PHRASES[pattern].format(accent=accent or "white")
    return f"{article} {text}{phrase}{detail}."


# --- portable objects -----------------------------------------------------------------------


@dataclass(frozen=True)
class ItemSpec:
    """One portable object to create: class, looks and habit weight."""

    object_class: str
    colour: str
    material: str
    pattern: str = "plain"
    accent: str | None = None
    appeal: float = 1.0


#: The default inventory, in order: ``--objects K`` takes the first K and invents more after it.
DEFAULT_ITEMS: tuple[ItemSpec, ...] = (
    ItemSpec("mug", "red", "ceramic", appeal=6.0),
    ItemSpec("mug", "white", "ceramic", appeal=2.0),
    ItemSpec("paper_cup", "blue", "paper", appeal=1.0),
    ItemSpec("water_bottle", "silver", "steel", appeal=4.0),
    ItemSpec("phone", "black", "glass", appeal=6.0),
    ItemSpec("laptop", "silver", "aluminium", appeal=6.0),
    ItemSpec("kettle", "white", "plastic", appeal=2.0),
    ItemSpec("dish_brush", "green", "plastic", appeal=3.0),
    ItemSpec("watering_can", "green", "plastic", appeal=2.0),
    ItemSpec("mug", "black", "ceramic", "striped", "white", appeal=1.0),
    ItemSpec("book", "yellow", "paper", appeal=2.0),
    ItemSpec("water_bottle", "blue", "plastic", appeal=1.0),
    ItemSpec("lunch_box", "red", "plastic", appeal=3.0),
    ItemSpec("mug", "green", "ceramic", "dotted", "white", appeal=0.3),
    ItemSpec("mug", "yellow", "ceramic", appeal=0.0),
    ItemSpec("book", "blue", "paper", "striped", "white", appeal=0.5),
    ItemSpec("phone", "white", "plastic", appeal=0.3),
    ItemSpec("book", "red", "paper", appeal=0.0),
    ItemSpec("paper_cup", "white", "paper", appeal=0.5),
    ItemSpec("laptop", "black", "plastic", appeal=0.4),
    ItemSpec("water_bottle", "green", "glass", appeal=0.0),
    ItemSpec("mug", "blue", "ceramic", "checked", "white", appeal=0.8),
)

_INVENTED_CLASSES = (
    "mug",
    "book",
    "water_bottle",
    "paper_cup",
    "phone",
    "lunch_box",
    "mug",
    "book",
)
_INVENTED_COLOURS = ("orange", "pink", "purple", "teal", "navy", "grey", "brown", "cream", "beige")
_CLASS_MATERIALS: dict[str, tuple[str, ...]] = {
    "mug": ("ceramic", "enamel", "glass"),
    "book": ("paper",),
    "water_bottle": ("plastic", "steel", "glass"),
    "paper_cup": ("paper",),
    "phone": ("plastic", "glass"),
    "lunch_box": ("plastic", "steel"),
}

#: Where each portable class lives: (room kind, support kind) by preference.
HOMES: dict[str, tuple[tuple[str, str], ...]] = {
    "mug": (("coffee_room", "shelf"), ("coffee_room", "counter")),
    "paper_cup": (("coffee_room", "counter"),),
    "water_bottle": (("office", "desk"), ("coffee_room", "counter")),
    "phone": (("office", "desk"), ("office", "table")),
    "laptop": (("office", "desk"),),
    "kettle": (("coffee_room", "counter"),),
    "dish_brush": (("coffee_room", "counter"),),
    "watering_can": (("storage", "shelf"), ("coffee_room", "counter")),
    "book": (("office", "shelf"), ("storage", "shelf"), ("lounge", "table")),
    "lunch_box": (),
}


def _item_parts(spec: ItemSpec) -> tuple[Part, ...]:
    """Return the local-frame parts of a portable object (origin at the main body's centre)."""
    rgb = PALETTE[spec.colour]
    accent = PALETTE[spec.accent] if spec.accent else PALETTE["white"]

    def paint(shape: Shape, colour: RGB = rgb, pattern: str = spec.pattern) -> Part:
        return Part(shape, colour, spec.material, pattern, accent)

    def cyl(radius: float, half: float) -> Cylinder:
        return Cylinder(0.0, 0.0, -half, half, radius)

    def box(sx: float, sy: float, sz: float) -> Box:
        return Box((-sx / 2, -sy / 2, -sz / 2), (sx / 2, sy / 2, sz / 2))

    c = spec.object_class
    if c == "mug":
        handle = Box((0.042, -0.007, -0.03), (0.064, 0.007, 0.03))
        return (paint(cyl(0.042, 0.0475)), paint(handle, pattern="plain"))
    if c == "paper_cup":
        return (paint(cyl(0.04, 0.055)),)
    if c == "water_bottle":
        cap = Cylinder(0.0, 0.0, 0.11, 0.14, 0.018)
        return (paint(cyl(0.035, 0.11)), paint(cap, PALETTE["black"], "plain"))
    if c == "phone":
        return (paint(box(0.075, 0.155, 0.01)),)
    if c == "laptop":
        return (paint(box(0.3, 0.21, 0.02)),)
    if c == "kettle":
        lid = Cylinder(0.0, 0.0, 0.1, 0.12, 0.05)
        handle = Box((-0.11, -0.015, -0.02), (-0.08, 0.015, 0.1))
        return (paint(cyl(0.08, 0.1)), paint(lid, PALETTE["black"], "plain"), paint(handle))
    if c == "dish_brush":
        head = Box((-0.03, 0.08, -0.025), (0.03, 0.13, 0.025))
        return (paint(box(0.04, 0.16, 0.03)), paint(head, PALETTE["white"], "plain"))
    if c == "watering_can":
        spout = Box((0.07, -0.012, 0.0), (0.16, 0.012, 0.03))
        return (paint(cyl(0.07, 0.09)), paint(spout))
    if c == "book":
        return (paint(box(0.17, 0.24, 0.03)),)
    if c == "lunch_box":
        cover = Box((-0.1, -0.075, 0.025), (0.1, 0.075, 0.035))
        return (paint(box(0.2, 0.15, 0.05)), paint(cover, PALETTE["white"], "plain"))
    raise EggError(f"no body for portable class {c!r}", field="object_class")


def _detail(object_class: str) -> str:
    return {
        "mug": " with a handle",
        "kettle": " with a black lid",
        "water_bottle": " with a black cap",
        "dish_brush": " with white bristles",
        "lunch_box": " with a white lid",
        "watering_can": " with a long spout",
    }.get(object_class, "")


def _invented_items(
    count: int, dice: Dice, taken: set[tuple[str, str, str, str]]
) -> list[ItemSpec]:
    """Return ``count`` more objects whose looks differ from every object already made."""
    made: list[ItemSpec] = []
    attempt = 0
    while len(made) < count:
        object_class = _INVENTED_CLASSES[attempt % len(_INVENTED_CLASSES)]
        attempt += 1
        colour = dice.pick((*_INVENTED_COLOURS, "red", "white", "black", "blue", "green", "yellow"))
        material = dice.pick(_CLASS_MATERIALS[object_class])
        pattern = dice.pick(("plain", "plain", "striped", "dotted", "checked"))
        key = (object_class, colour, material, pattern)
        if key in taken:
            continue
        taken.add(key)
        appeal = 0.0 if dice.chance(0.3) else round(dice.uniform(0.2, 2.0), 2)
        accent = (
            None if pattern == "plain" else ("black" if colour in {"white", "cream"} else "white")
        )
        made.append(ItemSpec(object_class, colour, material, pattern, accent, appeal))
    return made


# --- rooms and fixtures ---------------------------------------------------------------------

#: Room kinds and their footprints (width along x, depth along y), metres.
ROOM_SIZES: dict[str, tuple[float, float]] = {
    "coffee_room": (5.0, 4.0),
    "office": (6.0, 5.0),
    "meeting_room": (5.0, 4.5),
    "storage": (3.5, 3.0),
    "corridor": (8.0, 2.4),
    "lounge": (5.0, 4.0),
}
#: Which rooms ``--rooms R`` builds: the first R of these, then more offices, meeting rooms, lounges.
ROOM_ORDER = ("coffee_room", "office", "meeting_room", "storage", "corridor", "lounge")
_EXTRA_KINDS = ("office", "meeting_room", "lounge")
MIN_ROOMS = 2
MAX_ROOMS = 40


class _Builder:
    """Accumulates fixtures and supports with unique readable names (``wooden_table_0``)."""

    def __init__(self, dice: Dice) -> None:
        self.dice = dice
        self.objects: dict[str, WorldObject] = {}
        self.supports: dict[str, Support] = {}
        self.counts: Counter[tuple[str, str]] = Counter()

    def name(self, colour: str, object_class: str) -> str:
        key = (colour, object_class)
        name = f"{colour}_{object_class}_{self.counts[key]}"
        self.counts[key] += 1
        return name

    def fixture(
        self,
        room: str,
        object_class: str,
        colour: str,
        material: str,
        parts: list[Part],
        detail: str = "",
        state: str = "idle",
    ) -> str:
        name = self.name(colour, object_class)
        lo, hi = bounds_of(tuple(parts))
        centre = tuple(round((a + b) / 2, 4) for a, b in zip(lo, hi, strict=True))
        self.objects[name] = WorldObject(
            name=name,
            object_class=object_class,
            colour=colour,
            material=material,
            pattern="plain",
            accent=None,
            caption=appearance_caption(
                colour, material, NOUNS[object_class][0], "plain", None, detail
            ),
            portable=False,
            parts=tuple(parts),
            appeal=1.0,
            room=room,
            position=(centre[0], centre[1], centre[2]),
            state=state,
        )
        return name

    def support(
        self,
        owner: str,
        kind: str,
        room: str,
        top: float,
        rect: Rect,
        access: tuple[str, ...],
        reserved_x: tuple[tuple[float, float], ...] = (),
        suffix: str = "",
    ) -> None:
        x0, y0, x1, y1 = rect
        margin, pitch_x, pitch_y = 0.13, 0.34, 0.3
        xs = _steps(x0 + margin, x1 - margin, pitch_x)
        ys = _steps(y0 + margin, y1 - margin, pitch_y)
        slots = tuple(
            (round(x, 3), round(y, 3))
            for y in ys
            for x in xs
            if not any(a - 0.12 <= x <= b + 0.12 for a, b in reserved_x)
        )
        name = owner + suffix
        self.supports[name] = Support(name, owner, kind, room, round(top, 4), rect, slots, access)


def _steps(low: float, high: float, pitch: float) -> list[float]:
    """Return evenly spread points from low to high, at most ``pitch`` apart (one if too short)."""
    if high <= low:
        return [(low + high) / 2]
    count = int((high - low) / pitch) + 1
    if count == 1:
        return [(low + high) / 2]
    step = (high - low) / (count - 1)
    return [low + i * step for i in range(count)]


def _part(lo: Vec3, hi: Vec3, colour: str, material: str = "wood", pattern: str = "plain") -> Part:
    return Part(Box(lo, hi), PALETTE[colour], material, pattern)


def _cylinder(
    cx: float,
    cy: float,
    z0: float,
    z1: float,
    radius: float,
    colour: str,
    material: str = "plastic",
) -> Part:
    return Part(Cylinder(cx, cy, z0, z1, radius), PALETTE[colour], material)


def _table(b: _Builder, room: str, cx: float, cy: float, w: float, d: float, colour: str) -> None:
    top = 0.75
    parts = [_part((cx - w / 2, cy - d / 2, top - 0.04), (cx + w / 2, cy + d / 2, top), colour)]
    for sx in (-1, 1):
        for sy in (-1, 1):
            lx, ly = cx + sx * (w / 2 - 0.07), cy + sy * (d / 2 - 0.07)
            parts.append(_cylinder(lx, ly, 0.0, top - 0.04, 0.03, colour, "wood"))
    name = b.fixture(
        room, "table", colour, "wood" if colour == "wooden" else "laminate", parts, " on four legs"
    )
    rect = (cx - w / 2, cy - d / 2, cx + w / 2, cy + d / 2)
    b.support(name, "table", room, top, rect, ("-x", "+x", "-y", "+y"))


def _chair(b: _Builder, room: str, cx: float, cy: float, back_side: str, colour: str) -> None:
    seat = 0.46
    parts = [
        _part((cx - 0.21, cy - 0.21, seat - 0.04), (cx + 0.21, cy + 0.21, seat), colour, "plastic"),
        _cylinder(cx, cy, 0.0, seat - 0.04, 0.025, "grey", "steel"),
    ]
    offsets = {"+y": (0.0, 0.19), "-y": (0.0, -0.19), "+x": (0.19, 0.0), "-x": (-0.19, 0.0)}
    ox, oy = offsets[back_side]
    hx, hy = (0.21, 0.02) if back_side in {"+y", "-y"} else (0.02, 0.21)
    parts.append(
        _part(
            (cx + ox - hx, cy + oy - hy, seat),
            (cx + ox + hx, cy + oy + hy, seat + 0.42),
            colour,
            "plastic",
        )
    )
    b.fixture(room, "chair", colour, "plastic", parts)


def _desk(b: _Builder, room: str, x0: float, y0: float, x1: float, y1: float, access: str) -> None:
    top = 0.75
    colour = "white"
    parts = [_part((x0, y0, top - 0.03), (x1, y1, top), colour, "laminate")]
    if access in {"-y", "+y"}:
        parts += [
            _part((x0, y0, 0.0), (x0 + 0.03, y1, top - 0.03), "grey", "steel"),
            _part((x1 - 0.03, y0, 0.0), (x1, y1, top - 0.03), "grey", "steel"),
        ]
    else:
        parts += [
            _part((x0, y0, 0.0), (x1, y0 + 0.03, top - 0.03), "grey", "steel"),
            _part((x0, y1 - 0.03, 0.0), (x1, y1, top - 0.03), "grey", "steel"),
        ]
    name = b.fixture(room, "desk", colour, "laminate", parts, " on grey steel legs")
    b.support(name, "desk", room, top, (x0, y0, x1, y1), (access,))


def _shelf(
    b: _Builder,
    room: str,
    rect: Rect,
    access: str,
    planks: tuple[float, ...],
    used: tuple[int, ...],
    colour: str = "white",
) -> None:
    x0, y0, x1, y1 = rect
    t = 0.025
    top = planks[-1] + 0.25
    parts: list[Part] = []
    along_x = access in {"-y", "+y"}
    if along_x:
        back_y = (y1 - 0.02, y1) if access == "-y" else (y0, y0 + 0.02)
        parts += [
            _part((x0, y0, 0.0), (x0 + t, y1, top), colour, "laminate"),
            _part((x1 - t, y0, 0.0), (x1, y1, top), colour, "laminate"),
            _part((x0, back_y[0], 0.0), (x1, back_y[1], top), colour, "laminate"),
        ]
    else:
        back_x = (x1 - 0.02, x1) if access == "-x" else (x0, x0 + 0.02)
        parts += [
            _part((x0, y0, 0.0), (x1, y0 + t, top), colour, "laminate"),
            _part((x0, y1 - t, 0.0), (x1, y1, top), colour, "laminate"),
            _part((back_x[0], y0, 0.0), (back_x[1], y1, top), colour, "laminate"),
        ]
    for z in planks:
        parts.append(_part((x0, y0, z - t), (x1, y1, z), colour, "laminate"))
    name = b.fixture(room, "shelf", colour, "laminate", parts, f" with {len(planks)} shelves")
    inner = (x0 + t, y0 + t, x1 - t, y1 - t)
    for level in used:
        b.support(name, "shelf", room, planks[level], inner, (access,), suffix=f":{level}")


def _plant(b: _Builder, room: str, cx: float, cy: float) -> None:
    parts = [
        _cylinder(cx, cy, 0.0, 0.3, 0.14, "terracotta", "clay"),
        _cylinder(cx, cy, 0.3, 0.85, 0.24, "green", "leaves"),
    ]
    b.fixture(room, "plant", "green", "", parts, " in a terracotta pot", state="dry")


def _door(room: Room) -> Part:
    dx, _dy = room.door
    y0 = room.rect[1]
    return Part(Box((dx - 0.45, y0, 0.0), (dx + 0.45, y0 + 0.03, 2.05)), PALETTE["brown"], "wood")


def _furnish(b: _Builder, room: Room) -> None:
    """Place the fixtures of one room (a fixed layout per kind; colours vary with the seed)."""
    x0, y0, x1, y1 = room.rect
    w, d = x1 - x0, y1 - y0
    name, kind, dice = room.name, room.kind, b.dice
    if kind == "coffee_room":
        colour = dice.pick(("grey", "white", "beige"))
        counter = b.fixture(
            name,
            "counter",
            colour,
            "laminate",
            [_part((x0 + 0.2, y1 - 0.62, 0.0), (x0 + 3.6, y1 - 0.02, 0.9), colour, "laminate")],
        )
        machine_x, sink_x = (x0 + 0.38, x0 + 0.74), (x0 + 2.35, x0 + 2.85)
        b.support(
            counter,
            "counter",
            name,
            0.9,
            (x0 + 0.2, y1 - 0.62, x0 + 3.6, y1 - 0.02),
            ("-y",),
            reserved_x=(machine_x, sink_x),
        )
        b.fixture(
            name,
            "coffee_machine",
            "black",
            "plastic",
            [
                _part(
                    (machine_x[0], y1 - 0.42, 0.9),
                    (machine_x[1], y1 - 0.08, 1.32),
                    "black",
                    "plastic",
                ),
                _part(
                    (machine_x[0] + 0.04, y1 - 0.52, 0.9),
                    (machine_x[1] - 0.04, y1 - 0.42, 0.925),
                    "steel",
                    "steel",
                ),
                _part(
                    (machine_x[0] + 0.12, y1 - 0.5, 1.2),
                    (machine_x[1] - 0.12, y1 - 0.42, 1.26),
                    "steel",
                    "steel",
                ),
            ],
            " with a steel drip tray",
            state="off",
        )
        b.fixture(
            name,
            "sink",
            "steel",
            "steel",
            [_part((sink_x[0], y1 - 0.5, 0.9), (sink_x[1], y1 - 0.12, 0.906), "steel", "steel")],
        )
        fx = (sink_x[0] + sink_x[1]) / 2
        b.fixture(
            name,
            "faucet",
            "steel",
            "steel",
            [
                _cylinder(fx, y1 - 0.08, 0.906, 1.2, 0.016, "steel", "steel"),
                _part(
                    (fx - 0.012, y1 - 0.24, 1.17), (fx + 0.012, y1 - 0.08, 1.2), "steel", "steel"
                ),
            ],
            " with a curved spout",
            state="off",
        )
        _table(b, name, x0 + w * 0.55, y0 + d * 0.38, 1.2, 0.8, dice.pick(("wooden", "white")))
        chair = dice.pick(("black", "red", "blue"))
        _chair(b, name, x0 + w * 0.55 - 0.3, y0 + d * 0.38 - 0.65, "-y", chair)
        _chair(b, name, x0 + w * 0.55 + 0.3, y0 + d * 0.38 + 0.65, "+y", chair)
        _shelf(b, name, (x0 + 0.02, y0 + 0.9, x0 + 0.38, y0 + 2.1), "+x", (0.9, 1.3, 1.7), (0, 1))
        _plant(b, name, x1 - 0.4, y0 + 0.9)
    elif kind == "office":
        _desk(b, name, x0 + 0.4, y1 - 0.75, x0 + 1.9, y1 - 0.05, "-y")
        _desk(b, name, x0 + 3.4, y1 - 0.75, x0 + 4.9, y1 - 0.05, "-y")
        chair = dice.pick(("black", "grey", "blue"))
        _chair(b, name, x0 + 1.15, y1 - 1.2, "-y", chair)
        _chair(b, name, x0 + 4.15, y1 - 1.2, "-y", chair)
        _table(b, name, x0 + w * 0.45, y0 + d * 0.3, 1.0, 1.0, dice.pick(("wooden", "white")))
        _shelf(
            b,
            name,
            (x1 - 0.38, y0 + 0.9, x1 - 0.02, y0 + 2.5),
            "-x",
            (0.5, 0.9, 1.3, 1.7),
            (1, 2),
            colour=dice.pick(("white", "wooden")),
        )
        _plant(b, name, x0 + 0.45, y0 + 0.9)
    elif kind == "meeting_room":
        _table(b, name, x0 + w / 2, y0 + d / 2, 2.4, 1.1, dice.pick(("wooden", "white", "grey")))
        chair = dice.pick(("black", "grey", "red"))
        for sx in (-0.7, 0.7):
            _chair(b, name, x0 + w / 2 + sx, y0 + d / 2 - 0.95, "-y", chair)
            _chair(b, name, x0 + w / 2 + sx, y0 + d / 2 + 0.95, "+y", chair)
        b.fixture(
            name,
            "tv",
            "black",
            "glass",
            [_part((x0 + 1.8, y1 - 0.06, 1.0), (x0 + 3.2, y1 - 0.02, 1.8), "black", "glass")],
        )
        _plant(b, name, x1 - 0.45, y1 - 0.45)
    elif kind == "storage":
        _shelf(
            b, name, (x0 + 0.3, y1 - 0.42, x0 + 2.0, y1 - 0.02), "-y", (0.4, 0.8, 1.2, 1.6), (1, 2)
        )
        _shelf(
            b,
            name,
            (x0 + 0.02, y0 + 0.6, x0 + 0.42, y0 + 1.9),
            "+x",
            (0.4, 0.8, 1.2, 1.6),
            (1, 2),
            colour="grey",
        )
        for i, (bx, by) in enumerate(((x1 - 0.7, y0 + 1.2), (x1 - 0.65, y0 + 1.75))):
            b.fixture(
                name,
                "cardboard_box",
                "brown",
                "cardboard",
                [
                    _part(
                        (bx - 0.25, by - 0.22, 0.0),
                        (bx + 0.25, by + 0.22, 0.4 + 0.1 * i),
                        "brown",
                        "cardboard",
                    )
                ],
            )
    elif kind == "corridor":
        _table(b, name, x0 + w * 0.45, y1 - 0.35, 1.0, 0.5, dice.pick(("wooden", "white")))
        b.fixture(
            name,
            "bench",
            "wooden",
            "wood",
            [
                _part((x0 + 5.5, y1 - 0.45, 0.4), (x0 + 7.0, y1 - 0.05, 0.45), "wooden"),
                _part((x0 + 5.55, y1 - 0.4, 0.0), (x0 + 5.6, y1 - 0.1, 0.4), "black", "steel"),
                _part((x0 + 6.9, y1 - 0.4, 0.0), (x0 + 6.95, y1 - 0.1, 0.4), "black", "steel"),
            ],
        )
        _plant(b, name, x0 + 0.5, y1 - 0.5)
    elif kind == "lounge":
        sofa = dice.pick(("blue", "grey", "green"))
        b.fixture(
            name,
            "sofa",
            sofa,
            "fabric",
            [
                _part((x0 + 1.0, y1 - 0.95, 0.0), (x0 + 3.2, y1 - 0.05, 0.45), sofa, "fabric"),
                _part((x0 + 1.0, y1 - 0.25, 0.45), (x0 + 3.2, y1 - 0.05, 0.9), sofa, "fabric"),
            ],
        )
        low = 0.45
        cx, cy = x0 + 2.1, y1 - 1.7
        parts = [
            _part((cx - 0.5, cy - 0.3, low - 0.03), (cx + 0.5, cy + 0.3, low), "wooden"),
            _part((cx - 0.45, cy - 0.25, 0.0), (cx + 0.45, cy + 0.25, low - 0.03), "wooden"),
        ]
        table = b.fixture(name, "table", "wooden", "wood", parts, " that stands low")
        b.support(
            table, "table", name, low, (cx - 0.5, cy - 0.3, cx + 0.5, cy + 0.3), ("-x", "+x", "-y")
        )
        _shelf(b, name, (x1 - 0.38, y0 + 0.8, x1 - 0.02, y0 + 2.2), "-x", (0.5, 0.9, 1.3), (1,))
        _plant(b, name, x0 + 0.45, y0 + 0.9)


def _room_plan(count: int) -> list[tuple[str, str]]:
    """Return (name, kind) of the ``count`` rooms: the standard five, then numbered extras."""
    if not MIN_ROOMS <= count <= MAX_ROOMS:
        raise EggError(
            f"rooms must be between {MIN_ROOMS} and {MAX_ROOMS}, got {count}", field="rooms"
        )
    plan = [(kind, kind) for kind in ROOM_ORDER[: min(count, len(ROOM_ORDER))]]
    seen = Counter(kind for kind, _ in plan)
    extra = 0
    while len(plan) < count:
        kind = _EXTRA_KINDS[extra % len(_EXTRA_KINDS)]
        extra += 1
        seen[kind] += 1
        plan.append((f"{kind}_{seen[kind]}", kind))
    return plan


def build_world(seed: int, rooms: int = 5, objects: int = 18) -> World:
    """Return the seeded building: ``rooms`` rooms side by side along x, furnished, and ``objects``
    portable objects placed at their homes (a lunch box starts away: it comes with the person).
    """
    if not 1 <= objects <= 400:
        raise EggError(f"objects must be between 1 and 400, got {objects}", field="objects")
    dice = Dice(seed, "world")
    builder = _Builder(dice)
    room_map: dict[str, Room] = {}
    cursor = 0.0
    for name, kind in _room_plan(rooms):
        w, d = ROOM_SIZES[kind]
        rect = (round(cursor, 3), 0.0, round(cursor + w, 3), d)
        wall = dice.pick(((226, 222, 212), (210, 220, 228), (232, 226, 200), (222, 222, 222)))
        floor = dice.pick(((150, 150, 155), (120, 96, 70), (178, 168, 150), (95, 105, 120)))
        room = Room(
            name,
            kind,
            rect,
            2.6,
            wall,
            floor,
            (244, 244, 244),
            (round(cursor + w * 0.8, 3), 0.0),
            (),
        )
        room = replace(room, door=(round(cursor + w * 0.8, 3), 0.25), parts=(_door(room),))
        room_map[name] = room
        _furnish(builder, room)
        cursor += w + 0.3
    specs = list(DEFAULT_ITEMS[:objects])
    taken = {(s.object_class, s.colour, s.material, s.pattern) for s in DEFAULT_ITEMS}
    specs += _invented_items(objects - len(specs), dice, taken)
    world = World(room_map, builder.objects, builder.supports)
    _place_items(world, builder, specs, dice)
    return world


def _place_items(world: World, builder: _Builder, specs: list[ItemSpec], dice: Dice) -> None:
    """Create the portable objects and put each in a free slot at its home (or anywhere free)."""
    occupied: set[tuple[str, int]] = set()
    kind_of_room = {r.name: r.kind for r in world.rooms.values()}
    for spec in specs:
        parts = _item_parts(spec)
        noun = NOUNS[spec.object_class][0]
        name = builder.name(spec.colour, spec.object_class)
        world.objects[name] = WorldObject(
            name=name,
            object_class=spec.object_class,
            colour=spec.colour,
            material=spec.material,
            pattern=spec.pattern,
            accent=spec.accent,
            caption=appearance_caption(
                spec.colour,
                spec.material,
                noun,
                spec.pattern,
                spec.accent,
                _detail(spec.object_class),
            ),
            portable=True,
            parts=parts,
            appeal=spec.appeal,
            state=INITIAL_STATES.get(spec.object_class, "idle"),
        )
        homes = HOMES[spec.object_class]
        if not homes:
            world.initial[name] = None
            continue
        candidates: list[tuple[str, int]] = []
        for room_kind, support_kind in homes:
            for support in world.supports.values():
                if kind_of_room[support.room] == room_kind and support.kind == support_kind:
                    candidates += [(support.name, i) for i in range(len(support.slots))]
            if any(c not in occupied for c in candidates):
                break
        free = [c for c in candidates if c not in occupied]
        if not free:
            free = [
                (s.name, i)
                for s in world.supports.values()
                for i in range(len(s.slots))
                if (s.name, i) not in occupied
            ]
        if not free:
            raise EggError(
                f"no free place for {name}: use fewer objects or more rooms", field="objects"
            )
        choice = free[dice.index(min(len(free), 4))]
        occupied.add(choice)
        world.initial[name] = choice


#: The state each portable class starts in (operational states, §III: time-variant attributes).
INITIAL_STATES: dict[str, str] = {
    "mug": "clean",
    "paper_cup": "clean",
    "water_bottle": "empty",
    "phone": "idle",
    "laptop": "closed",
    "kettle": "empty",
    "watering_can": "empty",
    "lunch_box": "packed",
}


def slot_position(world: World, obj: WorldObject, support_name: str, slot: int) -> Vec3:
    """Return the position of ``obj`` resting in ``slot`` of ``support_name``."""
    support = world.supports[support_name]
    x, y = support.slots[slot]
    return (x, y, round(support.top + obj.drop, 4))

"""A hand-built graph for the offline reasoner's tests: three days in a coffee room and an office.

Written by hand, not by the simulator, so that the questions asked of it (``test_paraphrases``)
test language the simulator never produces. Times are Europe/Helsinki wall clock; Monday
2025-07-14 to Wednesday 2025-07-16. The default "now" of the tests is Wednesday 12:00.
"""

from __future__ import annotations

import pytest

from eggraph.clock import parse_wall
from eggraph.graph import EventGroundingGraph

TZ = "Europe/Helsinki"
NOW = "2025-07-16 12:00:00"


def t(text: str) -> int:
    """Return ns for a wall-clock time in the test zone (date optional: Monday)."""
    if len(text) <= 8:
        text = f"2025-07-14 {text}"
    if len(text) == 16:
        text += ":00"
    return parse_wall(text, TZ)


def build_office_graph() -> EventGroundingGraph:
    """Return the three-day graph described in the module docstring."""
    g = EventGroundingGraph(TZ)
    coffee = g.add_room("coffee room", (0.0, 0.0, 0.0), bounds=((-3.0, -3.0, 0.0), (3.0, 3.0, 3.0)))
    office = g.add_room("office", (10.0, 0.0, 0.0), bounds=((7.0, -3.0, 0.0), (13.0, 3.0, 3.0)))
    hall = g.add_room("hallway", (5.0, 0.0, 0.0), bounds=((3.0, -1.0, 0.0), (7.0, 1.0, 3.0)))
    spots = {coffee.id: (1.0, 0.5, 0.9), office.id: (10.5, 0.2, 0.75), hall.id: (5.0, 0.0, 0.5)}

    def obj(name: str, cls: str, caption: str, stays: list[tuple[int, str, str | None]]) -> int:
        node = g.add_object(name, cls, caption)
        for k, (room, start, end) in enumerate(stays):
            g.add_spatial_edge(room, node.id, t(start), t(end) if end else None)
            x, y, z = spots[room]
            g.objects[node.id].add_position(t(start), (x + 0.1 * k, y, z))
        return node.id

    red = obj(
        "red_mug_0",
        "mug",
        "a red ceramic mug with a white handle",
        [
            (coffee.id, "2025-07-14 08:00", "2025-07-14 09:08"),
            (office.id, "2025-07-14 09:08", "2025-07-14 11:55"),
            (coffee.id, "2025-07-14 11:55", None),
        ],
    )
    blue = obj(
        "blue_mug_1",
        "mug",
        "a navy blue striped porcelain mug",
        [
            (coffee.id, "2025-07-14 08:00", "2025-07-14 15:25"),
            (office.id, "2025-07-14 15:25", "2025-07-15 08:55"),
            (coffee.id, "2025-07-15 08:55", None),
        ],
    )
    glass_bottle = obj(
        "glass_bottle_0",
        "bottle",
        "a transparent glass water bottle with a black lid",
        [
            (office.id, "2025-07-14 08:00", "2025-07-15 17:05"),
        ],
    )
    steel = obj(
        "steel_bottle_0",
        "water bottle",
        "a silver stainless steel bottle",
        [
            (office.id, "2025-07-14 08:00", "2025-07-16 10:00"),
            (hall.id, "2025-07-16 10:00", "2025-07-16 10:05"),
            (coffee.id, "2025-07-16 10:05", None),
        ],
    )
    machine = obj(
        "coffee_machine_0",
        "coffee machine",
        "a black espresso machine",
        [(coffee.id, "2025-07-14 08:00", None)],
    )
    kettle = obj(
        "kettle_0", "kettle", "a white electric kettle", [(coffee.id, "2025-07-14 08:00", None)]
    )
    laptop = obj(
        "laptop_0",
        "laptop",
        "a grey laptop covered in stickers",
        [(office.id, "2025-07-14 08:00", None)],
    )
    phone = obj("phone_0", "phone", "a black smartphone", [(office.id, "2025-07-14 08:00", None)])
    table = obj(
        "office_table_0", "table", "a large wooden table", [(office.id, "2025-07-14 08:00", None)]
    )
    counter = obj(
        "counter_0", "counter", "a white kitchen counter", [(coffee.id, "2025-07-14 08:00", None)]
    )
    sponge = obj("sponge_0", "sponge", "a yellow sponge", [(coffee.id, "2025-07-14 08:00", None)])
    notebook = obj(
        "notebook_0",
        "notebook",
        "a spiral notebook with a cover",
        [(office.id, "2025-07-14 08:00", None)],
    )
    obj("plant_0", "plant", "a potted green plant", [(office.id, "2025-07-14 08:00", None)])

    for when, state in (
        ("08:00", "off"),
        ("08:55", "on"),
        ("09:05", "off"),
        ("2025-07-15 13:00", "on"),
        ("2025-07-15 13:05", "off"),
        ("2025-07-16 08:30", "on"),
        ("2025-07-16 08:40", "off"),
    ):
        g.objects[machine].add_state(t(when), state)
    for when, state in (
        ("08:00", "closed"),
        ("09:10", "open"),
        ("09:40", "closed"),
        ("2025-07-15 09:15", "open"),
        ("2025-07-15 10:30", "closed"),
    ):
        g.objects[laptop].add_state(t(when), state)

    def event(start: str, end: str, summary: str, room: int, roles: dict[int, str]) -> None:
        g.add_event(t(start), t(end), summary, room=room, roles=roles, position=spots[room])

    event(
        "2025-07-14 08:55",
        "2025-07-14 09:05",
        "The person brews coffee with the espresso machine into the red mug.",
        coffee.id,
        {machine: "brews the coffee", red: "filled with coffee"},
    )
    event(
        "2025-07-14 09:10",
        "2025-07-14 09:40",
        "The person sits at the office table and types on the laptop while sipping from the red mug.",
        office.id,
        {laptop: "used for typing", red: "drunk from", table: "the person sits at it"},
    )
    event(
        "2025-07-14 12:00",
        "2025-07-14 12:20",
        "The person washes the red mug in the sink with a sponge.",
        coffee.id,
        {red: "washed", sponge: "used to scrub the mug"},
    )
    event(
        "2025-07-14 15:30",
        "2025-07-14 15:40",
        "The person places the blue mug on the office table and leaves.",
        office.id,
        {blue: "placed on the table", table: "the mug is put on it"},
    )
    event(
        "2025-07-14 16:00",
        "2025-07-14 16:45",
        "The person makes a phone call.",
        office.id,
        {phone: "used for the call"},
    )
    event(
        "2025-07-15 09:00",
        "2025-07-15 09:08",
        "Someone boils water in the kettle and makes tea in the blue mug.",
        coffee.id,
        {kettle: "boils the water", blue: "holds the tea"},
    )
    event(
        "2025-07-15 09:15",
        "2025-07-15 10:30",
        "The person works on the laptop.",
        office.id,
        {laptop: "used for work"},
    )
    event(
        "2025-07-15 13:00",
        "2025-07-15 13:05",
        "The person brews a coffee into the blue mug using the coffee machine.",
        coffee.id,
        {blue: "filled with coffee", machine: "makes the coffee"},
    )
    event(
        "2025-07-15 13:10",
        "2025-07-15 13:20",
        "The person drinks coffee from the blue mug at the counter.",
        coffee.id,
        {blue: "drunk from", counter: "the mug is set down on it"},
    )
    event(
        "2025-07-15 17:00",
        "2025-07-15 17:10",
        "The person takes the glass bottle from the office table.",
        office.id,
        {glass_bottle: "picked up", table: "the bottle was on it"},
    )
    event(
        "2025-07-16 08:30",
        "2025-07-16 08:40",
        "The person makes coffee in the red mug with the coffee machine.",
        coffee.id,
        {red: "holds the coffee", machine: "brews"},
    )
    event(
        "2025-07-16 08:45",
        "2025-07-16 09:30",
        "The person writes notes in the notebook.",
        office.id,
        {notebook: "written in"},
    )
    event(
        "2025-07-16 10:00",
        "2025-07-16 10:05",
        "The person carries the steel bottle from the office to the coffee room.",
        hall.id,
        {steel: "carried"},
    )
    event(
        "2025-07-16 10:10",
        "2025-07-16 10:15",
        "The person refills the steel bottle with water at the sink.",
        coffee.id,
        {steel: "filled with water"},
    )
    return g


@pytest.fixture(scope="session")
def office_graph() -> EventGroundingGraph:
    """The hand-built three-day graph (shared: tests must not change it)."""
    return build_office_graph()

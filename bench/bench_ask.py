"""Benchmark: offline ``Memory.ask`` latency at 10^3 .. 10^5 events (target ≤ 20 ms at 10^5).

How it is made: a synthetic lifetime graph — 6 rooms, 48 objects (mugs, bottles, laptop, books,
kettle, ...) with captions, and N events drawn from 14 activity kinds, each with a varied summary
that names its objects and per-object roles, 15 events a day — is built in memory; then 24
questions covering every intent and modality are asked, each 5 times, with ``now`` at the last
observation. The per-graph ``GraphIndex`` is built on the first question and reused (its one-off
cost is reported separately). Times are wall-clock on this machine, one thread. LLM tokens: 0.

Run: ``.venv/bin/python bench/bench_ask.py [--sizes 1000,10000,100000] [--repeat 5]``.
"""

from __future__ import annotations

import argparse
import random
import statistics
import time

from eggraph.clock import NS_PER_S, parse_wall
from eggraph.graph import EventGroundingGraph
from eggraph.reason.memory import Memory

TZ = "Europe/Helsinki"
START = parse_wall("2023-01-02 07:00:00", TZ)
COLOURS = ("red", "blue", "green", "white", "black", "yellow")
MATERIALS = ("ceramic", "glass", "plastic", "steel", "paper", "wooden")
KINDS = {
    "mug": 8,
    "bottle": 6,
    "book": 6,
    "plate": 4,
    "phone": 2,
    "laptop": 2,
    "kettle": 2,
    "coffee machine": 2,
    "table": 6,
    "plant": 4,
    "sponge": 2,
    "lunch box": 4,
}
ACTIVITIES = (
    (
        "{p} brews coffee into the {mug} with the {coffee machine}.",
        ("mug", "coffee machine"),
        ("filled with coffee", "brews the coffee"),
    ),
    (
        "{p} drinks from the {mug} at the {table}.",
        ("mug", "table"),
        ("drunk from", "where the person sits"),
    ),
    ("{p} washes the {mug} with the {sponge}.", ("mug", "sponge"), ("washed", "used to scrub")),
    ("{p} reads the {book} at the {table}.", ("book", "table"), ("read", "the book lies on it")),
    (
        "{p} works on the {laptop} at the {table}.",
        ("laptop", "table"),
        ("used for work", "the workplace"),
    ),
    (
        "{p} boils water in the {kettle} and makes tea in the {mug}.",
        ("kettle", "mug"),
        ("boils the water", "holds the tea"),
    ),
    ("{p} takes a call on the {phone}.", ("phone",), ("used for a call",)),
    ("{p} waters the {plant}.", ("plant",), ("gets watered",)),
    ("{p} fills the {bottle} with water.", ("bottle",), ("filled with water",)),
    (
        "{p} leaves the {bottle} on the {table}.",
        ("bottle", "table"),
        ("left on the table", "where things are left"),
    ),
    (
        "{p} eats lunch from the {lunch box} at the {table}.",
        ("lunch box", "table"),
        ("holds the lunch", "where the person eats"),
    ),
    ("{p} puts the {plate} on the {table}.", ("plate", "table"), ("put down", "holds the plate")),
    ("{p} carries the {book} out of the room.", ("book",), ("taken out of the room",)),
    (
        "{p} picks up the {mug} from the {table}.",
        ("mug", "table"),
        ("picked up", "the mug was on it"),
    ),
)
PEOPLE = ("The person", "Someone", "The user", "A person")
QUESTIONS = (
    ("Was the red ceramic mug ever used to make coffee?", None),
    ("Did I water the plants yesterday?", None),
    ("Is the blue glass bottle in the kitchen?", None),
    ("How many mugs are there?", None),
    ("How many times did I make tea last week?", None),
    ("Which mug did I drink from yesterday afternoon?", None),
    ("What did I leave on the table this morning?", None),
    ("Which mug was used most often for coffee?", None),
    ("When did I last read a book?", None),
    ("When did I first use the laptop today?", None),
    ("What is the earliest time I was seen working yesterday?", None),
    ("During what period did I eat lunch yesterday?", None),
    ("How long did I spend working yesterday?", None),
    ("How long ago did I make coffee?", None),
    ("Where is the green plastic bottle?", None),
    ("Where was the white mug at 10:00 yesterday?", None),
    ("Where exactly is the black phone?", None),
    ("In which room did I last drink coffee?", None),
    ("What does the mug I washed yesterday look like?", None),
    ("What did I do right after making coffee yesterday morning?", None),
    ("What happened to the yellow book?", None),
    ("What was I doing at 15:00 yesterday?", None),
    ("Which objects did I use in the office between 9 and 11 yesterday?", None),
    ("When did the person last take something away?", None),
)


def build(n_events: int, seed: int = 7) -> EventGroundingGraph:
    """Return a synthetic graph with ``n_events`` events (see the module docstring)."""
    rng = random.Random(seed)
    g = EventGroundingGraph(TZ)
    rooms = [
        g.add_room(name, (10.0 * i, 0.0, 0.0))
        for i, name in enumerate(
            ("kitchen", "office", "living room", "corridor", "meeting room", "bedroom")
        )
    ]
    by_kind: dict[str, list[int]] = {}
    home: dict[int, int] = {}
    for kind, count in KINDS.items():
        for i in range(count):
            colour, material = COLOURS[i % len(COLOURS)], MATERIALS[(i // 2) % len(MATERIALS)]
            name = f"{colour}_{kind.replace(' ', '_')}_{i}"
            node = g.add_object(name, kind, f"a {colour} {material} {kind}")
            room = rooms[i % len(rooms)]
            g.add_spatial_edge(room.id, node.id, START)
            node.add_position(START, (room.position[0] + 0.1 * i, 0.5, 0.8))
            by_kind.setdefault(kind, []).append(node.id)
            home[node.id] = room.id
    per_day = 15
    for k in range(n_events):
        day, slot = divmod(k, per_day)
        start = (
            START
            + day * 86_400 * NS_PER_S
            + slot * 50 * 60 * NS_PER_S
            + rng.randrange(600) * NS_PER_S
        )
        template, slots, roles = ACTIVITIES[rng.randrange(len(ACTIVITIES))]
        chosen = {kind: rng.choice(by_kind[kind]) for kind in slots}
        words = {
            kind: g.objects[o].name.rsplit("_", 1)[0].replace("_", " ")
            for kind, o in chosen.items()
        }
        summary = template.format(p=rng.choice(PEOPLE), **words)
        room = home[chosen[slots[0]]]
        g.add_event(
            start,
            start + rng.randrange(60, 1800) * NS_PER_S,
            summary,
            room=room,
            roles={chosen[kind]: role for kind, role in zip(slots, roles, strict=True)},
            position=g.rooms[room].position,
        )
    return g


def main() -> None:
    """Print the latency table."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", default="1000,10000,100000")
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args()
    sizes = [int(s) for s in args.sizes.split(",")]
    print(
        f"{'events':>8} {'build s':>8} {'index s':>8} {'mean ms':>8} {'p50 ms':>7} "
        f"{'p95 ms':>7} {'max ms':>7} {'unknown':>8} {'tokens':>6}"
    )
    for size in sizes:
        began = time.perf_counter()
        graph = build(size)
        built = time.perf_counter() - began
        memory = Memory(graph)
        began = time.perf_counter()
        memory.ask("Where is the red mug?")  # builds and caches the graph's index
        indexed = time.perf_counter() - began
        times: list[float] = []
        unknown = 0
        tokens = 0
        for _ in range(args.repeat):
            for question, modality in QUESTIONS:
                t0 = time.perf_counter()
                answer = memory.ask(question, modality=modality)
                times.append((time.perf_counter() - t0) * 1000)
                unknown += answer.confidence == 0
                tokens += sum(answer.usage.values())
        times.sort()
        p95 = times[int(0.95 * (len(times) - 1))]
        print(
            f"{size:>8} {built:>8.2f} {indexed:>8.2f} {statistics.mean(times):>8.2f} "
            f"{statistics.median(times):>7.2f} {p95:>7.2f} {times[-1]:>7.2f} "
            f"{unknown // args.repeat:>5}/{len(QUESTIONS):<2} {tokens:>6}"
        )


if __name__ == "__main__":
    main()

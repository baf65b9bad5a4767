"""Random Event-Grounding Graphs for property tests: hypothesis strategies and a seeded maker."""

from __future__ import annotations

import random

from hypothesis import strategies as st

from eggraph.graph import EventGroundingGraph, ObservationPose, Pose
from eggraph.graph.derive import derive_room_inclusion

S = 1_000_000_000


def make_graph(
    seed: int, *, rooms: int = 3, objects: int = 6, events: int = 12
) -> EventGroundingGraph:
    """Return a random graph: events of 1–3 objects in random rooms at random times."""
    rng = random.Random(seed)
    graph = EventGroundingGraph("Europe/Helsinki")
    room_ids = [graph.add_room(f"room_{i}", (i * 5.0, 0.0, 0.0)).id for i in range(rooms)]
    object_ids = [
        graph.add_object(f"thing_{i}", rng.choice(["mug", "cup", "phone"])).id
        for i in range(objects)
    ]
    base = 1_750_000_000 * S
    for k in range(events):
        start = base + rng.randrange(0, 600) * S
        end = start + rng.randrange(0, 120) * S
        chosen = rng.sample(object_ids, rng.randint(1, min(3, len(object_ids))))
        room = rng.choice(room_ids) if rng.random() < 0.9 else None
        graph.add_event(
            start,
            end,
            f"event {k}",
            room=room,
            roles=dict.fromkeys(chosen, f"role {k}"),
            poses=[ObservationPose(start, Pose((rng.random(), rng.random(), 1.0)))],
        )
        for o in chosen:
            graph.objects[o].add_position(start, (rng.random(), rng.random(), 0.8))
    derive_room_inclusion(graph)
    return graph


graphs = st.builds(
    make_graph,
    seed=st.integers(0, 10_000),
    rooms=st.integers(1, 4),
    objects=st.integers(1, 8),
    events=st.integers(0, 25),
)

"""Observation records (the simulator's ``--no-render`` lines) made up for the store's tests."""

from __future__ import annotations

import json
import random
from pathlib import Path
from typing import Any

S = 1_000_000_000
BASE = 1_750_000_000 * S
ROOMS = ("kitchen", "office", "hall")
OBJECTS = {"red_mug_0": "mug", "phone_0": "phone", "book_0": "book", "table_0": "table"}


def make_records(count: int, seed: int = 0, *, batch: str = "batch_1") -> list[dict[str, Any]]:
    """Return ``count`` records, a minute apart: 1–3 objects carried between random rooms."""
    rng = random.Random(seed)
    records = []
    for k in range(count):
        start = BASE + k * 60 * S
        end = start + rng.randrange(2, 30) * S
        chosen = rng.sample(sorted(OBJECTS), rng.randint(1, 3))
        records.append(
            {
                "batch": batch,
                "event": f"event_{k:05d}",
                "start": start,
                "end": end,
                "location": rng.choice(ROOMS),
                "event_description": f"someone moves the {' and the '.join(chosen)}",
                "poses": [
                    {
                        "timestamp": t,
                        "camera_odom": [[rng.random(), rng.random(), 1.2], [0.0, 0.0, 0.0, 1.0]],
                        "base_odom": [[rng.random(), rng.random(), 0.0], [0.0, 0.0, 0.0, 1.0]],
                    }
                    for t in (start, end)
                ],
                "objects": {
                    name: {
                        "object_class": OBJECTS[name],
                        "description": "picked up",
                        "first_position": [rng.random(), rng.random(), 0.8],
                        "last_position": [rng.random(), rng.random(), 0.8],
                        "first_timestamp": start,
                        "last_timestamp": end,
                    }
                    for name in chosen
                },
            }
        )
    return records


def write_dataset(folder: Path, records: list[dict[str, Any]]) -> Path:
    """Write ``records`` as a records dataset (``observations.jsonl``, ``scene.yaml``)."""
    folder.mkdir(parents=True, exist_ok=True)
    lines = [json.dumps(r, sort_keys=True, separators=(",", ":")) for r in records]
    (folder / "observations.jsonl").write_text("\n".join(lines) + "\n")
    (folder / "scene.yaml").write_text("timezone: Europe/Helsinki\n")
    return folder

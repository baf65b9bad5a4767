"""How good a build is, measured against the simulator's truth log (for measuring only).

The builder never reads ``truth.json``; this module does, after a build, to say how far the
measured object positions are from the true ones (the centre of each object's main body at the
event's first and last frame, where the object is masked in those frames) and, for ``--reid appearance``, how well sightings were grouped
into objects: pairwise precision and recall — of the sighting pairs put in one object, the share
that truly are one object, and of those that truly are, the share put together.

It reads the documented JSON (``activities[].involved[].first_position/last_position`` and
``activities[].observation.yaml``) rather than importing the simulator, so ingest and sim stay
independent (DESIGN: the builder is tested against the simulator's truth).
"""

from __future__ import annotations

import json
import math
from collections import Counter
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from eggraph.errors import DatasetError
from eggraph.graph import Vec3
from eggraph.ingest.report import BuildReport


@dataclass(frozen=True)
class BuildScore:
    """Position errors (m) of every recovered sample with a true counterpart, and re-id scores.

    ``errors_by_class`` maps object class → errors; ``portable_errors`` are those of the objects
    the truth log marks portable (the ones people move, not furniture). ``precision``/``recall``/``f1`` are pairwise
    over the sightings matched to the truth log; ``unmatched`` counts sightings it does not know.
    ``incomparable`` counts samples the truth has no position for: the truth log gives positions
    at the event's first and last frame, and an object first (or last) masked in another frame —
    out of view until the person brings it, carried off before the end — was elsewhere then.
    """

    errors: tuple[float, ...]
    errors_by_class: dict[str, tuple[float, ...]]
    portable_errors: tuple[float, ...]
    precision: float
    recall: float
    unmatched: int
    incomparable: int

    @property
    def f1(self) -> float:
        """Return the harmonic mean of pairwise precision and recall."""
        total = self.precision + self.recall
        return 2 * self.precision * self.recall / total if total else 0.0

    def percentile(self, q: float) -> float:
        """Return the ``q``-th percentile of the position errors (m), NaN without any."""
        return float(np.percentile(self.errors, q)) if self.errors else math.nan


def score_build(report: BuildReport, truth_path: str | Path) -> BuildScore:
    """Compare ``report``'s sightings with the truth log at ``truth_path`` (a file or its folder).

    Positions are read from the graph (after fusing the views of objects that stayed put), at
    each sighting's first and last frame time.
    """
    path = Path(truth_path)
    if path.is_dir():
        path = path / "truth.json"
    try:
        truth = json.loads(path.read_text(encoding="utf-8"))
        expected: dict[tuple[str, str], tuple[Vec3 | None, Vec3 | None]] = {}
        classes: dict[str, str] = {n: o["object_class"] for n, o in truth["objects"].items()}
        portable = {n for n, o in truth["objects"].items() if o.get("portable")}
        for activity in truth["activities"]:
            observation = activity.get("observation")
            if not observation:
                continue
            keys = {observation["yaml"], f"{observation['batch']}/{observation['event']}"}
            seen = observation.get("objects") or {}
            for inv in activity["involved"]:
                frames = seen.get(inv["name"], {})
                first = frames.get("first_frame", observation["from_frame"])
                last = frames.get("last_frame", observation["to_frame"])
                pair = (
                    _vec(inv["first_position"]) if first == observation["from_frame"] else None,
                    _vec(inv["last_position"]) if last == observation["to_frame"] else None,
                )
                for key in keys:
                    expected[(key, inv["name"])] = pair
    except (OSError, ValueError, KeyError, TypeError) as err:
        raise DatasetError(f"not a readable truth log: {err!r}", file=path) from err

    errors: list[float] = []
    by_class: dict[str, list[float]] = {}
    portable_errors: list[float] = []
    pairs: list[tuple[str, int]] = []
    unmatched = incomparable = 0
    for s in report.sightings:
        true = expected.get((s.event, s.label))
        if true is None:
            unmatched += 1
            continue
        pairs.append((s.label, s.object_id))
        history = {p.t: p.position for p in report.graph.objects[s.object_id].positions}
        for t, measured, real in ((s.first_t, s.first, true[0]), (s.last_t, s.last, true[1])):
            if measured is None:
                continue
            if real is None:
                incomparable += 1
                continue
            error = math.dist(history.get(t, measured), real)
            errors.append(error)
            by_class.setdefault(classes.get(s.label, "?"), []).append(error)
            if s.label in portable:
                portable_errors.append(error)
    precision, recall = _pairwise(pairs)
    return BuildScore(
        tuple(errors),
        {k: tuple(v) for k, v in by_class.items()},
        tuple(portable_errors),
        precision,
        recall,
        unmatched,
        incomparable,
    )


def _pairwise(pairs: list[tuple[str, int]]) -> tuple[float, float]:
    """Return pairwise (precision, recall) of predicted groups against true identities."""

    def same(counts: Counter[object]) -> int:
        return sum(n * (n - 1) // 2 for n in counts.values())

    both = same(Counter(pairs))
    predicted = same(Counter(p for _, p in pairs))
    true = same(Counter(t for t, _ in pairs))
    return (both / predicted if predicted else 1.0, both / true if true else 1.0)


def _vec(values: list[float]) -> Vec3:
    return (float(values[0]), float(values[1]), float(values[2]))

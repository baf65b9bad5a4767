"""How good a build is, measured against the simulator's truth log (for measuring only).

The builder never reads ``truth.json``; this module does, after a build, to say how far the
measured object positions are from the true ones (the centre of each object's main body at the
event's first and last frame, where the object is masked in those frames) and, for ``--reid appearance``, how well sightings were grouped
into objects: pairwise precision and recall — of the sighting pairs put in one object, the share
that truly are one object, and of those that truly are, the share put together.

It also scores the support edges (what each object rests on or in): at each matched sighting's
first and last frame, the furniture the graph's support edge names against the truth log's
``support`` owner (``supports[name].owner``) — precision over the supports the graph states,
recall over the true ones, and how many true ones stand on furniture the graph never saw (no
edge can name those: the robot saw only the objects of each event).

It reads the documented JSON (``activities[].involved[].first_position/last_position`` and
``activities[].observation.yaml``) rather than importing the simulator, so ingest and sim stay
independent (DESIGN: the builder is tested against the simulator's truth).
"""

from __future__ import annotations

import json
import math
from bisect import bisect_right
from collections import Counter
from dataclasses import dataclass
from pathlib import Path
from typing import Any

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
    ``support_*``: precision of the support edges stated (``support_stated`` of them) and
    recall of the true supports (``support_true``), at sightings' first and last frames;
    ``support_unseen`` true supports are furniture the graph has no node for.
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
    support_precision: float = math.nan
    support_recall: float = math.nan
    support_stated: int = 0
    support_true: int = 0
    support_unseen: int = 0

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
        supports: dict[tuple[str, str], tuple[_Truth, _Truth]] = {}
        owners = {n: str(v["owner"]) for n, v in (truth.get("supports") or {}).items()}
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
                history = truth["objects"][inv["name"]]["history"]
                rests = (
                    _resting(history, activity["start"], inv["first_position"], owners),
                    _resting(history, activity["end"], inv["last_position"], owners),
                )
                support = (
                    rests[0] if first == observation["from_frame"] else _INCOMPARABLE,
                    rests[1] if last == observation["to_frame"] else _INCOMPARABLE,
                )
                for key in keys:
                    expected[(key, inv["name"])] = pair
                    supports[(key, inv["name"])] = support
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
    scored = _support_score(report, supports)
    return BuildScore(
        tuple(errors),
        {k: tuple(v) for k, v in by_class.items()},
        tuple(portable_errors),
        precision,
        recall,
        unmatched,
        incomparable,
        *scored,
    )


SAME_SPOT = 0.01
"""Distance (m) within which a frame's true position is the resting position."""

_Truth = str | None
_INCOMPARABLE = "\0incomparable"
"""Marks a frame whose truth is not where the object rests (masked first or last elsewhere)."""


def _resting(
    history: list[dict[str, Any]], t: int, position: list[float], owners: dict[str, str]
) -> str | None:
    """Return the furniture an object rests on at ``t`` (ns) when seen at ``position``.

    The placement in force at ``t`` says where it rests; a frame that shows it elsewhere (in
    the person's hand, carried in or about to be carried off) shows it resting on nothing.
    """
    times = [int(p["time"]) for p in history]
    placement = history[max(0, bisect_right(times, t) - 1)]
    support, rest = placement.get("support"), placement.get("position")
    if placement.get("held") or not isinstance(support, str) or rest is None:
        return None
    if math.dist(rest, position) > SAME_SPOT:
        return None
    return owners.get(support, support.split(":")[0])


def _support_score(
    report: BuildReport, truth: dict[tuple[str, str], tuple[_Truth, _Truth]]
) -> tuple[float, float, int, int, int]:
    """Return support (precision, recall, stated, true, unseen) over the matched sightings."""
    graph = report.graph
    labels: dict[int, Counter[str]] = {}
    for s in report.sightings:
        labels.setdefault(s.object_id, Counter())[s.label] += 1
    name_of = {oid: c.most_common(1)[0][0] for oid, c in labels.items()}
    known = set(name_of.values())
    stated = true = hit = unseen = 0
    for s in report.sightings:
        expected = truth.get((s.event, s.label))
        if expected is None:
            continue
        for t, real in ((s.first_t, expected[0]), (s.last_t, expected[1])):
            if real == _INCOMPARABLE:
                continue
            valid = [
                e
                for e in graph.parent_edges(s.object_id)
                if e.parent in graph.objects and e.relation in ("on", "in") and e.valid_at(t)
            ]
            edge = max(valid, key=lambda e: (e.start, e.id), default=None)
            said = name_of.get(edge.parent, graph.objects[edge.parent].name) if edge else None
            stated += said is not None
            true += real is not None
            unseen += real is not None and real not in known
            hit += said is not None and said == real
    return (
        hit / stated if stated else math.nan,
        hit / true if true else math.nan,
        stated,
        true,
        unseen,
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

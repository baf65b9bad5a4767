"""Re-identification: which graph object is this sighting of? (§V: assumptions; §V-A)

The paper assumes "a method for re-identifying objects post-mapping session is established" and
uses ground-truth names in its experiments. Two methods behind one Protocol, looked up by name
(``--reid name|appearance``):

- ``name``: the dataset's object names are identities, as in the reference implementation;
- ``appearance``: names are not identities. A sighting is matched to a known object of the same
  class by the similarity of its colour histogram and by 3D proximity of where it is seen to where
  that object was last seen; within one event each object is matched at most once (two mugs in one
  event are two mugs). No match → a new object.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Protocol

from eggraph.errors import EggError, LookupFailed
from eggraph.graph import EventGroundingGraph, Vec3
from eggraph.perception.appearance import Appearance


@dataclass
class Track:
    """What re-identification knows of one graph object: class, appearance, last position.

    ``position`` (m) and ``t`` (ns) are its latest position sample; ``appearance`` is the
    pixel-weighted merge of every view of it so far.
    """

    object_id: int
    object_class: str
    appearance: Appearance | None
    position: Vec3 | None
    t: int | None


class SightingLike(Protocol):
    """The part of a sighting re-identification reads."""

    @property
    def label(self) -> str: ...

    @property
    def object_class(self) -> str: ...

    @property
    def first(self) -> Vec3 | None: ...

    @property
    def last(self) -> Vec3 | None: ...

    @property
    def appearance(self) -> Appearance | None: ...

    @property
    def size_m(self) -> float | None:
        """The longest side (m) of what was seen of the object, None when not measured."""
        ...


class ReIdentifier(Protocol):
    """Assigns the sightings of one event to graph objects (an id) or to a new object (None).

    ``keeps_names`` says whether a new object takes the dataset's name for it (names are
    identities) or gets a made-up readable one (``red_mug_0``).
    """

    keeps_names: bool

    def assign(
        self,
        graph: EventGroundingGraph,
        tracks: Mapping[int, Track],
        sightings: Sequence[SightingLike],
    ) -> list[int | None]:
        """Return, per sighting, the id of the object it shows, or None for a new object."""
        ...


class NameReId:
    """The dataset's names are identities (the reference implementation's assumption)."""

    keeps_names = True

    def assign(
        self,
        graph: EventGroundingGraph,
        tracks: Mapping[int, Track],
        sightings: Sequence[SightingLike],
    ) -> list[int | None]:
        """Return the id of the object with each sighting's name, or None if new."""
        del tracks
        return [_object_id(graph, s.label) for s in sightings]


@dataclass(frozen=True)
class AppearanceReId:
    """Match by class, colour-histogram similarity and 3D proximity (greedy, one-to-one).

    A candidate's score is ``a + proximity_weight · exp(-d² / 2σ²)`` with ``a`` the
    Bhattacharyya coefficient of the histograms and ``d`` (m) the distance from where the
    sighting is first seen to the object's last position. A pair is accepted when
    ``a >= min_appearance`` and the score reaches ``accept``: a near-identical look matches from
    anywhere (an object carried off while the robot was not watching), a fair look matches only
    close to where the object was left — except that an object larger than ``large_m`` (a table,
    a chair, a plant: furniture does not wander off) matches only within ``large_reach_m`` of
    where it was, so two identical tables in two rooms stay two tables. Pairs are taken best
    first, each object and sighting once.
    """

    min_appearance: float = 0.4
    proximity_sigma_m: float = 0.35
    proximity_weight: float = 0.5
    accept: float = 0.8
    large_m: float = 0.5
    large_reach_m: float = 1.0
    keeps_names = False

    def score(self, sighting: SightingLike, track: Track) -> float | None:
        """Return the match score of ``sighting`` against ``track``, or None if not eligible."""
        if track.object_class != sighting.object_class:
            return None
        if sighting.appearance is None or track.appearance is None:
            similarity = self.min_appearance
        else:
            similarity = sighting.appearance.similarity(track.appearance)
        if similarity < self.min_appearance:
            return None
        seen = sighting.first if sighting.first is not None else sighting.last
        proximity = 0.0
        if seen is not None and track.position is not None:
            d = math.dist(seen, track.position)
            size = sighting.size_m
            if size is not None and size > self.large_m and d > self.large_reach_m:
                return None
            proximity = math.exp(-0.5 * (d / self.proximity_sigma_m) ** 2)
        total = similarity + self.proximity_weight * proximity
        return total if total >= self.accept else None

    def assign(
        self,
        graph: EventGroundingGraph,
        tracks: Mapping[int, Track],
        sightings: Sequence[SightingLike],
    ) -> list[int | None]:
        """Return the greedy one-to-one best matches; unmatched sightings get None."""
        del graph
        pairs = []
        for i, sighting in enumerate(sightings):
            for track in tracks.values():
                score = self.score(sighting, track)
                if score is not None:
                    pairs.append((score, i, track.object_id))
        pairs.sort(key=lambda p: (-p[0], p[1], p[2]))
        result: list[int | None] = [None] * len(sightings)
        taken: set[int] = set()
        for _, i, object_id in pairs:
            if result[i] is None and object_id not in taken:
                result[i] = object_id
                taken.add(object_id)
        return result


def _object_id(graph: EventGroundingGraph, name: str) -> int | None:
    try:
        return graph.object_named(name).id
    except LookupFailed:
        return None


_REGISTRY: dict[str, Callable[[], ReIdentifier]] = {
    "name": NameReId,
    "appearance": AppearanceReId,
}


def reid_names() -> list[str]:
    """Return the registered re-identification methods, sorted."""
    return sorted(_REGISTRY)


def get_reid(name: str) -> ReIdentifier:
    """Return the re-identifier registered as ``name`` (``name`` or ``appearance``)."""
    factory = _REGISTRY.get(name)
    if factory is None:
        raise EggError(
            f"unknown re-identification {name!r}; expected one of {', '.join(reid_names())}",
            field="reid",
        )
    return factory()

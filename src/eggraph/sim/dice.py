"""Seeded randomness whose streams are stable across Python versions and run order.

Only ``random.Random.random()`` is used: Python guarantees its sequence for an integer seed, while
``choice``, ``randrange`` or ``shuffle`` may change between versions. Every concern of the
simulator (world, schedule, phrasing, questions, ...) draws from its own named stream, so adding a
draw in one place does not shift the numbers another place sees — the world and the activities of a
seed stay the same whether or not frames are rendered.
"""

from __future__ import annotations

import hashlib
import math
import random
from collections.abc import Sequence
from typing import TypeVar

T = TypeVar("T")


def derive_seed(seed: int, *streams: int | str) -> int:
    """Return a 64-bit seed for the stream named by ``streams`` under the run's ``seed``."""
    text = "/".join([str(seed), *(str(part) for part in streams)])
    return int.from_bytes(hashlib.blake2b(text.encode(), digest_size=8).digest(), "little")


class Dice:
    """A named random stream with the few draws the simulator needs."""

    def __init__(self, seed: int, *streams: int | str) -> None:
        self._seed = seed
        self._streams = streams
        self._random = random.Random(derive_seed(seed, *streams))

    def child(self, *streams: int | str) -> Dice:
        """Return an independent stream below this one (e.g. per day or per activity)."""
        return Dice(self._seed, *self._streams, *streams)

    def random(self) -> float:
        """Return a float in [0, 1)."""
        return self._random.random()

    def uniform(self, low: float, high: float) -> float:
        """Return a float in [low, high)."""
        return low + (high - low) * self._random.random()

    def index(self, count: int) -> int:
        """Return an int in [0, count)."""
        return min(count - 1, int(self._random.random() * count))

    def integer(self, low: int, high: int) -> int:
        """Return an int in [low, high] (both ends included)."""
        return low + self.index(high - low + 1)

    def chance(self, probability: float) -> bool:
        """Return True with ``probability``."""
        return self._random.random() < probability

    def pick(self, items: Sequence[T]) -> T:
        """Return one of ``items``, uniformly."""
        return items[self.index(len(items))]

    def weighted(self, weights: Sequence[float]) -> int:
        """Return an index drawn with the given non-negative ``weights`` (not all zero)."""
        total = math.fsum(weights)
        target = self._random.random() * total
        running = 0.0
        for position, weight in enumerate(weights):
            running += weight
            if target < running:
                return position
        return max(i for i, w in enumerate(weights) if w > 0)

    def shuffled(self, items: Sequence[T]) -> list[T]:
        """Return a shuffled copy of ``items`` (Fisher-Yates on ``random()``)."""
        result = list(items)
        for last in range(len(result) - 1, 0, -1):
            other = self.index(last + 1)
            result[last], result[other] = result[other], result[last]
        return result

    def sample(self, items: Sequence[T], count: int) -> list[T]:
        """Return ``count`` distinct items of ``items`` in draw order."""
        return self.shuffled(items)[:count]

    def normal(self, mean: float, sigma: float) -> float:
        """Return a normal draw (Box-Muller on two ``random()`` draws)."""
        u1 = 1.0 - self._random.random()
        u2 = self._random.random()
        return mean + sigma * math.sqrt(-2.0 * math.log(u1)) * math.cos(2.0 * math.pi * u2)

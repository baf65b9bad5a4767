"""Fewer garbage collections while a store makes records by the hundred thousand.

Loading a store or ingesting a dataset allocates millions of long-lived objects (events, edges,
samples) and almost no cyclic garbage. At CPython's default threshold (a young-generation
collection every 700 allocations) the collector ran thousands of times over them: a quarter of
a year's build. Inside ``fewer_collections`` the young generation is collected every 50,000
allocations instead; the collector still runs, so a cycle made meanwhile is still freed.
"""

from __future__ import annotations

import gc
from collections.abc import Iterator
from contextlib import contextmanager

BULK_THRESHOLD = 50_000
"""Allocations between young-generation collections while records are made in bulk."""


@contextmanager
def fewer_collections() -> Iterator[None]:
    """Raise the collector's young-generation threshold for the block, then restore it."""
    before = gc.get_threshold()
    gc.set_threshold(max(before[0], BULK_THRESHOLD), *before[1:])
    try:
        yield
    finally:
        gc.set_threshold(*before)

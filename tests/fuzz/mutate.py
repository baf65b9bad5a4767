"""Seeded mutations of files: byte-level damage and structure-aware value swaps.

Byte mutations flip, delete, duplicate and truncate spans and splice in nasty tokens (huge and
non-finite numbers, bad UTF-8, unbalanced brackets, YAML tags and anchors); structural ones
parse the seed, replace or delete one random value (a string where a number was, 10^30 where a
time was, a nested list where a mapping was) and write it back. Each file's mutation is a pure
function of (seed document, index), so a failure names a reproducible case.
"""

from __future__ import annotations

import json
import random
from collections.abc import Callable
from typing import Any

NASTY_TOKENS = [
    "1e309", "-1e309", "1000000000000000000000000000000", "-1", "0", "NaN", "Infinity",
    "-Infinity", "null", "true", "false", '""', "[]", "{}", "[[[[[[[[", "]]]]", "\x00", "9" * 40,
    ":", "- ", "&a", "*a", "!!python/object:os.system", "'", '"', "\\u0000", ",", "#", "\t",
]  # fmt: skip

NASTY_VALUES: list[Any] = [
    None, True, -1, 0, 10**30, -(10**30), 1e308, float("nan"), float("inf"), "x", "", [], {},
    [[]], {"a": {}}, [1, 2], "2026-13-45 99:99:99", "9" * 30, [[[[0]]]], 0.5, "<object0>",
]  # fmt: skip


def mutate_bytes(data: bytes, rng: random.Random) -> bytes:
    """Return ``data`` with one to three byte-level mutations."""
    out = bytearray(data)
    for _ in range(rng.randint(1, 3)):
        op = rng.randrange(6)
        at = rng.randrange(len(out) + 1)
        if op == 0 and out:  # flip a byte to anything (invalid UTF-8 included)
            out[min(at, len(out) - 1)] = rng.randrange(256)
        elif op == 1:  # delete a span
            del out[at : at + rng.randint(1, 40)]
        elif op == 2:  # duplicate a span
            out[at:at] = out[at : at + rng.randint(1, 40)]
        elif op == 3:  # truncate
            del out[at:]
        else:  # splice a nasty token
            out[at:at] = rng.choice(NASTY_TOKENS).encode("utf-8", "surrogatepass")
    return bytes(out)


def _paths(node: Any, prefix: tuple[Any, ...] = ()) -> list[tuple[Any, ...]]:
    found = [prefix]
    if isinstance(node, dict):
        for key, value in node.items():
            found += _paths(value, (*prefix, key))
    elif isinstance(node, list):
        for i, value in enumerate(node[:50]):
            found += _paths(value, (*prefix, i))
    return found


def mutate_structure(doc: Any, rng: random.Random) -> Any:
    """Return a copy of ``doc`` with one value replaced by a nasty one, or deleted."""
    copy = json.loads(json.dumps(doc))
    path = rng.choice(_paths(copy)[1:] or [()])
    if not path:
        return rng.choice(NASTY_VALUES)
    parent = copy
    for part in path[:-1]:
        parent = parent[part]
    if rng.random() < 0.2 and isinstance(parent, dict):
        del parent[path[-1]]
    else:
        parent[path[-1]] = rng.choice(NASTY_VALUES)
    return copy


def mutants(
    seed_text: str,
    count: int,
    *,
    parse: Callable[[str], Any] | None,
    dump: Callable[[Any], str] | None,
    salt: int,
) -> list[bytes]:
    """Return ``count`` mutated files of ``seed_text``: half byte-level, half structural."""
    rng = random.Random(salt)
    seed = seed_text.encode("utf-8")
    doc = parse(seed_text) if parse is not None else None
    files = []
    for i in range(count):
        if doc is not None and dump is not None and i % 2:
            files.append(dump(mutate_structure(doc, rng)).encode("utf-8"))
        else:
            files.append(mutate_bytes(seed, rng))
    return files

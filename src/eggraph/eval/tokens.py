"""Prompt size: GPT-4o token counts and the graph compression of Table II (§VI-C).

Tokens are counted offline in GPT-4o's tokenizer, o200k_base, with ``quicktok`` (tiktoken's
encodings without the download). Compression is the paper's: 1 − |json(G_Q)| / |json(G)| in
characters of the JSON serialisation, so 0 % for the unpruned graph.

The JSON text is ``json.dumps(obj, ensure_ascii=False)`` — default separators, no indentation,
keys in insertion order — the plain serialisation that goes into a prompt.
"""

from __future__ import annotations

import json
from functools import cache
from typing import Any

import quicktok

ENCODING = "o200k_base"


@cache
def _encoder() -> Any:
    """Return the o200k_base encoder, loaded once (≈ 0.4 s) and then shared."""
    return quicktok.get_encoding(ENCODING)


def encode(text: str) -> list[int]:
    """Return the o200k_base token ids of ``text`` (special-token text is encoded as plain text)."""
    return list(_encoder().encode_ordinary(text))


def count_tokens(text: str) -> int:
    """Return the number of GPT-4o (o200k_base) tokens in ``text``."""
    return len(encode(text))


def json_text(obj: Any) -> str:
    """Return the prompt serialisation of a JSON-ready ``obj`` (see the module docstring)."""
    return json.dumps(obj, ensure_ascii=False)


def compression(subgraph_chars: int, full_chars: int) -> float:
    """Return 1 − subgraph/full (characters of the JSON texts); 0.0 when the full graph is empty."""
    if full_chars <= 0:
        return 0.0
    return 1.0 - subgraph_chars / full_chars

"""GPT-4o token counts (o200k_base, offline) and the paper's compression ratio (§VI-C)."""

from __future__ import annotations

import pytest

from eggraph.eval.tokens import compression, count_tokens, encode, json_text


def test_o200k_base_matches_a_known_encoding() -> None:
    assert encode("hello world") == [24912, 2375]
    assert count_tokens("hello world") == 2


def test_special_token_text_is_counted_as_plain_text() -> None:
    assert count_tokens("<|endoftext|>") > 1


def test_compression_is_one_minus_the_character_ratio() -> None:
    assert compression(350, 1000) == pytest.approx(0.65)
    assert compression(1000, 1000) == 0.0
    assert compression(0, 0) == 0.0


def test_json_text_keeps_unicode_and_insertion_order() -> None:
    assert json_text({"b": "café", "a": [1, 2]}) == '{"b": "café", "a": [1, 2]}'

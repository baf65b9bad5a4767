"""Typos are read as the one graph or lexicon word one edit away, and only then."""

from __future__ import annotations

import pytest

from eggraph.reason.offline.spelling import Speller
from eggraph.reason.offline.wordnet import default_wordnet

VOCABULARY = ["laptop", "coffee", "kettle", "mug", "lunch", "total", "phone", "bottle", "battle"]


@pytest.fixture(scope="module")
def speller() -> Speller:
    return Speller(VOCABULARY, default_wordnet())


@pytest.mark.parametrize(
    ("typed", "read"),
    [
        ("what time i made tea yesturday?", "what time i made tea yesterday?"),
        ("total time on the labtop", "total time on the laptop"),
        ("when was it brought to the cofee room", "when was it brought to the coffee room"),
        ("how many calls in totall", "how many calls in total"),
    ],
)
def test_a_typo_is_read_as_its_one_neighbour(speller: Speller, typed: str, read: str) -> None:
    text, fixes = speller.correct(typed)
    assert text == read
    assert len(fixes) == 1


def test_words_names_and_ties_are_left_alone(speller: Speller) -> None:
    # English words, a name with no neighbour, and "bittle" one edit from both bottle and battle
    for text in ("where is my mug", "did emma take the phone", "the bittle"):
        assert speller.correct(text) == (text, ())

"""The WordNet reader: categories, scene senses, readings, and the fallback when it is absent."""

from __future__ import annotations

import pytest

from eggraph.reason.offline import wordnet as wordnet_module
from eggraph.reason.offline.wordnet import default_wordnet

WN = default_wordnet()
pytestmark = pytest.mark.skipif(
    WN is None, reason="WordNet's files are absent (apt-get install wordnet-base)"
)


def test_categories_follow_the_scene_sense_of_a_noun() -> None:
    """A knife is a cutting tool, a cactus a plant, a mug a drinking vessel (not a mugful)."""
    assert WN is not None
    assert "cutting_tool" in WN.categories("knife")
    assert "plant" in WN.categories("cactus")
    assert "drinking_vessel" in WN.categories("mug")
    assert "kitchen_appliance" in WN.categories("stove")
    assert "entity" not in WN.categories("knife")  # too general to say anything


def test_inflected_words_find_their_entries() -> None:
    """Exceptions and suffix rules: knives → knife, scrubbed → scrub."""
    assert WN is not None
    assert WN.base_form("knives", "n") == "knife"
    assert WN.base_form("scrubbed", "v") == "scrub"
    assert WN.synsets("knives", "n")[0].lemmas[0] == "knife"


def test_reading_tells_things_from_actions_and_fillers() -> None:
    """The commoner reading decides: a microwave is a thing, to make an action, 'unbroken'
    neither a noun nor a verb."""
    assert WN is not None
    assert WN.reading("microwave") is not None and WN.reading("microwave")[0] == "n"  # type: ignore[index]
    assert WN.scene_sense("microwave") is not None
    assert WN.reading("make") == ("v", 41)
    assert WN.reading("unbroken") is None


def test_verbs_specialize_into_their_ways() -> None:
    """To chop is a way to cut, to sip a way to drink; "fill" is not a way to eat (its
    commonest sense is to make full)."""
    assert WN is not None
    assert "chop" in WN.verb_specializations("cut")
    assert "sip" in WN.verb_specializations("drink")
    assert "fill" not in WN.verb_specializations("eat")


def test_wordnet_can_be_turned_off(monkeypatch: pytest.MonkeyPatch) -> None:
    """EGG_WORDNET=none: the reasoner falls back to its own lexicon (no error)."""
    monkeypatch.setenv("EGG_WORDNET", "none")
    default_wordnet.cache_clear()
    try:
        assert wordnet_module.default_wordnet() is None
    finally:
        monkeypatch.delenv("EGG_WORDNET")
        default_wordnet.cache_clear()
    assert default_wordnet() is not None

"""WordNet, read straight from its database files: categories, synonyms and verb generalizations.

People ask for "a cutting tool", "the cooking vessel", "any plant", "did I clean the pan?" where the
graph says "knife", "pot", "cactus", "scrubs the pan". A hand-written lexicon can list a few dozen
such links; WordNet (Princeton, 3.0) holds them for the whole language: hypernyms (a knife is an
edge tool, a cutter, a tool), synonyms (a synset's lemmas) and, for verbs, troponyms (to scrub is
to clean). This module reads the WNDB files that Debian's ``wordnet-base`` installs
(``/usr/share/wordnet``; ``EGG_WORDNET`` names another folder) as wndb(5WN) documents them:
``index.<pos>`` is sorted by lemma, so a lookup is a binary search over a memory-mapped file, and
each synset is one line of ``data.<pos>`` at the byte offset its id names — nothing is loaded up
front and the first lookup costs microseconds.

Where the files are absent, ``default_wordnet()`` returns None and the offline reasoner keeps its
own lexicon alone (``egg ask --explain`` says which it used).
"""

from __future__ import annotations

import mmap
import os
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

POS_FILES = {"n": "noun", "v": "verb"}
WORD_FILES = {"a": "adj", "r": "adv"}
"""Parts of speech only looked up (is it a word?), never read for senses."""

CONCRETE_LEXFILES = (frozenset([6, 13, 20, 27]), frozenset([5, 17]))
"""Lexicographer files of things a robot sees (lexnames(5WN)), in order of preference:
noun.artifact, noun.food, noun.plant, noun.substance; then noun.animal and noun.object.
"Table" is first an array (noun.group), "mug" a mugful (noun.quantity) and "drill" also a
baboon: a scene object means its first sense of the most preferred kind."""

HYPERNYM = "@"
INSTANCE_HYPERNYM = "@i"

_SEARCH_PATH = ("/usr/share/wordnet", "/usr/local/share/wordnet", "/usr/share/WordNet-3.0/dict")

# Synsets too general to say anything about a scene object: every artefact is an "object", a
# "whole", an "instrumentality". Lemmas of these never become an object's category.
TOO_GENERAL = frozenset(
    [
        "entity",
        "physical_entity",
        "abstraction",
        "object",
        "whole",
        "artifact",
        "artefact",
        "unit",
        "thing",
        "matter",
        "substance",
        "instrumentality",
        "instrumentation",
        "living_thing",
        "animate_thing",
        "organism",
        "being",
        "part",
        "portion",
        "component",
        "piece",
        "commodity",
        "trade_good",
        "good",
        "article",
        "material",
        "stuff",
        "structure",
        "construction",
        "covering",
        "creation",
        "content",
        "message",
        "relation",
        "attribute",
        "measure",
        "quantity",
        "group",
        "grouping",
        "collection",
        "act",
        "deed",
        "human_action",
        "human_activity",
        "event",
        "psychological_feature",
        "state",
        "location",
        "point",
        "area",
        "region",
        "room",  # a toilet is "a room or building": rooms are the room layer, never objects
        "place",
        "space",
        "building",
        "system",
        "causal_agent",
        "cause",
        "agent",
        "person",
        "individual",
        "someone",
        "somebody",
        "mortal",
        "soul",
        "natural_object",
        "sheet",
        "flat_solid",
        "solid",
        "shape",
        "form",
    ]
)


@dataclass(frozen=True, slots=True)
class Synset:
    """One synset: its lexicographer file (``CONCRETE_LEXFILES``), lemmas (spaces as
    underscores), pointers (symbol, offset, pos) and gloss."""

    offset: int
    pos: str
    lexfile: int
    lemmas: tuple[str, ...]
    pointers: tuple[tuple[str, int, str], ...]
    gloss: str

    def related(self, symbol: str) -> list[tuple[int, str]]:
        """Return (offset, pos) of every pointer with ``symbol`` ("@" hypernym, "~" hyponym)."""
        return [(off, pos) for sym, off, pos in self.pointers if sym == symbol]


class WordNet:
    """A reader over one WNDB folder (``index.noun``, ``data.noun``, ``index.verb``, ...)."""

    def __init__(self, root: Path) -> None:
        self.root = root
        self._index: dict[str, mmap.mmap] = {}
        self._data: dict[str, mmap.mmap] = {}
        self._exceptions: dict[str, dict[str, str]] = {}
        for pos, name in POS_FILES.items():
            self._index[pos] = _map(root / f"index.{name}")
            self._data[pos] = _map(root / f"data.{name}")
            exc = root / f"{name}.exc"
            table: dict[str, str] = {}
            if exc.is_file():
                for line in exc.read_text(encoding="latin-1").splitlines():
                    parts = line.split()
                    if len(parts) >= 2:
                        table.setdefault(parts[0], parts[1])
            self._exceptions[pos] = table
        for pos, name in WORD_FILES.items():
            if (root / f"index.{name}").is_file():
                self._index[pos] = _map(root / f"index.{name}")
                self._exceptions[pos] = {}
        self.synsets = lru_cache(maxsize=1 << 14)(self._synsets)
        self.synset = lru_cache(maxsize=1 << 15)(self._synset)

    # -- lookups ---------------------------------------------------------------------------------

    def _synsets(self, lemma: str, pos: str) -> tuple[Synset, ...]:
        """Return the synsets of ``lemma`` ("pick_up", "knife") in ``pos``, most frequent first."""
        line = self._index_line(lemma.lower().replace(" ", "_").replace("-", "_"), pos)
        if line is None:
            base = self.base_form(lemma, pos)
            if base is None or base == lemma:
                return ()
            line = self._index_line(base, pos)
            if line is None:
                return ()
        fields = line.split()
        synset_count = int(fields[2])
        offsets = fields[-synset_count:]
        return tuple(self.synset(int(off), pos) for off in offsets)

    def _synset(self, offset: int, pos: str) -> Synset:
        data = self._data[pos]
        end = data.find(b"\n", offset)
        line = data[offset : end if end >= 0 else len(data)].decode("latin-1")
        head, _, gloss = line.partition(" | ")
        fields = head.split()
        words = int(fields[3], 16)
        lemmas = tuple(fields[4 + 2 * i].lower() for i in range(words))
        at = 4 + 2 * words
        count = int(fields[at])
        pointers = []
        for i in range(count):
            sym, off, ppos = fields[at + 1 + 4 * i : at + 4 + 4 * i]
            pointers.append((sym, int(off), "n" if ppos == "n" else ppos))
        lemmas = tuple(_strip_marker(w) for w in lemmas)
        return Synset(offset, pos, int(fields[1]), lemmas, tuple(pointers), gloss.strip())

    def knows(self, word: str) -> bool:
        """Return whether ``word`` (or its dictionary form) is an English word WordNet lists,
        as a noun, verb, adjective or adverb: what a spelling corrector must leave alone."""
        word = word.lower()
        for pos in self._index:
            if self._index_line(word, pos) is not None:
                return True
            if pos in POS_FILES and self.base_form(word, pos) is not None:
                return True
        return word.endswith(("er", "est", "ly")) and any(
            self._index_line(word[: -len(end)], pos) is not None
            for end in ("er", "est", "ly")
            for pos in self._index
            if word.endswith(end)
        )

    def base_form(self, word: str, pos: str) -> str | None:
        """Return the dictionary form of an inflected ``word`` ("knives" → "knife"), or None."""
        word = word.lower().replace(" ", "_")
        if word in self._exceptions[pos]:
            return self._exceptions[pos][word]
        rules = _NOUN_SUFFIXES if pos == "n" else _VERB_SUFFIXES
        for suffix, ending in rules:
            if word.endswith(suffix) and len(word) > len(suffix) + 1:
                candidate = word[: len(word) - len(suffix)] + ending
                if self._index_line(candidate, pos) is not None:
                    return candidate
        return None

    def _index_line(self, lemma: str, pos: str) -> str | None:
        """Binary-search the sorted ``index.<pos>`` for the line of ``lemma``."""
        data = self._index[pos]
        key = lemma.encode("latin-1", "replace") + b" "
        lo, hi = 0, len(data)
        while lo < hi:
            mid = (lo + hi) // 2
            start = data.rfind(b"\n", 0, mid) + 1
            end = data.find(b"\n", start)
            end = len(data) if end < 0 else end
            line = data[start:end]
            if line.startswith(b"  "):  # the licence header sorts before every lemma
                lo = end + 1
                continue
            if line.startswith(key):
                return line.decode("latin-1")
            if line < key:
                lo = end + 1
            else:
                hi = start
        return None

    # -- what the reasoner asks ------------------------------------------------------------------

    def categories(self, noun: str, *, depth: int = 8) -> dict[str, int]:
        """Return category lemma → distance for ``noun``: its hypernyms' lemmas ("knife" →
        {"edge_tool": 1, "cutter": 2, "cutting_implement": 2, "tool": 3, ...}).

        Only the noun's scene-object sense is followed (``scene_sense``: a mug is a drinking
        vessel, not a mugful), instance hypernyms count as hypernyms, and ``TOO_GENERAL``
        lemmas are left out (so the closure stops meaning anything before it reaches "entity").
        """
        found: dict[str, int] = {}
        sense = self.scene_sense(noun)
        frontier = [(sense, 0)] if sense is not None else []
        seen: set[int] = set()
        while frontier:
            synset, dist = frontier.pop()
            if synset.offset in seen or dist > depth:
                continue
            seen.add(synset.offset)
            if dist > 0:
                for lemma in synset.lemmas:
                    if lemma not in TOO_GENERAL:
                        found[lemma] = min(found.get(lemma, dist), dist)
            if any(lemma in TOO_GENERAL for lemma in synset.lemmas) and dist > 0:
                continue
            for symbol in (HYPERNYM, INSTANCE_HYPERNYM):
                for off, pos in synset.related(symbol):
                    frontier.append((self.synset(off, pos), dist + 1))
        return found

    def scene_sense(self, noun: str) -> Synset | None:
        """Return the most frequent sense of ``noun`` of the most preferred concrete kind."""
        senses = self.synsets(noun, "n")
        for kinds in CONCRETE_LEXFILES:
            for synset in senses:
                if synset.lexfile in kinds:
                    return synset
        return None

    def reading(self, word: str) -> tuple[str, int] | None:
        """Return (pos, lexicographer file of its first sense) of ``word``'s commoner reading
        as a noun or a verb, by WordNet's sense-tagged counts ("microwave" → a noun of
        noun.artifact, "make" → a verb); None for a word that is neither (an adjective, an
        adverb, a word WordNet lacks)."""
        best: tuple[int, int, str, int] | None = None
        for rank, pos in enumerate(("v", "n")):
            line = self._index_line(word.lower(), pos)
            if line is None:
                base = self.base_form(word, pos)
                line = self._index_line(base, pos) if base else None
            if line is None:
                continue
            fields = line.split()
            tagged = int(fields[-int(fields[2]) - 1])
            first = self.synset(int(fields[-int(fields[2])]), pos)
            key = (tagged, -rank, pos, first.lexfile)
            if best is None or key[:2] > best[:2]:
                best = key
        return (best[2], best[3]) if best is not None else None

    def verb_specializations(self, verb: str, *, senses: int = 1, depth: int = 1) -> frozenset[str]:
        """Return the verbs that are ways of ``verb`` ("cut" → chop, slice, dice; "clean" →
        scrub, wipe): lemmas of its troponyms up to ``depth`` steps from its ``senses`` most
        frequent senses, plus the other lemmas of those senses — each only where the troponym
        is that lemma's own commonest sense (to "fill" is first to make full, not to eat)."""
        out: set[str] = set()
        frontier = [(s, 0) for s in self.synsets(verb, "v")[:senses]]
        while frontier:
            synset, dist = frontier.pop()
            out.update(
                lemma
                for lemma in synset.lemmas
                if dist == 0 or self.synsets(lemma, "v")[:1] == (synset,)
            )
            if dist < depth:
                frontier.extend(
                    (self.synset(off, pos), dist + 1) for off, pos in synset.related("~")
                )
        return frozenset(out - {verb})


def _strip_marker(word: str) -> str:
    """Drop an adjective's syntactic marker ("long(a)" → "long")."""
    cut = word.find("(")
    return word[:cut] if cut > 0 else word


def _map(path: Path) -> mmap.mmap:
    with path.open("rb") as handle:
        return mmap.mmap(handle.fileno(), 0, access=mmap.ACCESS_READ)


_NOUN_SUFFIXES = (
    ("ses", "s"),
    ("xes", "x"),
    ("zes", "z"),
    ("ches", "ch"),
    ("shes", "sh"),
    ("men", "man"),
    ("ies", "y"),
    ("s", ""),
)
_VERB_SUFFIXES = (
    ("ies", "y"),
    ("es", "e"),
    ("es", ""),
    ("ed", "e"),
    ("ed", ""),
    ("ing", "e"),
    ("ing", ""),
    ("s", ""),
)


@lru_cache(maxsize=1)
def default_wordnet() -> WordNet | None:
    """Return the WordNet of ``EGG_WORDNET`` or of the usual install folders, or None if absent.

    ``EGG_WORDNET=none`` turns WordNet off (to measure what it adds).
    """
    configured = os.environ.get("EGG_WORDNET")
    if configured is not None and configured.strip().lower() in ("", "none", "off", "0"):
        return None
    folders = [configured] if configured else list(_SEARCH_PATH)
    for folder in folders:
        root = Path(folder)
        if all(
            (root / f"{kind}.{name}").is_file()
            for name in POS_FILES.values()
            for kind in ("index", "data")
        ):
            try:
                return WordNet(root)
            except (OSError, ValueError):
                return None
    return None

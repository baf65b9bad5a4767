"""Tokens and lemmas: the one way the offline reasoner reads both questions and the graph.

Questions, room names, object names, classes, captions, event summaries and role descriptions
(§III–§IV-A) all pass through ``normalize`` → ``tokenize`` → ``lemma``, so a question word and a
graph word meet in the same form ("brewed" and "brewing" → "brew", "mugs" → "mug",
"coffee-making" → "coffee make"). Lemmas come from ``lemminflect``, which needs a part of speech;
with no tagger offline, ``lemma`` takes the verb reading when the word is an inflected verb form
that is not also a noun form of itself ("left" → "leave", "working" → "work"), else the noun
reading ("glasses" → "glass", "was" → "be" through the auxiliary).
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from functools import lru_cache

from lemminflect import getAllLemmas, getAllLemmasOOV

from eggraph.reason.offline.lexicon import STOPWORDS

_CONTRACTIONS: tuple[tuple[re.Pattern[str], str], ...] = tuple(
    (re.compile(pattern), repl)
    for pattern, repl in (
        (r"\bcan't\b", "can not"),
        (r"\bwon't\b", "will not"),
        (r"\bshan't\b", "shall not"),
        (r"n't\b", " not"),
        (r"\b(what|where|when|who|how|which|it|that|there|here|this)'s\b", r"\1 is"),
        (r"'re\b", " are"),
        (r"'ve\b", " have"),
        (r"'ll\b", " will"),
        (r"'d\b", " would"),
        (r"\bi'm\b", "i am"),
        (r"'s\b", ""),  # a possessive: "the person's mug" → "the person mug"
        (r"s'\s", "s "),
    )
)

_TOKEN_RE = re.compile(
    r"(?P<date>\d{4}-\d{1,2}-\d{1,2})"
    r"|(?P<clock>\d{1,2}:\d{2}(?::\d{2})?)"
    r"|(?P<num>\d+(?:\.\d+)?)(?:st|nd|rd|th)?"
    r"|(?P<name>[a-z][a-z0-9]*(?:_[a-z0-9]+)+)"
    r"|(?P<word>[a-z]+)"
    r"|(?P<punct>[?,.;:!])"
)

_LEMMA_OVERRIDES: dict[str, str] = {
    "evening": "evening",
    "morning": "morning",
    "ceiling": "ceiling",
    "glasses": "glasses",
    "spectacles": "spectacles",
    "headphones": "headphones",
    "earphones": "earphones",
    "scissors": "scissors",
    "keys": "key",
    "as": "as",
    "was": "be",
    "has": "have",
    "does": "do",
    "is": "be",
    "its": "its",
    "this": "this",
    "his": "his",
    "bus": "bus",
    "lens": "lens",
    "news": "news",
    "dishes": "dish",
    "boxes": "box",
    "grey": "grey",
    "gray": "grey",
    "left": "leave",
    "saw": "see",
    "things": "thing",
    "data": "data",
    "clothes": "clothes",
    "tv": "tv",
    "pc": "pc",
    "wc": "wc",
}


@dataclass(frozen=True, slots=True)
class Token:
    """A word of the normalized text: surface form, lemma, kind and character span."""

    text: str
    lemma: str
    kind: str  # "word", "name", "num", "clock", "date" or "punct"
    start: int
    end: int

    @property
    def is_content(self) -> bool:
        """Return whether the token can carry meaning (a word or name, not a stop word)."""
        return (
            self.kind in ("word", "name")
            and self.lemma not in STOPWORDS
            and self.text not in STOPWORDS
        )


def normalize(text: str) -> str:
    """Return ``text`` lower-cased, with quotes unified, contractions expanded, hyphens split.

    Hyphens between letters become spaces ("coffee-making" → "coffee making"); ISO dates keep
    theirs. Character offsets of tokens refer to this normalized string.
    """
    out = text.lower().replace("\u2019", "'").replace("\u2018", "'").replace("`", "'")
    out = out.replace("\u2013", "-").replace("\u2014", " - ")
    for pattern, repl in _CONTRACTIONS:
        out = pattern.sub(repl, out)
    out = re.sub(r"(?<=[a-z])-(?=[a-z])", " ", out)
    out = re.sub(r"(?<=\d)\s*(a\.m\.|am)\b", " am", out)
    out = re.sub(r"(?<=\d)\s*(p\.m\.|pm)\b", " pm", out)
    return re.sub(r"\s+", " ", out).strip()


def tokenize(text: str) -> list[Token]:
    """Return the tokens of already ``normalize``d text, each with its lemma."""
    tokens: list[Token] = []
    for match in _TOKEN_RE.finditer(text):
        kind = match.lastgroup or "word"
        surface = match.group(kind)
        lem = lemma(surface) if kind == "word" else surface
        tokens.append(Token(surface, lem, kind, match.start(), match.start() + len(surface)))
    return tokens


def analyze_text(text: str) -> list[Token]:
    """Return ``tokenize(normalize(text))``: the tokens of raw text."""
    return tokenize(normalize(text))


@lru_cache(maxsize=1 << 16)
def lemma(word: str) -> str:
    """Return the lemma of one lower-case word (see the module docstring for the rule)."""
    if word in _LEMMA_OVERRIDES:
        return _LEMMA_OVERRIDES[word]
    if len(word) <= 2:
        return word
    lemmas = getAllLemmas(word)
    if not lemmas:
        if word.endswith(("ing", "ed")):
            return getAllLemmasOOV(word, "VERB").get("VERB", (word,))[0]
        if word.endswith("s") and not word.endswith("ss"):
            return getAllLemmasOOV(word, "NOUN").get("NOUN", (word,))[0]
        return word
    noun = lemmas.get("NOUN")
    verb = lemmas.get("VERB") or lemmas.get("AUX")
    if verb and verb[0] != word and (noun is None or noun[0] == word):
        return verb[0]
    if noun:
        return noun[0]
    if verb:
        return verb[0]
    return word


def lemmas_of(text: str) -> list[str]:
    """Return the lemmas of the content words of raw ``text`` (names split at underscores)."""
    out: list[str] = []
    for token in analyze_text(text.replace("_", " ")):
        if token.kind == "word" and token.is_content:
            out.append(token.lemma)
    return out


def phrase_key(text: str) -> tuple[str, ...]:
    """Return the lemma sequence of a short phrase, stop words kept out ("coffee room")."""
    return tuple(lemmas_of(text))


ARTICLES = frozenset({"a", "an", "the"})


def name_key(text: str) -> tuple[str, ...]:
    """Return the lemma sequence of a name or class, keeping every word but articles.

    Names keep their function words: a "watering can" is not a "watering", and "can" is a
    stop word everywhere else.
    """
    return tuple(
        t.lemma
        for t in analyze_text(text.replace("_", " "))
        if t.kind in ("word", "num") and t.text not in ARTICLES
    )

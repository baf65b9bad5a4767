"""Word-level text normalisation shared by the deterministic judge and the caption-memory baseline.

Both need the same notion of "the content words of a sentence": the judge compares a generated
answer with the gold one (S^text, paper §VI-A), and the ReMEmbR-like caption memory ranks captions
against a question by word overlap (§VI-B). Keeping one normaliser means a word that counts as a
match for one counts for the other. It is deliberately separate from the offline reasoner's
(``eggraph.reason.offline.text``): a judge that shared the reasoner's reading of words would score
the reasoner's own normalisation mistakes as right.

The rules, in order:

1. lower-case (Unicode NFKC first, so ``ﬁ`` and ``fi`` agree);
2. number words ``zero`` … ``twenty`` become digits, so "three mugs" and "3 mugs" agree;
3. words are runs of letters and digits; an underscore splits a word, so the object name
   ``red_mug_0`` reads as ``red mug 0``;
4. stop words (articles, pronouns, auxiliaries, question words, common prepositions) are dropped;
   negations (``no``, ``not``, ``never``, ``none``, ``nothing``) are *kept*, they change meaning;
5. each remaining word is lemmatised with ``lemminflect``, preferring the verb lemma, then the
   noun lemma ("making" → "make", "mugs" → "mug", "left" → "leave").
"""

from __future__ import annotations

import re
import unicodedata
from functools import lru_cache

import lemminflect

_NUMBER_NAMES = (
    "zero one two three four five six seven eight nine ten eleven twelve thirteen fourteen "
    "fifteen sixteen seventeen eighteen nineteen twenty"
)
NUMBER_WORDS = {word: str(value) for value, word in enumerate(_NUMBER_NAMES.split())}

_STOP_TEXT = """
    a an the this that these those it its it's they them their there here
    i me my we us our you your he him his she her
    is are was were be been being am do does did done has have had having
    will would shall should can could may might must
    what which who whom whose when where why how
    of in on at to from by with for about into onto over under between during through
    and or but if then than so as also just very
    any some ever
"""
STOP_WORDS = frozenset(_STOP_TEXT.split())

_WORD = re.compile(r"[^\W_]+")
# A numeral standing on its own: not glued to letters or to an identifier's underscore, so the
# instance index in ``red_mug_0`` is not a number but the "3" in "3 mugs" and "15:30" are.
_NUMERAL = re.compile(r"(?<![\w.])\d+(?:\.\d+)?(?![\w])")


def normalize(text: str) -> str:
    """Return ``text`` lower-cased (NFKC) with number words replaced by digits (rules 1–2)."""
    lowered = unicodedata.normalize("NFKC", text).lower()
    return re.sub(r"[a-z]+", lambda m: NUMBER_WORDS.get(m.group(0), m.group(0)), lowered)


def words(text: str) -> list[str]:
    """Return every word of ``text`` after rules 1–3, stop words included, in order."""
    return _WORD.findall(normalize(text))


def content_words(text: str) -> list[str]:
    """Return the lemmatised content words of ``text`` (rules 1–5), in order, with repeats."""
    return [lemma(w) for w in words(text) if w not in STOP_WORDS]


def numerals(text: str) -> set[str]:
    """Return the standalone numerals of ``text`` (number words included), e.g. {"3", "15"}.

    Numbers written as part of an identifier (``mug_0``) are not numerals. Values are
    canonicalised (``3.0`` → ``3``) so equal numbers compare equal.
    """
    found = set()
    for match in _NUMERAL.findall(normalize(text)):
        value = float(match)
        found.add(str(int(value)) if value.is_integer() else repr(value))
    return found


@lru_cache(maxsize=65536)
def lemma(word: str) -> str:
    """Return the lemma of one lower-case ``word``: verb lemma, else noun lemma, else the word."""
    if word.isdigit():
        return word
    lemmas = lemminflect.getAllLemmas(word)
    for upos in ("VERB", "NOUN"):
        if upos in lemmas:
            return str(lemmas[upos][0])
    return word

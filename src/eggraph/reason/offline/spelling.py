"""Typos in questions: "what time I made tea yesturday?", "total time on the labtop".

People type fast. A word that is no English word (WordNet's lists), no word of the graph
(its captions, roles, object names and classes, rooms) and no word of the reader's own
lexicon is read as the one such word it is one edit away from ("yesturday" → "yesterday",
"labtop" → "laptop"; two edits for words of eight letters or more) — when exactly one is. A
word with no such neighbour, or with two, is left alone: a name ("Emma") or an unknown word
is better set aside than guessed. The corrections are reported so that the answer can say
what it read.
"""

from __future__ import annotations

import re
from collections.abc import Iterable

from rapidfuzz import process
from rapidfuzz.distance import Levenshtein

from eggraph.reason.offline.lexicon import STOPWORDS
from eggraph.reason.offline.timeparse import CALENDAR_WORDS
from eggraph.reason.offline.wordnet import WordNet

_WORD = re.compile(r"\b[a-z]{4,}\b")
_TIME_WORDS = CALENDAR_WORDS | frozenset(
    [
        "yesterday",
        "today",
        "tonight",
        "tomorrow",
        "morning",
        "afternoon",
        "evening",
        "night",
        "midnight",
        "noon",
        "weekend",
        "week",
        "hour",
        "minute",
        "second",
        "ago",
        "total",
        "first",
        "last",
        "third",
        "often",
        "times",
        "where",
        "which",
        "when",
        "what",
        "long",
    ]
)
"""Words of the question's own frame, which a graph's captions may never use."""


class Speller:
    """Corrects the typos of a question against one graph's words and the reader's lexicon.

    Args:
        vocabulary: the words a question may mean (the graph's and the lexicon's).
        wordnet: the English words to leave alone (None: only ``vocabulary`` and stop words).
    """

    def __init__(self, vocabulary: Iterable[str], wordnet: WordNet | None) -> None:
        words = {w for w in vocabulary if w.isalpha() and len(w) >= 3}
        words.update(_TIME_WORDS)
        self.vocabulary = sorted(words)
        self._known = frozenset(words) | STOPWORDS
        self.wordnet = wordnet
        self._cache: dict[str, str | None] = {}

    def correct(self, text: str) -> tuple[str, tuple[tuple[str, str], ...]]:
        """Return ``text`` (normalized, lower case) with its typos corrected, and the pairs
        (typed, read) of what was corrected."""
        fixes: list[tuple[str, str]] = []

        def fix(m: re.Match[str]) -> str:
            word = m.group(0)
            better = self._better(word)
            if better is None:
                return word
            fixes.append((word, better))
            return better

        return _WORD.sub(fix, text), tuple(fixes)

    def _better(self, word: str) -> str | None:
        if word in self._cache:
            return self._cache[word]
        found: str | None = None
        if word not in self._known and not (self.wordnet is not None and self.wordnet.knows(word)):
            limit = 2 if len(word) >= 8 else 1
            near = process.extract(
                word,
                self.vocabulary,
                scorer=Levenshtein.distance,
                score_cutoff=limit,
                limit=3,
            )
            if near:
                best = min(score for _, score, _ in near)
                closest = [w for w, score, _ in near if score == best]
                if len(closest) == 1:
                    found = closest[0]
        self._cache[word] = found
        return found

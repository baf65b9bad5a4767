"""Reading a question: what it asks for (its focus and modality) and what it is about (I_Q words).

The paper lets an LLM read the question twice — once to pick T_Q and L_Q, once to pick O_Q and E_Q
(§V-B) — and a third time to answer it. The offline reasoner reads it once, into an ``Analysis``:

- the **focus**: the kind of answer wanted (yes/no, a count, objects, a room, a place, a time, an
  interval, a duration, an appearance, an activity, an object's history, a state), detected from
  the question's wh-word, auxiliaries and cue words, after polite wrappers ("can you tell me")
  are set aside; the focus gives the default **modality** (§VI-A's text, binary, node, time
  point, plus ours) when the caller names none;
- **selectors**: order (first/last), rank (most/least, by count or by time spent), negation;
- **clauses**: the main clause and, for "before/after/while <something happened>", an anchor
  clause; each holds room mentions, object mentions (a head class with colour, material, pattern
  and other descriptors, grounded to object ids), and the remaining content words grouped into
  activity ``Concept``s;
- the **time expression** (``timeparse``).

No template is matched: each step looks at a small part of the question (a wh-word, the words
around a noun, the words after "before") and at the graph's own vocabulary (``GraphIndex``).
"""

from __future__ import annotations

import re
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from enum import Enum
from typing import TYPE_CHECKING

from lemminflect import getAllLemmas

from eggraph.errors import EggError
from eggraph.reason.base import Modality
from eggraph.reason.offline.grounding import Concept, GraphIndex
from eggraph.reason.offline.lexicon import (
    COLOURS,
    CONSUMABLES,
    DEVICE_VERBS,
    LIGHT_VERBS,
    MATERIALS,
    NEGATIONS,
    NUMBER_WORDS,
    PARTICLES,
    SCAFFOLD,
    STATE_CHANGE_VERBS,
    STATE_WORDS,
    STOPWORDS,
    SWITCH_PARTICLES,
    SWITCH_VERBS,
)
from eggraph.reason.offline.text import ARTICLES, Token, normalize, tokenize
from eggraph.reason.offline.timeparse import PARTS_OF_DAY, TimeExpr, parse_time

if TYPE_CHECKING:
    from eggraph.graph import EventGroundingGraph, ObjectNode


class Focus(str, Enum):
    """The kind of answer a question wants."""

    YESNO = "yesno"
    COUNT = "count"
    OBJECT = "object"
    ROOM = "room"  # the room an event happened in
    LOCATION = "location"  # where an object is or was
    TIME = "time"
    INTERVAL = "interval"
    DURATION = "duration"
    SINCE = "since"  # how long ago
    APPEARANCE = "appearance"
    ACTIVITY = "activity"
    HISTORY = "history"
    STATE = "state"


DEFAULT_MODALITY: dict[Focus, Modality] = {
    Focus.YESNO: Modality.BINARY,
    Focus.COUNT: Modality.TEXT,
    Focus.OBJECT: Modality.NODE,
    Focus.ROOM: Modality.TEXT,
    Focus.LOCATION: Modality.TEXT,
    Focus.TIME: Modality.TIME_POINT,
    Focus.INTERVAL: Modality.TIME_INTERVAL,
    Focus.DURATION: Modality.DURATION,
    Focus.SINCE: Modality.DURATION,
    Focus.APPEARANCE: Modality.TEXT,
    Focus.ACTIVITY: Modality.TEXT,
    Focus.HISTORY: Modality.TEXT,
    Focus.STATE: Modality.TEXT,
}

_PREFIXES: tuple[tuple[str, ...], ...] = tuple(
    tuple(p.split())
    for p in (
        "can you please tell me",
        "could you please tell me",
        "can you tell me",
        "could you tell me",
        "would you tell me",
        "will you tell me",
        "can you remind me",
        "could you remind me",
        "can you remember",
        "could you remember",
        "do you remember",
        "do you recall",
        "do you know",
        "did you see",
        "did you notice",
        "can you check",
        "could you check",
        "please tell me",
        "tell me",
        "remind me",
        "show me",
        "let me know",
        "i want to know",
        "i would like to know",
        "i wonder",
        "i am wondering",
        "i am curious",
        "please",
        "hey robot",
        "hey",
        "hi",
        "hello",
        "robot",
        "quick question",
        "quick one",
        "one more thing",
        "by the way",
        "btw",
        "excuse me",
        "sorry",
        "question",
    )
)
_AUX = frozenset(
    [
        "is",
        "are",
        "was",
        "were",
        "am",
        "do",
        "does",
        "did",
        "has",
        "have",
        "had",
        "can",
        "could",
        "will",
        "would",
        "should",
        "shall",
        "may",
        "might",
    ]
)
_WH = frozenset(["what", "which", "where", "when", "how", "who", "whom", "whose", "why"])
_GENERIC_OBJECT = frozenset(
    ["object", "thing", "item", "stuff", "something", "anything", "everything", "belonging"]
)
_GENERIC_EVENT = frozenset(
    ["event", "activity", "action", "time", "occasion", "moment", "instance"]
)
_RELATIONS: dict[tuple[str, ...], tuple[str, bool]] = {
    ("right", "after"): ("after", True),
    ("just", "after"): ("after", True),
    ("immediately", "after"): ("after", True),
    ("directly", "after"): ("after", True),
    ("soon", "after"): ("after", True),
    ("shortly", "after"): ("after", True),
    ("right", "before"): ("before", True),
    ("just", "before"): ("before", True),
    ("immediately", "before"): ("before", True),
    ("directly", "before"): ("before", True),
    ("shortly", "before"): ("before", True),
    ("prior", "to"): ("before", False),
    ("as", "soon", "as"): ("after", True),
    ("after",): ("after", False),
    ("before",): ("before", False),
    ("since",): ("after", False),
    ("until",): ("before", False),
    ("till",): ("before", False),
    ("following",): ("after", False),
    ("afterwards",): ("after", False),
    ("while",): ("during", False),
    ("between",): ("between", False),
    ("each", "time"): ("whenever", False),
    ("every", "time"): ("whenever", False),
    ("whenever",): ("whenever", False),
    ("in", "between"): ("between", False),
    ("during",): ("during", False),
    ("when",): ("during", False),
    ("earlier", "than"): ("before", False),
    ("later", "than"): ("after", False),
}
_ORDER_FIRST = frozenset(["first", "earliest", "initially", "originally", "firstly"])
_ORDER_LAST = frozenset(
    ["last", "latest", "lastly", "finally", "recent", "recently", "previous", "final"]
)
_ORDINALS: dict[str, int] = {
    "second": 2,
    "third": 3,
    "fourth": 4,
    "fifth": 5,
    "sixth": 6,
    "seventh": 7,
    "eighth": 8,
    "ninth": 9,
    "tenth": 10,
}
"""Ordinals beyond first and last; "second to last" / "penultimate" count from the end."""
_FROM_END = frozenset(["last", "final", "latest"])
_SOMEONE = frozenset(
    ["anyone", "anybody", "someone", "somebody", "me", "him", "her", "them", "us", "the", "a"]
)
_SPAN_WORDS = frozenset(["to", "till", "until", "from"])
_SIZE_RANKS = {
    "largest": "most",
    "greatest": "most",
    "highest": "most",
    "biggest": "most",
    "smallest": "least",
    "lowest": "least",
}
_AMOUNT_NOUNS = frozenset(["number", "count", "amount", "share", "total"])
"""Nouns a size superlative ranks by count ("the largest number of events")."""
_RANK_WORDS = frozenset(["longest", "shortest", "fewest", "least", "most", *_SIZE_RANKS])
"""Superlatives read as a rank (``Analysis.rank``), never as an activity word."""
_QUANTIFIERS = frozenset(["every", "each", "always", "daily", "both", "all", "single"])
"""Quantifier words: they say how many occasions must hold, not what happened."""
_TOTAL_WORDS = frozenset(["total", "altogether", "overall", "combined", "spend", "spent", "sum"])
_SUMMING = (
    frozenset(["add", "sum", "tally", "tot", "count", "put"]),
    frozenset(["up", "together"]),
)
"""Verb + particle that ask for a total: "added together", "adding up", "summed up"."""
_PERSON_SUBJECTS = frozenset(
    ["i", "we", "you", "someone", "somebody", "anyone", "anybody", "person", "he", "she", "they"]
)
_THIRD_PERSONS = _PERSON_SUBJECTS - {"you"}
"""People who may be a clause's subject other than the robot spoken to ("you")."""
_POSITION_WORDS = frozenset(
    ["position", "coordinate", "coordinates", "xyz", "exact", "exactly", "precise", "precisely"]
)
_SEEN_WORDS = frozenset(["see", "saw", "seen", "observe", "notice", "spot", "catch", "witness"])
_FOCUS_NOUNS = frozenset(
    [
        "room",
        "place",
        "location",
        "area",
        "spot",
        "position",
        "coordinate",
        "colour",
        "color",
        "appearance",
        "look",
        "like",
        "looks",
        "describe",
        "description",
        "state",
        "status",
        "duration",
        "period",
        "interval",
        "span",
        "window",
        "timespan",
        "timeframe",
        "whereabouts",
        "date",
        "day",
        "hour",
        "minute",
        "second",
        "clock",
        "long",
        "ago",
        "many",
        "much",
        "number",
        "count",
        "different",
        "distinct",
        "unique",
        "separate",
        "whole",
        "entire",
        "kind",
        "sort",
        "material",
        "pattern",
        "happen",
        "occur",
        "go",
        "going",
        "done",
    ]
)
_TIME_META = frozenset(["start", "begin", "end", "finish", "stop", "last"])
"""Verbs about an occasion's time, not its content: "when did the call start", "how long did it take"."""
_TIME_FOCI = frozenset({"time", "interval", "duration", "since"})
POSTURE = frozenset(
    ["stand", "sit", "lie", "rest", "hang", "wait", "locate", "position", "situate", "park"]
)
"""Verbs that say only where a thing or the robot was ("parked in the hall", "lying on the bed")."""
MOTION = (
    frozenset(
        [
            "arrive",
            "come",
            "enter",
            "reach",
            "get",
            "go",
            "move",
            "end",
            "land",
            "appear",
            "bring",
            "return",
            "stay",
            "remain",
            "be",
        ]
    )
    | POSTURE
)
"""Verbs that, with an object and a room, say only that the object came to be in the room."""
_PHRASAL: dict[tuple[str, str], tuple[str, ...]] = {
    ("take", "place"): (),  # "took place" is "happened": scaffolding, not taking
    ("leave", "with"): ("take", "away"),
    ("walk", "off"): ("take", "away"),
    ("get", "rid"): ("throw", "away"),
    ("make", "off"): ("take", "away"),
}
"""Verb + function word pairs that mean another verb phrase (the function word is a stop word)."""
_PHRASAL_AFTER = frozenset(["look", "go", "run", "chase", "name", "ask", "take", "come"])
_HEAD_FILLERS = frozenset(
    [
        "exact",
        "precise",
        "very",
        "most",
        "total",
        "overall",
        "whole",
        "entire",
        "combined",
        "approximate",
        "current",
        "present",
        "complete",
        "full",
    ]
)
_PRONOUNS = frozenset(["it", "them", "they", "this", "that", "these", "those", "one", "ones"])
_DETERMINERS = frozenset(
    [
        "the",
        "a",
        "an",
        "my",
        "your",
        "our",
        "his",
        "her",
        "their",
        "this",
        "that",
        "these",
        "those",
        "its",
    ]
)
_STATE_VERBS = frozenset(["be", "stay", "remain", "sit", "lie", "stand", "rest", "keep", "leave"])


@dataclass
class Mention:
    """A reference to objects: "the red ceramic mug", "my bottle", "something".

    ``candidates`` maps object id → how well it fits (1 best); empty for a generic mention
    ("something"), whose ``head`` is None. ``rooms`` holds a room named as a modifier ("the
    office table").
    """

    text: str
    head: tuple[str, ...] | None
    modifiers: tuple[str, ...]
    candidates: dict[int, float]
    first: int
    last: int
    rooms: frozenset[int] = frozenset()
    conflicted: bool = False
    spatial: bool = False  # named after a spatial preposition: "on the table", "from the desk"
    preposition: str | None = None  # which one: "into" for "what went into the pot?"

    @property
    def generic(self) -> bool:
        """Return whether the mention names no class ("something", "which objects")."""
        return self.head is None


@dataclass
class Clause:
    """What one clause says: rooms, object mentions, activity concepts, light verbs."""

    rooms: dict[int, float] = field(default_factory=dict)
    room_words: list[str] = field(default_factory=list)
    mentions: list[Mention] = field(default_factory=list)
    concepts: list[Concept] = field(default_factory=list)
    light: bool = False
    pronoun: bool = False
    ignored: list[str] = field(default_factory=list)
    """Words that match nothing in the graph and say nothing about what happened ("single",
    "unbroken", "session"): set aside, at a cost in confidence, instead of vetoing every event."""
    missing: list[str] = field(default_factory=list)
    """Things named that the graph holds nothing of ("the microwave"): they veto every event."""

    @property
    def empty(self) -> bool:
        """Return whether the clause says nothing the graph could ground."""
        return not (self.rooms or self.mentions or self.concepts or self.light)


@dataclass
class Analysis:
    """A question read once, for the planner and the answerer alike."""

    question: str
    focus: Focus
    modality: Modality
    time: TimeExpr
    main: Clause
    anchor: Clause | None = None
    anchor2: Clause | None = None  # "between <anchor> and <anchor2>"
    relation: str | None = None  # "before", "after", "during", "between"
    anchor_time: TimeExpr | None = None  # a time said inside the anchor clause, for it alone
    anchor_nth: int | None = None  # "after making coffee for the second time": which anchor
    immediate: bool = False
    order: str | None = None  # "first", "last"
    nth: int | None = None  # an ordinal occasion: 2 = the second, -2 = the second to last
    every: str | None = None  # "day": on every observed day; "time": on every occasion
    every_part: tuple[float, float] | None = None  # "every morning": hours of each day
    rank: str | None = None  # "most", "least"
    rank_by: str = "count"  # or "duration"
    negated: bool = False
    total: bool = False
    seen: bool = False
    count_of: str = "objects"  # or "events", "rooms"
    target: Mention | None = None
    state: str | None = None
    change: str | None = None  # "when was it switched on": the state an object came to be in
    definite: bool = False  # the activity is a definite noun: "the refill", "that call"
    stranded: str | None = None  # a preposition ending the question: "what did I pour it into?"
    spelled: tuple[tuple[str, str], ...] = ()  # typos read as words: ("yesturday", "yesterday")
    copula: bool = False  # "where IS the mug", "is the mug in the kitchen"
    present: bool = False  # the copula is in the present tense: "where is", not "where was"
    endpoint: str = "start"  # which end of an occasion a time question asks for
    notes: list[str] = field(default_factory=list)

    @property
    def ignored(self) -> list[str]:
        """Return the question's words that matched nothing in the graph and were set aside."""
        return self.main.ignored + (self.anchor.ignored if self.anchor is not None else [])

    @property
    def missing(self) -> list[str]:
        """Return the things the question names that the graph holds nothing of ("microwave")."""
        return self.main.missing + (self.anchor.missing if self.anchor is not None else [])

    @property
    def vacuous(self) -> bool:
        """Return whether the question holds no word the graph or a question form could use."""
        return not any(t.kind in ("word", "name") for t in tokenize(normalize(self.question)))

    @property
    def landmarks(self) -> list[Mention]:
        """Return the object mentions other than the target (constraints on events)."""
        return [m for m in self.main.mentions if m is not self.target and not m.generic]

    @property
    def places(self) -> list[Mention]:
        """Return the landmarks named as places ("on the table"): never part of the answer."""
        return [m for m in self.landmarks if m.spatial]


def detect_modality(question: str) -> Modality:
    """Return the modality a question asks for, from its words alone (no graph needed)."""
    body, yesno = _strip_prefix(tokenize(normalize(question)))
    return _detect_focus(body, {}, yesno)[1]


class Analyzer:
    """Reads questions against one graph's ``GraphIndex``."""

    def __init__(self, index: GraphIndex) -> None:
        self.index = index

    def analyze(self, question: str, now: int) -> Analysis:
        """Return the ``Analysis`` of ``question`` asked at ``now`` (ns)."""
        norm, spelled = self.index.speller.correct(normalize(question))
        tokens = tokenize(norm)
        time = parse_time(norm, now, self.index.graph.timezone)
        used = [any(a <= t.start < b for a, b in time.spans) for t in tokens]
        body, yesno = _strip_prefix(tokens)
        skip = len(tokens) - len(body)
        for i in range(skip):
            used[i] = True
        for i in range(skip, len(tokens) - 1):
            after = tokens[i + 2].text if i + 2 < len(tokens) else ""
            timed = i + 2 < len(tokens) and used[i + 2]  # "up to an hour ago": the time follows
            if (
                tokens[i].text == "up"
                and tokens[i + 1].text == "to"
                and (after in _IDIOM_END or timed)
            ):
                used[i] = used[i + 1] = True  # "what was I up to?": doing, not an "up" event
        focus_info: dict[str, object] = {}
        focus, default_modality = _detect_focus(body, focus_info, yesno)
        wh_word = focus_info.get("wh_at")
        if isinstance(wh_word, int):
            spoken = [skip + i for i, tok in enumerate(body) if tok.kind != "punct"]
            focus_info["wh_at"] = spoken[wh_word] if wh_word < len(spoken) else None
        relation, immediate, anchor_range = _find_relation(tokens, used, skip, focus)
        anchor2: Clause | None = None
        main_idx = [i for i in range(len(tokens)) if not used[i] and not _in(i, anchor_range)]
        drop = _TIME_META if focus.value in _TIME_FOCI else frozenset()
        if focus.value in _TIME_FOCI and re.search(
            r"\b(?:it|that|this)\s+(?:take|took|takes)\b|\b(?:take|took|takes)\s*(?:[?.!]|$|to\b)",
            norm,
        ):
            # "how long did it take to ...", "how long did the tea take?": time, not taking
            drop = drop | {"take"}
        main_drop = drop
        if focus in (Focus.LOCATION, Focus.ROOM) and not any(
            tokens[i].text in _THIRD_PERSONS for i in main_idx
        ):
            main_drop = (
                drop | POSTURE
            )  # "where was the robot standing", "where is the vase sitting"
        main = self._clause(tokens, main_idx, main_drop)
        anchor = None
        if anchor_range is not None:
            anchor_idx = [i for i in range(*anchor_range) if not used[i]]
            if relation == "between":
                # "between filling the can and watering the pots": two anchors; "between my two
                # calls": two occasions of one
                cut = next((k for k, i in enumerate(anchor_idx) if tokens[i].text == "and"), None)
                if cut is not None and cut + 1 < len(anchor_idx):
                    second = self._clause(tokens, anchor_idx[cut + 1 :], drop)
                    if not second.empty:
                        anchor2 = second
                        anchor_idx = anchor_idx[:cut]
            anchor = self._clause(tokens, anchor_idx, drop)
            said = {tokens[i].lemma for i in anchor_idx} | {tokens[i].text for i in anchor_idx}
            seen_only = not (anchor.concepts or anchor.rooms or anchor.light) and bool(
                _SEEN_WORDS & said
            )
            if (anchor.empty and not anchor.pronoun) or seen_only:
                anchor, relation = None, None
                if seen_only:
                    # "... when the robot last saw it": a last sighting, not an event
                    focus_info["seen"] = True
                    focus_info["order"] = (
                        "last" if said & _ORDER_LAST else ("first" if said & _ORDER_FIRST else None)
                    )
        words = {t.lemma for i, t in enumerate(tokens) if i in main_idx} | {
            t.text for i, t in enumerate(tokens) if i in main_idx
        }
        main_time, anchor_time = time, None
        if anchor is not None and anchor_range is not None and time.found:
            lo = tokens[anchor_range[0]].start
            hi = tokens[anchor_range[1] - 1].end if anchor_range[1] > anchor_range[0] else lo
            if all(lo <= a and b <= hi + 1 for a, b in time.spans):
                # "what did I do after making coffee between 8 and 9?": the time places the anchor
                main_time, anchor_time = TimeExpr(), time
        recurring = re.search(
            r"\b(?:every|each)\s+(?:single\s+)?(morning|afternoon|evening|night)s?\b", norm
        )
        if recurring and main_time is time and time.start is not None and not time.point:
            # "every morning": the mornings of every day, not this morning
            main_time = TimeExpr(spans=time.spans, ever=True)
        analysis = Analysis(
            question,
            focus,
            default_modality,
            main_time,
            main,
            anchor=anchor,
            anchor2=anchor2,
            relation=relation,
            immediate=immediate,
            anchor_time=anchor_time,
        )
        analysis.spelled = spelled
        if anchor_range is not None and analysis.anchor is not None:
            analysis.anchor_nth = _ordinal_in([tokens[i].text for i in range(*anchor_range)])
            kept = analysis.anchor
            if kept.mentions and not (kept.concepts or kept.light) and main.concepts:
                # "did I peel the potatoes before the carrots?": the anchor's verb is elided
                kept.concepts = list(main.concepts)
        analysis.endpoint = (
            "end" if {"end", "finish", "stop", "ended", "finished", "stopped"} & words else "start"
        )
        analysis.copula = bool(focus_info.get("copula"))
        analysis.present = bool(focus_info.get("present"))
        analysis.count_of = str(focus_info.get("count_of", "objects"))
        self._selectors(analysis, tokens, main_idx, words)
        if recurring:
            analysis.every = "day"
            analysis.every_part = PARTS_OF_DAY[recurring.group(1)]
        if relation == "whenever" and (main.concepts or main.light):
            analysis.every = None  # the quantifier is the relation: after each anchor occasion
        elif relation == "whenever":
            # "whenever I typed, was it on the desk?": a state during each occasion
            analysis.relation = "during"
        copular = _copular(body, analysis)
        analysis.change = _state_change(tokens, main_idx, copular=copular)
        if focus is Focus.YESNO and copular == "present":
            analysis.present = True  # "is the window open right now?"
        analysis.definite = _definite_activity(tokens, main_idx, main)
        analysis.stranded = _stranded(tokens, used)
        if analysis.stranded is None and re.search(
            r"\bwhat\s+(?:(?:was|is|got)\s+used|(?:did|do|does)\s+(?:i|you|we|he|she|they|"
            r"someone|somebody|the\s+person)\s+use)\s+to\b",
            norm,
        ):
            # "what was used to dry the dog?", "what did I use to get the cactus out?": the
            # instrument
            analysis.stranded = "with"
        if focus_info.get("seen"):
            analysis.seen = True
            analysis.order = analysis.order or focus_info.get("order")  # type: ignore[assignment]
        analysis.target = self._target(analysis, tokens, focus_info)
        if _counts_activity_noun(analysis, tokens):
            analysis.count_of = "events"
        self._refine_focus(analysis, words, focus_info.get("wh_at"))
        anchor_clause = analysis.anchor
        if (
            anchor_clause is not None
            and anchor_clause.pronoun
            and analysis.target is not None
            and not anchor_clause.mentions
        ):
            anchor_clause.mentions.append(analysis.target)
        return analysis

    # -- clauses -----------------------------------------------------------------------------

    def _clause(self, tokens: list[Token], idx: list[int], drop: frozenset[str]) -> Clause:
        clause = Clause()
        index = self.index
        taken: set[int] = set()
        positions = [i for i in idx if tokens[i].kind in ("word", "name")]
        # rooms: longest phrase first; remember which tokens named which rooms
        room_at: dict[int, frozenset[int]] = {}
        for first, last, ids, words in self._scan_phrases(
            tokens, positions, taken, index.match_room
        ):
            for r, w in ids.items():
                clause.rooms[r] = max(w, clause.rooms.get(r, 0.0))
            clause.room_words.append(" ".join(words))
            for i in range(first, last + 1):
                room_at[i] = frozenset(ids)
        # objects
        self._scan_objects(tokens, positions, taken, clause, room_at)
        clause.mentions = _heads_of_compounds(clause.mentions)
        # residual words → concepts
        residual_lemmas: list[str] = []
        residual_texts: list[str] = []
        fixed: list[bool] = []  # a mention's head: may complete a phrase, never a concept alone
        heads = {m.last for m in clause.mentions}
        for i in positions:
            if i in taken:
                if i in heads and tokens[i].kind == "word":
                    residual_lemmas.append(tokens[i].lemma)
                    residual_texts.append(tokens[i].text)
                    fixed.append(True)
                continue
            tok = tokens[i]
            lem = tok.lemma
            if lem in _SEEN_WORDS and i + 1 < len(tokens) and tokens[i + 1].text in _SOMEONE:
                continue  # "did you catch anyone making calls": the robot saw, the call happened
            if tok.text in _PRONOUNS or lem in _PRONOUNS:
                clause.pronoun = True
                continue
            if tok.kind == "name" or len(tok.text) == 1:
                continue  # names are mentions; single letters ("x, y, z") carry nothing
            if (
                not tok.is_content
                or lem in SCAFFOLD
                or tok.text in SCAFFOLD
                or lem in _FOCUS_NOUNS
                or lem in NEGATIONS
                or lem in _ORDER_FIRST
                or lem in _ORDER_LAST
                or lem in _ORDINALS
                or lem in _QUANTIFIERS
                or tok.text in _RANK_WORDS
                or lem in NUMBER_WORDS
                or (lem == "day" and i > 0 and tokens[i - 1].lemma in _QUANTIFIERS)
                or lem in _TOTAL_WORDS
                or lem in _POSITION_WORDS
                or lem in _GENERIC_OBJECT
                or lem in _WH
                or lem in drop
            ):
                continue
            nxt = tokens[i + 1].text if i + 1 < len(tokens) else ""
            if _sums(tokens, i):
                continue  # "added together", and its particle after it
            if tok.text in ("over", "throughout", "across") and nxt in _WH:
                continue  # "over what time span": the question's own preposition
            if (
                tok.text in _DAY_KINDS
                and nxt == "day"
                and i > 0
                and tokens[i - 1].text in ("every", "each")
            ):
                continue  # "every school day" is every day
            if (lem, nxt) in _PHRASAL:
                # "leaving with something" is taking it away; "get rid of" is throwing away
                for part in _PHRASAL[(lem, nxt)]:
                    residual_lemmas.append(part)
                    residual_texts.append(tok.text)
                    fixed.append(False)
                continue
            residual_lemmas.append(lem)
            residual_texts.append(tok.text)
            fixed.append(False)
        concepts = index.phrase_concepts(residual_lemmas, residual_texts, fixed)
        kept: list[Concept] = []
        light_words: set[str] = set()
        for concept in concepts:
            words = concept.text.split()
            if len(words) == 1 and (concept.alternatives[0][0] <= LIGHT_VERBS):
                clause.light = True
                light_words |= concept.alternatives[0][0]
                continue
            if len(words) == 1 and concept.alternatives[0][0] <= STATE_WORDS:
                kept.append(Concept(concept.text, concept.alternatives, required=False))
                continue
            if len(words) == 1 and concept.alternatives[0][0] <= PARTICLES and len(concepts) > 1:
                # "drink out of", "wrap up", "hang back up": a caption may say "drinks from",
                # "finishes": the particle helps a match, never vetoes one
                kept.append(Concept(concept.text, concept.alternatives, required=False))
                continue
            kept.append(concept)
        if any(
            (
                (tokens[i].lemma == "have" and tokens[i].text != "have")
                or tokens[i].text in ("have", "having")
            )
            and not _perfect(tokens, i)
            for i in positions
        ):
            light_words.add("have")  # "had a coffee", "having lunch": "have" is a stop word
        # a verb another concept's phrase already holds ("making" beside "phone calls", whose
        # paraphrases include "make a call") adds nothing of its own
        phrases = [c for c in kept if len(c.alternatives[0][0]) > 1]
        kept = [
            c
            for c in kept
            if len(c.alternatives[0][0]) > 1
            or not any(c.alternatives[0][0] < alt for p in phrases for alt, _ in p.alternatives)
        ]
        kept = index.consumables(kept, light_words)
        named = {lem for m in clause.mentions if m.head for lem in m.head}
        grounded: list[Concept] = []
        logged = any(
            index.graph.objects[o].states
            for m in clause.mentions
            for o in m.candidates
            if o in index.graph.objects
        )
        for concept in kept:
            if logged and concept.alternatives[0][0] <= DEVICE_VERBS:
                grounded.append(concept)  # "how long did the dishwasher run?": its state log
                continue
            verdict = index.ungrounded(concept)
            if verdict == "filler":
                clause.ignored.append(concept.text)
                continue
            if verdict == "missing" and not _noun_like(concept.text, tokens, idx):
                verdict = "ok"  # "end up", "water the plant": a verb here, not a thing
            if verdict == "missing":
                # the thing itself, not the activities the lexicon relates it to ("heat")
                clause.missing.append(concept.text)
                grounded.append(Concept(concept.text, concept.alternatives[:1], True))
                continue
            grounded.append(concept)
        clause.concepts = [_discount(c, named) for c in grounded]
        return clause

    def _scan_phrases(
        self,
        tokens: list[Token],
        positions: list[int],
        taken: set[int],
        lookup: Callable[[tuple[str, ...]], dict[int, float]],
    ) -> list[tuple[int, int, dict[int, float], list[str]]]:
        """Return (first, last, ids, words) of each longest phrase ``lookup`` knows, left to right."""
        found_all: list[tuple[int, int, dict[int, float], list[str]]] = []
        n = len(positions)
        k = 0
        longest = self.index.max_key_len
        while k < n:
            matched = False
            for size in range(min(longest, n - k), 0, -1):
                window = positions[k : k + size]
                if window[-1] - window[0] != size - 1 or any(i in taken for i in window):
                    continue
                if tokens[window[0]].text in ARTICLES or tokens[window[-1]].text in ARTICLES:
                    continue
                key = tuple(tokens[i].lemma for i in window if tokens[i].text not in ARTICLES)
                if not key:
                    continue
                found = lookup(key)
                if found:
                    found_all.append(
                        (window[0], window[-1], found, [tokens[i].text for i in window])
                    )
                    taken.update(window)
                    k += size
                    matched = True
                    break
            if not matched:
                k += 1
        return found_all

    def _scan_objects(
        self,
        tokens: list[Token],
        positions: list[int],
        taken: set[int],
        clause: Clause,
        room_at: dict[int, frozenset[int]],
    ) -> None:
        index = self.index
        graph = index.graph
        n = len(positions)
        k = 0
        pos_set = set(positions)
        while k < n:
            i = positions[k]
            if i in taken:
                k += 1
                continue
            tok = tokens[i]
            named = _named(graph, tok.text) if tok.kind == "name" else []
            if named:
                obj = named[0]
                clause.mentions.append(Mention(tok.text, (tok.text,), (), {obj.id: 1.0}, i, i))
                taken.add(i)
                k += 1
                continue
            best: tuple[int, dict[int, float]] | None = None
            for size in range(min(index.max_key_len, n - k), 0, -1):
                window = positions[k : k + size]
                if window[-1] - window[0] != size - 1 or any(j in taken for j in window):
                    continue
                key = tuple(tokens[j].lemma for j in window)
                if (
                    size == 1
                    and (tokens[i].text in STOPWORDS or key[0] in STOPWORDS)
                    and not (_after_determiner(tokens, i, index))
                ):
                    continue  # "can" in "where can I find" is not a watering can
                if size == 1 and (
                    (
                        tokens[i].text.endswith("ed")
                        and (tokens[i].lemma != tokens[i].text or _participle(tokens[i].text))
                        and not (i > 0 and tokens[i - 1].text in _DETERMINERS)
                    )
                    or (
                        i > 0
                        and tokens[i - 1].text in _PERSON_SUBJECTS
                        and not _after_determiner(tokens, i, index)
                    )
                ):
                    # "the eggs were fried", "dished up", "did somebody fry the eggs": a verb,
                    # not the fries or a dish
                    continue
                found = index.match_object_key(key)
                if (
                    not found
                    and size == 1
                    and key[0] not in CONSUMABLES
                    and _after_determiner(tokens, i, index)
                    and not (i + 1 < len(tokens) and tokens[i + 1].is_content)
                ):
                    # a caption word names an object only as the head of its noun phrase
                    found = index.match_object_key(key, weak=True)
                if found:
                    best = (size, found)
                    break
            if best is None:
                k += 1
                continue
            size, found = best
            window = positions[k : k + size]
            first, last = window[0], window[-1]
            modifiers: list[str] = []
            rooms: set[int] = set()
            j = first - 1
            while j >= 0 and j in pos_set:
                lem = tokens[j].lemma
                if j in room_at:
                    rooms |= room_at[j]
                    first = j
                    j -= 1
                    continue
                if j in taken or not tokens[j].is_content or not index.is_descriptor(lem):
                    break
                modifiers.insert(0, lem)
                taken.add(j)
                first = j
                j -= 1
            j = last + 1
            if j < len(tokens) and tokens[j].text in ("with", "of", "made"):
                j += 1
                while j < len(tokens) and tokens[j].text in ("of", "a", "an", "the", "some"):
                    j += 1
                while j < len(tokens) and j in pos_set and j not in taken and tokens[j].is_content:
                    lem = tokens[j].lemma
                    if not (lem in COLOURS or lem in MATERIALS or index.is_descriptor(lem)):
                        break
                    if (
                        any(index.modifier_fit(o, lem) > 0 for o in found)
                        or lem in COLOURS
                        or lem in MATERIALS
                    ):
                        modifiers.append(lem)
                        taken.add(j)
                        last = j
                        j += 1
                    else:
                        break
            head = tuple(tokens[p].lemma for p in window)
            candidates, conflicted = _fit(index, found, modifiers)
            if rooms:
                in_rooms = {
                    o: w
                    for o, w in candidates.items()
                    if any(e.parent in rooms for e in graph.parent_edges(o))
                    or any(graph.events[ev].room in rooms for ev in graph.events_of(o))
                }
                candidates = in_rooms or candidates
            text = " ".join(t.text for t in tokens[first : last + 1])
            preposition = _preposition_before(tokens, first)
            clause.mentions.append(
                Mention(
                    text,
                    head,
                    tuple(modifiers),
                    candidates,
                    first,
                    last,
                    frozenset(rooms),
                    conflicted,
                    preposition is not None,
                    preposition,
                )
            )
            taken.update(window)
            k += size

    # -- selectors and target ------------------------------------------------------------------

    def _selectors(self, a: Analysis, tokens: list[Token], idx: list[int], words: set[str]) -> None:
        texts = [tokens[i].text for i in idx]
        for pos, word in enumerate(texts):
            nxt = texts[pos + 1] if pos + 1 < len(texts) else ""
            if word in ("most", "more") and nxt in ("recent", "recently", "lately"):
                a.order = "last"
            elif word in ("most", "more") or word in (
                "often",
                "frequently",
                "commonly",
                "mostly",
                "usually",
                "favorite",
                "favourite",
            ):
                if a.rank is None:
                    a.rank = "most"
            elif word in ("least", "fewest", "rarely", "seldom", "less"):
                a.rank = "least"
            elif word in _SIZE_RANKS and nxt in _AMOUNT_NOUNS:
                a.rank = _SIZE_RANKS[word]  # "the largest number of events", "the lowest count"
            elif word in ("longest",):
                a.rank, a.rank_by = "most", "duration"
            elif word in ("shortest",):
                a.rank, a.rank_by = "least", "duration"
            elif (n := _ordinal_at(texts, pos)) is not None:
                a.nth = n
                if n < 0:
                    a.order = None
            elif word in _ORDER_FIRST and a.order is None:
                a.order = "first"
            elif word in _ORDER_LAST and a.order is None and a.nth is None:
                a.order = "last"
            # ("every morning" is read with its part of the day in ``analyze``)
            every_day = word in ("every", "each") and nxt in _DAY_KINDS  # "every school day"
            if every_day or word == "daily" or (word == "all" and nxt == "days"):
                a.every = "day"
            elif word == "always" or (word in ("every", "each") and nxt in ("time", "occasion")):
                a.every = a.every or "time"
            elif word == "all" and pos <= 2 and a.focus is Focus.YESNO:
                a.every = a.every or "time"  # "were all my calls in the office?"
            if word in NEGATIONS:
                a.negated = True
        if a.rank is not None and ({"time", "long"} & set(texts)) and a.focus is not Focus.TIME:
            a.rank_by = "duration"
        a.total = bool(_TOTAL_WORDS & words) or any(_sums(tokens, i) for i in idx)
        a.seen = bool(_SEEN_WORDS & words)
        for k, i in enumerate(idx):
            nxt = tokens[idx[k + 1]].text if k + 1 < len(idx) else ""
            if tokens[i].text in ("on", "in", "off") and (
                nxt in ("which", "what", "and", ",") or nxt in _DETERMINERS or nxt in ARTICLES
            ):
                continue  # "a day on which", "on the desk": a preposition, not a state
            if tokens[i].text in STATE_WORDS and tokens[i].text not in ("working",):
                a.state = tokens[i].text
        if re.search(
            r"\b(?:is|was)\s+there\s+(?:a|any|one)\s+day\b"
            r"|\b(?:on\s+)?(?:all|each|every\s+one)\s+(?:of\s+)?(?:the\s+|these\s+|those\s+)?"
            r"(?:\w+\s+)?days\b",
            a.question.lower(),
        ):
            # "was there a day on which I did not ...": not every day
            a.every = "day"

    def _target(self, a: Analysis, tokens: list[Token], info: dict[str, object]) -> Mention | None:
        mentions = a.main.mentions
        wh_at = info.get("wh_at")
        if a.focus in (Focus.OBJECT, Focus.COUNT) and isinstance(wh_at, int):
            # the mention right after which/what/how many is the asked-for class
            for m in mentions:
                if 0 <= m.first - wh_at <= 3 and _only_fillers(tokens, wh_at + 1, m.first):
                    if (
                        a.stranded is not None
                        and any(tokens[j].text in _AUX for j in range(wh_at + 1, m.first))
                        and any(
                            not c.alternatives[0][0] <= MOTION | PARTICLES | _STATE_VERBS
                            for c in a.main.concepts
                        )
                    ):
                        break  # "what was the table cleaned with?": the table is the patient
                    return m
            return Mention("object", None, (), {}, wh_at, wh_at)
        if a.focus is Focus.OBJECT:
            return Mention("object", None, (), {}, 0, 0)
        return mentions[0] if mentions else None

    def _refine_focus(self, a: Analysis, words: set[str], wh_at: object) -> None:
        main = a.main
        if (
            a.focus is Focus.ACTIVITY
            and isinstance(wh_at, int)
            and a.target is not None
            and not a.target.generic
            and 0 < a.target.first - wh_at <= 2
        ):
            # "what laptop did someone use ...": a class right after the wh-word is the answer
            a.focus, a.modality = Focus.OBJECT, Modality.NODE
        if (
            a.focus is Focus.LOCATION
            and a.target is not None
            and not a.target.generic
            and main.concepts
            and not main.rooms
            and a.anchor is None
            and all(c.alternatives[0][0] <= MOTION | PARTICLES for c in main.concepts)
        ):
            # "where has the bottle ended up?", "where did the mug go?": where it came to be
            main.concepts = []
            a.copula = True
        if a.focus is Focus.LOCATION and a.target is None:
            a.focus = Focus.ROOM
        if (
            a.focus is Focus.ROOM
            and a.target is not None
            and (a.copula or a.stranded is not None)
            and all(
                c.alternatives[0][0] <= _STATE_VERBS | MOTION | PARTICLES for c in main.concepts
            )
        ):
            # "which room is the novel in, and what is it lying on?", "which room did the phone
            # end up in?": where it is
            a.focus = Focus.LOCATION
            if main.concepts and all(
                c.alternatives[0][0] <= MOTION | PARTICLES for c in main.concepts
            ):
                main.concepts = []  # where it came to be, as "where did the mug end up?"
                a.copula = True
        if a.focus is Focus.HISTORY and a.target is None:
            a.focus = Focus.ACTIVITY
        if (
            a.focus is Focus.COUNT
            and a.count_of == "objects"
            and (a.target is None or a.target.generic)
            and not ({"object", "thing", "item"} & words)
        ):
            a.count_of = "events"
        if a.focus in (Focus.LOCATION, Focus.ROOM) and (_POSITION_WORDS & words):
            a.modality = Modality.POSITION
        if (
            a.focus is Focus.TIME
            and a.relation == "during"
            and a.anchor is not None
            and not main.concepts
        ):
            pass
        if a.focus is Focus.APPEARANCE and a.target is None and main.concepts:
            a.focus = Focus.ACTIVITY
        if (
            a.focus is Focus.ACTIVITY
            and a.present
            and a.target is not None
            and not a.target.generic
            and not main.concepts
            and a.anchor is None
        ):
            # "what is the coffee machine doing now?": a thing's doing is its state
            a.focus = Focus.STATE


def _ordinal_at(texts: list[str], pos: int) -> int | None:
    """Return the ordinal the word at ``pos`` names, negative from the end ("second" → 2,
    "second to last" / "second from the end" → -2, "penultimate" → -2), or None ("30 seconds"
    is a duration)."""
    word = texts[pos]
    if word == "penultimate":
        return -2
    if word not in _ORDINALS or (pos > 0 and texts[pos - 1].isdigit()):
        return None
    after = texts[pos + 1 : pos + 3]
    n = _ORDINALS[word]
    return -n if _FROM_END & set(after) or "end" in after else n


def _ordinal_in(texts: list[str]) -> int | None:
    """Return the ordinal a clause names ("the second time", "for the last time" → -1), if any."""
    for pos, word in enumerate(texts):
        n = _ordinal_at(texts, pos)
        if n is not None:
            return n
        if word in _ORDER_FIRST:
            return 1
    return None


def _noun_like(text: str, tokens: list[Token], idx: list[int]) -> bool:
    """Return whether the word ``text`` follows a determiner or a number in the clause ("the
    microwave", "any scissors"): read as a thing, not a verb."""
    for pos, i in enumerate(idx):
        if tokens[i].text == text and pos > 0:
            before = tokens[idx[pos - 1]]
            return (
                before.text in _DETERMINERS
                or before.text in ("any", "some", "no")
                or (before.kind == "num")
            )
    return False


def _stranded(tokens: list[Token], used: list[bool]) -> str | None:
    """Return the preposition that ends the question, its object left out, if any.

    "What did I pour the milk into?", "what did I sip from on Tuesday?" and "... from this
    morning?" end in one: the time after it needs no preposition or brings its own. In
    "... on 2025-07-22" or "... in the morning" the "on"/"in" governs the time instead.
    """
    left = [i for i, t in enumerate(tokens) if t.kind != "punct" and not used[i]]
    if len(left) > 1 and tokens[left[-1]].text == "of" and tokens[left[-2]].text in ("out", "off"):
        return "from"  # "what did the charger come out of?"
    if not left or tokens[left[-1]].text not in _STRANDABLE:
        return None
    i = left[-1]
    nxt = tokens[i + 1] if i + 1 < len(tokens) else None
    governs = nxt is not None and (nxt.kind in ("date", "clock", "num") or nxt.text in _TIME_NOUNS)
    return None if governs and tokens[i].text in _TIME_PREPOSITIONS else tokens[i].text


def _definite_activity(tokens: list[Token], idx: list[int], clause: Clause) -> bool:
    """Return whether an activity word of the clause follows "the", "that" or "this".

    "How long did the refill take?" means one occasion, the best-matching one; "how long did
    I spend refilling" may add several up.
    """
    heads = {m.last for m in clause.mentions}
    said = {c.text.split()[0] for c in clause.concepts}
    return any(
        i > 0
        and i not in heads
        and tokens[i].text in said
        and tokens[i - 1].text in ("the", "that", "this")
        for i in idx
    )


def _heads_of_compounds(mentions: list[Mention]) -> list[Mention]:
    """Return the mentions with each noun-noun compound read as its head: in "the dog towel"
    the towel is meant and "dog" only says which one, so the mention of "dog" right before
    the mention of "towel" goes (the towel's own words may still name the dog)."""
    kept: list[Mention] = []
    for m in mentions:
        if (
            kept
            and not kept[-1].generic
            and not m.generic
            and kept[-1].last + 1 == m.first
            and not (set(kept[-1].candidates) & set(m.candidates))
            and m.text not in STATE_WORDS
            and not m.text.endswith(("ing", "ed"))
        ):
            kept[-1] = m
            continue
        kept.append(m)
    return kept


def _sums(tokens: list[Token], i: int) -> bool:
    """Return whether token ``i`` is part of a summing phrase ("added together", "adding up")."""
    verbs, particles = _SUMMING
    if tokens[i].lemma in verbs:
        return any(t.text in particles for t in tokens[i + 1 : i + 4])  # "adding it all up"
    return tokens[i].text in particles and any(t.lemma in verbs for t in tokens[max(0, i - 3) : i])


def _perfect(tokens: list[Token], i: int) -> bool:
    """Return whether the "have" at ``i`` is the perfect auxiliary ("have not been used")."""
    j = i + 1
    while j < len(tokens) and tokens[j].text in ("not", "never", "ever", "already", "just", "i"):
        j += 1
    return j < len(tokens) and (tokens[j].text == "been" or _participle(tokens[j].text))


def _copular(body: list[Token], a: Analysis) -> str | None:
    """Return the tense ("present", "past") when the question's verb is "be", else None."""
    first = next((t.text for t in body if t.kind != "punct"), "")
    if first in ("is", "are", "am") or (a.copula and a.present):
        return "present"
    return "past" if a.copula or first in ("was", "were") else None


_DAY_KINDS = frozenset(["day", "single", "school", "working", "work", "business", "weekday"])
"""Words after "every" that make it "every day"."""
_ON_ENDS = frozenset(["for", "at", "again", "this", "that", "today", "yesterday", "when", "and"])
"""Words after "put on" that leave it without an object: the idiom "put the kettle on"."""


def _state_change(tokens: list[Token], idx: list[int], *, copular: str | None) -> str | None:
    """Return the state a verb of the clause says an object entered ("switched on" → "on").

    A switch verb takes its particle up to four words on ("turn the machine on"); a verb such
    as "open" counts when it is a verb, not a state after "be". "Is it switched on" asks about
    the state now; "was the laptop opened" is a change, "was it closed" the state itself.
    """
    if copular == "present":
        return None
    spoken = [i for i in idx if tokens[i].kind != "punct"]
    for k, i in enumerate(spoken):
        tok = tokens[i]
        if tok.lemma in SWITCH_VERBS:
            for j in spoken[k + 1 : k + 5]:
                if tokens[j].text in SWITCH_PARTICLES:
                    return SWITCH_PARTICLES[tokens[j].text]
        if tok.lemma == "put" and k + 1 < len(spoken) and tokens[spoken[k + 1]].text == "on":
            after = spoken[k + 2] if k + 2 < len(spoken) else None
            if after is None or tokens[after].text in _ON_ENDS:
                return "on"  # "when was the kettle put on?": switched on, not put on something
        state = STATE_CHANGE_VERBS.get(tok.lemma)
        if state is not None and not (copular is not None and tok.text in STATE_WORDS):
            return state
    return None


def _discount(concept: Concept, named: set[str]) -> Concept:
    """Drop paraphrases that only repeat an object the clause already names.

    "work on the laptop": the paraphrase "laptop" of "work" is no evidence of working when the
    laptop is required anyway ("picks up the laptop" is not working); the exact words stay.
    """
    if not named:
        return concept
    alternatives = tuple(
        (lemmas, weight)
        for k, (lemmas, weight) in enumerate(concept.alternatives)
        if k == 0 or not lemmas <= named
    )
    return replace(concept, alternatives=alternatives)


def _in(i: int, span: tuple[int, int] | None) -> bool:
    return span is not None and span[0] <= i < span[1]


def _named(graph: EventGroundingGraph, text: str) -> list[ObjectNode]:
    """Return the object whose name is ``text`` (as typed: ``red_mug_0``), if any."""
    try:
        return [graph.object_named(text)]
    except EggError:
        return [o for o in graph.objects.values() if o.name.lower() == text]


def _after_determiner(tokens: list[Token], i: int, index: GraphIndex) -> bool:
    j = i - 1
    while j >= 0 and tokens[j].kind == "word" and index.is_descriptor(tokens[j].lemma):
        j -= 1
    return j >= 0 and tokens[j].text in _DETERMINERS


_SPATIAL_PREPOSITIONS = frozenset(
    [
        "on",
        "onto",
        "in",
        "into",
        "at",
        "from",
        "under",
        "beneath",
        "below",
        "above",
        "over",
        "near",
        "beside",
        "by",
        "behind",
        "inside",
        "next",
        "off",
        "out",
        "against",
        "across",
    ]
)


def _preposition_before(tokens: list[Token], first: int) -> str | None:
    """Return the spatial preposition the mention starting at ``first`` follows, if any."""
    j = first - 1
    while j >= 0 and (tokens[j].text in _DETERMINERS or tokens[j].text in ("of", "to")):
        j -= 1
    return tokens[j].text if j >= 0 and tokens[j].text in _SPATIAL_PREPOSITIONS else None


def _counts_activity_noun(a: Analysis, tokens: list[Token]) -> bool:
    """Return whether "how many" counts an activity noun after the object it names.

    In "how many phone calls", "how many mug washes" the counted head is the plural activity
    ("calls"), the object word before it only a modifier: the answer is the number of
    occasions. "How many mugs did I wash" counts the objects: no plural activity noun follows.
    """
    target = a.target
    if a.focus is not Focus.COUNT or a.count_of != "objects" or target is None or target.generic:
        return False
    after = target.last + 1
    if after >= len(tokens) or tokens[after].kind != "word":
        return False
    tok = tokens[after]
    plural = tok.text != tok.lemma and tok.text.endswith("s")
    return plural and any(tok.lemma in c.alternatives[0][0] for c in a.main.concepts)


def _only_fillers(tokens: list[Token], lo: int, hi: int) -> bool:
    fillers = _DETERMINERS | {
        "of",
        "different",
        "distinct",
        "unique",
        "separate",
        "kind",
        "type",
        "piece",
        "sort",
    }
    return (
        all(
            tokens[j].text in fillers
            or tokens[j].text in COLOURS
            or tokens[j].text in MATERIALS
            or tokens[j].kind == "word"
            for j in range(lo, hi)
        )
        and hi - lo <= 3
    )


def _fit(
    index: GraphIndex, found: dict[int, float], modifiers: list[str]
) -> tuple[dict[int, float], bool]:
    """Return the objects that best fit the modifiers, and whether some modifier excluded all."""
    if not found:
        return {}, False
    scored: dict[int, tuple[float, float]] = {}
    for oid, weight in found.items():
        fits = [index.modifier_fit(oid, m) for m in modifiers]
        if any(f < 0 for f in fits):
            continue
        scored[oid] = (weight, sum(fits))
    if not scored:
        return {}, True
    best_weight = max(w for w, _ in scored.values())
    scored = {o: s for o, s in scored.items() if s[0] >= best_weight - 1e-9}
    best_hits = max(h for _, h in scored.values())
    hard = [m for m in modifiers if m in COLOURS or m in MATERIALS]
    if hard and best_hits == 0:
        return {}, True
    chosen = {o: s[0] for o, s in scored.items() if s[1] >= best_hits - 1e-9}
    return chosen, False


_YESNO_PREFIXES: tuple[tuple[str, ...], ...] = tuple(
    tuple(p.split())
    for p in (
        "true or false",
        "yes or no",
        "is it true that",
        "is it correct that",
        "is it the case that",
        "is it true",
        "confirm that",
        "confirm whether",
        "check whether",
        "check if",
        "tell me whether",
        "tell me if",
        "whether",
        "if",
    )
)


def _strip_prefix(tokens: list[Token]) -> tuple[list[Token], bool]:
    """Drop polite wrappers ("can you tell me", "do you know") from the front of a question.

    Returns the rest and whether a wrapper made it a yes/no question ("true or false: ...",
    "is it true that ...", "tell me whether ...").
    """
    words = [t.text for t in tokens]
    start = 0
    yesno = False
    changed = True
    while changed:
        changed = False
        for prefix in (*_YESNO_PREFIXES, *_PREFIXES):
            if tuple(words[start : start + len(prefix)]) == prefix:
                start += len(prefix)
                yesno = yesno or prefix in _YESNO_PREFIXES
                changed = True
                break
        while start < len(words) and words[start] in (",", ":", "that", "-"):
            start += 1
            changed = True
    return tokens[start:], yesno


def _detect_focus(
    body: list[Token], info: dict[str, object], yesno: bool = False
) -> tuple[Focus, Modality]:
    """Return the focus and its default modality from the question's leading words."""
    words = [t.text for t in body if t.kind != "punct"]
    lemmas = [t.lemma for t in body if t.kind != "punct"]
    focus = _focus_of(words, lemmas, info)
    if yesno:
        focus = Focus.YESNO
    modality = DEFAULT_MODALITY[focus]
    if focus in (Focus.LOCATION, Focus.ROOM) and _POSITION_WORDS & set(words):
        modality = Modality.POSITION
    return focus, modality


def _focus_of(words: list[str], lemmas: list[str], info: dict[str, object]) -> Focus:
    text = " " + " ".join(words) + " "
    # position of the first wh-word that starts a clause
    wh = next((i for i, w in enumerate(words) if w in _WH), None)
    imperative = words[0] if words else ""
    if imperative in ("list", "name", "identify", "enumerate"):
        # "name the room where ...", "list the objects ...": as "what is the <noun> ..."
        if len(words) > 1 and words[1] in _DETERMINERS:
            focus = _focus_of(["what", "is", *words[1:]], ["what", "be", *lemmas[1:]], info)
            if isinstance(info.get("wh_at"), int):
                info["wh_at"] = max(0, int(info["wh_at"]) - 1)  # type: ignore[call-overload]
            return focus
        info["wh_at"] = 0
        return Focus.OBJECT
    if imperative in ("describe",):
        return Focus.APPEARANCE
    if imperative in ("count",):
        info["wh_at"] = 0
        return Focus.COUNT
    if words and words[0] in _AUX and (wh is None or (wh > 0 and not _embedded_wh(words, wh))):
        # "did I make coffee ...?" unless the aux wraps an embedded wh-question
        return Focus.YESNO
    if wh is None:
        if any(w in ("whether",) for w in words):
            return Focus.YESNO
        fragment = _fragment_focus(words, lemmas, info)
        if fragment is not None:
            return fragment
        if "describe" in words or "appearance" in words:
            return Focus.APPEARANCE
        return Focus.ACTIVITY
    if (
        wh >= 2
        and words[wh - 1] in ("during", "in", "at", "on", "for")
        and words[wh - 2] in _FRAGMENT_FOCI
        and words[0] not in _AUX
    ):
        # "period during which I read", "time at which ...": a relative clause on a focus noun
        return _FRAGMENT_FOCI[words[wh - 2]]
    w0 = words[wh]
    rest = words[wh + 1 :]
    rest_text = " " + " ".join(rest) + " "
    nxt = rest[0] if rest else ""
    info["wh_at"] = wh
    info["copula"] = nxt in ("is", "are", "was", "were", "am")
    info["present"] = nxt in ("is", "are", "am")
    if (
        wh > 0
        and words[wh - 1] in ("between", "from")
        and (w0 == "when" or nxt in ("time", "times", "hour", "hours"))
    ):
        # "between which times ...", "from when to when ...": both ends of an occasion
        return Focus.INTERVAL
    if w0 == "how":
        if re.match(r" (many|much) (minutes|hours|seconds|mins|secs|time) ", rest_text) and not (
            rest_text.startswith(" many times ")
        ):
            return Focus.DURATION
        if rest_text.startswith(" many ") or (
            rest_text.startswith(" much ") and " time " not in rest_text
        ):
            info["wh_at"] = wh + 1
            after = rest[1] if len(rest) > 1 else ""
            if (
                after in ("times", "time", "occasions", "events", "activities", "separate")
                or " times " in rest_text
            ):
                info["count_of"] = "events"
            elif after in ("rooms", "room", "locations", "places"):
                info["count_of"] = "rooms"
            return Focus.COUNT
        if (
            rest_text.startswith(" long ago ")
            or rest_text.startswith(" long has it been ")
            or rest_text.startswith(" much time has passed ")
            or rest_text.startswith(" long since ")
        ):
            return Focus.SINCE
        if (
            rest_text.startswith(" long ")
            or rest_text.startswith(" much time ")
            or rest_text.startswith(" many minutes ")
            or rest_text.startswith(" many hours ")
            or rest_text.startswith(" many seconds ")
        ):
            return Focus.DURATION
        if rest_text.startswith(" often ") or rest_text.startswith(" frequently "):
            info["count_of"] = "events"
            return Focus.COUNT
        if " look " in rest_text:
            return Focus.APPEARANCE
        return Focus.ACTIVITY
    if w0 == "when":
        if " ago " in text:
            return Focus.SINCE
        return Focus.TIME
    if w0 == "where":
        return Focus.LOCATION
    if w0 in ("who", "whom", "whose", "why"):
        return Focus.ACTIVITY
    # what / which: the head noun, past copulas, determiners and order words
    head_at = 0
    while head_at < len(rest) and (
        rest[head_at] in ("is", "was", "are", "were", "be", "been")
        or rest[head_at] in _DETERMINERS
        or rest[head_at] in _ORDER_FIRST | _ORDER_LAST | _HEAD_FILLERS
    ):
        head_at += 1
    head = rest[head_at] if head_at < len(rest) else ""
    if head == "time" and ({"spend", "spent", "total", "take", "took"} & set(rest)):
        return Focus.DURATION
    if head in ("time", "hour", "date", "day", "moment") or rest_text.startswith(" exact time "):
        if any(f" {w} " in rest_text for w in ("period", "interval", "span", "stretch", "range")):
            return Focus.INTERVAL  # "what time span", "what span of time"
        return Focus.TIME
    if head in ("period", "interval", "timespan", "span", "stretch", "window", "times"):
        return Focus.INTERVAL if head != "times" else Focus.TIME
    if head in ("duration",) or " duration " in rest_text:
        return Focus.DURATION
    if head in ("room", "rooms", "location", "place", "area", "part") or rest_text.startswith(
        " kind of room "
    ):
        return Focus.ROOM
    if head in ("position", "coordinates", "coordinate") or " coordinates " in rest_text:
        info["copula"] = True
        return Focus.LOCATION
    if (
        head in ("colour", "color", "material", "pattern", "shape", "size")
        or " look like " in rest_text
        or " appearance " in rest_text
        or " looks like " in rest_text
    ):
        return Focus.APPEARANCE
    if head in ("state", "status", "condition", "mode"):
        return Focus.STATE
    if (
        rest_text.startswith(" happened to ")
        or rest_text.startswith(" was done with ")
        or rest_text.startswith(" happened with ")
        or (" do with " in rest_text)
        or (" did with " in rest_text)
    ):
        return Focus.HISTORY
    if head in ("activity", "activities", "event", "events", "action", "actions", "task", "tasks"):
        return Focus.ACTIVITY
    if w0 == "what" and _does_something(words[wh + 1 :], lemmas[wh + 1 :]):
        # "what did I do ...", "what was the person doing", not "what did I drink from"
        return Focus.ACTIVITY
    up_to = next((i for i, w in enumerate(rest[:-1]) if w == "up" and rest[i + 1] == "to"), None)
    if up_to is not None and (up_to + 2 == len(rest) or rest[up_to + 2] in _IDIOM_END):
        return Focus.ACTIVITY  # "what was the person up to at 9:20?"
    if (
        rest_text.startswith(" happened ")
        or rest_text.startswith(" was happening ")
        or rest_text.startswith(" went on ")
        or rest_text.startswith(" was going on ")
        or " happen " in rest_text
    ):
        return Focus.ACTIVITY
    return Focus.OBJECT


_EXISTENTIAL = frozenset(["any", "anything", "anyone", "anybody", "someone", "somebody"])
_FRAGMENT_FOCI: dict[str, Focus] = {
    "location": Focus.LOCATION,
    "whereabouts": Focus.LOCATION,
    "position": Focus.LOCATION,
    "coordinates": Focus.LOCATION,
    "coordinate": Focus.LOCATION,
    "xyz": Focus.LOCATION,
    "duration": Focus.DURATION,
    "length": Focus.DURATION,
    "period": Focus.INTERVAL,
    "interval": Focus.INTERVAL,
    "window": Focus.INTERVAL,
    "span": Focus.INTERVAL,
    "timespan": Focus.INTERVAL,
    "timeframe": Focus.INTERVAL,
    "stretch": Focus.INTERVAL,
    "colour": Focus.APPEARANCE,
    "color": Focus.APPEARANCE,
    "material": Focus.APPEARANCE,
    "appearance": Focus.APPEARANCE,
    "state": Focus.STATE,
    "status": Focus.STATE,
    "time": Focus.TIME,
    "date": Focus.TIME,
}
"""Nouns that say what a verbless fragment asks for: "phone location", "colour of the mug"."""
_STRANDABLE = frozenset(["from", "into", "in", "inside", "on", "onto", "with", "at", "to", "out"])
"""Prepositions that may end a question, their object being what is asked for: "what did I
pour the milk into?" wants the cup, not the milk it names."""
_TIME_PREPOSITIONS = frozenset(["on", "at", "in", "from", "to"])
_TIME_NOUNS = frozenset(
    [
        *("monday", "tuesday", "wednesday", "thursday", "friday", "saturday", "sunday", "the"),
        *("noon", "midday", "midnight", "morning", "afternoon", "evening", "night", "around"),
        *("january", "february", "march", "april", "june", "july", "august", "september"),
        *("october", "november", "december"),
    ]
)
"""Words a time expression starts with when a preposition of time governs it ("on Monday")."""
_IDIOM_END = frozenset(["", "?", ".", "!", ",", "at", "on", "in", "this", "yesterday", "today"])
"""What may follow the idiom "up to" (doing) rather than a bound ("up to 10 am")."""
_TIME_STARTERS = frozenset(
    [
        *("right", "now", "currently", "today", "yesterday", "this", "at", "on", "last"),
        *("earlier", "during", "when", "while", "in", "that", "which"),
    ]
)
"""Words that open a time expression or a relative clause after a fragment's focus noun:
"laptop state right now", "period during which I read" still name their focus."""
_FRAGMENT_PREDICATES = frozenset(["in", "inside", "at", "on", "near", "under", "by", "still"])


def _fragment_focus(words: list[str], lemmas: list[str], info: dict[str, object]) -> Focus | None:
    """Return the focus of a question with no wh-word and no leading auxiliary, if it is a fragment.

    People type fragments: "red mug?" (where is it), "phone location", "colour of the handset?",
    "number of times the mug was used?", "any tea today?", "coffee made around noon?". A focus
    noun at the end or before "of" names what is wanted (the most specific one: "time window"
    is an interval); "any ..." or a participle or a place preposition make a yes/no question;
    a bare noun phrase asks where the thing is. An imperative ("describe the mug") is not a
    fragment: None lets the caller read it.
    """
    if not words:
        return None
    first = getAllLemmas(words[0])
    if "VERB" in first and first["VERB"][0] == words[0] and "NOUN" not in first:
        return None
    if words[0] in _EXISTENTIAL:
        return Focus.YESNO
    head = 0
    while head < len(words) - 1 and (
        words[head] in ("and", "so", "then", "also", "the", "a", "my")
        or lemmas[head] in _ORDINALS
        or lemmas[head] in _ORDER_FIRST
        or lemmas[head] in _ORDER_LAST
    ):
        head += 1  # "and the room she was seen in least often?", "second thing I took out?"
    if lemmas[head] in _GENERIC_OBJECT:
        info["wh_at"] = head
        return Focus.OBJECT
    if lemmas[head] in ("room", "place") and head + 1 < len(words):
        info["wh_at"] = head
        return Focus.ROOM
    for i, word in enumerate(words[:-1]):
        if word in ("number", "count", "tally") and words[i + 1] == "of":
            info["wh_at"] = i + 1
            if i + 2 < len(words) and words[i + 2] in ("times", "occasions", "events"):
                info["count_of"] = "events"
            return Focus.COUNT
        if word == "time" and words[i + 1] == "since":
            return Focus.SINCE
    if {"start", "begin", "beginning"} & set(words) and {"end", "finish"} & set(words):
        return Focus.INTERVAL  # "start and end of the tea making"
    named = [
        _FRAGMENT_FOCI[w]
        for i, w in enumerate(words)
        if w in _FRAGMENT_FOCI
        and (i == len(words) - 1 or words[i + 1] == "of" or words[i + 1] in _TIME_STARTERS)
    ]
    if named:
        focus = next((f for f in named if f is not Focus.TIME), named[0])
        if focus is Focus.LOCATION:
            info["copula"] = info["present"] = True
        return focus
    if any(w in _FRAGMENT_PREDICATES or _participle(w) for w in words):
        return Focus.YESNO
    info["copula"] = info["present"] = True
    return Focus.LOCATION


def _participle(word: str) -> bool:
    """Return whether ``word`` reads only as an inflected verb ("made", "brewed", "washed")."""
    readings = getAllLemmas(word)
    verb = readings.get("VERB")
    return bool(verb) and verb[0] != word and ("NOUN" not in readings or word.endswith("ed"))


_AFTER_MAIN_DO = frozenset(
    [
        "this",
        "that",
        "yesterday",
        "today",
        "tonight",
        "at",
        "in",
        "on",
        "after",
        "before",
        "during",
        "when",
        "while",
        "then",
        "next",
        "first",
        "last",
        "there",
        "here",
        "around",
        "between",
        "since",
        "until",
    ]
)


def _does_something(words: list[str], lemmas: list[str]) -> bool:
    """Return whether "do" is the main verb after the wh-word ("what did I do", "doing").

    One "did" is usually an auxiliary ("what did I drink from"); a second form, "doing"/"done",
    or a "did" that ends its clause ("the first thing I did this morning") is the verb itself.
    """
    if any(w in ("doing", "done") for w in words):
        return True
    forms = [i for i, lem in enumerate(lemmas) if lem == "do"]
    if len(forms) >= 2:
        return True
    if forms and forms[0] > 0:
        nxt = words[forms[0] + 1] if forms[0] + 1 < len(words) else ""
        return nxt == "" or nxt in _AFTER_MAIN_DO or nxt[:1].isdigit()
    return False


def _embedded_wh(words: list[str], wh: int) -> bool:
    """Return whether an aux-initial question is a wrapper around a wh-question."""
    lead = words[:wh]
    return len(lead) <= 4 and any(
        w in ("know", "remember", "recall", "tell", "say", "see", "notice") for w in lead
    )


def _find_relation(
    tokens: list[Token], used: list[bool], skip: int, focus: Focus
) -> tuple[str | None, bool, tuple[int, int] | None]:
    """Return (relation, immediate, anchor token range) for "before/after/while <event>"."""
    n = len(tokens)
    first_wh = next((i for i in range(skip, n) if tokens[i].text in _WH), None)
    for i in range(skip, n):
        if used[i]:
            continue
        for key, (relation, immediate) in sorted(_RELATIONS.items(), key=lambda kv: -len(kv[0])):
            size = len(key)
            if tuple(t.text for t in tokens[i : i + size]) != key:
                continue
            if any(used[j] for j in range(i, i + size)):
                continue
            if key == ("when",) and (
                first_wh is None or i == first_wh or (i > 0 and tokens[i - 1].text in _SPAN_WORDS)
            ):
                continue  # "from when to when": the question's wh-phrase, not an anchor
            if key == ("since",) and focus is Focus.SINCE:
                continue  # "how long since I made coffee": the occasion itself, not an anchor
            if i + size < n and tokens[i + size].text in _WH:
                continue  # "during which time ...", "after what ...": part of the wh-phrase
            if key == ("after",) and i > 0 and tokens[i - 1].lemma in _PHRASAL_AFTER:
                continue  # "looking after the plant" is caring for it, not a time
            start = i + size
            end = start
            while end < n and tokens[end].text not in (",", "?", ";", ".", "!"):
                if end > start and tokens[end].text in _WH and focus is not Focus.YESNO:
                    break
                end += 1
            if end == start or all(used[j] for j in range(start, end)):
                continue
            for j in range(i, i + size):
                used[j] = True
            return relation, immediate, (start, end)
    return None, False, None

"""Grounding question words in the graph's own vocabulary: rooms L_Q, objects O_Q, events E_Q.

The paper's planner (an LLM, §V-B) is shown the room list, then the names and captions of objects
and the summaries of events in G^(1), and picks those relevant to the question. ``GraphIndex``
does the same offline, once per graph: it collects each room's name, each object's class, name,
caption and attributes (I^i, §III), and an inverted index from lemmas to the events whose summary
s_T or role descriptions d^i_T (§IV-A) contain them. A question's words then find their nodes by
lookup rather than by scanning: at 10^5 events a question costs a few posting-list unions, and
they are intersected with the stage-1 view so that T_Q and L_Q narrow the search.

Every match returns the ids of nodes that exist; nothing here can invent a node (the paper's
"hallucinated nodes and edges" failure, §VI-D).
"""

from __future__ import annotations

import heapq
import logging
import re
from bisect import bisect_left, bisect_right, insort
from collections.abc import Callable, Collection, Iterable, Iterator, Sequence
from dataclasses import dataclass, field
from functools import lru_cache
from itertools import islice
from math import log

from lemminflect import getAllLemmas
from rapidfuzz import fuzz, process

from eggraph.graph import EventGroundingGraph, EventNode
from eggraph.reason.offline.lexicon import (
    ACTIVITY_GROUPS,
    BEVERAGES,
    CATENATIVE_VERBS,
    COLOUR_FAMILY,
    COLOURS,
    CONSUMABLES,
    FOODS,
    HYPERNYMS,
    MATERIAL_FAMILY,
    MATERIALS,
    OBJECT_GROUPS,
    OBJECT_KINDS,
    OCCURRENCE_NOUNS,
    PARTICLES,
    PATTERNS,
    ROOM_GROUPS,
    SCAFFOLD,
    SIZES,
    STOPWORDS,
)
from eggraph.reason.offline.semantic import MAX_DOCS, SemanticMatcher
from eggraph.reason.offline.spelling import Speller
from eggraph.reason.offline.text import lemmas_of, name_key, phrase_key
from eggraph.reason.offline.wordnet import WordNet, default_wordnet

logger = logging.getLogger(__name__)

EXACT = 1.0
SYNONYM = 0.85
FUZZY = 0.7
KIND = 0.8
"""Weight of an object named by its kind ("device" for a coffee machine, ``OBJECT_KINDS``)."""
WEAK = 0.5
SOFT = 0.5
PARTIAL = 0.7
"""Factor on the score of a document that misses one of a long description's concepts."""
_PARTIAL_FROM = 3
"""How many required concepts a description needs before one may be missing."""
TROPONYM = 0.75
"""Weight of a more specific verb of the graph for a question's verb ("chop" for "cut")."""
_TOO_GENERAL_VERBS = frozenset(
    [
        "be",
        "do",
        "have",
        "make",
        "get",
        "take",
        "put",
        "go",
        "move",
        "use",
        "come",
        "give",
        "change",
        "set",
        "turn",
        "run",
        "keep",
        "let",
        "hold",
        "bring",
        "carry",
        "leave",
        "see",
    ]
)
"""Verbs whose troponyms are half the language: their specializations are not looked up."""


@lru_cache(maxsize=1 << 16)
def text_lemmas(text: str) -> frozenset[str]:
    """Return the content lemmas of a summary, role or caption (cached: texts repeat)."""
    return frozenset(lemmas_of(text))


def _group_index(
    groups: Iterable[frozenset[str]], key_of: Callable[[str], tuple[str, ...]] = phrase_key
) -> dict[tuple[str, ...], list[int]]:
    """Map each member phrase (as a lemma tuple) of each group to the groups that hold it."""
    index: dict[tuple[str, ...], list[int]] = {}
    for gi, group in enumerate(groups):
        for member in group:
            key = key_of(member) or (member,)
            index.setdefault(key, []).append(gi)
    return index


_ROOM_GROUP_OF = _group_index(ROOM_GROUPS, name_key)
_OBJECT_GROUP_OF = _group_index(OBJECT_GROUPS, name_key)
_ACTIVITY_GROUP_OF = _group_index(ACTIVITY_GROUPS)
_ACTIVITY_MEMBERS: tuple[tuple[tuple[str, ...], ...], ...] = tuple(
    tuple(phrase_key(m) or (m,) for m in group) for group in ACTIVITY_GROUPS
)
_ACTIVITY_PHRASES: dict[frozenset[str], list[int]] = {}
for _key, _groups in _ACTIVITY_GROUP_OF.items():
    if len(_key) > 1:
        _ACTIVITY_PHRASES.setdefault(frozenset(_key), []).extend(_groups)


_OBJECT_SYNONYMS: dict[str, frozenset[str]] = {}
for _group in OBJECT_GROUPS:
    _words = {m for m in _group if " " not in m}
    for _word in _words:
        _OBJECT_SYNONYMS[_word] = _OBJECT_SYNONYMS.get(_word, frozenset()) | (_words - {_word})


def _with_object_synonyms(alternatives: dict[frozenset[str], float]) -> None:
    """Add each activity alternative with its object word swapped for a synonym of the object.

    The lexicon spells an activity with one name of its object ("talk on the phone"), but a
    summary names the object as it was seen ("talks on the black smartphone"): matching is by
    lemma sets, so the modifier in between does no harm, while the other name does. A swapped
    alternative weighs as a paraphrase. Only phrases are swapped: an object word alone ("tv")
    is weak evidence of an activity already, and its synonyms ("screen") weaker still.
    """
    for lemmas in [alt for alt in alternatives if len(alt) > 1]:
        for word in lemmas:
            for other in _OBJECT_SYNONYMS.get(word, ()):
                alternatives.setdefault((lemmas - {word}) | {other}, SYNONYM)


def _synonym_keys(
    key: tuple[str, ...],
    group_of: dict[tuple[str, ...], list[int]],
    groups: Sequence[frozenset[str]],
) -> set[tuple[str, ...]]:
    """Return the other members (lemma tuples) of every group ``key`` belongs to."""
    found: set[tuple[str, ...]] = set()
    for gi in group_of.get(key, ()):
        for member in groups[gi]:
            other = phrase_key(member) or (member,)
            if other != key:
                found.add(other)
    return found


@dataclass
class ObjectEntry:
    """What a question can say about one object: its key phrases and descriptor words."""

    id: int
    name: str
    descriptors: frozenset[str]
    colours: frozenset[str]
    materials: frozenset[str]
    primary_colours: frozenset[str] = frozenset()
    """The object's main colour: the one in its name, else the first its caption names."""
    name_words: frozenset[str] = frozenset()


@dataclass(frozen=True)
class Concept:
    """One unit of meaning of an activity phrase: alternatives (lemma conjunctions) with weights.

    A document (an event's summary and roles) matches the concept when it holds every lemma of
    one alternative; the concept's weight for it is that alternative's weight.
    """

    text: str
    alternatives: tuple[tuple[frozenset[str], float], ...]
    required: bool = True
    rivals: frozenset[str] = frozenset()
    """Lemmas that contradict the concept (another food or drink than the one it names)."""
    thing: frozenset[str] = frozenset()
    """For a phrase about a food or drink ("make coffee"), that food or drink. Empty for a soft
    concept (a food or drink word after a verb), which a document may miss unless it names a
    rival."""


@dataclass
class EventMatch:
    """Events matched by a list of concepts: event id → score in (0, 1]."""

    scores: dict[int, float] = field(default_factory=dict)

    @property
    def ids(self) -> frozenset[int]:
        """Return the matched event ids."""
        return frozenset(self.scores)


class GraphIndex:
    """The graph's vocabulary, indexed once and kept current (``refresh``) as the graph grows.

    Args:
        graph: the graph to index; its rooms, objects, events and edges are read, never changed.
    """

    def __init__(self, graph: EventGroundingGraph, semantic: SemanticMatcher | None = None) -> None:
        self.semantic = semantic
        self.wordnet: WordNet | None = default_wordnet()
        self._build(graph)

    def _build(self, graph: EventGroundingGraph) -> None:
        """Index ``graph`` from scratch."""
        self.graph = graph
        self._speller: Speller | None = None
        self.signature = self._signature(graph)
        self.room_keys: dict[tuple[str, ...], dict[int, float]] = {}
        self.object_keys: dict[tuple[str, ...], dict[int, float]] = {}
        self.weak_object_keys: dict[tuple[str, ...], dict[int, float]] = {}
        self.objects: dict[int, ObjectEntry] = {}
        self.descriptor_vocabulary: set[str] = set()
        self.doc_texts: list[str] = []
        self.docs: list[frozenset[str]] = []
        self.events_of_doc: list[list[int]] = []
        self.starts_of_doc: list[list[int]] = []
        self.doc_of_event: dict[int, int] = {}
        self.objects_of_doc: dict[int, dict[int, int]] = {}
        """Per event text: object id → how many of its events involve the object (role edges)."""
        self.postings: dict[str, set[int]] = {}
        self.vocabulary: list[str] = []
        self.longest_event = 0
        self.latest_end = -1
        self._doc_ids: dict[tuple[str, ...], int] = {}
        self._events_seen = 0
        self._build_rooms()
        self._build_objects()
        self._room_names = self._room_name_pattern()
        self._add_events(list(graph.events.values()))

    def refresh(self, graph: EventGroundingGraph) -> None:
        """Bring the index up to date with ``graph`` as it is now.

        A memory grows by appending events (``observe``): their texts, postings and time-sorted
        occasions are added in place — O(new events × log n), never a rebuild — and new objects
        re-index the objects alone (a few hundred, not the events). Anything else (another
        graph, new rooms, whose names are cut out of every summary; an old event given a new
        edge) rebuilds from scratch.
        """
        signature = self._signature(graph)
        if signature == self.signature:
            return
        old = self.signature
        new_events = list(islice(graph.events.values(), self._events_seen, None))
        new_edges = sum(len(graph.edges_of_event(e.id)) for e in new_events)
        if (
            graph is not self.graph
            or signature[1] != old[1]
            or len(graph.events) < self._events_seen
            or old[4] + new_edges != signature[4]
        ):
            self._build(graph)
            return
        words = len(self.vocabulary)
        if signature[2] != old[2]:
            self._build_objects()
            self._speller = None
        self._add_events(new_events)
        if len(self.vocabulary) != words:
            self._speller = None  # new words to correct typos towards
        self.signature = signature

    @staticmethod
    def _signature(graph: EventGroundingGraph) -> tuple[int, ...]:
        return (
            id(graph),
            len(graph.rooms),
            len(graph.objects),
            len(graph.events),
            len(graph.event_edges),
            len(graph.spatial_edges),
        )

    @property
    def speller(self) -> Speller:
        """Return the corrector of question typos against this graph's words and the lexicon
        (made on first use: most questions are spelt right, but each is checked)."""
        if self._speller is None:
            words: set[str] = set(self.postings)
            for keys in (self.object_keys, self.room_keys):
                for key in keys:
                    words.update(key)
            words |= self.descriptor_vocabulary
            for phrase in _ACTIVITY_PHRASES:
                words.update(phrase)
            self._speller = Speller(words, self.wordnet)
        return self._speller

    def object_words(self, oid: int) -> frozenset[str]:
        """Return the nouns a caption may call an object by: its class and the words of its
        name, less colours and materials (which other objects share)."""
        entry = self.objects.get(oid)
        obj = self.graph.objects.get(oid)
        if entry is None or obj is None:
            return frozenset()
        words = text_lemmas(obj.object_class) | entry.name_words
        return frozenset(w for w in words if w not in COLOURS and w not in MATERIALS)

    def stale(self, graph: EventGroundingGraph) -> bool:
        """Return whether ``graph`` is not the graph this index was built from, as it is now."""
        return self._signature(graph) != self.signature

    # -- building ---------------------------------------------------------------------------

    def _build_rooms(self) -> None:
        exact: dict[tuple[str, ...], dict[int, float]] = {}
        for room in self.graph.rooms.values():
            key = name_key(room.name)
            stripped = tuple(w for w in key if not w.isdigit())
            for k in {key, stripped}:
                if k:
                    exact.setdefault(k, {})[room.id] = EXACT
        synonyms: dict[tuple[str, ...], dict[int, float]] = {}
        for key, rooms in exact.items():
            for other in _synonym_keys(key, _ROOM_GROUP_OF, ROOM_GROUPS):
                if other not in exact:
                    for rid in rooms:
                        synonyms.setdefault(other, {})[rid] = SYNONYM
        self.room_keys = {**synonyms, **exact}

    def _build_objects(self) -> None:
        self.objects = {}
        self.descriptor_vocabulary = set()
        exact: dict[tuple[str, ...], dict[int, float]] = {}
        weak: dict[tuple[str, ...], dict[int, float]] = {}
        for obj in self.graph.objects.values():
            class_key = name_key(obj.object_class)
            named_key = tuple(
                w
                for w in name_key(obj.name)
                if not w.isdigit()
                and w not in COLOURS
                and w not in MATERIALS
                and w not in PATTERNS
                and w not in SIZES
            )
            keys = {class_key, class_key[-1:], named_key, named_key[-1:]}
            if len(named_key) > 1:
                keys.add(named_key[-2:])
            for key in keys:
                if key:
                    exact.setdefault(key, {})[obj.id] = (
                        EXACT if key in (class_key, named_key) else 0.95
                    )
            attribute_text = " ".join(str(v) for v in obj.attributes.values() if isinstance(v, str))
            words = (
                text_lemmas(obj.caption)
                | text_lemmas(obj.name.replace("_", " "))
                | text_lemmas(obj.object_class.replace("_", " "))
                | text_lemmas(attribute_text)
            )
            colours = frozenset(COLOURS[w] for w in words if w in COLOURS)
            materials = frozenset(MATERIALS[w] for w in words if w in MATERIALS)
            patterns = frozenset(PATTERNS[w] for w in words if w in PATTERNS)
            descriptors = frozenset(words) | colours | materials | patterns
            named_words = text_lemmas(obj.name.replace("_", " "))
            caption_colours = [
                COLOURS[w.lower()]
                for w in obj.caption.replace(",", " ").split()
                if w.lower() in COLOURS
            ]
            primary = frozenset(COLOURS[w] for w in named_words if w in COLOURS) or frozenset(
                caption_colours[:1]
            )
            self.objects[obj.id] = ObjectEntry(
                obj.id, obj.name, descriptors, colours, materials, primary, named_words
            )
            self.descriptor_vocabulary |= descriptors
            for word in text_lemmas(obj.caption):
                if word not in COLOURS and word not in MATERIALS and word not in SCAFFOLD:
                    weak.setdefault((word,), {})[obj.id] = WEAK
        synonyms: dict[tuple[str, ...], dict[int, float]] = {}
        for key, objs in exact.items():
            for other in _synonym_keys(key, _OBJECT_GROUP_OF, OBJECT_GROUPS):
                if other not in exact:
                    for oid, w in objs.items():
                        slot = synonyms.setdefault(other, {})
                        slot[oid] = max(slot.get(oid, 0.0), SYNONYM * w)
        for kind, members in OBJECT_KINDS.items():
            kind_key = name_key(kind)
            if kind_key in exact or kind_key in synonyms:
                continue
            slot = {}
            for member in members:
                for oid, w in exact.get(name_key(member), {}).items():
                    slot[oid] = max(slot.get(oid, 0.0), KIND * w)
            if slot:
                synonyms[kind_key] = slot
        self._add_categories(exact, synonyms)
        self.object_keys = {**synonyms, **exact}
        self.weak_object_keys = {k: v for k, v in weak.items() if k not in self.object_keys}

    def _add_categories(
        self,
        exact: dict[tuple[str, ...], dict[int, float]],
        synonyms: dict[tuple[str, ...], dict[int, float]],
    ) -> None:
        """Let each object be named by its WordNet categories ("cutting tool" for a knife).

        The categories are the hypernyms of the object's class (``WordNet.categories``), as key
        phrases of weight ``KIND`` beside the lexicon's own kinds; a class's own name or
        synonym always weighs more, so "the pot" is the pot even when a kettle is a pot too.
        """
        if self.wordnet is None:
            return
        by_class: dict[str, list[int]] = {}
        for obj in self.graph.objects.values():
            by_class.setdefault(obj.object_class, []).append(obj.id)
        for object_class, ids in by_class.items():
            words = name_key(object_class)
            if not words:
                continue
            found: set[str] = set()
            for noun in dict.fromkeys(("_".join(words), words[-1])):
                found |= self.wordnet.categories(noun).keys()
            for lemma in sorted(found):
                key = name_key(lemma.replace("_", " ").replace("-", " "))
                if not key or key in exact or key == words:
                    continue
                slot = synonyms.setdefault(key, {})
                for oid in ids:
                    slot[oid] = max(slot.get(oid, 0.0), KIND)

    def _room_name_pattern(self) -> re.Pattern[str] | None:
        """Return the pattern of the graph's multi-word room names: a room's name inside a
        summary ("to the coffee room") is a place, not an activity, and must not make the event
        match "coffee"."""
        names = sorted(
            (r.name for r in self.graph.rooms.values() if len(r.name.split()) > 1),
            key=len,
            reverse=True,
        )
        if not names:
            return None
        return re.compile("|".join(r"\b" + re.escape(n) + r"\b" for n in names), re.IGNORECASE)

    def _add_events(self, events: Sequence[EventNode]) -> None:
        """Index ``events`` (new to the index): one document per distinct text (summary and
        roles), its postings, and its occasions kept sorted by start."""
        graph = self.graph
        for event in events:
            roles = sorted(e.role for e in graph.edges_of_event(event.id) if e.role)
            key = (event.summary, *roles)
            doc = self._doc_ids.get(key)
            if doc is None:
                doc = len(self.docs)
                self._doc_ids[key] = doc
                summary = (
                    self._room_names.sub(" ", event.summary) if self._room_names else event.summary
                )
                lemmas = text_lemmas(summary).union(*(text_lemmas(r) for r in roles))
                self.docs.append(lemmas)
                self.doc_texts.append(" ".join((event.summary, *roles)))
                self.events_of_doc.append([])
                self.starts_of_doc.append([])
                for lem in lemmas:
                    posting = self.postings.get(lem)
                    if posting is None:
                        self.postings[lem] = posting = set()
                        insort(self.vocabulary, lem)
                    posting.add(doc)
            # occasions in (start, id) order; appended events mostly go at the end
            starts, occasions = self.starts_of_doc[doc], self.events_of_doc[doc]
            at = bisect_right(starts, event.start)
            while at and starts[at - 1] == event.start and occasions[at - 1] > event.id:
                at -= 1
            starts.insert(at, event.start)
            occasions.insert(at, event.id)
            self.doc_of_event[event.id] = doc
            tally = self.objects_of_doc.setdefault(doc, {})
            for edge in graph.edges_of_event(event.id):
                if edge.kind == "role":
                    tally[edge.node] = tally.get(edge.node, 0) + 1
            self.longest_event = max(self.longest_event, event.end - event.start)
            self.latest_end = max(self.latest_end, event.end)
        self._events_seen += len(events)
        self.max_key_len = max((len(k) for k in (*self.room_keys, *self.object_keys)), default=1)

    # -- rooms and objects -------------------------------------------------------------------

    def match_room(self, key: tuple[str, ...]) -> dict[int, float]:
        """Return room id → weight for a lemma phrase (exact names beat synonyms)."""
        return self.room_keys.get(key, {})

    def match_object_key(self, key: tuple[str, ...], *, weak: bool = False) -> dict[int, float]:
        """Return object id → weight for a lemma phrase naming a class or an object."""
        found = self.object_keys.get(key)
        if found:
            return found
        return self.weak_object_keys.get(key, {}) if weak else {}

    def modifier_fit(self, oid: int, modifier: str) -> float:
        """Return how well descriptor ``modifier`` fits object ``oid``: >0 yes, 0 no, -1 conflict.

        Colours and materials are exclusive attributes: an object described as blue conflicts
        with "red"; a neighbouring colour ("navy" for blue) fits by half. A word of the object's
        name, or its main colour, fits best (1.5): "the white mug" is ``white_mug_0`` rather than
        a green mug with white dots.
        """
        entry = self.objects[oid]
        if modifier in COLOURS:
            colour = COLOURS[modifier]
            if colour in entry.primary_colours:
                return 1.5
            if colour in entry.colours:
                return 1.0
            if entry.colours & COLOUR_FAMILY.get(colour, frozenset()):
                return 0.5
            return -1.0 if entry.colours else 0.0
        if modifier in MATERIALS:
            material = MATERIALS[modifier]
            if material in entry.materials:
                return 1.0
            if entry.materials & MATERIAL_FAMILY.get(material, frozenset()):
                return 0.5
            return -1.0 if entry.materials else 0.0
        canonical = PATTERNS.get(modifier, modifier)
        if modifier in entry.name_words:
            return 1.5
        return 1.0 if canonical in entry.descriptors or modifier in entry.descriptors else 0.0

    def is_descriptor(self, word: str) -> bool:
        """Return whether ``word`` can describe an object's appearance or identity."""
        return (
            word in COLOURS
            or word in MATERIALS
            or word in PATTERNS
            or word in SIZES
            or word in self.descriptor_vocabulary
        )

    # -- events ------------------------------------------------------------------------------

    def concept(self, words: Sequence[str], text: str) -> Concept:
        """Return the concept for a lemma phrase: itself, its paraphrases, fuzzy neighbours."""
        key = tuple(words)
        alternatives: dict[frozenset[str], float] = {frozenset(key): EXACT}
        # a food or drink word alone is the thing ("getting water"), not its verb ("to water")
        groups = (
            [] if len(key) == 1 and key[0] in CONSUMABLES else list(_ACTIVITY_GROUP_OF.get(key, ()))
        )
        if len(key) > 1:
            groups += _ACTIVITY_PHRASES.get(frozenset(key), [])
        for gi in groups:
            for member in _ACTIVITY_MEMBERS[gi]:
                alternatives.setdefault(frozenset(member), SYNONYM)
        if groups:
            _with_object_synonyms(alternatives)
        for hyponym in HYPERNYMS.get(" ".join(key), ()):
            alternatives.setdefault(frozenset({hyponym}), SYNONYM)
        if (
            len(key) == 1
            and self.wordnet is not None
            and key[0] not in _TOO_GENERAL_VERBS
            and key[0] not in CATENATIVE_VERBS
        ):
            # "did I cut the onion?" matches "chops the onion": WordNet's ways of cutting, as
            # far as the graph uses them
            for way in self.wordnet.verb_specializations(key[0]):
                words = tuple(way.split("_"))
                if (
                    way not in _TOO_GENERAL_VERBS
                    and not any(w in PARTICLES or w in STOPWORDS for w in words)
                    and all(w in self.postings for w in words)
                ):
                    alternatives.setdefault(frozenset(words), TROPONYM)
        if (
            len(key) == 1
            and key[0] not in self.postings
            and not _known_elsewhere(key[0], alternatives, self.postings)
        ):
            for word, score, _ in process.extract(
                key[0], self.vocabulary, scorer=fuzz.ratio, limit=3, score_cutoff=85
            ):
                if abs(len(word) - len(key[0])) <= 2:
                    alternatives.setdefault(frozenset({word}), FUZZY * score / 100)
        required = not (len(key) == 1 and _is_modifier_word(key[0]))
        consumed = frozenset(key) & CONSUMABLES
        if consumed and len(key) > 1:
            # "make coffee": an event that says "brews tea" contradicts it, one that says "brews" not
            kind = BEVERAGES if consumed <= BEVERAGES else FOODS
            return Concept(
                text, tuple(alternatives.items()), required, frozenset(kind - consumed), consumed
            )
        return Concept(text, tuple(alternatives.items()), required)

    def ungrounded(self, concept: Concept) -> str:
        """Return what a concept that may match no event is: "ok", "filler" or "missing".

        A question's leftover words are required of every event it is about, so one word the
        graph never uses ("my longest unbroken laptop session") used to veto every event. A
        word that matches some event is "ok". A single word that matches none is read with
        WordNet: a thing a robot could see ("microwave": a concrete noun) is "missing" — the
        graph holds nothing of it, so nothing matches and "did I use the microwave?" is no; an
        adjective or adverb, a noun of time, state, quantity, attribute or relation, a stative
        or catenative verb, an occurrence noun ("session"), a word for a person ("my mum's
        glasses": people are no nodes) is "filler" and is set aside. Verbs
        of action and nouns of acts stay "ok": an absent "dance" is an event that did not happen.
        """
        if len(concept.text.split()) > 1 or len(concept.alternatives[0][0]) != 1:
            return "ok"
        (word,) = concept.alternatives[0][0]
        if word in OCCURRENCE_NOUNS or word in CATENATIVE_VERBS:
            return "ok" if self._match_docs([concept]) else "filler"
        wordnet = self.wordnet
        if wordnet is None or word in CONSUMABLES or word in self.postings:
            return "ok"
        if not concept.required or self._match_docs([concept]):
            return "ok"
        reading = wordnet.reading(word)
        if reading is None:
            return "ok"  # an adjective or adverb is not required anyway; an unknown word is content
        pos, lexfile = reading
        if word in _KIN or (pos == "n" and lexfile == _PERSON_NOUN_FILE):
            return "filler"  # "my mum's glasses", "the owner": people are no nodes (§III)
        if pos == "n" and wordnet.scene_sense(word) is not None:
            return "missing"
        if pos == "n" and lexfile in _ABSTRACT_NOUN_FILES:
            return "filler"
        if pos == "v" and lexfile == _STATIVE_VERB_FILE:
            return "filler"
        return "ok"

    def phrase_concepts(
        self, lemmas: Sequence[str], texts: Sequence[str], fixed: Sequence[bool] | None = None
    ) -> list[Concept]:
        """Group adjacent lemmas into lexicon phrases ("make coffee"), then one concept each.

        ``fixed`` marks lemmas that belong to an object mention ("phone" in "talk on the
        phone"): they may complete a phrase but never make a concept of their own.
        """
        fixed = list(fixed) if fixed is not None else [False] * len(lemmas)
        concepts: list[Concept] = []
        i = 0
        while i < len(lemmas):
            for size in (3, 2):
                window = lemmas[i : i + size]
                if len(window) != size or all(fixed[i : i + size]):
                    continue
                loose = frozenset(
                    lem for lem, f in zip(window, fixed[i : i + size], strict=True) if not f
                )
                key = frozenset(window) if frozenset(window) in _ACTIVITY_PHRASES else loose
                if key in _ACTIVITY_PHRASES and len(key) > 1:
                    # "take a phone call": the phrase "take a call" around the object "phone"
                    concepts.append(self.concept(sorted(key), " ".join(texts[i : i + size])))
                    i += size
                    break
            else:
                if not fixed[i]:
                    concepts.append(self.concept([lemmas[i]], texts[i]))
                i += 1
        return concepts

    def consumables(self, concepts: list[Concept], light: set[str]) -> list[Concept]:
        """Read food and drink words as what they are: the thing consumed, not the activity.

        "having a coffee" is drinking (the light verb "have" with a beverage); and in "drink
        coffee" the beverage is soft: an event that says only "sips from the mug" does not
        contradict it, while one that says "tea" does.
        """
        exact = [c.alternatives[0][0] for c in concepts]
        has_verb = any(not (lem <= CONSUMABLES) for lem in exact)
        out = list(concepts)
        if not has_verb and "have" in light:
            for lem in exact:
                if lem <= BEVERAGES:
                    out.insert(0, self.concept(["drink"], "have"))
                    break
                if lem <= FOODS:
                    out.insert(0, self.concept(["eat"], "have"))
                    break
            has_verb = len(out) > len(concepts)
        if not has_verb:
            return out
        softened: list[Concept] = []
        for concept in out:
            lem = concept.alternatives[0][0]
            if len(lem) == 1 and lem <= CONSUMABLES:
                rivals = frozenset((BEVERAGES if lem <= BEVERAGES else FOODS) - lem)
                softened.append(Concept(concept.text, concept.alternatives, True, rivals))
            else:
                softened.append(concept)
        return softened

    def match_docs(self, concepts: Sequence[Concept]) -> dict[int, float]:
        """Return doc id → mean concept weight, for docs matching every required concept.

        When no document matches lexically and the optional semantic matcher is present, the
        documents whose embedding is close to the activity phrase match with their similarity.
        """
        found = self._match_docs(concepts)
        if found or not concepts or self.semantic is None or len(self.docs) > MAX_DOCS:
            return found
        phrase = " ".join(c.text for c in concepts)
        try:
            similarities = self.semantic.match(phrase, self.doc_texts)
        except Exception:
            logger.exception("semantic matching failed; continuing without it")
            self.semantic = None
            return found
        threshold = self.semantic.threshold
        return {d: sim for d, sim in enumerate(similarities) if sim >= threshold}

    def _match_docs(self, concepts: Sequence[Concept]) -> dict[int, float]:
        if not concepts:
            return {}
        per_concept: list[tuple[Concept, dict[int, float]]] = []
        soft: list[tuple[dict[int, float], set[int]]] = []
        for concept in concepts:
            weights: dict[int, float] = {}
            for lemmas, weight in concept.alternatives:
                for doc in self._docs_with_all(lemmas):
                    if weights.get(doc, 0.0) < weight:
                        weights[doc] = weight
            if concept.rivals and concept.thing:
                rival_docs = set().union(*(self.postings.get(r, set()) for r in concept.rivals))
                own = set().union(*(self.postings.get(t, set()) for t in concept.thing))
                weights = {d: w for d, w in weights.items() if d in own or d not in rival_docs}
            elif concept.rivals:
                # soft: a document fits at half weight unless it names a rival
                rival_docs = set().union(*(self.postings.get(r, set()) for r in concept.rivals))
                soft.append((weights, rival_docs))
                continue
            if not weights and not concept.required:
                continue
            per_concept.append((concept, weights))
        if not per_concept:
            return {}
        said = len(per_concept)  # the words a long description gave, required or not
        optional = [cw for cw in per_concept if not cw[0].required]
        per_concept = [cw for cw in per_concept if cw[0].required] or optional
        if per_concept is optional:
            optional = []
        per_concept.sort(key=lambda cw: len(cw[1]))
        candidates = set(per_concept[0][1])
        for _, weights in per_concept[1:]:
            candidates &= weights.keys()
        for concept, weights in optional:
            # a word that is not required ("out" of "drink out of") narrows the matches when
            # some hold it and vetoes none
            narrowed = candidates & weights.keys()
            if narrowed:
                candidates = narrowed
                per_concept.append((concept, weights))
        partial = False
        if not candidates and said >= _PARTIAL_FROM:
            # a long description ("the kids left their shoes lying in the hallway") rarely has
            # every word in one caption: a document missing one concept still matches, weaker
            counts: dict[int, int] = {}
            for _, weights in per_concept:
                for d in weights:
                    counts[d] = counts.get(d, 0) + 1
            candidates = {d for d, k in counts.items() if k == len(per_concept) - 1}
            partial = True
        for weights, rival_docs in soft:
            candidates = {d for d in candidates if d in weights or d not in rival_docs}
        n = len(per_concept) + len(soft)
        factor = PARTIAL if partial else 1.0
        return {
            d: factor
            * (sum(w.get(d, 0.0) for _, w in per_concept) + sum(w.get(d, SOFT) for w, _ in soft))
            / n
            for d in candidates
        }

    def _docs_with_all(self, lemmas: frozenset[str]) -> set[int]:
        sets = [self.postings.get(lem) for lem in lemmas]
        if not sets or any(s is None for s in sets):
            return set()
        present = sorted((s for s in sets if s is not None), key=len)
        out = set(present[0])
        for s in present[1:]:
            out &= s
        return out

    def match_events(
        self, concepts: Sequence[Concept], within: Collection[int] | Iterable[int] | None = None
    ) -> EventMatch:
        """Return the events (restricted to ``within`` when given) matching every concept."""
        docs = self.match_docs(concepts)
        scores: dict[int, float] = {}
        if within is not None:
            allowed = within if isinstance(within, Collection) else set(within)
            total = sum(len(self.events_of_doc[d]) for d in docs)
            if total > len(allowed):
                for ev in allowed:
                    doc = self.doc_of_event.get(ev)
                    if doc is not None and doc in docs:
                        scores[ev] = docs[doc]
                return EventMatch(scores)
            for doc, score in docs.items():
                for ev in self.events_of_doc[doc]:
                    if ev in allowed:
                        scores[ev] = score
            return EventMatch(scores)
        for doc, score in docs.items():
            for ev in self.events_of_doc[doc]:
                scores[ev] = score
        return EventMatch(scores)

    def events_in_order(
        self, docs: Iterable[int], *, latest_first: bool, start: int | None, end: int | None
    ) -> Iterator[int]:
        """Yield the events of ``docs`` starting within [start, end], by start time.

        A lazy merge of the docs' time-sorted event lists: the first or last occasion of an
        activity costs O(docs · log n), not a pass over every matching event.
        """
        runs: list[Iterator[tuple[int, int]]] = []
        for doc in docs:
            starts = self.starts_of_doc[doc]
            events = self.events_of_doc[doc]
            lo = 0 if start is None else bisect_left(starts, start)
            hi = len(starts) if end is None else bisect_right(starts, end)
            if lo >= hi:
                continue
            runs.append(_run(starts, events, lo, hi, latest_first))
        for _, event in heapq.merge(*runs):
            yield event

    def text_matches(self, concepts: Sequence[Concept], text: str) -> float:
        """Return the mean weight with which ``text`` (a role, a summary) matches ``concepts``."""
        words = text_lemmas(text)
        total = 0.0
        counted = 0
        for concept in concepts:
            best = max((w for lem, w in concept.alternatives if lem <= words), default=0.0)
            if concept.thing and concept.rivals & words and not concept.thing & words:
                best = 0.0  # "brews tea" is not making coffee
            elif (
                best == 0.0 and concept.rivals and not concept.thing and not concept.rivals & words
            ):
                best = SOFT
            if best == 0.0:
                if concept.required:
                    return 0.0
                continue
            total += best
            counted += 1
        return total / counted if counted else 0.0

    def idf(self, lemma: str) -> float:
        """Return log(1 + docs / (1 + docs containing ``lemma``))."""
        return log(1 + len(self.docs) / (1 + len(self.postings.get(lemma, ()))))


_ABSTRACT_NOUN_FILES = frozenset([3, 7, 9, 11, 15, 23, 24, 26, 28])
"""WordNet noun files (lexnames(5WN)) that name no act or thing: noun.Tops, noun.attribute,
noun.cognition, noun.event, noun.location, noun.quantity, noun.relation, noun.state, noun.time."""
_PERSON_NOUN_FILE = 18
"""noun.person: "wife", "owner", "flatmate" — who did something, never a thing in the scene."""
_KIN = frozenset(["mum", "mummy", "nan", "nana", "gran", "granny", "ma", "pa"])
"""Words for people whose commonest WordNet sense is another ("mum": a chrysanthemum)."""
_STATIVE_VERB_FILE = 42
"""verb.stative: being and having ("stretch", "lie"), not doing."""


def _run(
    starts: list[int], events: list[int], lo: int, hi: int, latest_first: bool
) -> Iterator[tuple[int, int]]:
    """Yield (sort key, event) of ``events[lo:hi]`` forwards, or backwards by negated start."""
    if latest_first:
        for i in range(hi - 1, lo - 1, -1):
            yield -starts[i], events[i]
    else:
        for i in range(lo, hi):
            yield starts[i], events[i]


def _known_elsewhere(
    word: str, alternatives: dict[frozenset[str], float], postings: dict[str, set[int]]
) -> bool:
    return any(all(lem in postings for lem in alt) for alt in alternatives)


@lru_cache(maxsize=4096)
def _is_modifier_word(word: str) -> bool:
    """Return whether a word reads only as an adjective or adverb ("quickly", "carefully")."""
    if word.endswith("ly") or word in STOPWORDS or word in PARTICLES:
        return True
    readings = getAllLemmas(word)
    return bool(readings) and not ({"NOUN", "VERB", "PROPN"} & readings.keys())

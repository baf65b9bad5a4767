"""Graph operations shared by the offline planner and answerer: which events and objects qualify.

A question's clause constrains events in up to five ways — a time window, rooms, activity
concepts, the objects it names (the target and landmarks such as "on the table"), and a relation
to an anchor event — and each is one set operation over indexes of the graph (§IV-A): a window
is a bisection, a room an edge lookup, a concept a posting-list union, an object its event edges.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import replace

from eggraph.graph import EventGroundingGraph, View
from eggraph.reason.offline.grounding import GraphIndex, text_lemmas
from eggraph.reason.offline.intent import MOTION, Analysis, Clause, Focus, Mention
from eggraph.reason.offline.lexicon import PARTICLES

_BEING_PARTICLES = PARTICLES - {"away", "off"}
"""Particles that keep a thing in the room named: "ended up out on the balcony"."""


def room_is_predicate(a: Analysis) -> bool:
    """Return whether the question's room is what it asks about, not a filter on events.

    "Is the mug in the kitchen?", "which objects are in the office?", "how long was the bottle
    in the kitchen?" ask about containment (spatial edges); no activity restricts them.
    """
    main = a.main
    # ("out on the balcony" is in it; "away from the lab" is not)
    motion_only = all(c.alternatives[0][0] <= MOTION | _BEING_PARTICLES for c in main.concepts)
    if not asked_rooms(a) - set().union(*(m.rooms for m in main.mentions)) or (
        not motion_only or a.anchor is not None
    ):
        # "did I use the kitchen scale?", "was the garden hose in the garage?": a room that
        # names an object is no predicate
        return False
    if (main.concepts or main.light) and (a.target is None or a.target.generic):
        return False
    if a.target is not None and not a.target.generic:
        return a.focus in (
            Focus.YESNO,
            Focus.LOCATION,
            Focus.DURATION,
            Focus.COUNT,
            Focus.OBJECT,
            Focus.TIME,
            Focus.INTERVAL,
            Focus.SINCE,
        )
    return a.focus in (Focus.OBJECT, Focus.COUNT) and a.count_of == "objects"


def needs_history(a: Analysis) -> bool:
    """Return whether the answer needs the named objects' whole histories (F^H, §V-B).

    Where an object is (it may have moved since the events asked about), what happened to it,
    and its state do; "when did I use the mug" needs only the occasions that match.
    """
    return a.focus in (Focus.LOCATION, Focus.HISTORY, Focus.STATE) or room_is_predicate(a)


def is_static(a: Analysis) -> bool:
    """Return whether the question asks only about objects as they are, no event involved.

    "How many mugs are there?", "describe the red mug", "which objects are in the office?":
    the spatial layer answers them; no event narrows them.
    """
    main = a.main
    if main.concepts or main.light or a.anchor is not None or a.time.bounded:
        return False
    if a.order is not None or a.rank is not None or a.negated:
        return False
    if a.focus is Focus.APPEARANCE:
        return a.target is not None and not a.target.generic
    if a.focus in (Focus.COUNT, Focus.OBJECT) and a.count_of == "objects":
        return not main.rooms or room_is_predicate(a)
    return False


def constraint_rooms(a: Analysis) -> set[int]:
    """Return L_Q: the rooms that restrict events (best-weighted names only)."""
    if room_is_predicate(a) or not a.main.rooms:
        return set()
    return best_rooms(a.main.rooms)


def asked_rooms(a: Analysis) -> set[int]:
    """Return the best-named rooms of the main clause other than those naming an object ("the
    garden hose"): the rooms a containment question asks about."""
    modifiers = set().union(*(m.rooms for m in a.main.mentions))
    rest = {r: w for r, w in a.main.rooms.items() if r not in modifiers}
    return best_rooms(rest or a.main.rooms)


def best_rooms(rooms: dict[int, float]) -> set[int]:
    """Return the rooms with the best match weight (an exact name beats a synonym)."""
    if not rooms:
        return set()
    top = max(rooms.values())
    return {r for r, w in rooms.items() if w >= top - 1e-9}


def best_candidates(mention: Mention) -> set[int]:
    """Return the mention's best-fitting object ids."""
    if not mention.candidates:
        return set()
    top = max(mention.candidates.values())
    return {o for o, w in mention.candidates.items() if w >= top - 1e-9}


def involves(graph: EventGroundingGraph, event: int, objects: set[int]) -> bool:
    """Return whether an event has a role edge to one of ``objects``."""
    return any(e.node in objects for e in graph.edges_of_event(event) if e.kind == "role")


def _involves_other(
    graph: EventGroundingGraph, event: int, classes: set[str], objects: set[int]
) -> bool:
    """Return whether the event involves another object of the mention's class: then a caption
    naming the class ("reads the book") is about that one (the yellow book), not the blue."""
    return any(
        e.node not in objects
        and e.node in graph.objects
        and graph.objects[e.node].object_class in classes
        for e in graph.edges_of_event(event)
    )


def mentions_word(index: GraphIndex, event: int, mention: Mention) -> bool:
    """Return whether the event's summary or roles name the mention's class (no edge needed)."""
    doc = index.doc_of_event.get(event)
    if doc is None or mention.head is None:
        return False
    return mention.head[-1] in index.docs[doc]


def clause_events(
    clause: Clause,
    view: View,
    index: GraphIndex,
    *,
    rooms: bool = True,
    window: tuple[int | None, int | None] | None = None,
    target: Mention | None = None,
) -> dict[int, float]:
    """Return event id → match score for the events of ``view`` that satisfy ``clause``.

    The target must take part in the event (an event edge); a landmark ("on the table") must
    take part or be named by the summary or a role. An empty clause matches every event.
    """
    graph = index.graph
    pool: Iterable[int] = view.events
    if window is not None and (window[0] is not None or window[1] is not None):
        lo, hi = window
        if view.is_whole_graph or len(view.events) > graph.count_starting_within(lo, hi):
            # the graph's start index finds the window's events in O(log n + k)
            kept = view.events
            pool = [e for e in graph.events_overlapping(lo, hi) if e in kept]
        else:
            pool = [
                e
                for e in pool
                if (lo is None or graph.events[e].end >= lo)
                and (hi is None or graph.events[e].start <= hi)
            ]
    if rooms and clause.rooms:
        chosen = best_rooms(clause.rooms)
        pool = [e for e in pool if graph.events[e].room in chosen]
    pool_set = set(pool)
    if clause.concepts:
        scores = activity_scores(clause, pool_set, index)
    else:
        scores = dict.fromkeys(pool_set, 1.0)
    mentions = list(clause.mentions)
    for mention in mentions:
        if mention.generic:
            continue
        objects = best_candidates(mention)
        if not objects:
            return {}
        is_target = target is not None and mention is target
        classes = {graph.objects[o].object_class for o in objects if o in graph.objects}
        scores = {
            e: s
            for e, s in scores.items()
            if involves(graph, e, objects)
            or (
                not is_target
                and mentions_word(index, e, mention)
                and not _involves_other(graph, e, classes, objects)
            )
        }
    return scores


_TRANSFER_VERBS = frozenset(
    [
        "take",
        "pull",
        "lift",
        "remove",
        "grab",
        "get",
        "fetch",
        "pick",
        "draw",
        "retrieve",
        "slide",
        "tip",
        "pour",
        "empty",
        "put",
        "place",
        "set",
        "lay",
        "drop",
        "throw",
        "insert",
        "stick",
        "stuff",
        "tuck",
        "load",
        "store",
        "stash",
        "move",
        "bring",
        "carry",
        "go",
        "end",
        "return",
    ]
)
"""Verbs that only move a thing from or to a place: "pulled out of the cabinet" is any event
in which the cabinet is the source, however the captioner worded it ("take X from cabinet")."""
_TRANSFER_MATCH = 0.9


def activity_scores(clause: Clause, pool: set[int], index: GraphIndex) -> dict[int, float]:
    """Return event id → how well the events of ``pool`` match the clause's activity: its
    concepts against summaries and roles, and for a verb that only moves things, the events in
    which the named place is the source or destination (``_transfers``)."""
    scores = index.match_events(clause.concepts, within=pool).scores
    for ev, score in _transfers(clause, pool, index).items():
        scores[ev] = max(scores.get(ev, 0.0), score)
    return scores


def _transfers(clause: Clause, pool: set[int], index: GraphIndex) -> dict[int, float]:
    """Return the events of ``pool`` in which a place the clause names after a source or
    destination preposition ("out of the cabinet", "into the bin") has that role — by its
    role label or by the caption's wording — when the clause's verb only moves things."""
    if not all(c.alternatives[0][0] <= _TRANSFER_VERBS | PARTICLES for c in clause.concepts):
        return {}
    graph = index.graph
    found: dict[int, float] = {}
    for mention in clause.mentions:
        direction = "from" if mention.preposition in ("from", "out", "off") else mention.preposition
        role_words = ROLE_OF_PREPOSITION.get(direction or "")
        if not mention.spatial or role_words is None:
            continue
        places = best_candidates(mention)
        for oid in places:
            for ev in graph.events_of(oid):
                if ev not in pool:
                    continue
                labelled = any(
                    edge.node == oid and bool(edge.role) and role_says(edge.role, role_words)
                    for edge in graph.edges_of_event(ev)
                )
                if labelled or index.object_words(oid) & _after_preposition(
                    graph.events[ev].summary, direction or "", frozenset()
                ):
                    found[ev] = _TRANSFER_MATCH
    return found


def anchor_events(a: Analysis, view: View, index: GraphIndex, *, second: bool = False) -> set[int]:
    """Return the events of ``view`` that the anchor clause ("after I made coffee") names, or,
    with ``second``, the closing clause of "between <anchor> and <second>"."""
    clause = a.anchor2 if second else a.anchor
    if clause is None:
        return set()
    time = a.anchor_time or a.time
    window = None
    if time.start is not None or time.end is not None:
        window = (time.start, time.end)
    elif time.point is not None:
        window = (time.point - index.longest_event, time.point + index.longest_event)
    found = clause_events(clause, view, index, window=window)
    if not found and clause.mentions and process_only(clause):
        # "while making the dough", "during the tank clean": steps never say "make"; the
        # occasion is the events of the thing being made or cleaned
        found = clause_events(replace(clause, concepts=[]), view, index, window=window)
    return set(found) if (clause.concepts or clause.mentions or clause.rooms) else set()


_PROCESS_VERBS = frozenset(
    [
        "make",
        "build",
        "work",
        "clean",
        "prepare",
        "fix",
        "repair",
        "assemble",
        "do",
        "cook",
        "bake",
        "change",
        "set",
        "finish",
        "job",
        "task",
    ]
)
"""Verbs (and nouns) of a process over an object, which action steps spell out step by step
("make the dough" is weighing, mixing, kneading it)."""


def process_only(clause: Clause) -> bool:
    """Return whether the clause's activity words only say a process went on over its objects."""
    return bool(clause.concepts) and all(
        c.alternatives[0][0] <= _PROCESS_VERBS | PARTICLES for c in clause.concepts
    )


def all_anchor_events(a: Analysis, view: View, index: GraphIndex) -> set[int]:
    """Return the events of both anchor clauses ("between X and Y" has two; others one)."""
    return anchor_events(a, view, index) | anchor_events(a, view, index, second=True)


_PLACEMENT = frozenset(
    [
        "put",
        "place",
        "leave",
        "set",
        "drop",
        "lay",
        "take",
        "pick",
        "pull",
        "lift",
        "slide",
        "tip",
        "tuck",
        "insert",
        "stash",
        "retrieve",
        "grab",
        "move",
        "carry",
        "bring",
        "remove",
        "fetch",
        "throw",
        "store",
        "hide",
        "drink",
        "eat",
        "read",
        "open",
        "close",
        "fill",
        "empty",
        "wash",
        "clean",
    ]
)
"""Activities that single out one object of the event: the thing put down, taken, drunk from."""


ROLE_OF_PREPOSITION: dict[str, frozenset[str]] = {
    "with": frozenset(["with", "instrument", "tool", "using", "use", "utensil", "by"]),
    "using": frozenset(["with", "instrument", "tool", "using", "use", "utensil", "by"]),
    "from": frozenset(["from", "source", "out"]),
    "into": frozenset(["into", "in", "destination", "target", "container", "receive", "to"]),
    "in": frozenset(["into", "in", "destination", "target", "container", "receive", "inside"]),
    "to": frozenset(["to", "destination", "target", "into", "onto", "recipient"]),
    "onto": frozenset(["onto", "on", "surface", "destination", "target", "to"]),
    "on": frozenset(["on", "onto", "surface", "destination", "support"]),
}
"""The role words an annotation gives the object of a stranded preposition: "what did I cut
the onion with?" asks for the object whose role is "with" or "instrument" (action-step
annotations), "what did it come from?" for the "source"."""


_SUMMARY_PREPOSITIONS: dict[str, tuple[str, ...]] = {
    "with": ("with", "using"),
    "using": ("with", "using"),
    "from": ("from", "out of", "off"),
    "into": ("into", "in", "inside"),
    "in": ("in", "into", "inside"),
    "to": ("to", "into", "onto"),
    "onto": ("onto", "on"),
    "on": ("on", "onto"),
}
"""How a caption says the preposition a question strands: "fried eggs in the black pan"."""
_PATIENT_ROLES = frozenset(["dobj", "obj", "object", "patient", "theme", "direct object"])
"""Role labels of the thing acted on, as action-step annotations give them ("dobj")."""
_PHRASE_WORDS = 6
"""Words after a caption's preposition that may name its object ("with what looks like a blue
spray bottle")."""


def _after_preposition(summary: str, preposition: str, activity: frozenset[str]) -> frozenset[str]:
    """Return the lemmas of the few words after the caption's way of saying ``preposition``
    — the first one after the activity's words when the caption holds them ("boils water in
    the kettle and makes tea in the mug": the kettle): where its object is named when the
    annotation gives no role."""
    words = summary.lower().replace(",", " ").replace(".", " ").split()
    start = next((k for k, w in enumerate(words) if text_lemmas(w) & activity), None)
    found: list[tuple[int, frozenset[str]]] = []
    for form in _SUMMARY_PREPOSITIONS.get(preposition, (preposition,)):
        parts = form.split()
        for k in range(len(words) - len(parts) + 1):
            if words[k : k + len(parts)] == parts:
                after = words[k + len(parts) : k + len(parts) + _PHRASE_WORDS]
                found.append((k, text_lemmas(" ".join(after))))
    if start is not None:
        later = sorted(f for f in found if f[0] > start)
        if later:
            return later[0][1]
    return frozenset().union(*(lemmas for _, lemmas in found))


def role_says(role: str, words: frozenset[str]) -> bool:
    """Return whether an event edge's role d^i_T gives one of ``words`` ("from", "source").

    A short role is a label ("into", "dobj", "instrument"); in a longer one ("used to heat
    water", "put in the sink") a bare preposition may be grammar, not the role: there only the
    role nouns and "into"/"onto"/"from" count.
    """
    said = set(role.lower().split())
    said |= text_lemmas(role)
    if len(role.split()) > 2:
        said -= _GRAMMAR_WORDS
    return bool(words & said)


_GRAMMAR_WORDS = frozenset(["to", "in", "on", "with", "by", "out", "using", "use", "inside"])


def role_objects(
    index: GraphIndex,
    events: Iterable[int],
    clause: Clause,
    exclude: set[int],
    *,
    by_role: bool = False,
    preposition: str | None = None,
    places: dict[int, str] | None = None,
) -> dict[int, list[int]]:
    """Return object id → events, for objects in ``events`` whose role fits the clause's activity.

    For activities that single out an object (putting, taking, moving, §III's role d^i_T),
    and for any activity when ``by_role``: "what did I leave on the table?" wants the thing
    left, not the table or the other objects of the event. When no role description fits, or
    the activity involves every object alike ("make coffee" uses the mug and the machine),
    every involved object counts. A stranded preposition picks the objects whose role says it
    ("with", "instrument"), else those the caption names right after it ("fried the eggs in
    the black pan": the pan), as a captioner that gives no roles still says.
    """
    graph = index.graph
    singles_out = by_role or any(
        concept.alternatives[0][0] & _PLACEMENT for concept in clause.concepts
    )
    role_words = ROLE_OF_PREPOSITION.get(preposition or "", frozenset())
    activity = frozenset().union(*(c.alternatives[0][0] for c in clause.concepts))
    fitting: dict[int, list[int]] = {}
    anyrole: dict[int, list[int]] = {}
    by_preposition: dict[int, list[int]] = {}
    by_place: dict[int, list[int]] = {}
    by_summary: dict[int, list[int]] = {}
    by_patient: dict[int, list[int]] = {}
    for ev in events:
        after = (
            _after_preposition(graph.events[ev].summary, preposition or "", activity)
            if role_words
            else None
        )
        # "what went into the pot?": in an event where the pot's role is the preposition's
        # ("into", "destination"), the other objects are what went there
        placed = any(
            edge.node in (places or {})
            and edge.role
            and role_says(
                edge.role, ROLE_OF_PREPOSITION.get((places or {})[edge.node], frozenset())
            )
            for edge in graph.edges_of_event(ev)
        )
        for edge in graph.edges_of_event(ev):
            if edge.kind != "role" or edge.node in exclude or edge.node not in graph.objects:
                continue
            anyrole.setdefault(edge.node, []).append(ev)
            if placed:
                by_place.setdefault(edge.node, []).append(ev)
            if role_words and edge.role and role_says(edge.role, role_words):
                by_preposition.setdefault(edge.node, []).append(ev)
            if after and index.object_words(edge.node) & after:
                by_summary.setdefault(edge.node, []).append(ev)
            if singles_out and edge.role and index.text_matches(clause.concepts, edge.role) > 0:
                fitting.setdefault(edge.node, []).append(ev)
            if singles_out and edge.role and edge.role.strip().lower() in _PATIENT_ROLES:
                by_patient.setdefault(edge.node, []).append(ev)
    return by_preposition or by_summary or fitting or by_patient or by_place or anyrole

"""The levels above the events (``eggraph.graph.levels``) on small simulated worlds."""

from __future__ import annotations

import itertools
import json
import random
from datetime import date
from pathlib import Path

import pytest

from eggraph import load, save
from eggraph.clock import NS_PER_S, to_datetime
from eggraph.errors import GraphError
from eggraph.graph import EventGroundingGraph, Levels, levels_of
from eggraph.graph.levels import PARTS, activity_key, activity_phrase, compose_summary
from eggraph.prune import TimeWindow, time_prune
from tests.sim_days import simulated_days


@pytest.fixture(scope="module")
def week(tmp_path_factory: pytest.TempPathFactory) -> EventGroundingGraph:
    """Seven simulated days (seed 5)."""
    return simulated_days(tmp_path_factory.mktemp("sim") / "week", seed=5, days=7)


def _copy_events(source: EventGroundingGraph, order: list[int]) -> EventGroundingGraph:
    """Return a graph with ``source``'s rooms and objects, its events added one by one in
    ``order``, with the levels attached before the first and read after each."""
    graph = EventGroundingGraph(source.timezone)
    for room in source.rooms.values():
        graph.add_room(room.name, room.position, id=room.id)
    for obj in source.objects.values():
        graph.add_object(obj.name, obj.object_class, obj.caption, id=obj.id)
    levels = levels_of(graph)
    for event_id in order:
        event = source.events[event_id]
        roles = {e.node: e.role for e in source.edges_of_event(event_id) if e.kind == "role"}
        graph.add_event(
            event.start, event.end, event.summary, room=event.room, roles=roles, id=event_id
        )
        levels.current()
    return graph


def _shape(levels: Levels) -> tuple[object, ...]:
    levels.current()
    episodes = [(e.start, e.end, tuple(e.events), sorted(e.objects)) for e in levels.episodes]
    periods = [
        (p.label, p.totals.total.count, p.totals.total.time_ns, levels.summary(p.totals))
        for p in levels.periods_within(None, None)
    ]
    days = [(d.label, levels.summary(d.totals)) for d in levels.days()]
    links = {o: levels.timeline(o) for o in levels.graph.objects}
    return episodes, periods, days, links


def test_folding_events_one_at_a_time_gives_the_levels_derived_from_scratch(
    week: EventGroundingGraph,
) -> None:
    batch = _shape(Levels(week))
    in_order = _copy_events(week, week.events_in_order())
    assert _shape(levels_of(in_order)) == batch
    shuffled = week.events_in_order()
    random.Random(3).shuffle(shuffled)
    assert _shape(levels_of(_copy_events(week, shuffled))) == batch


def test_episodes_are_contiguous_runs_linked_by_an_object_or_room_within_the_gap(
    week: EventGroundingGraph,
) -> None:
    levels = levels_of(week)
    order = [i for episode in levels.episodes for i in episode.events]
    assert order == week.events_in_order()
    assert any(len(e.events) > 1 for e in levels.episodes)
    for episode in levels.episodes:
        seen_objects: set[int] = set()
        seen_rooms: set[int] = set()
        end = None
        for event_id in episode.events:
            event = week.events[event_id]
            objects = set(week.objects_of_event(event_id))
            if end is not None:
                assert event.start - end <= levels.gap_ns
                assert objects & seen_objects or event.room in seen_rooms
            seen_objects |= objects
            seen_rooms.add(event.room) if event.room is not None else None
            end = event.end if end is None else max(end, event.end)
    for before, after in zip(levels.episodes, levels.episodes[1:], strict=False):
        first = week.events[after.events[0]]
        linked = set(week.objects_of_event(first.id)) & before.objects or first.room in before.rooms
        assert first.start - before.end > levels.gap_ns or not linked


def test_periods_count_each_event_once_in_the_local_part_of_day_it_starts_in(
    week: EventGroundingGraph,
) -> None:
    levels = levels_of(week)
    parts = levels.periods_within(None, None)
    assert sum(p.totals.total.count for p in parts) == len(week.events)
    assert sum(d.totals.total.count for d in levels.days()) == len(week.events)
    for event in week.events.values():
        local = to_datetime(event.start, week.timezone)
        name = next(n for n, lo, hi in PARTS if lo <= local.hour < hi)
        part = levels.period(local.date(), name)
        assert part.start <= event.start < part.end and part.totals.total.count
    with pytest.raises(GraphError):
        levels.period(date(2025, 1, 1), "teatime")
    day = levels.days()[0]
    assert sum(t.count for t in day.totals.activities.values()) == day.totals.total.count
    assert day.totals.total.time_ns == sum(
        week.events[i].duration_ns
        for i in week.events
        if to_datetime(week.events[i].start, week.timezone).date() == day.day
    )


@pytest.mark.parametrize(("begin_h", "end_h"), [(9, 96), (0, 200), (13.5, 14.2), (30, 1000)])
def test_totals_over_a_window_count_the_events_of_time_pruning(
    week: EventGroundingGraph, begin_h: float, end_h: float
) -> None:
    levels = levels_of(week)
    span = week.time_span()
    assert span is not None
    start = span[0] + int(begin_h * 3600 * NS_PER_S)
    end = span[0] + int(end_h * 3600 * NS_PER_S)
    totals = levels.totals(start, end)
    assert totals.total.count == len(time_prune(week.view(), TimeWindow(start, end)).events)
    inside = [i for i, e in week.events.items() if start <= e.start and e.end <= end]
    assert totals.total.count == len(inside)
    direct = levels.aggregate(inside)
    assert totals.activities.keys() == direct.activities.keys()
    for key, tally in direct.activities.items():
        got = totals.activities[key]
        assert (got.count, got.time_ns, got.first_event) == (
            tally.count,
            tally.time_ns,
            tally.first_event,
        )


def test_links_follow_each_objects_events_in_time_order(week: EventGroundingGraph) -> None:
    levels = levels_of(week)
    mug = next(o for o in week.objects.values() if o.object_class == "mug")
    timeline = levels.timeline(mug.id)
    assert timeline == sorted(week.events_of(mug.id), key=lambda i: (week.events[i].start, i))
    assert levels.previous_event(mug.id, timeline[0]) is None
    assert levels.next_event(mug.id, timeline[-1]) is None
    for a, b in itertools.pairwise(timeline):
        assert levels.next_event(mug.id, a) == b and levels.previous_event(mug.id, b) == a
        assert levels.links(a)[mug.id][1] == b


def test_summaries_count_activities_in_past_tense() -> None:
    assert activity_phrase("Someone opens the laptop on the desk and types for a while.") == (
        "opened the laptop on the desk and typed"
    )
    assert activity_phrase("At the sink, someone washes the red mug under the faucet.") == (
        "washed the red mug under the faucet"
    )
    graph = EventGroundingGraph("Europe/Helsinki")
    room = graph.add_room("kitchen").id
    mug = graph.add_object("red_mug_0", "mug").id
    machine = graph.add_object("coffee_machine_0", "coffee_machine").id
    laptop = graph.add_object("laptop_0", "laptop").id
    sink = graph.add_object("sink_0", "sink").id
    t0 = 1_750_000_000 * NS_PER_S
    events: list[int] = []
    for i, (caption, roles) in enumerate(
        [
            ("The person makes coffee with the red mug at the machine.", (mug, machine)),
            ("The user works at the laptop.", (laptop,)),
            ("Someone brews coffee into the red mug with the machine.", (machine, mug)),
            ("The person washes the red mug in the sink.", (mug, sink)),
        ]
    ):
        events.append(
            graph.add_event(
                t0 + i * 600 * NS_PER_S,
                t0 + (i * 600 + 60) * NS_PER_S,
                caption,
                room=room,
                roles=dict.fromkeys(roles, "used"),
            ).id
        )
    levels = levels_of(graph)
    assert activity_key(graph, graph.events[events[0]]) == "coffee_machine+mug"
    text = compose_summary(graph, levels.totals(None, None))
    assert text == (
        "made coffee with the red mug (twice), worked at the laptop and washed the red mug in the sink"
    )
    day = to_datetime(t0, graph.timezone).date()
    assert isinstance(day, date) and levels.period(day).totals.total.count == 4
    assert len(levels.episodes) == 1
    assert levels.episode_summary(levels.episodes[0]) == text


def test_levels_of_a_graph_without_events_are_empty(tmp_path: Path) -> None:
    levels = levels_of(EventGroundingGraph())
    assert levels.episodes == [] and levels.days() == []
    assert compose_summary(levels.graph, levels.totals(None, None)) == "nothing was observed"


def test_native_files_carry_the_levels_and_old_files_derive_them(
    week: EventGroundingGraph, tmp_path: Path
) -> None:
    path = tmp_path / "week.json"
    save(week, path)
    doc = json.loads(path.read_text())
    assert doc["version"] == 2
    stored = doc["levels"]
    levels = levels_of(week)
    assert stored["episodes"]["events"] == [len(e.events) for e in levels.episodes]
    assert sum(stored["episodes"]["events"]) == len(week.events)
    assert stored["periods"]["summary"][-1] == levels.summary(levels.days()[-1].totals)
    again = load(path)
    assert _shape(levels_of(again)) == _shape(levels)
    del doc["levels"]
    doc["version"] = 1
    old = tmp_path / "v1.json"
    old.write_text(json.dumps(doc))
    assert _shape(levels_of(load(old))) == _shape(levels)


def test_the_reference_export_carries_the_levels_as_a_key_the_reader_ignores(
    week: EventGroundingGraph, tmp_path: Path
) -> None:
    path = tmp_path / "week.ref.json"
    save(week, path, format="reference")
    doc = json.loads(path.read_text())
    assert set(doc) == {"nodes", "edges", "levels"}
    first_day = doc["levels"]["periods"]["start"][0]
    assert isinstance(first_day, str) and len(first_day) == len("2025-07-21 05:00:00")
    again = load(path, timezone=week.timezone)
    assert len(again.events) == len(week.events)
    assert "levels" not in again.attributes

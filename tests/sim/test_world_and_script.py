"""The world is consistent and the scripted history obeys its own rules (habits, slots, truth)."""

from __future__ import annotations

import re
from collections import Counter

import pytest

from eggraph.errors import EggError
from eggraph.sim.script import ScriptOptions, run_script
from eggraph.sim.world import build_world, slot_position


def test_world_names_are_unique_readable_and_objects_sit_in_distinct_slots() -> None:
    world = build_world(5, rooms=5, objects=18)
    assert list(world.rooms) == ["coffee_room", "office", "meeting_room", "storage", "corridor"]
    assert all(re.fullmatch(r"[a-z]+(_[a-z]+)*_\d+", name) for name in world.objects)
    portable = [o for o in world.objects.values() if o.portable]
    assert len(portable) == 18
    assert {"coffee_machine", "faucet", "table", "desk", "plant"} <= {
        o.object_class for o in world.objects.values()
    }
    places = [world.initial[o.name] for o in portable if world.initial[o.name] is not None]
    assert len(places) == len(set(places))
    for obj in portable:
        place = world.initial[obj.name]
        if place is None:
            continue
        support = world.supports[place[0]]
        x, y, z = slot_position(world, obj, *place)
        x0, y0, x1, y1 = support.rect
        assert x0 <= x <= x1 and y0 <= y <= y1
        assert z - obj.drop == pytest.approx(support.top)
        assert world.rooms[support.room].contains(x, y)


def test_more_rooms_and_objects_scale_the_world() -> None:
    world = build_world(1, rooms=9, objects=60)
    assert len(world.rooms) == 9 and "office_2" in world.rooms
    assert sum(o.portable for o in world.objects.values()) == 60
    looks = Counter(
        (o.object_class, o.colour, o.material, o.pattern)
        for o in world.objects.values()
        if o.portable
    )
    assert max(looks.values()) == 1
    with pytest.raises(EggError):
        build_world(1, rooms=1)


def test_history_is_consistent_with_the_activities() -> None:
    world = build_world(8)
    log = run_script(world, 8, ScriptOptions(days=4))
    assert 30 <= len(log.activities) <= 4 * 19
    starts = [a.start for a in log.activities]
    assert starts == sorted(starts)
    assert all(a.end <= b.start for a, b in zip(log.activities, log.activities[1:], strict=False))
    for activity in log.activities:
        assert 1 <= len(activity.involved) <= 5
        for inv in activity.involved:
            placement = log.objects[inv.name].at(activity.end)
            assert (placement.room, placement.support, placement.state) == (
                inv.after.room,
                inv.after.support,
                inv.after.state,
            )
            if inv.after.room is not None:
                assert placement.position == inv.last_position
    for obj in log.objects.values():
        times = [p.time for p in obj.history]
        assert times == sorted(times)


def test_habits_make_some_objects_used_often_and_some_never() -> None:
    world = build_world(2)
    log = run_script(world, 2, ScriptOptions(days=10))
    uses = Counter(inv.name for a in log.activities for inv in a.involved)
    never = [o.name for o in world.objects.values() if o.portable and o.appeal == 0]
    assert never and all(uses[n] == 0 for n in never)
    vessels = Counter(
        inv.name
        for a in log.activities
        if a.kind == "make_coffee"
        for inv in a.involved
        if inv.role == "vessel"
    )
    favourite, count = vessels.most_common(1)[0]
    assert favourite == "red_mug_0" and count >= 2 * min(vessels.values())
    kinds = Counter(a.kind for a in log.activities)
    assert {"make_coffee", "drink_coffee", "wash_mug", "work_on_laptop", "eat_lunch"} <= set(kinds)
    lunches = [a for a in log.activities if a.kind == "eat_lunch"]
    assert len({a.day for a in lunches}) == len(lunches)


def test_observation_fraction_and_fixed_activity_counts() -> None:
    world = build_world(3)
    always = run_script(
        world, 3, ScriptOptions(days=2, activities_per_day=25, observe_fraction=1.0)
    )
    assert len(always.activities) == 50 and all(a.observed for a in always.activities)
    never = run_script(build_world(3), 3, ScriptOptions(days=2, observe_fraction=0.0))
    assert not any(a.observed for a in never.activities)
    some = run_script(build_world(3), 3, ScriptOptions(days=6))
    share = sum(a.observed for a in some.activities) / len(some.activities)
    assert 0.4 < share < 0.85
    with pytest.raises(EggError):
        run_script(build_world(3), 3, ScriptOptions(days=0))

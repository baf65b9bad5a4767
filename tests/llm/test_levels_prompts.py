"""The LLM reasoner over the levels: stage 2 and answer prompts of a G^(1) too large to list."""

from __future__ import annotations

import re

import pytest

from eggraph.graph import EventGroundingGraph, levels_of
from eggraph.prune import TimeWindow, activity_prune, stage1_prune
from eggraph.reason.base import Modality
from eggraph.reason.llm.client import LLMClient
from eggraph.reason.llm.config import LLMConfig
from eggraph.reason.llm.prompts import candidate_lines, stage1_totals
from eggraph.reason.llm.reasoner import LLMAnswerer, LLMPlanner
from eggraph.reason.memory import Memory
from tests.llm.fake_server import FakeChatServer, by_schema
from tests.sim_days import simulated_days


@pytest.fixture(scope="module")
def week(tmp_path_factory: pytest.TempPathFactory) -> EventGroundingGraph:
    """Seven simulated days (seed 5)."""
    return simulated_days(tmp_path_factory.mktemp("sim") / "week", seed=5, days=7)


def _client(server: FakeChatServer) -> LLMClient:
    return LLMClient(LLMConfig(model="fake-model", base_url=server.base_url, retries=0))


def _user(body: dict) -> str:
    return next(m["content"] for m in body["messages"] if m["role"] == "user")


def test_a_large_stage1_graph_is_listed_as_activities_and_selecting_one_selects_its_events(
    week: EventGroundingGraph,
) -> None:
    view = week.view()
    listed = candidate_lines(view, list_events=10)
    assert "EVENTS: id start summary" not in listed.text
    assert "ACTIVITIES:" in listed.text and "LATEST EPISODES:" in listed.text
    counts = {int(n) for n in re.findall(r"^a\d+ (\d+) ", listed.text, flags=re.M)}
    assert max(counts) == max(
        t.count for t in levels_of(week).totals(None, None).activities.values()
    )
    assert candidate_lines(view, list_events=10, totals=stage1_totals(week, None)) == listed
    episode = levels_of(week).episodes[-1]
    script = {
        "stage1": {"reasoning": "all", "time_window": None, "rooms": None},
        "stage2": {
            "reasoning": "the most frequent activity",
            "objects": [],
            "events": [],
            "activities": [0, 999],
            "episodes": [episode.id, 10**6],
        },
    }
    with FakeChatServer([by_schema(script)] * 2) as server:
        planner = LLMPlanner(_client(server), list_events=10)
        window, rooms = planner.stage1("How often did I do it?", week, week.last_observation() or 0)
        g1 = stage1_prune(week, window, rooms)
        objects, events = planner.stage2("How often did I do it?", week, g1, 0)
        prompt = _user(server.requests[-1].body)
    assert objects == frozenset()
    assert re.search(r"^a0 ", prompt, flags=re.M)
    assert events == activity_prune(g1, [listed.activities[0]]).events | set(episode.events)


def test_a_small_stage1_graph_is_still_listed_event_by_event(week: EventGroundingGraph) -> None:
    first = min(week.events.values(), key=lambda e: e.start)
    g1 = stage1_prune(week, TimeWindow(first.start, first.start + 3 * 3600 * 10**9), None)
    listed = candidate_lines(g1, list_events=60)
    assert "EVENTS: id start summary" in listed.text and not listed.activities


def test_a_large_answer_graph_is_written_as_its_aggregates_and_a_few_events(
    week: EventGroundingGraph,
) -> None:
    mug = next(o for o in week.objects.values() if o.object_class == "mug")
    coffee = set(week.events_of(mug.id))
    script = {
        "answer_text": {
            "explanation": "the totals",
            "answer": "unknown",
            "evidence": [],
            "confidence": 0.0,
        }
    }
    view = week.view().with_nodes(week.view().spatial, coffee)
    with FakeChatServer([by_schema(script)]) as server:
        LLMAnswerer(_client(server), list_events=5).answer(
            "How often did I use the mug?", Modality.TEXT, view, week.last_observation() or 0
        )
        prompt = _user(server.requests[-1].body)
    assert f"TOTALS: {len(coffee)} events" in prompt
    tally = levels_of(week).aggregate(coffee).objects[mug.id]
    assert re.search(rf"^{mug.id} {mug.name} \[mug\] .* {tally.count}x ", prompt, flags=re.M)
    listed = re.findall(r"^(\d+) \d{4}-\d\d-\d\d \d\d:\d\d:\d\d\.\.", prompt, flags=re.M)
    assert 0 < len(listed) <= 14 and {int(i) for i in listed} <= coffee
    first = min(coffee, key=lambda ev: (week.events[ev].start, ev))
    assert first in {int(i) for i in listed}  # each activity's first occasion is shown


def test_the_offline_reasoner_summarizes_a_day(week: EventGroundingGraph) -> None:
    day = levels_of(week).days()[2]
    memory = Memory(week)
    answer = memory.ask("What did I do yesterday?", now=day.end + 3600 * 10**9)
    assert answer.modality is Modality.TEXT and answer.confidence > 0
    assert answer.value.lower() == levels_of(week).summary(day.totals).lower()
    assert set(answer.evidence) == {
        ev for ev, e in week.events.items() if day.start <= e.start and e.end < day.end
    }
    few = memory.ask("What did I do between 03:00 and 03:01 yesterday?", now=day.end + 3600 * 10**9)
    assert few.value != answer.value

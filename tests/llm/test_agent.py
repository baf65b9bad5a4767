"""The tool-calling agent: tool specs and results on the wire, the step limit, the tools."""

from __future__ import annotations

import json

from eggraph.prune import TimeWindow, location_prune, time_prune
from eggraph.reason.base import Modality
from eggraph.reason.llm.agent import AgentAnswerer, GraphTools
from eggraph.reason.llm.client import LLMClient
from eggraph.reason.llm.config import LLMConfig
from tests.llm.fake_server import (
    FakeChatServer,
    Responder,
    Step,
    by_schema,
    error,
    reply,
    reply_json,
)
from tests.llm.scene import at, coffee_scene

NOW = at("2025-07-29 12:00:00")
TOOLS = {
    "select_time",
    "select_rooms",
    "select_objects",
    "select_events",
    "expand_history",
    "show_view",
    "reset_view",
    "search_objects",
    "search_events",
    "object_history",
    "where_was",
}
FINAL = {
    "explanation": "event 204 moved it",
    "answer": "coffee room",
    "evidence": [4, 204],
    "confidence": 0.8,
}


def make_client(server: FakeChatServer) -> LLMClient:
    return LLMClient(LLMConfig(model="fake-model", base_url=server.base_url, retries=0))


def test_agent_calls_tools_sends_results_back_and_then_asks_for_the_schema() -> None:
    graph = coffee_scene()
    script = [
        reply(
            None,
            tool_calls=[
                ("search_objects", {"query": "phone"}),
                ("where_was", {"object": "phone_0", "time": "2025-07-29 11:00:00"}),
            ],
        ),
        reply(None, tool_calls=[("select_time", {"start": "2025-07-29 00:00:00", "end": None})]),
        reply("The phone went to the coffee room with event 204."),
        reply_json(FINAL),
    ]
    with FakeChatServer(script) as server:
        agent = AgentAnswerer(make_client(server))
        answer = agent.answer("Where is my phone?", Modality.TEXT, graph.view(), NOW)
    first, second, third, last = server.bodies()
    assert {t["function"]["name"] for t in first["tools"]} == TOOLS
    assert all(t["function"]["strict"] for t in first["tools"])
    assert first["tool_choice"] == "auto"
    assert 'Rooms: 100 "coffee room", 101 office.' in first["messages"][1]["content"]
    # each tool result answers its call id
    calls = second["messages"][2]["tool_calls"]
    results = second["messages"][3:5]
    assert [r["tool_call_id"] for r in results] == [c["id"] for c in calls]
    assert results[0]["content"].startswith(
        'object 4 phone_0 [phone] "A smartphone in a green case."'
    )
    assert 'room "coffee room"' in results[1]["content"]
    assert "last event before: event 204" in results[1]["content"]
    assert third["messages"][-1]["content"].startswith("working view: 2 rooms, 5 objects, 2 events")
    # the final request: the schema, no tools, the whole exploration as context
    assert "tools" not in last
    assert last["response_format"]["json_schema"]["name"] == "answer_text"
    assert last["messages"][-2]["content"] == "The phone went to the coffee room with event 204."
    assert answer.value == "coffee room"
    assert answer.evidence == (4, 204)
    assert answer.usage["calls"] == 4
    assert [name for name, _, _ in agent.trace] == ["search_objects", "where_was", "select_time"]


def test_agent_stops_at_the_step_limit() -> None:
    graph = coffee_scene()
    loop = reply(None, tool_calls=[("show_view", {})])
    with FakeChatServer([loop, loop, reply_json(FINAL)]) as server:
        AgentAnswerer(make_client(server), max_steps=2).answer(
            "q", Modality.TEXT, graph.view(), NOW
        )
    last = server.bodies()[-1]
    assert len(server.bodies()) == 3
    assert any(
        "step limit" in m.get("content", "") for m in last["messages"] if m["role"] == "user"
    )


def test_bad_tool_calls_come_back_as_errors_the_model_can_fix() -> None:
    tools = GraphTools(coffee_scene(), coffee_scene().view())
    assert tools.run("fly", "{}").startswith("error: no tool 'fly'")
    assert tools.run("where_was", '{"object": "phone_0"}').startswith("error: bad arguments")
    assert tools.run("where_was", "{not json").startswith("error: bad arguments")
    assert "no object named 'golden_mug'" in tools.run(
        "where_was", json.dumps({"object": "golden_mug", "time": "2025-07-29 11:00:00"})
    )


def test_a_server_without_tools_gets_the_plain_answerer() -> None:
    graph = coffee_scene()
    script: list[Step | Responder] = [
        error(400, "tools are not supported by this model"),
        by_schema({"answer_text": FINAL}),
    ]
    with FakeChatServer(script) as server:
        answer = AgentAnswerer(make_client(server)).answer("q", Modality.TEXT, graph.view(), NOW)
    assert answer.value == "coffee room"
    assert "<graph>" in server.bodies()[1]["messages"][1]["content"]


def test_pruning_tools_are_the_papers_operators() -> None:
    graph = coffee_scene()
    tools = GraphTools(graph, graph.view())
    tools.run(
        "select_time", json.dumps({"start": "2025-07-28 00:00:00", "end": "2025-07-28 23:59:59"})
    )
    tools.run("select_rooms", json.dumps({"rooms": [101]}))
    window = TimeWindow(at("2025-07-28 00:00:00"), at("2025-07-28 23:59:59"))
    assert tools.view == location_prune(time_prune(graph.view(), window), [101])
    tools.run("reset_view", "{}")
    assert tools.view == graph.view()


def test_history_and_search_tools_read_the_graph() -> None:
    graph = coffee_scene()
    tools = GraphTools(graph, graph.view())
    history = tools.run("object_history", '{"object": "1"}').splitlines()
    assert history[0].startswith("object 1 red_mug_0")
    events = [line.split()[1] for line in history if line.startswith("event ")]
    assert events == ["200", "201", "204"]
    assert (
        'role "drunk from"'
        in history[history.index(next(ln for ln in history if ln.startswith("event 201")))]
    )
    found = tools.run(
        "search_events",
        json.dumps({"query": "make coffee", "start": None, "end": None, "room": 100}),
    ).splitlines()
    assert [line.split()[1] for line in found] == ["200", "203", "204"]
    assert "no object matches" in tools.run("search_objects", '{"query": "giraffe"}')

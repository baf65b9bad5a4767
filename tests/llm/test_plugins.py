"""Selection by name: ``llm``/``agent`` reasoners, the ``llm`` judge and ``vlm`` captioners."""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any

import pytest

from eggraph.eval import metrics
from eggraph.perception import captioning
from eggraph.reason import memory, registry
from eggraph.reason.base import Modality
from eggraph.reason.llm import (
    AgentAnswerer,
    LLMAnswerer,
    LLMJudge,
    LLMPlanner,
    LLMSettings,
    VLMEventCaptioner,
    VLMObjectCaptioner,
    register,
)
from tests.llm.fake_server import FakeChatServer, by_schema, reply
from tests.llm.scene import coffee_scene


@pytest.fixture(autouse=True)
def _restore_registries() -> Iterator[None]:
    """Leave the process-wide registries as other tests expect them."""
    tables: list[dict[str, Any]] = [
        registry.REASONERS,
        metrics.JUDGES,
        captioning._REGISTRY,
    ]
    saved = [dict(t) for t in tables]
    yield
    for table, before in zip(tables, saved, strict=True):
        table.clear()
        table.update(before)


def test_memory_asks_through_the_llm_reasoner() -> None:
    graph = coffee_scene()
    script = {
        "stage1": {"reasoning": "now", "time_window": None, "rooms": None},
        "stage2": {"reasoning": "the phone", "objects": [4], "events": []},
        "answer_text": {
            "explanation": "event 204 took phone 4 to the coffee room",
            "answer": "In the coffee room.",
            "evidence": [4, 204],
            "confidence": 0.8,
        },
    }
    with FakeChatServer([by_schema(script)] * 3) as server:
        register(LLMSettings(base_url=server.base_url, model="fake-model", no_cache=True))
        mind = memory.Memory(graph, reasoner="llm")
        answer = mind.ask("Where is my phone?", Modality.TEXT)
    assert isinstance(mind.planner, LLMPlanner)
    assert isinstance(mind.answerer, LLMAnswerer)
    assert answer.value == "In the coffee room."
    assert answer.usage["calls"] == 3
    assert all(b["model"] == "fake-model" for b in server.bodies())


def test_memory_falls_back_to_the_offline_reasoner_when_the_model_talks_nonsense() -> None:
    graph = coffee_scene()
    with FakeChatServer([reply("no idea")] * 6) as server:
        register(LLMSettings(base_url=server.base_url, no_cache=True))
        answer = memory.Memory(graph, reasoner="llm").ask("Where is my phone?", Modality.TEXT)
    assert answer.value == memory.Memory(graph).ask("Where is my phone?", Modality.TEXT).value
    assert answer.usage["fallbacks"] == 3


def test_every_registry_gets_its_llm_entry() -> None:
    register(
        LLMSettings(base_url="http://127.0.0.1:9/v1", no_cache=True, judge_model="judge-model")
    )
    agent = memory.Memory(coffee_scene(), reasoner="agent")
    assert isinstance(agent.answerer, AgentAnswerer)
    assert not isinstance(agent.planner, LLMPlanner)  # the offline planner prunes first
    for name in ("llm", "agent"):
        made = registry.get_reasoner(name, coffee_scene())
        assert made.name == name
    assert isinstance(registry.get_reasoner("llm", coffee_scene()).planner, LLMPlanner)
    judge = metrics.get_judge("llm")
    assert isinstance(judge, LLMJudge)
    assert judge.client.model == "judge-model"
    pair = captioning.get_captioners("vlm", model="vision-model")
    assert isinstance(pair.objects, VLMObjectCaptioner)
    assert isinstance(pair.events, VLMEventCaptioner)
    assert pair.objects.client.model == "vision-model"

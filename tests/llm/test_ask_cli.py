"""``egg ask --reasoner llm --base-url ... --model ...`` drives the paper's three phases over HTTP."""

from __future__ import annotations

import json
from collections.abc import Iterator
from pathlib import Path

import pytest
from typer.testing import CliRunner

import eggraph
from eggraph.cli import app
from eggraph.reason import registry
from tests.llm.fake_server import FakeChatServer, by_schema
from tests.llm.scene import coffee_scene


@pytest.fixture(autouse=True)
def _restore_registry() -> Iterator[None]:
    saved = dict(registry.REASONERS)
    yield
    registry.REASONERS.clear()
    registry.REASONERS.update(saved)


def test_egg_ask_with_an_llm_sends_stage1_stage2_and_the_answer_request(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setenv("EGG_LLM_CACHE", str(tmp_path / "cache"))
    graph_file = tmp_path / "graph.json"
    eggraph.save(coffee_scene(), graph_file)
    script = {
        "stage1": {"reasoning": "no time given", "time_window": None, "rooms": None},
        "stage2": {"reasoning": "the phone", "objects": [4], "events": []},
        "answer_text": {
            "explanation": "event 204 took phone 4 to the coffee room",
            "answer": "In the coffee room.",
            "evidence": [4, 204],
            "confidence": 0.8,
        },
    }
    with FakeChatServer([by_schema(script)] * 3) as server:
        result = CliRunner().invoke(
            app,
            [
                "ask",
                str(graph_file),
                "Where is my phone?",
                "--modality",
                "text",
                "--reasoner",
                "llm",
                "--base-url",
                server.base_url,
                "--model",
                "m-test",
                "--json",
            ],
        )
        bodies = server.bodies()
    assert result.exit_code == 0, result.output
    answer = json.loads(result.stdout)
    assert answer["value"] == "In the coffee room."
    assert answer["evidence"] == [4, 204]
    names = [b["response_format"]["json_schema"]["name"] for b in bodies]
    assert names == ["stage1", "stage2", "answer_text"]
    assert all(b["model"] == "m-test" for b in bodies)
    # phase 2 is shown stage 1's objects: the phone's name is in the prompt
    assert "phone" in json.dumps(bodies[1]["messages"])

"""Structured replies: schema requests, mode degradation, extraction, think blocks, one repair."""

from __future__ import annotations

import json

import pytest
from pydantic import BaseModel, Field

from eggraph.reason.llm.client import LLMClient, RequestRejectedError
from eggraph.reason.llm.config import LLMConfig, StructuredMode
from eggraph.reason.llm.structured import (
    ReplyInvalidError,
    StructuredOutputError,
    ask_structured,
    parse_reply,
    strict_schema,
    strip_reasoning,
)
from tests.llm.fake_server import FakeChatServer, error, reply, reply_json


class Inner(BaseModel):
    """A nested value."""

    x: float = Field(description="a coordinate")


class Verdict(BaseModel):
    """A test reply."""

    answer: str = Field(description="the answer")
    where: Inner | None = Field(default=None, description="optional nested object")
    ids: list[int] = Field(description="cited ids")


ASK = [{"role": "system", "content": "be brief"}, {"role": "user", "content": "question?"}]
GOOD = {"answer": "kitchen", "where": None, "ids": [3]}


def make_client(server: FakeChatServer, mode: StructuredMode = StructuredMode.AUTO) -> LLMClient:
    return LLMClient(LLMConfig(model="m", base_url=server.base_url, structured=mode, retries=0))


def test_strict_schema_closes_objects_requires_all_fields_and_inlines_refs() -> None:
    schema = strict_schema(Verdict)
    assert schema["additionalProperties"] is False
    assert schema["required"] == ["answer", "where", "ids"]
    assert "$defs" not in schema
    assert "$ref" not in json.dumps(schema)
    assert "default" not in json.dumps(schema)
    nested = next(s for s in schema["properties"]["where"]["anyOf"] if s.get("type") == "object")
    assert nested["additionalProperties"] is False
    assert nested["required"] == ["x"]


def test_json_schema_mode_is_tried_first_and_the_prompt_is_left_alone() -> None:
    with FakeChatServer([reply_json(GOOD)]) as server:
        client = make_client(server)
        got = ask_structured(client, ASK, Verdict, name="verdict")
    body = server.bodies()[0]
    assert body["messages"] == ASK
    assert body["response_format"]["type"] == "json_schema"
    assert body["response_format"]["json_schema"]["name"] == "verdict"
    assert body["response_format"]["json_schema"]["strict"] is True
    assert body["response_format"]["json_schema"]["schema"] == strict_schema(Verdict)
    assert got.value == Verdict.model_validate(GOOD)
    assert got.mode is StructuredMode.JSON_SCHEMA
    assert client.structured_mode is StructuredMode.JSON_SCHEMA


def test_a_server_refusing_json_schema_gets_json_mode_then_text_and_is_remembered() -> None:
    script = [
        error(400, "response_format json_schema is not supported"),
        error(400, "response_format json_object is not supported"),
        reply("Sure! Here it is:\n```json\n" + json.dumps(GOOD) + "\n```"),
        reply(json.dumps(GOOD)),
    ]
    with FakeChatServer(script) as server:
        client = make_client(server)
        first = ask_structured(client, ASK, Verdict, name="verdict")
        second = ask_structured(client, ASK, Verdict, name="verdict")
    bodies = server.bodies()
    assert [b.get("response_format", {}).get("type") for b in bodies] == [
        "json_schema",
        "json_object",
        None,
        None,
    ]
    assert "JSON schema" in bodies[1]["messages"][-1]["content"]
    assert '"additionalProperties":false' in bodies[2]["messages"][-1]["content"]
    assert bodies[2]["messages"][0] == ASK[0]  # only the last user message gets the schema
    assert first.mode is second.mode is StructuredMode.TEXT
    assert first.value.answer == "kitchen"


def test_a_forced_mode_is_not_degraded() -> None:
    with FakeChatServer([error(400, "no json_schema here")]) as server:
        client = make_client(server, StructuredMode.JSON_SCHEMA)
        with pytest.raises(RequestRejectedError):
            ask_structured(client, ASK, Verdict, name="verdict")
    assert len(server.requests) == 1


@pytest.mark.parametrize(
    "text",
    [
        '<think>The answer might be {"answer": "office"}... no.</think>\n' + json.dumps(GOOD),
        "I considered the office.\n</think>\n\n" + json.dumps(GOOD),  # template opened the block
        "<thinking>\nhmm\n</thinking>" + json.dumps(GOOD),
        "[THINK]let me see[/THINK]" + json.dumps(GOOD),
        "The answer, as JSON: " + json.dumps(GOOD) + " Hope this helps.",
    ],
)
def test_reasoning_blocks_and_surrounding_prose_are_removed(text: str) -> None:
    assert parse_reply(text, Verdict).answer == "kitchen"


def test_an_unclosed_think_block_is_all_thought() -> None:
    assert strip_reasoning('{"a": 1}\n<think>and then {"answer": "x"') == '{"a": 1}'
    with pytest.raises(ReplyInvalidError, match="no JSON object"):
        parse_reply('<think>I will answer {"answer": "office", "ids": []}', Verdict)


def test_invalid_replies_are_explained() -> None:
    with pytest.raises(ReplyInvalidError, match=r"ids: Field required"):
        parse_reply('{"answer": "x"}', Verdict)
    with pytest.raises(ReplyInvalidError, match="malformed or incomplete"):
        parse_reply('{"answer": "x", "ids": [1, 2', Verdict)
    with pytest.raises(ReplyInvalidError, match="cut off"):
        parse_reply('{"answer": "x", "ids": [1, 2', Verdict, finish_reason="length")


def test_a_truncated_reply_gets_one_repair_round_with_the_problem_stated() -> None:
    script = [
        reply('{"answer": "kitch', finish_reason="length", prompt_tokens=50, completion_tokens=9),
        reply_json(GOOD, prompt_tokens=70, completion_tokens=11),
    ]
    with FakeChatServer(script) as server:
        client = make_client(server)
        got = ask_structured(client, ASK, Verdict, name="verdict")
    repair = server.bodies()[1]["messages"]
    assert repair[: len(ASK)] == ASK
    assert repair[-2] == {"role": "assistant", "content": '{"answer": "kitch'}
    assert "cut off" in repair[-1]["content"]
    assert '"required":["answer","where","ids"]' in repair[-1]["content"]
    assert got.value.ids == [3]
    assert (got.usage.prompt_tokens, got.usage.completion_tokens, got.usage.calls) == (120, 20, 2)


def test_two_bad_replies_raise_with_both_raw_outputs_and_the_usage() -> None:
    script = [reply("I cannot answer that."), reply('{"answer": 3}')]
    with FakeChatServer(script) as server:
        client = make_client(server)
        with pytest.raises(StructuredOutputError) as caught:
            ask_structured(client, ASK, Verdict, name="verdict")
    err = caught.value
    assert err.raw == ("I cannot answer that.", '{"answer": 3}')
    assert err.attempts == 2
    assert err.usage.calls == 2
    assert "after one repair round" in str(err)
    assert "\n" not in str(err).split(":", 1)[0]


def test_a_refusal_for_another_reason_keeps_the_mode_and_raises() -> None:
    with FakeChatServer([error(400, "maximum context length is 8192 tokens")]) as server:
        client = make_client(server)
        with pytest.raises(RequestRejectedError, match="context length"):
            ask_structured(client, ASK, Verdict, name="verdict")
    assert len(server.requests) == 1
    assert client.structured_mode is StructuredMode.AUTO

"""Structured replies from any chat model: schema-constrained where possible, repaired where not.

Every LLM step of the paper's pipeline (§V-B: stage-1 time window and rooms, stage-2 objects and
events, the phase-3 answer) must come back as data, not prose. Servers differ in what they can
promise, so the request degrades step by step (``StructuredMode``):

1. ``json_schema`` — ``response_format={"type": "json_schema", "json_schema": {..., "strict":
   true}}``: decoding is constrained to the pydantic model's schema (OpenAI, vLLM, recent Ollama);
2. ``json_object`` — JSON mode, the schema written into the prompt;
3. ``text`` — no response format; the JSON is extracted from the reply.

A server that rejects a mode (HTTP 400/422 naming the response format) is asked again one mode
lower, and the client remembers the mode that worked. Whatever the mode, the reply is parsed the same way: reasoning
blocks (``<think>…</think>`` and kin, closed, orphaned or cut off) are dropped, the JSON object
is taken whole, from a code fence, or found inside the text, and validated by the pydantic
model. A reply that fails gets exactly one repair round — the model sees its reply and the
validation errors — and then ``StructuredOutputError`` carries both raw replies and the usage.
"""

from __future__ import annotations

import contextlib
import copy
import json
import re
from dataclasses import dataclass
from typing import Any, Generic, TypeVar

from pydantic import BaseModel, ValidationError

from eggraph.reason.llm.client import LLMClient, LLMError, Message, RequestRejectedError, Usage
from eggraph.reason.llm.config import StructuredMode

T = TypeVar("T", bound=BaseModel)

_DEGRADE = (StructuredMode.JSON_SCHEMA, StructuredMode.JSON_OBJECT, StructuredMode.TEXT)
_TAGS = r"think|thinking|thought|reasoning|reflection"
_CLOSED = re.compile(rf"<({_TAGS})>.*?</\1\s*>|\[THINK\].*?\[/THINK\]", re.S | re.I)
_ORPHAN_CLOSE = re.compile(rf"</(?:{_TAGS})\s*>|\[/THINK\]", re.I)
_UNCLOSED = re.compile(rf"<(?:{_TAGS})>|\[THINK\]", re.I)
_FENCE = re.compile(r"```[ \t]*(?:json|JSON|jsonc)?[ \t]*\n?(.*?)```", re.S)


_FORMAT_WORDS = ("response_format", "json", "schema", "format", "structured", "guided", "grammar")


def refuses(err: RequestRejectedError, words: tuple[str, ...]) -> bool:
    """Return whether ``err`` is the server refusing a feature named by one of ``words``.

    Only such refusals change how the request is made: a 400 for another reason (a prompt
    over the context length, a bad model name) is an error, and must not lower the structured
    mode that later requests use.
    """
    detail = err.detail.lower()
    return err.status in (400, 404, 415, 422, 501) and any(word in detail for word in words)


class StructuredOutputError(LLMError):
    """The model did not produce a valid structured reply, even after the repair round."""


class ReplyInvalidError(ValueError):
    """A reply that holds no object valid for the schema; the message says what is wrong."""


@dataclass(frozen=True)
class Structured(Generic[T]):
    """A validated reply: the model instance, the usage of all rounds, the mode, the raw text."""

    value: T
    usage: Usage
    mode: StructuredMode
    raw: str


def strip_reasoning(text: str) -> str:
    """Return ``text`` without the reasoning a model wrote before its answer.

    Handles closed blocks (``<think>…</think>``, ``<thinking>``, ``<reasoning>``, ``[THINK]``),
    a closing tag whose opening the chat template already sent (keep what follows the last one),
    and an opening tag never closed (the reply was cut off mid-thought: nothing after it counts).
    """
    text = _CLOSED.sub("", text)
    closes = list(_ORPHAN_CLOSE.finditer(text))
    if closes:
        text = text[closes[-1].end() :]
    opened = _UNCLOSED.search(text)
    if opened:
        text = text[: opened.start()]
    return text.strip()


def json_candidates(text: str) -> list[Any]:
    """Return the JSON objects in a reply, most likely first: whole text, code fences, embedded."""
    text = strip_reasoning(text)
    found: list[Any] = []
    with contextlib.suppress(ValueError):
        found.append(json.loads(text))
    for block in _FENCE.findall(text):
        try:
            found.append(json.loads(block))
        except ValueError:
            continue
    decoder = json.JSONDecoder()
    i = text.find("{")
    while i != -1:
        try:
            value, end = decoder.raw_decode(text, i)
        except ValueError:
            i = text.find("{", i + 1)
            continue
        found.append(value)
        i = text.find("{", end)
    return [v for v in found if isinstance(v, dict)]


def _errors(err: ValidationError) -> str:
    parts = []
    for problem in err.errors()[:8]:
        where = ".".join(str(p) for p in problem["loc"]) or "(root)"
        parts.append(f"{where}: {problem['msg']}")
    return "; ".join(parts)


def parse_reply(text: str | None, model: type[T], *, finish_reason: str | None = None) -> T:
    """Return the first object in ``text`` valid as ``model``; raise ``ReplyInvalidError``."""
    candidates = json_candidates(text or "")
    first_error: ValidationError | None = None
    for candidate in candidates:
        try:
            return model.model_validate(candidate)
        except ValidationError as err:
            first_error = first_error or err
    if first_error is not None:
        raise ReplyInvalidError(f"the JSON does not match the schema: {_errors(first_error)}")
    if finish_reason == "length":
        raise ReplyInvalidError(
            "the reply was cut off (length limit) before the JSON object was complete"
        )
    if "{" in strip_reasoning(text or ""):
        raise ReplyInvalidError("the JSON object is malformed or incomplete")
    raise ReplyInvalidError("the reply holds no JSON object")


def strict_schema(model: type[BaseModel]) -> dict[str, Any]:
    """Return ``model``'s JSON schema in the form strict ``json_schema`` mode accepts.

    Every object gets ``additionalProperties: false`` and all its properties required (optional
    fields are already ``anyOf [..., null]``); defaults (which strict mode refuses) and titles are
    dropped;
    ``$ref``s to ``$defs`` are inlined (our models are not recursive), so no server has to
    resolve references or accept keywords beside a ``$ref``.
    """
    schema = copy.deepcopy(model.model_json_schema())
    definitions = schema.pop("$defs", {})

    def inline(node: Any) -> Any:
        if isinstance(node, list):
            return [inline(item) for item in node]
        if not isinstance(node, dict):
            return node
        ref = node.get("$ref")
        if isinstance(ref, str) and ref.startswith("#/$defs/"):
            target = inline(copy.deepcopy(definitions[ref.removeprefix("#/$defs/")]))
            siblings = {k: inline(v) for k, v in node.items() if k != "$ref"}
            return {**target, **siblings}
        return {k: inline(v) for k, v in node.items()}

    schema = inline(schema)

    def walk(node: Any) -> None:
        if isinstance(node, list):
            for item in node:
                walk(item)
            return
        if not isinstance(node, dict):
            return
        node.pop("default", None)
        node.pop("title", None)  # pydantic's titles repeat the property names: tokens for nothing
        properties = node.get("properties")
        if isinstance(properties, dict):
            node["additionalProperties"] = False
            node["required"] = list(properties)
            for sub in properties.values():
                walk(sub)
        for key, value in node.items():
            if key != "properties":
                walk(value)

    walk(schema)
    return schema


def schema_text(model: type[BaseModel]) -> str:
    """Return the schema as compact JSON text, for prompts in the modes without a schema."""
    return json.dumps(strict_schema(model), separators=(",", ":"), ensure_ascii=False)


def response_format(
    mode: StructuredMode, model: type[BaseModel], name: str
) -> dict[str, Any] | None:
    """Return the ``response_format`` request field for ``mode`` (None for ``TEXT``)."""
    if mode is StructuredMode.JSON_SCHEMA:
        return {
            "type": "json_schema",
            "json_schema": {
                "name": name,
                "description": (model.__doc__ or "").strip().split("\n")[0],
                "schema": strict_schema(model),
                "strict": True,
            },
        }
    if mode is StructuredMode.JSON_OBJECT:
        return {"type": "json_object"}
    return None


def _with_schema_instruction(messages: list[Message], model: type[BaseModel]) -> list[Message]:
    """Return ``messages`` with the schema appended to the last user message (modes 2 and 3)."""
    out = [dict(m) for m in messages]
    instruction = (
        "\n\nReply with one JSON object only, no other text, that follows this JSON schema:\n"
        + schema_text(model)
    )
    for message in reversed(out):
        if message.get("role") == "user" and isinstance(message.get("content"), str):
            message["content"] = message["content"] + instruction
            break
    else:
        out.append({"role": "user", "content": instruction.strip()})
    return out


def _modes_from(client: LLMClient) -> tuple[StructuredMode, ...]:
    """Return the modes to try: from the remembered one down, or just the one the user forced."""
    mode = client.structured_mode
    if mode is StructuredMode.AUTO:
        return _DEGRADE
    if client.config.structured is StructuredMode.AUTO:
        return _DEGRADE[_DEGRADE.index(mode) :]
    return (mode,)


def ask_structured(
    client: LLMClient, messages: list[Message], model: type[T], *, name: str
) -> Structured[T]:
    """Ask for a reply valid as ``model``; degrade modes on refusal, repair once on bad output.

    Raises ``StructuredOutputError`` (with both raw replies and the usage) when the repaired
    reply is still invalid, and ``LLMError`` when the server cannot be used at all.
    """
    modes = _modes_from(client)
    rejected: RequestRejectedError | None = None
    for mode in modes:
        sent = (
            messages
            if mode is StructuredMode.JSON_SCHEMA
            else _with_schema_instruction(messages, model)
        )
        try:
            first = client.chat(sent, response_format=response_format(mode, model, name))
        except RequestRejectedError as err:
            if not refuses(err, _FORMAT_WORDS):
                raise
            rejected = err
            continue
        if client.config.structured is StructuredMode.AUTO:
            client.structured_mode = mode
        break
    else:
        assert rejected is not None  # the loop ran at least once
        raise rejected
    try:
        value = parse_reply(first.content, model, finish_reason=first.finish_reason)
        return Structured(value, first.usage, mode, first.content or "")
    except ReplyInvalidError as problem:
        first_problem = problem
    repair = [
        *sent,
        {"role": "assistant", "content": first.content or ""},
        {
            "role": "user",
            "content": (
                f"That reply could not be used: {first_problem}. Reply again with one JSON object "
                "only, no other text, that follows this JSON schema:\n" + schema_text(model)
            ),
        },
    ]
    second = client.chat(repair, response_format=response_format(mode, model, name))
    usage = first.usage + second.usage
    try:
        value = parse_reply(second.content, model, finish_reason=second.finish_reason)
    except ReplyInvalidError as problem:
        raise StructuredOutputError(
            f"{client.describe()} gave no valid {name} reply after one repair round: {problem}",
            attempts=2,
            usage=usage,
            raw=(first.content or "", second.content or ""),
        ) from problem
    return Structured(value, usage, mode, second.content or "")

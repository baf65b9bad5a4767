"""Where the LLM settings come from: flags, then the environment, then a config file, then defaults.

The paper runs GPT-4o for selection and answering (§VI-A); eggraph talks to any server that speaks
the OpenAI chat-completions protocol (OpenAI, Ollama, vLLM, llama.cpp, ...), so the model, the
base URL and the key are settings, never constants. Precedence, highest first:

1. explicit arguments (the CLI's ``--model``, ``--base-url``, ``--no-cache``);
2. the environment: ``EGG_MODEL``, ``EGG_BASE_URL``, ``EGG_API_KEY`` (else ``OPENAI_API_KEY``),
   ``EGG_LLM_TIMEOUT`` (s), ``EGG_LLM_RETRIES``, ``EGG_LLM_CACHE`` (a directory),
   ``EGG_NO_CACHE`` (1/true), ``EGG_STRUCTURED`` (auto, json_schema, json_object, text);
3. a YAML file: ``EGG_LLM_CONFIG``, else ``$XDG_CONFIG_HOME/eggraph/llm.yaml``
   (``~/.config/eggraph/llm.yaml``), with the same keys in lower case without the prefix
   (``model``, ``base_url``, ``api_key`` or ``api_key_env``, ``timeout``, ``retries``,
   ``cache_dir``, ``no_cache``, ``structured``, ``temperature``, ``seed``);
4. defaults: ``gpt-4o`` (the paper's model) at OpenAI's endpoint, 120 s, 3 retries, cache on.
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from dataclasses import dataclass, replace
from enum import Enum
from pathlib import Path
from typing import Any

import yaml

from eggraph.errors import ReasonerError

DEFAULT_MODEL = "gpt-4o"
DEFAULT_TIMEOUT_S = 120.0
DEFAULT_RETRIES = 3

_LOCAL_HOSTS = ("127.0.0.1", "localhost", "[::1]", "0.0.0.0")


class StructuredMode(str, Enum):
    """How a structured reply is requested (tried in this order under ``AUTO``).

    ``JSON_SCHEMA``: ``response_format={"type": "json_schema", ...}`` — the server constrains
    decoding to the schema. ``JSON_OBJECT``: ``{"type": "json_object"}`` — valid JSON, schema in
    the prompt. ``TEXT``: no ``response_format``; the JSON is extracted from free text.
    """

    AUTO = "auto"
    JSON_SCHEMA = "json_schema"
    JSON_OBJECT = "json_object"
    TEXT = "text"

    @classmethod
    def parse(cls, text: str) -> StructuredMode:
        """Return the mode named ``text``; raise ``ReasonerError`` listing the valid ones."""
        try:
            return cls(text.strip().lower())
        except ValueError as err:
            names = ", ".join(m.value for m in cls)
            msg = f"unknown structured-output mode {text!r}; expected one of {names}"
            raise ReasonerError(msg, field="structured") from err


@dataclass(frozen=True)
class LLMConfig:
    """Resolved settings of one OpenAI-compatible endpoint.

    Attributes:
        model: the model name the server knows (``gpt-4o``, ``qwen2.5:7b``, ...).
        base_url: the API root including ``/v1``; None is OpenAI's.
        api_key: the bearer key; None for servers that need none (local ones).
        timeout_s: per-request timeout (s).
        retries: retries after the first attempt on 429, 5xx, timeouts and connection errors.
        cache_dir: where responses are kept, keyed by request; None disables the cache.
        structured: how structured replies are requested.
        temperature: sampling temperature, None to leave the server's default (reasoning models
            refuse any other value).
        seed: sampling seed sent to servers that honour it, None for none.
        backoff_s: the first retry's delay (s); it doubles each retry, capped at 30 s.
        cooldown_s: after a call failed every retry, how long (s) later calls fail at once.
    """

    model: str = DEFAULT_MODEL
    base_url: str | None = None
    api_key: str | None = None
    timeout_s: float = DEFAULT_TIMEOUT_S
    retries: int = DEFAULT_RETRIES
    cache_dir: Path | None = None
    structured: StructuredMode = StructuredMode.AUTO
    temperature: float | None = None
    seed: int | None = None
    backoff_s: float = 1.0
    cooldown_s: float = 60.0

    @property
    def is_local(self) -> bool:
        """Return whether the endpoint is on this machine (no key needed, no proxy wanted)."""
        if self.base_url is None:
            return False
        host = self.base_url.split("://", 1)[-1].split("/", 1)[0].rsplit(":", 1)[0]
        return host in _LOCAL_HOSTS or host.startswith("[::1")

    @property
    def endpoint(self) -> str:
        """Return the base URL as shown to users and used in cache keys."""
        return (self.base_url or "https://api.openai.com/v1").rstrip("/")

    def with_overrides(self, **changes: Any) -> LLMConfig:
        """Return a copy with the non-None ``changes`` applied."""
        return replace(self, **{k: v for k, v in changes.items() if v is not None})


def default_config_path(env: Mapping[str, str]) -> Path:
    """Return the config file to read: ``EGG_LLM_CONFIG`` or the XDG location."""
    if env.get("EGG_LLM_CONFIG"):
        return Path(env["EGG_LLM_CONFIG"]).expanduser()
    base = env.get("XDG_CONFIG_HOME") or str(Path.home() / ".config")
    return Path(base) / "eggraph" / "llm.yaml"


def default_cache_dir(env: Mapping[str, str]) -> Path:
    """Return the response cache directory: ``$XDG_CACHE_HOME/eggraph/llm`` (``~/.cache``)."""
    base = env.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "eggraph" / "llm"


def _read_file(path: Path, *, required: bool) -> dict[str, Any]:
    if not path.exists():
        if required:
            raise ReasonerError("LLM config file does not exist", file=path)
        return {}
    try:
        data = yaml.safe_load(path.read_text(encoding="utf-8")) or {}
    except (OSError, yaml.YAMLError) as err:
        raise ReasonerError(f"cannot read LLM config: {err}", file=path) from err
    if not isinstance(data, dict):
        raise ReasonerError("LLM config must be a mapping of settings", file=path)
    known = {
        "model",
        "base_url",
        "api_key",
        "api_key_env",
        "timeout",
        "retries",
        "cache_dir",
        "no_cache",
        "structured",
        "temperature",
        "seed",
    }
    unknown = sorted(set(data) - known)
    if unknown:
        msg = f"unknown setting(s) {', '.join(unknown)}; known: {', '.join(sorted(known))}"
        raise ReasonerError(msg, file=path)
    return data


def _number(value: Any, kind: type[float] | type[int], name: str, source: str) -> Any:
    try:
        return kind(value)
    except (TypeError, ValueError) as err:
        raise ReasonerError(f"expected a number, got {value!r}", file=source, field=name) from err


def _truthy(value: object) -> bool:
    return str(value).strip().lower() in {"1", "true", "yes", "on"}


def resolve_config(
    *,
    model: str | None = None,
    base_url: str | None = None,
    api_key: str | None = None,
    no_cache: bool = False,
    cache_dir: Path | None = None,
    structured: str | None = None,
    timeout_s: float | None = None,
    env: Mapping[str, str] | None = None,
    config_file: Path | None = None,
) -> LLMConfig:
    """Return the settings from arguments, then ``env`` (default ``os.environ``), then the file.

    ``config_file`` names the YAML file to read (it must exist); by default the one from
    ``default_config_path`` is read when present.
    """
    environ = os.environ if env is None else env
    path = config_file or default_config_path(environ)
    file = _read_file(path, required=config_file is not None or "EGG_LLM_CONFIG" in environ)
    source = str(path)

    def pick(arg: Any, env_name: str, file_key: str) -> Any:
        if arg is not None:
            return arg
        if environ.get(env_name):
            return environ[env_name]
        return file.get(file_key)

    key = api_key or environ.get("EGG_API_KEY") or file.get("api_key")
    if key is None and file.get("api_key_env"):
        key = environ.get(str(file["api_key_env"]))
    key = key or environ.get("OPENAI_API_KEY")
    chosen_url = pick(base_url, "EGG_BASE_URL", "base_url")
    timeout = pick(timeout_s, "EGG_LLM_TIMEOUT", "timeout")
    retries = pick(None, "EGG_LLM_RETRIES", "retries")
    off = no_cache or _truthy(environ.get("EGG_NO_CACHE", "")) or _truthy(file.get("no_cache", ""))
    directory = pick(cache_dir, "EGG_LLM_CACHE", "cache_dir")
    mode = pick(structured, "EGG_STRUCTURED", "structured")
    temperature = file.get("temperature")
    seed = file.get("seed")
    return LLMConfig(
        model=str(pick(model, "EGG_MODEL", "model") or DEFAULT_MODEL),
        base_url=str(chosen_url).rstrip("/") if chosen_url else None,
        api_key=str(key) if key else None,
        timeout_s=_number(timeout, float, "timeout", source)
        if timeout is not None
        else DEFAULT_TIMEOUT_S,
        retries=_number(retries, int, "retries", source)
        if retries is not None
        else DEFAULT_RETRIES,
        cache_dir=None
        if off
        else Path(directory).expanduser()
        if directory
        else default_cache_dir(environ),
        structured=StructuredMode.parse(str(mode)) if mode else StructuredMode.AUTO,
        temperature=_number(temperature, float, "temperature", source)
        if temperature is not None
        else None,
        seed=_number(seed, int, "seed", source) if seed is not None else None,
    )

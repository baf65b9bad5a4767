"""Wiring: the LLM reasoners, judge and captioners put into the registries that select them.

Four registries choose implementations by name, and this module fills their LLM entries, bound
to one set of ``LLMSettings`` (the CLI's ``--model``, ``--base-url``, ``--no-cache``, ...):

- ``eggraph.reason.memory`` (``Memory(graph, reasoner=...)``, ``egg ask``/``egg demo``) and
  ``eggraph.eval.runner`` (``egg eval --reasoner``): ``llm`` — the LLM planner and answerer of
  §V-B on one client, each falling back to the offline reasoner — and ``agent`` — the offline
  planner's G_Q as a start, then the tool-calling agent;
- ``eggraph.eval.metrics.JUDGES``: ``llm``, the S^text judge, falling back to the lexical one;
- ``eggraph.perception.captioning``: ``vlm``, the object and event captioners.

The factories make their clients when called, so registering needs no key and sends nothing;
the registries are imported here, when registering, and never by the reasoning modules.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from eggraph.reason.llm.client import LLMClient
from eggraph.reason.llm.config import resolve_config

if TYPE_CHECKING:
    from eggraph.graph import EventGroundingGraph
    from eggraph.perception.captioning import Captioners
    from eggraph.prune import Planner
    from eggraph.reason.base import Answerer


@dataclass(frozen=True)
class LLMSettings:
    """What the CLI passes on; None means "from the environment or config file" (``config.py``).

    Attributes:
        model, base_url: the endpoint; ``judge_model`` and ``vision_model`` override the model
            for the judge and the captioners.
        no_cache: send every request, keep nothing.
        cache_dir: the response cache directory.
        structured: ``auto``, ``json_schema``, ``json_object`` or ``text``.
        graph_format: ``compact`` or ``reference`` (the answer prompt's G_Q text).
        histories: put position and pose histories into the answer prompt.
        max_steps: the agent's step limit.
        guided: event captions prompted with the involved objects.
    """

    model: str | None = None
    base_url: str | None = None
    judge_model: str | None = None
    vision_model: str | None = None
    no_cache: bool = False
    cache_dir: Path | None = None
    structured: str | None = None
    graph_format: str = "compact"
    histories: bool = True
    max_steps: int = 8
    guided: bool = True

    def client(self, model: str | None = None) -> LLMClient:
        """Return a client for these settings (``model`` overrides the model)."""
        config = resolve_config(
            model=model or self.model,
            base_url=self.base_url,
            no_cache=self.no_cache,
            cache_dir=self.cache_dir,
            structured=self.structured,
        )
        return LLMClient(config)


def llm_pair(
    settings: LLMSettings, offline_planner: Planner, offline_answerer: Answerer
) -> tuple[Planner, Answerer]:
    """Return the ``llm`` reasoner: LLM planner and answerer on one client, offline fallbacks."""
    from eggraph.reason.llm.reasoner import LLMAnswerer, LLMPlanner

    client = settings.client()
    answerer = LLMAnswerer(
        client,
        fallback=offline_answerer,
        graph_format=settings.graph_format,
        histories=settings.histories,
    )
    return LLMPlanner(client, fallback=offline_planner), answerer


def agent_pair(
    settings: LLMSettings, offline_planner: Planner, offline_answerer: Answerer
) -> tuple[Planner, Answerer]:
    """Return the ``agent`` reasoner: the offline planner's G_Q, then the tool-calling agent."""
    from eggraph.reason.llm.agent import AgentAnswerer

    client = settings.client()
    return offline_planner, AgentAnswerer(
        client, fallback=offline_answerer, max_steps=settings.max_steps
    )


Pair = Callable[[LLMSettings, "Planner", "Answerer"], tuple["Planner", "Answerer"]]
PAIRS: dict[str, Pair] = {"llm": llm_pair, "agent": agent_pair}


def register_reasoners(settings: LLMSettings | None = None) -> None:
    """Register ``llm`` and ``agent`` in the one reasoner registry (``Memory``, ask, eval, demo)."""
    from eggraph.reason import registry

    chosen = settings or LLMSettings()
    for name, pair in PAIRS.items():

        def factory(graph: EventGroundingGraph, pair: Pair = pair) -> registry.Reasoner:
            offline = registry.get_reasoner("offline", graph)
            planner, answerer = pair(chosen, offline.planner, offline.answerer)
            return registry.Reasoner(planner, answerer, offline.modality_detector)

        registry.register_reasoner(name, factory)


def register_judge(settings: LLMSettings | None = None) -> None:
    """Register the ``llm`` S^text judge (``egg eval --judge llm``), the lexical one as fallback."""
    from eggraph.eval.metrics import JUDGES, LexicalJudge
    from eggraph.reason.llm.judge import LLMJudge

    chosen = settings or LLMSettings()
    JUDGES["llm"] = lambda: LLMJudge(chosen.client(chosen.judge_model), fallback=LexicalJudge())


def register_captioners(settings: LLMSettings | None = None) -> None:
    """Register the ``vlm`` captioners (``egg build --captioner vlm``)."""
    from eggraph.perception.captioning import Captioners, register_captioner
    from eggraph.reason.llm.captioners import VLMEventCaptioner, VLMObjectCaptioner

    chosen = settings or LLMSettings()

    def make(**options: Any) -> Captioners:
        client = chosen.client(options.get("model") or chosen.vision_model)
        guided = bool(options.get("guided", chosen.guided))
        return Captioners(VLMObjectCaptioner(client), VLMEventCaptioner(client, guided=guided))

    register_captioner("vlm", make)


def register(settings: LLMSettings | None = None) -> None:
    """Register every LLM entry: reasoners, judge and captioners."""
    register_reasoners(settings)
    register_judge(settings)
    register_captioners(settings)

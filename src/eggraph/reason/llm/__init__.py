"""LLM reasoning over any OpenAI-compatible server: planner, answerer, agent, judge, captioners.

The paper's pipeline with a model in the loop (§V-B): stage-1 and stage-2 selection of I_Q by the
model, the answer over the serialized G_Q, and the VLM captioning of §V-A, all through one client
(timeouts, retries, usage, a response cache) and one structured-output layer. ``register``
puts the ``llm``/``agent`` reasoners, the ``llm`` judge and the ``vlm`` captioners into their
registries.
"""

from eggraph.reason.llm.agent import AgentAnswerer, GraphTools
from eggraph.reason.llm.captioners import VLMEventCaptioner, VLMObjectCaptioner
from eggraph.reason.llm.client import ChatResult, LLMClient, LLMError, RequestRejectedError, Usage
from eggraph.reason.llm.config import LLMConfig, StructuredMode, resolve_config
from eggraph.reason.llm.graphtext import GRAPH_FORMATS, graph_text
from eggraph.reason.llm.judge import LLMJudge
from eggraph.reason.llm.plugins import (
    LLMSettings,
    register,
    register_captioners,
    register_judge,
    register_reasoners,
)
from eggraph.reason.llm.reasoner import LLMAnswerer, LLMPlanner
from eggraph.reason.llm.structured import StructuredOutputError, ask_structured

__all__ = [
    "GRAPH_FORMATS",
    "AgentAnswerer",
    "ChatResult",
    "GraphTools",
    "LLMAnswerer",
    "LLMClient",
    "LLMConfig",
    "LLMError",
    "LLMJudge",
    "LLMPlanner",
    "LLMSettings",
    "RequestRejectedError",
    "StructuredMode",
    "StructuredOutputError",
    "Usage",
    "VLMEventCaptioner",
    "VLMObjectCaptioner",
    "ask_structured",
    "graph_text",
    "register",
    "register_captioners",
    "register_judge",
    "register_reasoners",
    "resolve_config",
]

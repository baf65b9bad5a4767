"""G_Q as prompt text, in the reference implementation's JSON or eggraph's compact form.

The paper serializes G_Q to JSON for the answering prompt (§V-B) and its ablations count those
tokens (Table II). ``reference`` reproduces that JSON (``formats.reference``) for comparisons;
``compact`` (``formats.compact``) carries the same facts in fewer tokens and is the default.
Both are made inert for the prompt: in the JSON, ``<`` and ``>`` are written as ``\\u003c`` and
``\\u003e`` (the same JSON value), so no caption can close the ``<graph>`` block it sits in.
"""

from __future__ import annotations

import json
from collections.abc import Callable

from eggraph.errors import ReasonerError
from eggraph.formats.compact import view_to_compact
from eggraph.formats.reference import view_to_reference_dict
from eggraph.graph import View

GraphText = Callable[[View, bool], str]


def reference_text(view: View, histories: bool = True) -> str:
    """Return the reference JSON of ``view`` as one line, with ``<``/``>`` escaped."""
    text = json.dumps(view_to_reference_dict(view, histories=histories), ensure_ascii=False)
    return text.replace("<", "\\u003c").replace(">", "\\u003e")


def compact_text(view: View, histories: bool = True) -> str:
    """Return the compact text of ``view``."""
    return view_to_compact(view, histories=histories)


GRAPH_FORMATS: dict[str, GraphText] = {"compact": compact_text, "reference": reference_text}


def graph_text(view: View, format: str = "compact", *, histories: bool = True) -> str:
    """Return ``view`` serialized for a prompt in ``format`` (``compact`` or ``reference``)."""
    writer = GRAPH_FORMATS.get(format)
    if writer is None:
        names = ", ".join(GRAPH_FORMATS)
        raise ReasonerError(
            f"unknown graph format {format!r}; expected one of {names}", field="format"
        )
    return writer(view, histories)

"""The captioner seams: object crops → appearance caption, event frames → summary and roles.

The paper captions objects with a VLM over "views of each object from multiple perspectives"
(the time-invariant caption of I^i) and events with a video captioner that writes the summary
s_T and each involved object's role d^i_T (§V-A). Both are Protocols here, looked up by name in
one registry (``--captioner offline``), so a VLM captioner plugs in with
``register_captioner("vlm", factory)`` and the builder does not change.

The ``offline`` captioner needs no model: it uses the dataset's annotation when there is one
(``object_captions.json``, ``event_description``, an object's ``description``), and otherwise
composes the text from what the builder measured — the dominant colour, the class, the room,
how far the object moved.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Protocol, runtime_checkable

import numpy as np
import numpy.typing as npt

from eggraph.errors import EggError

MOVED_M = 0.10
"""A displacement between first and last frame larger than this (m) counts as "moved"."""


@dataclass(frozen=True)
class ObjectCaptionRequest:
    """What an object captioner gets: the instance's views and what is known about it.

    ``views`` are BGR crops of the instance from several events (largest first); ``annotation``
    is the dataset's caption if it has one; ``colour`` the measured dominant colour name;
    ``room`` the room it was first seen in.
    """

    name: str
    object_class: str
    views: Sequence[npt.NDArray[np.uint8]] = ()
    annotation: str | None = None
    colour: str | None = None
    room: str | None = None


@dataclass(frozen=True)
class EventObject:
    """An involved object as an event captioner sees it: name, class, role annotation, motion.

    ``displacement`` is the distance (m) between its first- and last-frame positions, None when
    either is unknown.
    """

    name: str
    object_class: str
    annotation: str | None = None
    displacement: float | None = None


@dataclass(frozen=True)
class EventCaptionRequest:
    """What an event captioner gets: keyframes of the clip, the room, the involved objects.

    ``start``/``end`` bound T (ns); ``annotation`` is the dataset's summary if it has one.
    """

    start: int
    end: int
    room: str
    objects: Sequence[EventObject]
    keyframes: Sequence[Path] = ()
    clip: Path | None = None
    annotation: str | None = None


@dataclass(frozen=True)
class EventCaption:
    """An event's summary s_T and the role d^i_T of each involved object (by name)."""

    summary: str
    roles: dict[str, str] = field(default_factory=dict)


@runtime_checkable
class ObjectCaptioner(Protocol):
    """Multi-view instance crops → a concise appearance caption (§V-A)."""

    def caption_object(self, request: ObjectCaptionRequest) -> str:
        """Return the caption of one object instance."""
        ...


@runtime_checkable
class EventCaptioner(Protocol):
    """Frames + involved objects → the summary s_T and each object's role d^i_T (§V-A)."""

    def caption_event(self, request: EventCaptionRequest) -> EventCaption:
        """Return the summary and roles of one event."""
        ...


@dataclass(frozen=True)
class Captioners:
    """The pair the builder uses: one for objects, one for events."""

    objects: ObjectCaptioner
    events: EventCaptioner


def _noun(object_class: str) -> str:
    return object_class.replace("_", " ")


def _article(text: str) -> str:
    return ("an " if text[:1].lower() in "aeiou" else "a ") + text


class OfflineCaptioner:
    """Annotations when present, else text composed from measurements (no model, no network)."""

    def caption_object(self, request: ObjectCaptionRequest) -> str:
        """Return the annotation, or "a <colour> <class> seen in the <room>"."""
        if request.annotation:
            return request.annotation
        words = " ".join(w for w in (request.colour, _noun(request.object_class)) if w)
        text = _article(words)
        if request.room:
            text += f" seen in the {_noun(request.room)}"
        return text[0].upper() + text[1:] + "."

    def caption_event(self, request: EventCaptionRequest) -> EventCaption:
        """Return the annotations, or a summary and roles composed from the objects' motion."""
        roles = {obj.name: obj.annotation or self._role(obj) for obj in request.objects}
        if request.annotation:
            return EventCaption(request.annotation, roles)
        room = _noun(request.room)
        if not request.objects:
            return EventCaption(f"Activity observed in the {room}.", roles)
        moved = [
            o for o in request.objects if o.displacement is not None and o.displacement > MOVED_M
        ]
        used = [o for o in request.objects if o not in moved]
        parts = []
        if moved:
            parts.append("moved " + _join([_article(_noun(o.object_class)) for o in moved]))
        if used:
            parts.append("used " + _join([_article(_noun(o.object_class)) for o in used]))
        return EventCaption(f"In the {room}, someone " + " and ".join(parts) + ".", roles)

    @staticmethod
    def _role(obj: EventObject) -> str:
        noun = _noun(obj.object_class)
        if obj.displacement is None:
            return f"The {noun} was involved; its motion was not measured."
        if obj.displacement > MOVED_M:
            return f"The {noun} was moved {obj.displacement:.2f} m."
        return f"The {noun} was used and stayed in place."


def _join(items: list[str]) -> str:
    return items[0] if len(items) == 1 else ", ".join(items[:-1]) + " and " + items[-1]


CaptionerFactory = Callable[..., Captioners]
"""Makes a ``Captioners`` pair; keyword options (model, endpoint, …) are the factory's own."""

_REGISTRY: dict[str, CaptionerFactory] = {
    "offline": lambda: Captioners(OfflineCaptioner(), OfflineCaptioner()),
}


def register_captioner(name: str, factory: CaptionerFactory) -> None:
    """Make ``factory`` available as ``--captioner name`` (a later registration replaces it)."""
    _REGISTRY[name] = factory


def captioner_names() -> list[str]:
    """Return the registered captioner names, sorted."""
    return sorted(_REGISTRY)


def get_captioners(name: str, **options: Any) -> Captioners:
    """Return the captioners registered as ``name``, made with ``options``."""
    factory = _REGISTRY.get(name)
    if factory is None:
        known = ", ".join(captioner_names())
        raise EggError(f"unknown captioner {name!r}; expected one of {known}", field="captioner")
    return factory(**options)

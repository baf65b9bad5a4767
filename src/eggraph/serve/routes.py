"""The ``/v1`` API: ingest, ask, prune, browse, and the live stream of new events.

Every handler that reads or writes the memory does it through ``MemoryHost.call`` — on the
memory's one thread — so answers never see half an append. Bad input is a 4xx naming the
field: an ``EggError`` is 422 (``LookupFailed`` 404), a record that breaks the schema is 422
with its path in the body, a write to a graph file is 405. Nothing a request sends names a
file: the server serves the one memory it was started on.
"""

from __future__ import annotations

import json
import time
from collections.abc import Callable
from importlib.metadata import version
from typing import Annotated, Any, Literal

from fastapi import APIRouter, Depends, HTTPException, Query, Request
from fastapi.responses import Response, StreamingResponse
from pydantic import BaseModel, ConfigDict, Field

from eggraph.errors import EggError, LookupFailed
from eggraph.prune import Selection, TimeWindow, plan_and_prune, staged_prune
from eggraph.serve import payloads
from eggraph.serve.host import BadRecordError, MemoryHost, ReadOnlyError
from eggraph.serve.security import Policy
from eggraph.serve.stream import Broadcaster, Full

VERSION = version("eggraph")
"""The installed version, read once (``importlib.metadata`` parses the METADATA file each call)."""

MAX_QUESTION = 2000
"""The longest question accepted (characters): longer is no question a robot asks."""


class Window(BaseModel):
    """T_Q: a time window; each side ns or ``YYYY-MM-DD HH:MM:SS`` in the scene zone, or open."""

    model_config = ConfigDict(extra="forbid")

    start: int | str | None = None
    end: int | str | None = None


class PruneRequest(BaseModel):
    """I_Q for the staged strategy (§V-B), or a question whose planner chooses it."""

    model_config = ConfigDict(extra="forbid")

    time: Window | None = Field(None, description="T_Q; omitted: not restricted.")
    rooms: list[str | int] | None = Field(None, description="L_Q, names or ids; omitted: all.")
    objects: list[str | int] = Field(default_factory=list, description="O_Q, names or ids.")
    events: list[int] = Field(default_factory=list, description="E_Q, event ids.")
    question: str | None = Field(
        None,
        max_length=MAX_QUESTION,
        description="Let the served reasoner's planner choose I_Q from this question instead.",
    )
    now: int | str | None = Field(None, description="When the question is asked (with question).")
    format: Literal["native", "reference"] = "native"


_RECORD_SCHEMA: dict[str, Any] = {
    "type": "object",
    "description": "One observed event: a line of the simulator's observations.jsonl.",
    "required": ["batch", "event", "start", "end", "location", "poses", "objects"],
    "properties": {
        "batch": {"type": "string"},
        "event": {"type": "string", "description": "With batch, the event's source key."},
        "start": {"type": "integer", "description": "ns since the epoch (UTC)"},
        "end": {"type": "integer", "description": "ns, >= start"},
        "location": {"type": "string", "description": "The room's name."},
        "event_description": {"type": "string"},
        "poses": {
            "type": "array",
            "items": {
                "type": "object",
                "required": ["timestamp", "camera_odom"],
                "description": "camera_odom/base_odom: [[x, y, z], [qx, qy, qz, qw]], map frame",
            },
        },
        "objects": {
            "type": "object",
            "description": "name → {object_class, description (its role), first_position, "
            "last_position ([x, y, z] m or null), first_timestamp, last_timestamp (ns)}",
        },
    },
}
RECORDS_SCHEMA: dict[str, Any] = {
    "oneOf": [_RECORD_SCHEMA, {"type": "array", "items": _RECORD_SCHEMA, "minItems": 1}]
}
"""``POST /v1/events``'s body for the OpenAPI page (the route validates with the ingest schema)."""


def _http(err: EggError) -> HTTPException:
    status = 404 if isinstance(err, LookupFailed) else 422
    return HTTPException(status, {"field": err.field, "message": err.message})


def api_router(host: MemoryHost, policy: Policy, broadcaster: Broadcaster) -> APIRouter:
    """Return the ``/v1`` routes over ``host``, guarded by ``policy``."""

    def reader(request: Request) -> None:
        policy.check(request, write=False)

    def writer(request: Request) -> None:
        policy.check(request, write=True)

    router = APIRouter(prefix="/v1")
    read = [Depends(reader)]
    summary_cache: dict[str, Any] = {}

    async def respond(make: Callable[[], dict[str, Any]]) -> Response:
        """Run ``make`` on the memory's thread and send its JSON (encoded there too).

        A plain ``json.dumps`` of the built dict: FastAPI's own encoder walks every value of a
        large answer or page again, at several times the cost.
        """

        def run() -> bytes:
            return json.dumps(make(), ensure_ascii=False, separators=(",", ":")).encode()

        try:
            body = await host.call(run)
        except EggError as err:
            raise _http(err) from None
        return Response(body, media_type="application/json")

    @router.get("/health", tags=["memory"])
    async def health() -> dict[str, Any]:
        """Say the server is up, what holds the memory and whether it takes writes."""
        return {
            "status": "ok",
            "version": VERSION,
            "engine": host.engine,
            "read_only": host.read_only,
        }

    @router.post(
        "/events",
        tags=["memory"],
        dependencies=[Depends(writer)],
        openapi_extra={
            "requestBody": {
                "required": True,
                "content": {"application/json": {"schema": RECORDS_SCHEMA}},
            }
        },
    )
    async def post_events(
        request: Request,
        robot: Annotated[
            str | None, Query(max_length=200, description="Robot id of these events.")
        ] = None,
    ) -> Any:
        """Append one event record or a JSON array of them, all or none, in one transaction.

        The record is a line of the simulator's ``observations.jsonl`` (``Memory.observe``'s
        schema). A bad record rejects the whole batch with 422 and its path; a record already
        stored (same robot, dataset and key) adds nothing. The reply lists the new events' ids
        once they are durable.
        """
        try:
            body = json.loads(await request.body())
        except (json.JSONDecodeError, UnicodeDecodeError) as err:
            raise HTTPException(
                422, [{"loc": ["body"], "msg": f"not JSON: {err}", "type": "json_invalid"}]
            ) from None
        except RecursionError:
            raise HTTPException(
                422, [{"loc": ["body"], "msg": "nested too deeply", "type": "json_invalid"}]
            ) from None
        batch = body if isinstance(body, list) else [body]
        if not batch:
            raise HTTPException(
                422, [{"loc": ["body"], "msg": "an empty batch", "type": "value_error"}]
            )
        try:
            added = await host.call(host.observe, batch, robot, write=True)
        except ReadOnlyError as err:
            raise HTTPException(405, err.message, headers={"Allow": "GET"}) from None
        except BadRecordError as err:
            where: list[Any] = ["body", err.index] if isinstance(body, list) else ["body"]
            where += (err.field or "").split(".") if err.field else []
            raise HTTPException(
                422, [{"loc": where, "msg": err.message, "type": "value_error"}]
            ) from None
        except EggError as err:
            raise _http(err) from None
        return {"added": added, "already_stored": len(batch) - len(added)}

    @router.get("/ask", tags=["reasoning"], dependencies=read)
    async def ask(
        q: Annotated[str, Query(min_length=1, max_length=MAX_QUESTION, description="Question.")],
        now: Annotated[
            str | None, Query(description="ns or 'YYYY-MM-DD HH:MM:SS'; default: last observation.")
        ] = None,
        modality: Annotated[
            str | None, Query(description="text, binary, node, time_point, … (default detected).")
        ] = None,
        reasoner: Annotated[str | None, Query(description="One of the served reasoners.")] = None,
    ) -> Response:
        """Answer a question (§V-B): value, modality, confidence, evidence, explanation, program."""

        def answer() -> dict[str, Any]:
            memory = host.memory_for(reasoner)
            graph = memory.graph
            moment = memory.now_of(payloads.parse_time(graph, now, "now"))
            began = time.perf_counter()
            result = memory.ask(q, modality=modality, now=moment)
            out = result.to_json()
            kinds = payloads.evidence_kinds(graph, result, moment)
            out["evidence_by_kind"] = kinds
            out.update(payloads.evidence_events(graph, kinds))
            out["now"] = moment
            out["reasoner"] = reasoner or host.reasoner
            out["elapsed_ms"] = round((time.perf_counter() - began) * 1000, 3)
            return out

        return await respond(answer)

    @router.post("/prune", tags=["reasoning"], dependencies=read)
    async def prune(request: PruneRequest) -> Response:
        """Prune G to G_Q with the staged strategy (§V-B) and return G_Q as a graph document."""

        def run() -> dict[str, Any]:
            from eggraph.formats import FORMATS

            memory = host.memory_for(None)
            graph = memory.graph
            if request.question is not None:
                moment = memory.now_of(request.now)
                result = plan_and_prune(graph, request.question, memory.planner, moment)
            else:
                window = None
                if request.time is not None:
                    start, end = request.time.start, request.time.end
                    window = TimeWindow(
                        payloads.parse_time(graph, str(start), "time.start")
                        if start is not None
                        else None,
                        payloads.parse_time(graph, str(end), "time.end")
                        if end is not None
                        else None,
                    )
                selection = Selection(
                    time=window,
                    rooms=frozenset(graph.resolve_room(r).id for r in request.rooms)
                    if request.rooms is not None
                    else None,
                    objects=frozenset(graph.resolve_object(o).id for o in request.objects),
                    events=frozenset(_event(graph, e) for e in request.events),
                )
                result = staged_prune(graph, selection)
            view = result.view
            text = FORMATS[request.format](payloads.subgraph(view))
            chosen = result.selection
            return {
                "format": request.format,
                "selection": {
                    "time": [chosen.time.start, chosen.time.end] if chosen.time else None,
                    "rooms": sorted(chosen.rooms) if chosen.rooms is not None else None,
                    "objects": sorted(chosen.objects),
                    "events": sorted(chosen.events),
                },
                "kept": view.summary(),
                "graph": json.loads(text),
            }

        return await respond(run)

    @router.get("/events", tags=["memory"], dependencies=read)
    async def get_events(
        start: Annotated[str | None, Query(description="ns or wall-clock text.")] = None,
        end: Annotated[str | None, Query(description="ns or wall-clock text.")] = None,
        room: Annotated[str | None, Query(max_length=200)] = None,
        object: Annotated[str | None, Query(max_length=200)] = None,
        robot: Annotated[str | None, Query(max_length=200)] = None,
        offset: Annotated[int, Query(ge=0)] = 0,
        limit: Annotated[int, Query(ge=1, le=payloads.MAX_PAGE)] = 100,
        spread: Annotated[
            bool, Query(description="A page spread evenly over all matches, not the first.")
        ] = False,
    ) -> Response:
        """Return a page of the events overlapping a window, in a room, with an object, by a robot."""

        def select() -> dict[str, Any]:
            graph = host.graph
            return payloads.select_events(
                graph,
                start=payloads.parse_time(graph, start, "start"),
                end=payloads.parse_time(graph, end, "end"),
                room=room,
                obj=object,
                robot=robot,
                offset=offset,
                limit=limit,
                spread=spread,
            )

        return await respond(select)

    @router.get("/objects", tags=["memory"], dependencies=read)
    async def get_objects(
        at: Annotated[
            str | None, Query(description="ns or wall-clock; default: last seen.")
        ] = None,
        offset: Annotated[int, Query(ge=0)] = 0,
        limit: Annotated[int, Query(ge=1, le=payloads.MAX_PAGE * 10)] = 1000,
    ) -> Response:
        """Return a page of objects with their position and room at a time (the floor plan's)."""

        def select() -> dict[str, Any]:
            graph = host.graph
            return payloads.objects_at(graph, payloads.parse_time(graph, at, "at"), offset, limit)

        return await respond(select)

    @router.get("/objects/{name}", tags=["memory"], dependencies=read)
    async def get_object(name: str) -> Response:
        """Return an object (name or id): attributes, position and state histories, its events."""
        return await respond(lambda: payloads.object_json(host.graph, name))

    @router.get("/summary", tags=["memory"], dependencies=read)
    async def summary() -> Response:
        """Return counts, time span, timezone, robots and rooms with their extents."""

        def make() -> dict[str, Any]:
            graph = host.graph
            key = (len(graph.events), len(graph.objects), len(graph.rooms))
            if summary_cache.get("key") != key:
                summary_cache["value"] = payloads.summary_json(graph)
                summary_cache["key"] = key
            value: dict[str, Any] = summary_cache["value"]
            return {**value, "read_only": host.read_only, "reasoners": list(host.reasoners)}

        return await respond(make)

    @router.get("/stream", tags=["memory"], dependencies=read)
    async def stream() -> StreamingResponse:
        """Server-sent events: ``hello`` with the event count, then one ``event`` per new event."""
        count = await host.call(lambda: len(host.graph.events))
        try:
            frames = broadcaster.subscribe({"events": count})
        except Full:
            raise HTTPException(
                503, "too many open streams", headers={"Retry-After": "5"}
            ) from None
        return StreamingResponse(
            frames,
            media_type="text/event-stream",
            headers={"Cache-Control": "no-store", "X-Accel-Buffering": "no"},
        )

    return router


def _event(graph: Any, event_id: int) -> int:
    if event_id not in graph.events:
        raise LookupFailed(f"no event with id {event_id}", field="events")
    return event_id

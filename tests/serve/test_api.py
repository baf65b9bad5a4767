"""Every ``/v1`` endpoint against the real server: answers, pages, histories, G_Q, ingest."""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path

import httpx
import pytest

from eggraph.formats import detect_format, save
from eggraph.formats.native import native_to_graph
from eggraph.store import Store
from tests.serve.conftest import TOKEN, Running
from tests.store.records import make_records

AUTH = {"Authorization": f"Bearer {TOKEN}"}


def new_records(count: int, start: int = 1000) -> list[dict[str, object]]:
    """Return ``count`` records with keys the 30-event store does not hold."""
    return make_records(start + count, seed=7, batch="posted")[start:]


def test_health_says_what_holds_the_memory(running: Callable[..., Running], store: Path) -> None:
    server = running(store)
    body = httpx.get(f"{server.url}/v1/health").json()
    assert body["status"] == "ok"
    assert body["engine"] == "sqlite"
    assert body["read_only"] is False


def test_summary_counts_rooms_robots_and_span(running: Callable[..., Running], store: Path) -> None:
    server = running(store)
    body = httpx.get(f"{server.url}/v1/summary").json()
    assert body["events"] == 30
    assert body["timezone"] == "UTC"
    assert {r["name"] for r in body["rooms"]} == {"kitchen", "office", "hall"}
    assert all(r["extent"] is not None for r in body["rooms"])
    assert body["robots"] == {"r1": 30}
    assert body["start"] < body["end"]


def test_ask_returns_the_answer_with_evidence_program_and_trace(
    running: Callable[..., Running], store: Path
) -> None:
    server = running(store)
    body = httpx.get(f"{server.url}/v1/ask", params={"q": "Where is the red mug?"}).json()
    assert body["value"] in {"kitchen", "office", "hall"}
    assert body["modality"] == "text"
    assert body["confidence"] > 0
    assert body["evidence"]
    assert body["program"].startswith("location(")
    assert body["trace"]
    kinds = body["evidence_by_kind"]
    mug = httpx.get(f"{server.url}/v1/objects/red_mug_0").json()
    assert mug["id"] in kinds["objects"]
    # the answer rests on where the mug was last seen: that event is named and sent along
    assert kinds["seen_in"] == [mug["events"][-1]]
    assert [e["id"] for e in body["evidence_events"]] == kinds["events"] + kinds["seen_in"]


def test_ask_takes_now_modality_and_reasoner(running: Callable[..., Running], store: Path) -> None:
    server = running(store)
    first = httpx.get(f"{server.url}/v1/events", params={"limit": 1}).json()["events"][0]
    body = httpx.get(
        f"{server.url}/v1/ask",
        params={
            "q": "Was the phone used?",
            "now": first["end_text"],
            "modality": "binary",
            "reasoner": "offline",
        },
    ).json()
    assert body["modality"] == "binary"
    assert body["now"] == first["end"] // 10**9 * 10**9
    assert body["reasoner"] == "offline"


@pytest.mark.parametrize(
    ("params", "field"),
    [
        ({"q": "Where?", "reasoner": "llm"}, "reasoner"),
        ({"q": "Where?", "now": "yesterday-ish"}, "now"),
    ],
)
def test_ask_refuses_a_bad_parameter_naming_it(
    running: Callable[..., Running], store: Path, params: dict[str, str], field: str
) -> None:
    server = running(store)
    response = httpx.get(f"{server.url}/v1/ask", params=params)
    assert response.status_code == 422
    assert response.json()["detail"]["field"] == field


def test_ask_without_a_question_is_422(running: Callable[..., Running], store: Path) -> None:
    server = running(store)
    assert httpx.get(f"{server.url}/v1/ask").status_code == 422
    assert httpx.get(f"{server.url}/v1/ask", params={"q": "x" * 2001}).status_code == 422


def test_events_page_through_everything_in_start_order(
    running: Callable[..., Running], store: Path
) -> None:
    server = running(store)
    seen: list[dict[str, object]] = []
    offset: int | None = 0
    while offset is not None:
        page = httpx.get(f"{server.url}/v1/events", params={"limit": 7, "offset": offset}).json()
        assert page["total"] == 30
        seen += page["events"]
        offset = page["next_offset"]
    assert len(seen) == 30
    starts = [e["start"] for e in seen]
    assert starts == sorted(starts)
    assert len({e["id"] for e in seen}) == 30


def test_a_spread_page_samples_the_whole_window(
    running: Callable[..., Running], store: Path
) -> None:
    server = running(store)
    everything = httpx.get(f"{server.url}/v1/events", params={"limit": 100}).json()["events"]
    page = httpx.get(f"{server.url}/v1/events", params={"limit": 5, "spread": "true"}).json()
    assert page["total"] == 30
    assert page["next_offset"] is None
    assert [e["id"] for e in page["events"]] == [everything[k * 6]["id"] for k in range(5)]


def test_events_filter_by_window_room_object_and_robot(
    running: Callable[..., Running], store: Path
) -> None:
    server = running(store)
    everything = httpx.get(f"{server.url}/v1/events", params={"limit": 100}).json()["events"]
    window = {"start": everything[5]["start"], "end": everything[9]["end"]}
    page = httpx.get(f"{server.url}/v1/events", params=window).json()
    assert [e["id"] for e in page["events"]] == [e["id"] for e in everything[5:10]]
    kitchen = httpx.get(f"{server.url}/v1/events", params={"room": "kitchen"}).json()
    assert kitchen["total"] == sum(e["room"] == "kitchen" for e in everything)
    mug = httpx.get(
        f"{server.url}/v1/events", params={"object": "red_mug_0", "room": "kitchen"}
    ).json()
    expected = [
        e["id"]
        for e in everything
        if e["room"] == "kitchen" and any(o["name"] == "red_mug_0" for o in e["objects"])
    ]
    assert [e["id"] for e in mug["events"]] == expected
    assert httpx.get(f"{server.url}/v1/events", params={"robot": "r1"}).json()["total"] == 30
    assert httpx.get(f"{server.url}/v1/events", params={"robot": "r9"}).json()["total"] == 0


def test_events_refuse_unknown_rooms_and_bad_pages(
    running: Callable[..., Running], store: Path
) -> None:
    server = running(store)
    missing = httpx.get(f"{server.url}/v1/events", params={"room": "attic"})
    assert missing.status_code == 404
    assert missing.json()["detail"]["field"] == "rooms"
    assert httpx.get(f"{server.url}/v1/events", params={"limit": 5000}).status_code == 422
    assert httpx.get(f"{server.url}/v1/events", params={"start": "noon"}).status_code == 422


def test_object_has_attributes_histories_and_events(
    running: Callable[..., Running], store: Path
) -> None:
    server = running(store)
    mug = httpx.get(f"{server.url}/v1/objects/red_mug_0").json()
    assert mug["object_class"] == "mug"
    assert mug["positions"]
    times = [p["t"] for p in mug["positions"]]
    assert times == sorted(times)
    assert mug["position"] == mug["positions"][-1]["position"]
    assert mug["events"]
    by_id = httpx.get(f"{server.url}/v1/objects/{mug['id']}").json()
    assert by_id["name"] == "red_mug_0"
    assert httpx.get(f"{server.url}/v1/objects/unicorn_0").status_code == 404


def test_objects_at_a_time_are_where_they_were_then(
    running: Callable[..., Running], store: Path
) -> None:
    server = running(store)
    mug = httpx.get(f"{server.url}/v1/objects/red_mug_0").json()
    first = mug["positions"][0]
    page = httpx.get(f"{server.url}/v1/objects", params={"at": first["t"]}).json()
    row = next(o for o in page["objects"] if o["name"] == "red_mug_0")
    assert row["position"] == first["position"]
    assert page["total"] == len(page["objects"])


def test_prune_returns_g_q_as_a_native_graph(running: Callable[..., Running], store: Path) -> None:
    server = running(store)
    body = httpx.post(
        f"{server.url}/v1/prune", json={"objects": ["red_mug_0"], "rooms": ["kitchen"]}
    ).json()
    graph = native_to_graph(body["graph"])
    assert sorted(graph.events) == body["kept"]["events"]
    assert sorted(graph.objects) == body["kept"]["objects"]
    assert graph.object_named("red_mug_0")
    assert body["selection"]["objects"] == [graph.object_named("red_mug_0").id]


def test_prune_returns_reference_json_and_follows_a_question(
    running: Callable[..., Running], store: Path
) -> None:
    server = running(store)
    reference = httpx.post(
        f"{server.url}/v1/prune", json={"question": "Where is the phone?", "format": "reference"}
    ).json()
    assert detect_format(reference["graph"]) == "reference"
    assert reference["kept"]["objects"]
    window = httpx.post(
        f"{server.url}/v1/prune",
        json={"time": {"start": "2025-06-15 15:06:40", "end": None}, "events": [3]},
    )
    assert window.status_code == 200, window.text


@pytest.mark.parametrize(
    ("body", "status"),
    [
        ({"rooms": ["attic"]}, 404),
        ({"events": [99999]}, 404),
        ({"format": "xml"}, 422),
        ({"path": "/etc/passwd"}, 422),
        ({"time": {"start": "soon"}}, 422),
    ],
)
def test_prune_refuses_what_it_cannot_select(
    running: Callable[..., Running], store: Path, body: dict[str, object], status: int
) -> None:
    server = running(store)
    assert httpx.post(f"{server.url}/v1/prune", json=body).status_code == status


def test_post_one_event_makes_it_answerable_and_durable(
    running: Callable[..., Running], store: Path
) -> None:
    server = running(store)
    record = new_records(1)[0]
    response = httpx.post(f"{server.url}/v1/events", json=record, headers=AUTH)
    assert response.status_code == 200, response.text
    added = response.json()["added"]
    assert len(added) == 1
    event = httpx.get(f"{server.url}/v1/events", params={"start": record["start"]}).json()
    assert event["events"][0]["id"] == added[0]
    again = httpx.post(f"{server.url}/v1/events", json=record, headers=AUTH).json()
    assert again == {"added": [], "already_stored": 1}
    with Store.open(store, create=False) as opened:
        assert opened.count("events") == 31


def test_post_a_batch_with_a_robot(running: Callable[..., Running], store: Path) -> None:
    server = running(store)
    batch = new_records(5)
    body = httpx.post(
        f"{server.url}/v1/events", json=batch, params={"robot": "r2"}, headers=AUTH
    ).json()
    assert len(body["added"]) == 5
    assert httpx.get(f"{server.url}/v1/events", params={"robot": "r2"}).json()["total"] == 5


def test_a_batch_with_one_bad_record_adds_nothing_and_names_the_field(
    running: Callable[..., Running], store: Path
) -> None:
    server = running(store)
    batch = new_records(4)
    mug = next(iter(batch[2]["objects"]))  # type: ignore[call-overload]
    batch[2]["objects"][mug]["first_position"] = [1.0, "two", 3.0]  # type: ignore[index]
    response = httpx.post(f"{server.url}/v1/events", json=batch, headers=AUTH)
    assert response.status_code == 422
    assert response.json()["detail"][0]["loc"] == ["body", 2, "objects", mug, "first_position", "1"]
    assert httpx.get(f"{server.url}/v1/summary").json()["events"] == 30
    with Store.open(store, create=False) as opened:
        assert opened.count("events") == 30
    good = httpx.post(f"{server.url}/v1/events", json=batch[:2], headers=AUTH).json()
    assert len(good["added"]) == 2


@pytest.mark.parametrize(
    ("content", "where"),
    [
        (b"{not json", ["body"]),
        (b"[]", ["body"]),
        (b'"a string"', ["body"]),
        (b"[1, 2]", ["body", 0]),
        (b'{"batch": "b"}', ["body", "event"]),
    ],
)
def test_a_malformed_body_is_422_with_its_path(
    running: Callable[..., Running], store: Path, content: bytes, where: list[object]
) -> None:
    server = running(store)
    response = httpx.post(f"{server.url}/v1/events", content=content, headers=AUTH)
    assert response.status_code == 422
    assert response.json()["detail"][0]["loc"] == where


def test_a_graph_file_is_served_read_only(
    running: Callable[..., Running], store: Path, tmp_path: Path
) -> None:
    with Store.open(store, create=False) as opened:
        graph = opened.load()
    path = tmp_path / "graph.json"
    save(graph, path)
    server = running(path)
    assert httpx.get(f"{server.url}/v1/health").json()["read_only"] is True
    assert httpx.get(f"{server.url}/v1/summary").json()["events"] == 30
    response = httpx.post(f"{server.url}/v1/events", json=new_records(1), headers=AUTH)
    assert response.status_code == 405
    assert "read-only" in response.json()["detail"]
    assert response.headers["allow"] == "GET"


def test_the_explorer_ships_from_the_package_with_a_strict_policy(
    running: Callable[..., Running], store: Path
) -> None:
    server = running(store)
    page = httpx.get(f"{server.url}/")
    assert page.status_code == 200
    assert "<title>eggraph explorer</title>" in page.text
    assert "script-src 'self'" in page.headers["content-security-policy"]
    for name in ("explorer.js", "explorer.css", "favicon.svg"):
        assert httpx.get(f"{server.url}/static/{name}").status_code == 200
    for name in ("../app.py", "..%2F__init__.py", "%2Fetc%2Fpasswd", "index.htm"):
        assert httpx.get(f"{server.url}/static/{name}").status_code == 404
    assert "/v1/ask" in json.dumps(httpx.get(f"{server.url}/openapi.json").json())

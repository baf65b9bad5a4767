"""``Memory`` and ``egg ask``: pluggable reasoners, the now argument, evidence, never raising."""

from __future__ import annotations

import json
import logging
from datetime import datetime
from pathlib import Path

import pytest
from typer.testing import CliRunner

from eggraph.cli import app
from eggraph.clock import parse_wall, zone
from eggraph.errors import ReasonerError
from eggraph.formats import save
from eggraph.graph import EventGroundingGraph, View
from eggraph.prune import Selection, plan_and_prune
from eggraph.reason.base import Answer, Modality
from eggraph.reason.memory import REASONERS, Memory, Reasoner, register_reasoner
from eggraph.reason.offline import OfflineEngine, OfflinePlanner

from .conftest import NOW, TZ


def test_now_may_be_text_an_aware_datetime_or_ns(office_graph: EventGroundingGraph) -> None:
    """The three forms of now give the same answer; the default is the last observation."""
    memory = Memory(office_graph)
    question = "When did I last make coffee?"
    moment = datetime(2025, 7, 15, 12, 0, tzinfo=zone(TZ))
    values = {
        memory.ask(question, now="2025-07-15 12:00:00").value,
        memory.ask(question, now=moment).value,
        memory.ask(question, now=parse_wall("2025-07-15 12:00:00", TZ)).value,
    }
    assert values == {"2025-07-14 08:55:00"}
    assert memory.ask(question).value == "2025-07-16 08:30:00"


def test_answers_cite_nodes_and_edges_that_exist(office_graph: EventGroundingGraph) -> None:
    """Every evidence id is a node or an edge of the graph, and the explanation names them."""
    memory = Memory(office_graph)
    for question in (
        "Which mug did I drink from yesterday?",
        "Where is the steel bottle?",
        "Was the red mug used to brew coffee?",
        "How long was the phone call?",
    ):
        answer = memory.ask(question, now=NOW)
        assert answer.confidence > 0, question
        assert answer.evidence, question
        for ident in answer.evidence:
            assert (
                office_graph.has_node(ident)
                or ident in office_graph.event_edges
                or (ident in office_graph.spatial_edges)
            )
        assert str(answer.evidence[0]) in answer.explanation


def test_unanswerable_questions_give_the_unknown_value_never_an_exception(
    office_graph: EventGroundingGraph,
) -> None:
    """Nonsense, empty text, an unknown object, a bad now or modality: unknown, confidence 0."""
    memory = Memory(office_graph)
    for question, modality, now in (
        ("", None, NOW),
        ("??? !!", None, NOW),
        ("When did I feed the cat?", None, NOW),
        ("Where is the purple umbrella?", Modality.POSITION, NOW),
        ("Where is the red mug?", "no-such-modality", NOW),
        ("Where is the red mug?", None, "not a time"),
    ):
        answer = memory.ask(question, modality=modality, now=now)
        assert answer.confidence == 0.0
        assert answer.explanation


def test_an_internal_failure_is_an_unknown_answer_and_is_logged(
    office_graph: EventGroundingGraph, caplog: pytest.LogCaptureFixture
) -> None:
    """A broken answerer cannot make ask() raise; the failure is logged with its traceback."""

    class Broken:
        def answer(self, question: str, modality: Modality, view: View, now: int) -> Answer:
            raise RuntimeError("boom")

    memory = Memory(office_graph, answerer=Broken())
    with caplog.at_level(logging.ERROR):
        answer = memory.ask("Where is the red mug?", now=NOW)
    assert answer.confidence == 0.0 and "boom" in answer.explanation
    assert "boom" in caplog.text


def test_reasoners_are_looked_up_by_name(office_graph: EventGroundingGraph) -> None:
    """A registered factory is used by name; an unknown name is an error that lists the known."""

    class Fixed:
        def answer(self, question: str, modality: Modality, view: View, now: int) -> Answer:
            return Answer("fixed", modality, 1.0)

    engine = OfflineEngine()
    register_reasoner("fixed-test", lambda graph: Reasoner(OfflinePlanner(engine), Fixed()))
    try:
        assert (
            Memory(office_graph, reasoner="fixed-test").ask("anything?", Modality.TEXT).value
            == "fixed"
        )
    finally:
        del REASONERS["fixed-test"]
    with pytest.raises(ReasonerError, match="offline"):
        Memory(office_graph, reasoner="nope")


def test_the_offline_planner_selects_the_paper_sets(office_graph: EventGroundingGraph) -> None:
    """The paper's example (§V-B): the mug I drank from yesterday — mugs merged with drinking."""
    planner = OfflinePlanner()
    now = parse_wall(NOW, TZ)
    result = plan_and_prune(
        office_graph, "Where is the mug that I drank coffee from yesterday?", planner, now
    )
    selection: Selection = result.selection
    names = {office_graph.objects[o].name for o in result.objects_star}
    assert selection.time is not None and selection.time.start is not None
    assert names == {"blue_mug_1"}
    assert {office_graph.events[e].summary for e in result.events_star} == {
        "The person drinks coffee from the blue mug at the counter."
    }


def test_room_predicates_do_not_prune_by_room(office_graph: EventGroundingGraph) -> None:
    """ "Is the mug in the office?" asks about the room; "what did I do in the office?" filters by it."""
    planner = OfflinePlanner()
    now = parse_wall(NOW, TZ)
    assert planner.stage1("Is the red mug in the office?", office_graph, now)[1] is None
    rooms = planner.stage1("What did I do in the office yesterday?", office_graph, now)[1]
    assert rooms is not None and {office_graph.rooms[r].name for r in rooms} == {"office"}


def test_egg_ask_prints_the_answer_and_json(
    office_graph: EventGroundingGraph, tmp_path: Path
) -> None:
    """``egg ask`` answers in text or JSON; bad options are one line and exit status 2."""
    path = tmp_path / "office.json"
    save(office_graph, path)
    runner = CliRunner()
    plain = runner.invoke(app, ["ask", str(path), "Where did I make tea?", "--now", NOW])
    assert plain.exit_code == 0, plain.output
    assert plain.output.splitlines()[0] == "coffee room"
    as_json = runner.invoke(
        app, ["ask", str(path), "When did I make tea?", "--json", "--modality", "time_interval"]
    )
    doc = json.loads(as_json.output)
    assert doc["modality"] == "time_interval"
    assert doc["value"] == ["2025-07-15 09:00:00", "2025-07-15 09:08:00"]
    bad = runner.invoke(app, ["ask", str(path), "x", "--modality", "colour"])
    assert bad.exit_code == 2
    late = runner.invoke(app, ["ask", str(path), "x", "--now", "tomorrow"])
    assert late.exit_code == 2

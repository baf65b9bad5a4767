"""Question programs: compiled from the reading, printed, evaluated with a trace of ids."""

from __future__ import annotations

from pathlib import Path

import pytest
from typer.testing import CliRunner

from eggraph.cli import app
from eggraph.clock import parse_wall
from eggraph.formats import save
from eggraph.graph import EventGroundingGraph
from eggraph.reason.memory import Memory
from eggraph.reason.offline import OfflineEngine
from eggraph.reason.offline.program import Choose, Relate, Scan, compile_program
from tests.reason.conftest import NOW, TZ


def _program(graph: EventGroundingGraph, question: str) -> object:
    analysis = OfflineEngine().analysis(graph, question, parse_wall(NOW, TZ))
    return compile_program(analysis, TZ)


def test_an_anchored_question_compiles_to_a_relation_of_two_scans(
    office_graph: EventGroundingGraph,
) -> None:
    """ "right after making coffee": the main scan related to the anchor's, immediately."""
    program = _program(office_graph, "What did I do right after making coffee?")
    node = program.root.events  # type: ignore[attr-defined]
    assert isinstance(node, Relate)
    assert node.relation == "after" and node.immediate and node.anchors == "last"
    assert node.anchor.activity == ("making coffee",)
    assert str(program).startswith("activity(relate(immediately after")


def test_ordinals_and_ranks_compile_to_a_choice(office_graph: EventGroundingGraph) -> None:
    """The n-th occasion, the longest one: a ``Choose`` over the scan."""
    second = _program(office_graph, "When did I make coffee for the second time?")
    node = second.root.events  # type: ignore[attr-defined]
    assert isinstance(node, Choose) and node.how == "nth 2" and isinstance(node.source, Scan)
    longest = _program(office_graph, "What was my longest phone call?").root.events  # type: ignore[attr-defined]
    assert isinstance(longest, Choose) and longest.how == "longest"


def test_words_the_graph_lacks_are_printed_as_missing_or_ignored(
    office_graph: EventGroundingGraph,
) -> None:
    """A thing never observed is 'missing' (it vetoes); a filler word is 'ignored'."""
    assert "missing='microwave'" in str(_program(office_graph, "Did I use the microwave?"))
    assert "ignored='session'" in str(_program(office_graph, "When was my last coffee session?"))


@pytest.mark.parametrize(
    ("question", "steps"),
    [
        ("When did I make coffee for the second time?", ["scan(", "choose(nth 2) -> event"]),
        ("Where is the red mug?", ["target -> red_mug_0", "location -> 'coffee room'"]),
        ("What did I do right after making coffee?", ["anchor events", "relate(", "choose("]),
    ],
)
def test_the_answer_carries_its_program_and_trace(
    office_graph: EventGroundingGraph, question: str, steps: list[str]
) -> None:
    """Every step the answer rests on is in the trace, in order, with ids."""
    answer = Memory(office_graph).ask(question, now=NOW)
    assert answer.program
    trace = list(answer.trace)
    at = 0
    for step in steps:
        found = [i for i, line in enumerate(trace) if step in line and i >= at]
        assert found, f"{step!r} not in {trace}"
        at = found[0]


def test_egg_ask_explain_prints_the_program(
    office_graph: EventGroundingGraph, tmp_path: Path
) -> None:
    """``egg ask --explain``: the answer, then the program and its numbered steps."""
    path = tmp_path / "office.json"
    save(office_graph, path)
    out = CliRunner().invoke(
        app,
        [
            "ask",
            str(path),
            "When did I make coffee for the second time?",
            "--now",
            NOW,
            "--explain",
        ],
    )
    assert out.exit_code == 0, out.output
    lines = out.output.splitlines()
    assert lines[0] == "2025-07-15 13:00:00"
    assert lines[2].startswith("program: time(choose(nth 2, scan(activity='make coffee')))")
    assert lines[3].startswith("  1. scan(activity='make coffee') -> events")
    assert any(line.startswith("  2. choose(nth 2) -> event") for line in lines)


def test_between_two_occasions_keeps_what_happened_in_between(
    office_graph: EventGroundingGraph,
) -> None:
    """ "between X and Y" relates to two scans; "between my two X" to the last pair of X."""
    two = _program(office_graph, "What did I do between making coffee and washing the mug?")
    node = two.root.events  # type: ignore[attr-defined]
    assert isinstance(node, Relate) and node.relation == "between" and node.until is not None
    memory = Memory(office_graph)
    answer = memory.ask("What did I do between my two coffees?", now=NOW)
    (related,) = [line for line in answer.trace if line.startswith("relate(between")]
    assert related.endswith("-> events 25")  # between the last two coffee occasions, 24 and 26
    once = memory.ask("What did I do between the two times I made coffee yesterday?", now=NOW)
    assert once.confidence == 0  # one coffee that day: nothing to look between


def test_the_planner_derives_i_q_from_the_program(office_graph: EventGroundingGraph) -> None:
    """Stage 1's T_Q and L_Q are the main scan's window and rooms; a room the question asks
    about ("is the mug in the office?") is the query's, not a filter on events."""
    from eggraph.reason.offline import OfflinePlanner

    engine = OfflineEngine()
    planner = OfflinePlanner(engine)
    now = parse_wall(NOW, TZ)
    question = "What did I do in the office yesterday?"
    program = engine.program(office_graph, question, now)
    window, rooms = planner.stage1(question, office_graph, now)
    assert program.main is not None and rooms == program.main.room_ids
    assert {office_graph.rooms[r].name for r in rooms} == {"office"}
    assert window is not None and (window.start, window.end) == program.main.span
    asked = engine.program(office_graph, "Is the red mug in the office?", now)
    assert "in_room='office'" in str(asked)
    assert planner.stage1("Is the red mug in the office?", office_graph, now)[1] is None


def test_an_ordinal_inside_the_anchor_chooses_the_anchor_occasion(
    office_graph: EventGroundingGraph,
) -> None:
    """ "right after making coffee for the second time": the second coffee is the anchor."""
    program = _program(office_graph, "What did I do right after making coffee for the second time?")
    node = program.root.events  # type: ignore[attr-defined]
    assert isinstance(node, Relate) and node.anchors == "nth 2"
    answer = Memory(office_graph).ask(
        "What did I do right after making coffee for the second time?", now=NOW
    )
    first = Memory(office_graph).ask(
        "What did I do right after making coffee for the first time?", now=NOW
    )
    assert answer.value != first.value


def test_an_anchor_without_a_verb_borrows_the_main_clause_s(
    office_graph: EventGroundingGraph,
) -> None:
    """ "Did I make coffee with the red mug before the blue one?": the anchor is making coffee
    with the blue mug, and "before" means before the first such occasion."""
    program = _program(office_graph, "Did I make coffee in the red mug before the blue mug?")
    node = program.root.events  # type: ignore[attr-defined]
    assert isinstance(node, Relate) and node.anchors == "first"
    assert node.anchor.activity == node.events.activity


def test_every_morning_checks_the_mornings_of_every_day(office_graph: EventGroundingGraph) -> None:
    """ "every morning" is each day's morning, not this morning's window."""
    engine = OfflineEngine()
    analysis = engine.analysis(
        office_graph, "Did I make coffee every morning?", parse_wall(NOW, TZ)
    )
    assert analysis.every == "day" and analysis.every_part == (5, 12)
    assert analysis.time.start is None and analysis.time.ever

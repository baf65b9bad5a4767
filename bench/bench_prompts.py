"""Benchmark: the LLM reasoner's prompt sizes per phase over a simulated year (issue 14).

How it is made: the graph of ``egg sim --seed 12 --days 365 --no-render --activities-per-day
280 --observe-fraction 1`` (102,200 events; give ``--graph`` to reuse a built one, else
``--dataset`` is built first) and the simulator's 100 questions, each asked at its own ``now``.
The LLM planner and answerer talk to the tests' scripted chat-completions server on 127.0.0.1
(``tests/llm/fake_server.py``; no network), which replies what a careful model would: stage 1
the offline planner's T_Q and L_Q, stage 2 the offline planner's O_Q and E_Q — as event ids when
the prompt lists events, else as the listed activities those events belong to — and a null
answer. Every request's messages (system + user) are counted in o200k_base tokens, per phase.

Run: ``.venv/bin/python bench/bench_prompts.py --graph year.json --dataset year/``.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from collections import defaultdict
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from tests.llm.fake_server import FakeChatServer, Step, reply_json

from eggraph import load
from eggraph.clock import coerce_time, format_wall
from eggraph.eval.qa import load_qa
from eggraph.eval.tokens import count_tokens
from eggraph.graph import EventGroundingGraph, View
from eggraph.graph.levels import activity_key
from eggraph.ingest.builder import build_graph
from eggraph.prune import plan_and_prune, stage1_prune
from eggraph.reason.base import Modality
from eggraph.reason.llm.client import LLMClient
from eggraph.reason.llm.config import LLMConfig
from eggraph.reason.llm.prompts import candidate_lines, stage1_totals
from eggraph.reason.llm.reasoner import LLMAnswerer, LLMPlanner
from eggraph.reason.offline.planner import OfflinePlanner

NULL_ANSWERS: dict[str, Any] = {
    "answer_text": "unknown",
    "answer_binary": None,
    "answer_node": [],
    "answer_time_point": None,
    "answer_time_interval": None,
    "answer_duration": None,
    "answer_position": None,
}


class CarefulModel:
    """The scripted server's responder: the offline planner's choices, as a model would give."""

    def __init__(self, graph: EventGroundingGraph) -> None:
        self.graph = graph
        self.offline = OfflinePlanner()
        self.question = ""
        self.now = 0
        self.tokens: dict[str, list[int]] = defaultdict(list)
        self.over: list[tuple[str, int, str]] = []
        self.dump: Path | None = None

    def ask(self, question: str, now: int) -> None:
        """Set the question the next requests are about."""
        self.question, self.now = question, now

    def __call__(self, body: dict[str, Any]) -> Step:
        name = ((body.get("response_format") or {}).get("json_schema") or {}).get("name", "")
        text = "\n".join(str(m.get("content") or "") for m in body["messages"])
        phase = "answer" if name.startswith("answer_") else name
        self.tokens[phase].append(count_tokens(text))
        if self.tokens[phase][-1] > 4000:
            self.over.append((phase, self.tokens[phase][-1], self.question))
            if self.dump is not None:
                self.dump.write_text(text)
        graph, tz = self.graph, self.graph.timezone
        window, rooms = self.offline.stage1(self.question, graph, self.now)
        if name == "stage1":
            chosen = None
            if window is not None:
                chosen = {
                    "start": format_wall(window.start, tz) if window.start is not None else None,
                    "end": format_wall(window.end, tz) if window.end is not None else None,
                }
            return reply_json(
                {"reasoning": "offline", "time_window": chosen, "rooms": sorted(rooms or [])}
            )
        if name == "stage2":
            g1 = stage1_prune(graph, window, rooms)
            objects, events = self.offline.stage2(self.question, graph, g1, self.now)
            totals = stage1_totals(graph, window) if rooms is None else None
            listed = candidate_lines(g1, totals=totals)
            wanted = {activity_key(graph, graph.events[e]) for e in events}
            activities = [i for i, key in enumerate(listed.activities) if key in wanted]
            return reply_json(
                {
                    "reasoning": "offline",
                    "objects": sorted(objects),
                    "events": [] if listed.activities else sorted(events),
                    "activities": activities,
                    "episodes": [],
                }
            )
        answer = {"explanation": "none", "evidence": [], "confidence": 0.0}
        return reply_json({**answer, "answer": NULL_ANSWERS.get(name)})


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--dataset", type=Path, required=True, help="egg sim output (questions)")
    parser.add_argument("--graph", type=Path, help="the dataset's built graph (else built)")
    parser.add_argument("--limit", type=int, default=None, help="ask only the first N questions")
    parser.add_argument("--dump", type=Path, help="write the last prompt over 4,000 tokens here")
    args = parser.parse_args()
    began = time.perf_counter()
    graph = load(args.graph) if args.graph else build_graph(args.dataset, progress=False).graph
    loaded = time.perf_counter() - began
    records = load_qa(args.dataset / "questions.jsonl")[: args.limit]
    model = CarefulModel(graph)
    model.dump = args.dump
    with FakeChatServer([model] * (3 * len(records))) as server:
        client = LLMClient(LLMConfig(model="fake-model", base_url=server.base_url, retries=0))
        planner, answerer = LLMPlanner(client), LLMAnswerer(client)
        asked = time.perf_counter()
        for record in records:
            now = (
                coerce_time(record.now, graph.timezone)
                if record.now is not None
                else graph.last_observation() or 0
            )
            model.ask(record.question, now)
            staged = plan_and_prune(graph, record.question, planner, now)
            view: View = staged.view
            answerer.answer(record.question, Modality(record.modality), view, now)
        took = time.perf_counter() - asked
    print(
        f"{len(graph.events):,} events, {len(records)} questions; graph ready in {loaded:.1f} s, "
        f"asked in {took:.1f} s"
    )
    print("\n| phase | prompts | mean tokens | max tokens | ≤ 4,000 |")
    print("|---|---:|---:|---:|---:|")
    for phase in ("stage1", "stage2", "answer"):
        counts = model.tokens.get(phase, [])
        if counts:
            within = sum(c <= 4000 for c in counts)
            print(
                f"| {phase} | {len(counts)} | {statistics.mean(counts):,.0f} | {max(counts):,} | "
                f"{within}/{len(counts)} |"
            )
    for phase, tokens, question in model.over:
        print(f"over 4,000: {phase} {tokens:,} tokens: {question}")
    print(f"\ncommand: .venv/bin/python {' '.join(sys.argv)}")


if __name__ == "__main__":
    main()

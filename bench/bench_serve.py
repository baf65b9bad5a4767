"""Benchmark ``egg serve``: load, fuzzed bodies, clients that leave mid-request, and kill -9.

How it is made: bench_ask's synthetic lifetime graph (6 rooms, 48 objects, 14 activity kinds)
at ``--events`` events is put into a SQLite store, and ``egg serve`` itself is started on it as
a subprocess (rate limit off, a token for writes). Then:

- load: ``--clients`` concurrent clients (one asyncio process, httpx, keep-alive) for
  ``--seconds``; each request is an ask (``--ask-share``, bench_ask's 24 questions over every
  intent) or the ingest of one new record (a person moving one of the objects), back to back
  (``--think`` s between requests). Reported: errors (any non-2xx or failed request), ask
  latency p50/p99 as the client sees it, acknowledged events per second. A second run of the
  same clients asks only, to separate the server's own cost from what ingest adds;
- fuzz: ``--fuzz`` request bodies and query strings — mutated records (bit flips, truncation,
  wrong types, 10^30 times, NaN, deep nesting, bad UTF-8), random bytes, junk prune selections,
  odd questions and parameters — and ``--disconnects`` raw clients that leave mid-headers,
  mid-body or before the answer; every reply must be 4xx (or 2xx for a body that is still
  valid), never 5xx, and the server must still answer afterwards;
- kills: ``--kills`` times, writers post events while the server is killed with SIGKILL at a
  random moment; every event whose POST was acknowledged must be in the store, which must pass
  its integrity check, and the server must start again on it.

Run: ``.venv/bin/python bench/bench_serve.py [--events 100000] [--clients 100] [--seconds 60]``
"""

from __future__ import annotations

import argparse
import asyncio
import json
import os
import random
import signal
import socket
import statistics
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import httpx
from rich.console import Console
from rich.table import Table

sys.path.insert(0, str(Path(__file__).resolve().parent))

from bench_ask import QUESTIONS, build
from eggraph.store import Store

TOKEN = "bench-token"
EGG = str(Path(sys.executable).parent / "egg")
S = 1_000_000_000
ROOMS = ("kitchen", "office", "living room", "corridor", "meeting room", "bedroom")
OBJECTS = {"red_mug_0": "mug", "blue_bottle_1": "bottle", "green_book_2": "book"}


def free_port() -> int:
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return int(sock.getsockname()[1])


def make_store(events: int, folder: Path) -> tuple[Path, int]:
    """Put bench_ask's graph of ``events`` events into a new store; return it and its last time."""
    db = folder / f"serve{events}.db"
    graph = build(events)
    last = graph.last_observation() or 0
    with Store.open(db) as store:
        store.put(graph)
    return db, last


class Records:
    """New observation records, each a unique source, a minute after the one before."""

    def __init__(self, after: int, tag: str) -> None:
        self.t = after
        self.k = 0
        self.tag = tag
        self.rng = random.Random(tag)

    def next(self) -> dict[str, Any]:
        self.k += 1
        self.t += 60 * S
        start, end = self.t, self.t + 20 * S
        name = self.rng.choice(sorted(OBJECTS))
        a, b = (
            [round(self.rng.uniform(0, 50), 3), round(self.rng.uniform(0, 5), 3), 0.8] for _ in "ab"
        )
        return {
            "batch": f"bench-{self.tag}",
            "event": f"event_{self.k:07d}",
            "start": start,
            "end": end,
            "location": self.rng.choice(ROOMS),
            "event_description": f"A person moves the {name.rsplit('_', 1)[0].replace('_', ' ')}.",
            "poses": [
                {"timestamp": t, "camera_odom": [[a[0], a[1], 1.2], [0.0, 0.0, 0.0, 1.0]]}
                for t in (start, end)
            ],
            "objects": {
                name: {
                    "object_class": OBJECTS[name],
                    "description": "moved",
                    "first_position": a,
                    "last_position": b,
                    "first_timestamp": start,
                    "last_timestamp": end,
                }
            },
        }


class Server:
    """``egg serve`` on the store, as a subprocess."""

    def __init__(self, db: Path) -> None:
        self.port = free_port()
        self.url = f"http://127.0.0.1:{self.port}"
        env = {**os.environ, "EGG_BENCH_TOKEN": TOKEN}
        began = time.perf_counter()
        self.process = subprocess.Popen(
            [
                EGG,
                "serve",
                str(db),
                "--port",
                str(self.port),
                "--rate",
                "0",
                "--token-env",
                "EGG_BENCH_TOKEN",
                "--log-level",
                "warning",
            ],
            env=env,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
        )
        deadline = time.monotonic() + 600
        while True:
            try:
                if httpx.get(f"{self.url}/v1/health", timeout=2).status_code == 200:
                    break
            except httpx.HTTPError:
                pass
            if self.process.poll() is not None or time.monotonic() > deadline:
                raise RuntimeError("egg serve did not start")
            time.sleep(0.2)
        self.started_s = time.perf_counter() - began

    def alive(self) -> bool:
        try:
            return httpx.get(f"{self.url}/v1/health", timeout=30).status_code == 200
        except httpx.HTTPError:
            return False

    def stop(self) -> None:
        self.process.send_signal(signal.SIGTERM)
        try:
            self.process.wait(30)
        except subprocess.TimeoutExpired:
            self.process.kill()
            self.process.wait()

    def kill(self) -> None:
        self.process.send_signal(signal.SIGKILL)
        self.process.wait()


# -- load ------------------------------------------------------------------------------------


@dataclass
class Load:
    asks: list[float] = field(default_factory=list)
    ingests: list[float] = field(default_factory=list)
    acknowledged: int = 0
    errors: dict[str, int] = field(default_factory=dict)
    seconds: float = 0.0

    def error(self, kind: str) -> None:
        self.errors[kind] = self.errors.get(kind, 0) + 1


async def load(
    url: str, clients: int, seconds: float, ask_share: float, think: float, last: int, tag: str
) -> Load:
    """Run ``clients`` clients against ``url`` for ``seconds``; return what they saw."""
    out = Load()
    records = Records(last, tag)
    auth = {"Authorization": f"Bearer {TOKEN}"}
    limits = httpx.Limits(max_connections=clients, max_keepalive_connections=clients)
    async with httpx.AsyncClient(base_url=url, limits=limits, timeout=120) as client:
        deadline = time.perf_counter() + seconds

        async def one(rng: random.Random) -> None:
            while time.perf_counter() < deadline:
                began = time.perf_counter()
                try:
                    if rng.random() < ask_share:
                        question = rng.choice(QUESTIONS)[0]
                        response = await client.get("/v1/ask", params={"q": question})
                        took = out.asks
                    else:
                        response = await client.post(
                            "/v1/events", json=records.next(), headers=auth
                        )
                        took = out.ingests
                        if response.status_code == 200:
                            out.acknowledged += len(response.json()["added"])
                    if response.status_code != 200:
                        out.error(str(response.status_code))
                    else:
                        took.append(time.perf_counter() - began)
                except httpx.HTTPError as err:
                    out.error(type(err).__name__)
                if think:
                    await asyncio.sleep(rng.expovariate(1 / think))

        began = time.perf_counter()
        await asyncio.gather(*(one(random.Random(i)) for i in range(clients)))
        out.seconds = time.perf_counter() - began
    return out


def percentile(values: list[float], q: float) -> float:
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, int(q * len(ordered)))] * 1000 if ordered else float("nan")


def probe(url: str, last: int, repeat: int = 5) -> tuple[float, float]:
    """Return the median ask latency (ms) alone, and right after one ingest, one client."""
    records = Records(last + 5 * 10**14, "probe")
    auth = {"Authorization": f"Bearer {TOKEN}"}
    alone: list[float] = []
    after: list[float] = []
    with httpx.Client(base_url=url, timeout=600) as client:
        for _ in range(repeat):
            for times in (alone, after):
                if times is after:
                    client.post("/v1/events", json=records.next(), headers=auth)
                began = time.perf_counter()
                client.get("/v1/ask", params={"q": "Where is the red mug?"})
                times.append((time.perf_counter() - began) * 1000)
    return statistics.median(alone), statistics.median(after)


# -- fuzz ------------------------------------------------------------------------------------


def mutate(rng: random.Random, base: dict[str, Any]) -> bytes:
    """Return one malformed (or still valid) request body made from ``base``."""
    text = json.dumps(base)
    kind = rng.randrange(12)
    if kind == 0:  # flip bits
        raw = bytearray(text.encode())
        for _ in range(rng.randint(1, 8)):
            raw[rng.randrange(len(raw))] ^= 1 << rng.randrange(8)
        return bytes(raw)
    if kind == 1:  # truncate
        return text.encode()[: rng.randrange(len(text))]
    if kind == 2:  # random bytes
        return rng.randbytes(rng.randint(0, 2000))
    if kind == 3:  # deep nesting
        depth = rng.choice((100, 1000, 10_000, 100_000))
        return b"[" * depth + b"]" * depth
    doc = json.loads(text)
    if kind == 4:
        doc["start"] = rng.choice((10**30, -(10**30), "soon", None, [], 1.5e300))
    elif kind == 5:
        obj = next(iter(doc["objects"].values()))
        obj["first_position"] = rng.choice(
            ([float("nan"), 0, 0], [1e308, 1e308, 1e308], [1], "x", {})
        )
    elif kind == 6:
        del doc[rng.choice(sorted(doc))]
    elif kind == 7:
        doc["objects"] = rng.choice(([], "mug", {"": {}}, {str(i): {} for i in range(50)}))
    elif kind == 8:
        doc["poses"] = [{"timestamp": "now"}] * rng.randint(0, 50)
    elif kind == 9:
        doc = [doc, rng.choice((1, None, "x", [], {}))] * rng.randint(1, 5)
    elif kind == 10:
        doc["location"] = rng.choice(("", "x" * 100_000, "\u0000", "room\ud800"))
    else:
        doc["end"] = doc["start"] - rng.randint(1, 10**12)
    body = json.dumps(doc, allow_nan=True).encode("utf-8", "surrogatepass")
    if rng.random() < 0.1:
        body += b"\xff\xfe"
    return body


def fuzz(url: str, count: int, last: int) -> dict[str, Any]:
    """Send ``count`` fuzzed requests; return status counts and the 5xx seen."""
    rng = random.Random(12)
    records = Records(last + 10**15, "fuzz")
    auth = {"Authorization": f"Bearer {TOKEN}"}
    statuses: dict[int, int] = {}
    fives: list[str] = []
    odd = [
        "",
        " ",
        "?",
        "Where is the 🦄?",
        "x" * 1999,
        "\u0000",
        "%s%s%n",
        "' OR 1=1 --",
        "<script>alert(1)</script>",
    ]
    with httpx.Client(base_url=url, timeout=120) as client:
        for i in range(count):
            kind = i % 10
            if kind < 5:
                request = client.build_request(
                    "POST", "/v1/events", content=mutate(rng, records.next()), headers=auth
                )
            elif kind == 5:
                junk = rng.choice(
                    (
                        {"rooms": [rng.randbytes(5).hex()]},
                        {"time": {"start": 10**40}},
                        {"objects": [None]},
                        {"events": [-1, 10**20]},
                        {"question": "x" * 3000},
                        {"format": "xml"},
                        [1, 2],
                        "x",
                        {"now": "noon", "question": "where?"},
                    )
                )
                request = client.build_request(
                    "POST", "/v1/prune", content=json.dumps(junk).encode()
                )
            elif kind == 6:
                request = client.build_request(
                    "GET",
                    "/v1/ask",
                    params={
                        "q": rng.choice(odd) + rng.choice(QUESTIONS)[0][: rng.randrange(40)],
                        "now": rng.choice(
                            ("", "0", "-1", "99999999999999999999999", "2025-13-45 99:99:99", "now")
                        ),
                        "modality": rng.choice(("", "text", "binary", "bogus", "node")),
                    },
                )
            elif kind == 7:
                request = client.build_request(
                    "GET",
                    "/v1/events",
                    params={
                        "start": rng.choice(("", "-5", "1e9", "x", str(10**30))),
                        "limit": rng.choice(("0", "1", "1000", "1001", "-3", "x")),
                        "offset": rng.choice(("0", "-1", str(10**12), "y")),
                        "room": rng.choice(("", "kitchen", "attic", "0", "99999")),
                    },
                )
            elif kind == 8:
                request = client.build_request(
                    "GET",
                    f"/v1/objects/{rng.choice(('red_mug_0', '..%2F..%2Fetc%2Fpasswd', '%00', '999999', 'x' * 300))}",
                )
            else:
                request = client.build_request(
                    "POST",
                    "/v1/events",
                    content=mutate(rng, records.next()),
                    headers={
                        "Authorization": rng.choice(("Bearer", "Bearer x", "Basic " + TOKEN, ""))
                    },
                )
            try:
                response = client.send(request)
                statuses[response.status_code] = statuses.get(response.status_code, 0) + 1
                if response.status_code >= 500:
                    fives.append(
                        f"{request.method} {request.url.path} → {response.status_code}: {response.text[:120]}"
                    )
            except httpx.HTTPError as err:
                statuses[-1] = statuses.get(-1, 0) + 1
                fives.append(f"{request.method} {request.url.path} → {type(err).__name__}")
    return {"statuses": statuses, "fives": fives}


def disconnects(port: int, count: int) -> int:
    """Open ``count`` raw connections that leave mid-request; return how many were made."""
    rng = random.Random(5)
    heads = [
        b"GET /v1/ask?q=Where%20is%20the%20red%20mug",
        b"GET /v1/ask?q=Which%20mug%20was%20used%20most%20often%20for%20coffee%3F HTTP/1.1\r\nHost: x\r\n\r\n",
        b"POST /v1/events HTTP/1.1\r\nHost: x\r\nContent-Length: 5000\r\nAuthorization: Bearer "
        + TOKEN.encode()
        + b'\r\n\r\n[{"batch":',
        b'POST /v1/prune HTTP/1.1\r\nHost: x\r\nTransfer-Encoding: chunked\r\n\r\n10\r\n{"objects": [',
        b"GET /v1/stream HTTP/1.1\r\nHost: x\r\n\r\n",
        b"POST /v1/events HTTP/1.1\r\nHost: x\r\nContent-Le",
    ]
    for _ in range(count):
        with socket.create_connection(("127.0.0.1", port), timeout=10) as sock:
            sock.sendall(rng.choice(heads))
            if rng.random() < 0.5:
                time.sleep(rng.random() * 0.05)
            sock.setsockopt(
                socket.SOL_SOCKET, socket.SO_LINGER, b"\x01\x00\x00\x00\x00\x00\x00\x00"
            )
    return count


# -- kills -----------------------------------------------------------------------------------


async def write_until_killed(
    url: str, records: Records, acknowledged: set[str], stop: asyncio.Event
) -> None:
    auth = {"Authorization": f"Bearer {TOKEN}"}
    async with httpx.AsyncClient(base_url=url, timeout=60) as client:
        while not stop.is_set():
            batch = [records.next() for _ in range(random.randint(1, 20))]
            try:
                response = await client.post("/v1/events", json=batch, headers=auth)
            except httpx.HTTPError:
                return
            if response.status_code == 200:
                acknowledged.update(f"{r['batch']}/{r['event']}" for r in batch)


def kill_trial(db: Path, server: Server, last: int, trial: int) -> dict[str, Any]:
    """Post while the server is SIGKILLed; check every acknowledged event is stored; restart."""
    acknowledged: set[str] = set()
    records = Records(last + (trial + 1) * 10**14, f"kill{trial}")

    async def run() -> None:
        stop = asyncio.Event()
        writers = [
            asyncio.create_task(write_until_killed(server.url, records, acknowledged, stop))
            for _ in range(4)
        ]
        deadline = time.monotonic() + 120
        while not acknowledged and time.monotonic() < deadline:
            await asyncio.sleep(0.05)
        await asyncio.sleep(random.uniform(0.5, 3.0))
        server.kill()
        stop.set()
        await asyncio.gather(*writers)

    asyncio.run(run())
    with Store.open(db, create=False) as store:
        problems = store.integrity_problems()
        held = store.known_sources("robot", "online")
    missing = acknowledged - held
    return {"acknowledged": len(acknowledged), "missing": len(missing), "problems": problems}


# -- report ----------------------------------------------------------------------------------


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--events", type=int, default=100_000)
    parser.add_argument("--clients", type=int, default=100)
    parser.add_argument("--seconds", type=float, default=60.0)
    parser.add_argument("--ask-share", type=float, default=0.9)
    parser.add_argument(
        "--think", type=float, default=0.0, help="mean seconds between a client's requests"
    )
    parser.add_argument("--fuzz", type=int, default=1000)
    parser.add_argument("--disconnects", type=int, default=200)
    parser.add_argument("--kills", type=int, default=3)
    args = parser.parse_args()
    console = Console()
    folder = Path(tempfile.mkdtemp(prefix="egg-bench-serve-"))
    began = time.perf_counter()
    db, last = make_store(args.events, folder)
    console.print(f"store of {args.events:,} events in {time.perf_counter() - began:.1f} s: {db}")
    server = Server(db)
    console.print(f"egg serve answering after {server.started_s:.1f} s")
    rows: list[tuple[str, str]] = [
        ("memory", f"{args.events:,} events (bench_ask's graph), SQLite"),
        ("server start (open store + index)", f"{server.started_s:.1f} s"),
    ]
    try:
        httpx.get(f"{server.url}/v1/ask", params={"q": "Where is the red mug?"}, timeout=600)
        alone, after = probe(server.url, last)
        rows.append(
            (
                "one client: ask / ask right after an ingest",
                f"{alone:.0f} / {after:.0f} ms (medians of 5)",
            )
        )
        for label, share in (("90 % ask / 10 % ingest", args.ask_share), ("asks only", 1.0)):
            # the index the previous phase's ingests made stale is rebuilt before timing starts
            httpx.get(f"{server.url}/v1/ask", params={"q": "Where is the red mug?"}, timeout=600)
            seen = asyncio.run(
                load(
                    server.url,
                    args.clients,
                    args.seconds,
                    share,
                    args.think,
                    last + len(rows) * 10**13,
                    label[:3],
                )
            )
            errors = sum(seen.errors.values())
            rows += [
                (
                    f"{label}: requests",
                    f"{len(seen.asks) + len(seen.ingests) + errors:,} in {seen.seconds:.0f} s ({args.clients} clients, think {args.think:g} s)",
                ),
                (f"{label}: errors", f"{errors}" + (f" {seen.errors}" if errors else "")),
                (
                    f"{label}: ask p50 / p99",
                    f"{percentile(seen.asks, 0.5):.0f} / {percentile(seen.asks, 0.99):.0f} ms ({len(seen.asks):,} asks, {len(seen.asks) / seen.seconds:.1f}/s)",
                ),
            ]
            if seen.ingests:
                rows.append(
                    (
                        f"{label}: ingest",
                        f"{seen.acknowledged / seen.seconds:.1f} events/s acknowledged; POST p50 / p99 {percentile(seen.ingests, 0.5):.0f} / {percentile(seen.ingests, 0.99):.0f} ms",
                    )
                )
        fuzzed = fuzz(server.url, args.fuzz, last)
        rows.append(
            (
                "fuzzed requests",
                f"{args.fuzz:,}: "
                + ", ".join(f"{k}×{v}" for k, v in sorted(fuzzed["statuses"].items())),
            )
        )
        rows.append(
            (
                "fuzz: 5xx or failed",
                f"{len(fuzzed['fives'])}"
                + (f" e.g. {fuzzed['fives'][:3]}" if fuzzed["fives"] else ""),
            )
        )
        made = disconnects(server.port, args.disconnects)
        rows.append(("clients gone mid-request", f"{made}; server alive after: {server.alive()}"))
        for trial in range(args.kills):
            result = kill_trial(db, server, last, trial)
            server = Server(db)
            rows.append(
                (
                    f"kill -9 #{trial + 1}",
                    f"{result['acknowledged']:,} acknowledged, {result['missing']} missing, integrity {'ok' if not result['problems'] else result['problems']}; restarted in {server.started_s:.1f} s",
                )
            )
    finally:
        server.stop()
    table = Table(title="egg serve under load and faults")
    table.add_column("measure")
    table.add_column("result")
    for row in rows:
        table.add_row(*row)
    console.print(table)
    console.print("command: " + " ".join(["python", "bench/bench_serve.py", *sys.argv[1:]]))


if __name__ == "__main__":
    main()

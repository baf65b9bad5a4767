"""``egg build --store``, ``egg export`` and the commands that read a store like a graph file."""

from __future__ import annotations

import json
import sqlite3
from pathlib import Path

from typer.testing import CliRunner

from eggraph.cli import app
from eggraph.formats import load
from eggraph.formats.native import dumps_native
from eggraph.store import SCHEMA_VERSION, Store
from tests.store.records import make_records, write_dataset

runner = CliRunner()


def test_build_into_a_store_then_ask_info_prune_and_export(tmp_path: Path) -> None:
    dataset = write_dataset(tmp_path / "ds", make_records(40, seed=5))
    db = str(tmp_path / "m.db")
    done = runner.invoke(app, ["build", str(dataset), "--store", db, "--no-progress"])
    assert done.exit_code == 0, done.output
    again = runner.invoke(app, ["build", str(dataset), "--store", db, "--no-progress"])
    assert "0 added, 40 already" in again.output
    info = runner.invoke(app, ["info", db, "--json"])
    assert json.loads(info.output)["events"] == 40
    assert json.loads(info.output)["timezone"] == "Europe/Helsinki"
    ask = runner.invoke(app, ["ask", db, "Where is the red mug?"])
    assert ask.exit_code == 0 and ask.output.strip()
    pruned = runner.invoke(app, ["prune", db, "--robots", "robot", "--json"])
    assert len(json.loads(pruned.output)["events"]) == 40
    out = tmp_path / "g.json"
    assert runner.invoke(app, ["export", db, "-o", str(out)]).exit_code == 0
    with Store.open(db, create=False) as store:
        assert dumps_native(load(out)) == dumps_native(store.load())
    ref = tmp_path / "g.ref.json"
    assert (
        runner.invoke(app, ["export", db, "-o", str(ref), "--format", "reference"]).exit_code == 0
    )
    assert len(load(ref).events) == 40


def test_a_newer_store_fails_in_one_line(tmp_path: Path) -> None:
    db = tmp_path / "m.db"
    Store.open(db).close()
    with sqlite3.connect(db) as conn:
        conn.execute("UPDATE meta SET value = '99' WHERE key = 'schema_version'")
    result = runner.invoke(app, ["info", str(db)])
    assert result.exit_code == 2
    assert result.output.strip().splitlines() == [
        f"egg: {db}: schema version 99 is newer than this eggraph's {SCHEMA_VERSION}; "
        "upgrade eggraph to open it"
    ]


def test_build_needs_exactly_one_destination(tmp_path: Path) -> None:
    dataset = write_dataset(tmp_path / "ds", make_records(3))
    result = runner.invoke(app, ["build", str(dataset)])
    assert result.exit_code == 2
    assert "exactly one of --output and --store" in result.output

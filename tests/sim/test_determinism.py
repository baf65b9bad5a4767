"""Same seed and options give byte-identical datasets; another seed gives another history."""

from __future__ import annotations

import hashlib
from pathlib import Path

import pytest

from eggraph.errors import EggError
from eggraph.sim import simulate

from .conftest import TINY_CAMERA


def _digests(root: Path) -> dict[str, str]:
    return {
        p.relative_to(root).as_posix(): hashlib.sha256(p.read_bytes()).hexdigest()
        for p in sorted(root.rglob("*"))
        if p.is_file()
    }


def test_rendering_again_gives_the_same_bytes(rendered: Path, tmp_path: Path) -> None:
    again = tmp_path / "again"
    simulate(again, seed=3, days=1, camera=TINY_CAMERA, progress=False, questions=40)
    first, second = _digests(rendered), _digests(again)
    assert len(first) > 20
    assert first == second


def test_records_again_give_the_same_bytes_and_another_seed_differs(
    records: Path, tmp_path: Path
) -> None:
    simulate(tmp_path / "same", seed=3, days=2, render=False, progress=False, questions=60)
    simulate(tmp_path / "other", seed=4, days=2, render=False, progress=False, questions=60)
    assert _digests(tmp_path / "same") == _digests(records)
    other = _digests(tmp_path / "other")
    assert other["truth.json"] != _digests(records)["truth.json"]


def test_the_world_and_history_do_not_depend_on_rendering(rendered: Path, tmp_path: Path) -> None:
    simulate(tmp_path / "plain", seed=3, days=1, render=False, progress=False, questions=40)
    assert (tmp_path / "plain" / "questions.jsonl").read_bytes() == (
        rendered / "questions.jsonl"
    ).read_bytes()
    assert (tmp_path / "plain" / "object_captions.json").read_bytes() == (
        rendered / "object_captions.json"
    ).read_bytes()


def test_an_earlier_output_is_replaced_but_a_foreign_folder_is_refused(tmp_path: Path) -> None:
    target = tmp_path / "data"
    simulate(target, seed=2, days=1, render=False, progress=False, questions=5)
    before = _digests(target)
    simulate(target, seed=2, days=1, render=False, progress=False, questions=5)
    assert _digests(target) == before
    foreign = tmp_path / "foreign"
    foreign.mkdir()
    (foreign / "notes.txt").write_text("mine")
    with pytest.raises(EggError, match="not empty"):
        simulate(foreign, seed=2, days=1, render=False, progress=False)
    assert (foreign / "notes.txt").read_text() == "mine"

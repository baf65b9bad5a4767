"""Files eggraph writes get the umask's permissions, not a temp file's 0600."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from eggraph.fileio import creation_mode, write_atomic


@pytest.mark.parametrize("mask", [0o022, 0o077, 0o002])
def test_a_new_file_gets_the_mode_of_the_umask(tmp_path: Path, mask: int) -> None:
    old = os.umask(mask)
    try:
        assert creation_mode() == 0o666 & ~mask
        write_atomic(tmp_path / "graph.json", "{}")
    finally:
        os.umask(old)
    assert (tmp_path / "graph.json").stat().st_mode & 0o777 == 0o666 & ~mask
    assert (tmp_path / "graph.json").read_text() == "{}"


def test_rewriting_a_file_keeps_its_mode(tmp_path: Path) -> None:
    target = tmp_path / "graph.json"
    target.write_text("old")
    target.chmod(0o640)
    write_atomic(target, b"new")
    assert target.stat().st_mode & 0o777 == 0o640
    assert target.read_bytes() == b"new"
    assert [p.name for p in tmp_path.iterdir()] == ["graph.json"]

"""Small simulated datasets shared by the simulator's tests (made once per session in tmp)."""

from __future__ import annotations

from pathlib import Path

import pytest

from eggraph.sim import CameraSpec, simulate

TINY_CAMERA = CameraSpec().scaled(160, 120)


@pytest.fixture(scope="session")
def rendered(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """One rendered day (seed 3) at 160×120, three frames per event, 40 questions."""
    root = tmp_path_factory.mktemp("sim") / "rendered"
    simulate(root, seed=3, days=1, camera=TINY_CAMERA, progress=False, questions=40)
    return root


@pytest.fixture(scope="session")
def records(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """Two days (seed 3) as observation records, no frames."""
    root = tmp_path_factory.mktemp("sim") / "records"
    simulate(root, seed=3, days=2, render=False, progress=False, questions=60)
    return root

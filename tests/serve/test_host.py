"""The memory's thread: one call at a time, queued writes before queued reads, none starved."""

from __future__ import annotations

import threading

import pytest

from eggraph.serve import host as host_module
from eggraph.serve.host import _Worker


def queue_behind_a_blocker(worker: _Worker, calls: list[tuple[str, bool]]) -> list[str]:
    """Hold the thread, queue ``calls`` (name, is-write), release it; return the run order."""
    order: list[str] = []
    started, release = threading.Event(), threading.Event()

    def blocker() -> None:
        started.set()
        release.wait(10)

    worker.submit(blocker, ())
    assert started.wait(10)
    futures = [worker.submit(order.append, (name,), write=write) for name, write in calls]
    release.set()
    for future in futures:
        future.result(10)
    return order


def test_queued_writes_run_before_queued_reads() -> None:
    worker = _Worker()
    try:
        order = queue_behind_a_blocker(
            worker, [("r1", False), ("w1", True), ("r2", False), ("w2", True)]
        )
    finally:
        worker.stop()
    assert order == ["w1", "w2", "r1", "r2"]


def test_a_run_of_writes_lets_a_read_through(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(host_module, "WRITE_STREAK", 2)
    worker = _Worker()
    try:
        order = queue_behind_a_blocker(
            worker, [("r1", False), *((f"w{i}", True) for i in range(5))]
        )
    finally:
        worker.stop()
    assert order == ["w0", "w1", "r1", "w2", "w3", "w4"]


def test_an_error_reaches_the_caller_and_the_thread_goes_on() -> None:
    worker = _Worker()
    try:
        with pytest.raises(ZeroDivisionError):
            worker.submit(lambda: 1 / 0, ()).result(10)
        assert worker.submit(sum, ([1, 2],)).result(10) == 3
    finally:
        worker.stop()
    with pytest.raises(RuntimeError):
        worker.submit(sum, ([1],))

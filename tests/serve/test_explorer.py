"""The explorer in a real browser: Debian's chromium driven by Playwright over a simulated memory.

The memory is what a new user makes: ``egg sim --no-render`` then ``egg build --store``, in
``tmp_path``. The browser opens ``/``, asks "Where is the red mug?", and must show the answer,
highlight an evidence event on the timeline and the mug on the plan, take a live event from
the stream, and render a screenshot that is not blank. In CI a missing chromium fails; elsewhere
the test skips with the reason.
"""

from __future__ import annotations

import os
import subprocess
import sys
from collections.abc import Callable
from pathlib import Path

import cv2
import numpy as np
import pytest

from tests.serve.conftest import TOKEN, Running

CHROMIUM = Path("/usr/bin/chromium")
ARGS = [
    "--no-sandbox",
    "--disable-gpu",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
]
EGG = str(Path(sys.executable).parent / "egg")


def _unavailable(reason: str) -> None:
    if os.environ.get("CI", "").lower() == "true":
        pytest.fail(f"the browser test is required in CI: {reason}")
    pytest.skip(reason)


@pytest.fixture
def simulated(tmp_path: Path) -> Path:
    """Return a store built from one simulated day (seed 1: it has a red mug)."""
    sim = tmp_path / "sim"
    db = tmp_path / "memory.db"
    subprocess.run(
        [EGG, "sim", "--seed", "1", "--days", "1", "--no-render", "-o", str(sim)],
        check=True,
        capture_output=True,
    )
    subprocess.run(
        [EGG, "build", str(sim), "--store", str(db), "--no-progress"],
        check=True,
        capture_output=True,
    )
    return db


def test_the_explorer_answers_and_highlights_the_evidence(
    running: Callable[..., Running], simulated: Path, tmp_path: Path
) -> None:
    try:
        from playwright.sync_api import sync_playwright
    except ImportError:
        _unavailable("playwright is not installed")
    if not CHROMIUM.exists():
        _unavailable("no /usr/bin/chromium (apt-get install chromium)")
    server = running(simulated)
    errors: list[str] = []
    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=str(CHROMIUM), args=ARGS)
        try:
            page = browser.new_page(viewport={"width": 1440, "height": 900})
            page.on("pageerror", lambda err: errors.append(str(err)))
            page.goto(server.url + "/")
            page.wait_for_selector("body[data-ready=true]", timeout=20_000)
            assert page.locator(".tl-event").count() == 10
            assert page.locator("#plan-svg circle.obj").count() > 5
            page.wait_for_selector("#live.on", timeout=10_000)

            page.fill("#ask-input", "Where is the red mug?")
            page.click("#ask-button")
            page.wait_for_selector(".tl-event.evidence, .tl-event.seen-in", timeout=20_000)
            value = page.locator("#answer-value").inner_text()
            assert "table" in value or "room" in value or "office" in value, value
            assert page.locator("#answer-confidence").inner_text().startswith("confidence ")
            assert "red_mug_0" in page.locator("#answer-explanation").inner_text()
            assert (page.locator("#answer-program").text_content() or "").startswith("location(")
            mug = page.locator("#object-list li.evidence").first.inner_text()
            assert mug.startswith("red_mug_0")
            assert page.locator("#plan-svg circle.obj.evidence").count() >= 1

            # hovering an event shows its summary, roles and time
            page.locator(".tl-event").first.hover()
            tip = page.locator("#tooltip").inner_text()
            assert "event" in tip and "2025-07-21" in tip

            # a posted event arrives on the timeline without a reload
            import httpx

            record = _record()
            added = httpx.post(
                f"{server.url}/v1/events",
                json=record,
                headers={"Authorization": f"Bearer {TOKEN}"},
            ).json()["added"]
            page.wait_for_selector(f".tl-event[data-id='{added[0]}']", timeout=10_000)

            shot = tmp_path / "explorer.png"
            page.screenshot(path=str(shot))
        finally:
            browser.close()
    assert errors == []
    image = cv2.imread(str(shot))
    assert image is not None and image.shape[:2] == (900, 1440)
    assert float(image.std()) > 10.0
    colours = np.unique(image.reshape(-1, 3)[::7], axis=0)
    assert len(colours) > 200


def _record() -> dict[str, object]:
    """Return a record in the simulated day's rooms, after its last event."""
    start = 1_753_103_000 * 10**9
    end = start + 30 * 10**9
    return {
        "batch": "live",
        "event": "event_0001",
        "start": start,
        "end": end,
        "location": "office",
        "event_description": "A person puts the red mug on the white desk.",
        "poses": [
            {"timestamp": t, "camera_odom": [[7.0, 2.5, 1.25], [0.0, 0.0, 0.0, 1.0]]}
            for t in (start, end)
        ],
        "objects": {
            "red_mug_0": {
                "object_class": "mug",
                "description": "put down",
                "first_position": [6.5, 3.0, 0.8],
                "last_position": [7.2, 3.4, 0.78],
                "first_timestamp": start,
                "last_timestamp": end,
            }
        },
    }

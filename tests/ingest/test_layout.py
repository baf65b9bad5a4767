"""The event YAML reader: its JSON fast path for mask polygons always agrees with PyYAML."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml
from egg_synth import RED, Square, SynthDataset

from eggraph.ingest.layout import load_event_yaml


@pytest.mark.parametrize(
    "text",
    [
        "first_mask: [[97, 52], [97, 80],\n    [96, 81]]\nlast_mask: [[1, 2], [3, 4], [5, 6]]\n",
        "a: [1, 2]\nb: 'x [3, 4]'\n",  # a sequence inside quotes stays text
        'a: "[1, 2]"\n',
        "a: |\n  [1, 2]\n",  # ... and inside a block scalar
        "a: [010, 2]\n",  # YAML 1.1 octal, not JSON
        "a: [1., .5]\n",
        "a: [1, 2,]\n",
        "a: [[1, 2], [1e5, 3]]\n",  # '1e5' is a string to YAML 1.1
        "a: [-0, -1.5]\n",
        "a: []\n",
        "a: [1, 2]\nb: __egg_flow_0__\n",  # a value that looks like the placeholder
        "a: [1, 2] # comment\n",
        "objects_of_interest:\n  mug:\n    first_mask: [[0, 0], [4, 0], [4, 4]]\n",
    ],
)
def test_fast_path_reads_what_pyyaml_reads(text: str) -> None:
    assert load_event_yaml(text) == yaml.safe_load(text)


def test_fast_path_agrees_on_a_written_event(tmp_path: Path) -> None:
    ds = SynthDataset(tmp_path)
    _, path = ds.event(1, "kitchen", [Square("red_mug_0", "mug", RED, 30, 40)])
    text = path.read_text()
    assert load_event_yaml(text) == yaml.safe_load(text)

"""A process that appends records to a store one by one, printing each id once its append returned.

Run as ``python -m tests.store.ingest_worker STORE RECORDS.jsonl ROBOT``: the crash tests kill
it at random moments and the fleet tests run several at once.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

from eggraph import Memory


def main() -> None:
    """Observe every line of the records file, one transaction each."""
    location, records, robot = sys.argv[1], Path(sys.argv[2]), sys.argv[3]
    with Memory.open(location, robot=robot, dataset="crash") as memory:
        for line in records.read_text().splitlines():
            added = memory.observe(line)
            record = json.loads(line)
            print(f"{record['batch']}/{record['event']} {added}", flush=True)


if __name__ == "__main__":
    main()

"""Observation records: events already measured upstream, one JSON object per line.

The simulator's ``--no-render`` mode writes ``observations.jsonl`` instead of frames: per
observed event its interval (ns), room, description, the robot's poses, and per involved object
its class, role description, and position (m) and time (ns) at the first and last frame. It is
the same information the builder measures from an EGG-layout dataset (§V-A) — so records become
``EventObservation``s and the rest of the build is shared. Records carry no pixels, so under
``--reid appearance`` only class and 3D proximity can match them.
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Container, Mapping
from pathlib import Path
from typing import Any

from pydantic import BaseModel, ConfigDict, Field, ValidationError

from eggraph.errors import DatasetError
from eggraph.graph import ObservationPose, Pose
from eggraph.ingest.layout import Coord, Ns, first_problem
from eggraph.ingest.layout import Odom as _Odom
from eggraph.ingest.observe import EventObservation, Sighting

RECORDS_FILE = "observations.jsonl"


class _Pose(BaseModel):
    model_config = ConfigDict(extra="ignore")

    timestamp: Ns
    base_odom: _Odom | None = None
    camera_odom: _Odom


class _Object(BaseModel):
    model_config = ConfigDict(extra="ignore")

    object_class: str
    description: str = ""
    first_position: tuple[Coord, Coord, Coord] | None
    last_position: tuple[Coord, Coord, Coord] | None
    first_timestamp: Ns
    last_timestamp: Ns


class _Record(BaseModel):
    model_config = ConfigDict(extra="ignore")

    batch: str
    event: str
    start: Ns
    end: Ns
    location: str = Field(min_length=1)
    event_description: str | None = None
    poses: list[_Pose]
    objects: dict[str, _Object]


def read_records(
    path: Path, known: Container[str]
) -> tuple[list[EventObservation], list[tuple[str, str]], int]:
    """Return the records of ``path`` not in ``known`` (digests), the bad ones, and the known count.

    A bad line is returned as (``<file> line <n>``, reason naming the key) and does not stop the
    others; ``--append`` recognises a record by the digest of its line.
    """
    try:
        lines = path.read_text(encoding="utf-8").splitlines()
    except (OSError, UnicodeDecodeError) as err:
        raise DatasetError(f"cannot read: {err}", file=path) from err
    observations: list[EventObservation] = []
    bad: list[tuple[str, str]] = []
    already = 0
    for number, line in enumerate(lines, start=1):
        if not line.strip():
            continue
        digest = hashlib.sha256(line.encode("utf-8")).hexdigest()[:16]
        if digest in known:
            already += 1
            continue
        item = f"{path.name} line {number}"
        try:
            observations.append(_observation(line, digest))
        except DatasetError as err:
            bad.append(
                (
                    item,
                    DatasetError(err.message, file=f"{path}:{number}", field=err.field).one_line(),
                )
            )
    return observations, bad, already


def parse_record(record: str | Mapping[str, Any]) -> EventObservation:
    """Return the observation of one record: a line of ``observations.jsonl`` or its object.

    The digest is that of the line (an object is written as the canonical line the simulator
    writes: sorted keys, compact), so a record observed online and the same line read from a
    file are one source. A bad record raises ``DatasetError`` naming the key.
    """
    if isinstance(record, str):
        line = record.strip()
    else:
        line = json.dumps(record, sort_keys=True, separators=(",", ":"), ensure_ascii=False)
    return _observation(line, hashlib.sha256(line.encode("utf-8")).hexdigest()[:16])


def _observation(line: str, digest: str) -> EventObservation:
    try:
        # pydantic parses and validates the line in one pass (twice as fast as json.loads
        # and then validating the objects — a year of records spent 7 s there); a bad line is
        # read again the slow way, whose messages (Python's JSON errors) name the problem.
        record = _Record.model_validate_json(line)
    except ValidationError:
        record = _validated_slowly(line)
    if record.end < record.start:
        raise DatasetError(f"end {record.end} is before start {record.start}", field="end")
    poses = tuple(
        ObservationPose(
            p.timestamp,
            Pose(p.camera_odom[0], p.camera_odom[1]),
            Pose(p.base_odom[0], p.base_odom[1]) if p.base_odom is not None else None,
        )
        for p in record.poses
    )
    sightings = tuple(
        Sighting(
            label=name,
            object_class=obj.object_class,
            role=obj.description,
            first_t=obj.first_timestamp,
            last_t=obj.last_timestamp,
            first=obj.first_position,
            last=obj.last_position,
            appearance=None,
        )
        for name, obj in record.objects.items()
    )
    return EventObservation(
        key=f"{record.batch}/{record.event}",
        digest=digest,
        start=record.start,
        end=record.end,
        location=record.location,
        description=record.event_description or None,
        poses=poses,
        sightings=sightings,
    )


def _validated_slowly(line: str) -> _Record:
    """Return the record of ``line`` or raise ``DatasetError`` naming what is wrong with it."""
    try:
        return _Record.model_validate(json.loads(line))
    except json.JSONDecodeError as err:
        raise DatasetError(f"malformed JSON: {err.msg}") from None
    except ValidationError as err:
        key, message = first_problem(err)
        raise DatasetError(message, field=key) from None

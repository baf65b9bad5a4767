"""The store's relational schema, versioned, and the migrations between versions.

One schema serves both engines: ``TYPES`` names the few column types that differ. Every record
of the graph model has a table — ``nodes`` (one row per node id, so ids stay unique across node
kinds and edges can reference any spatial node by foreign key), ``rooms``, ``objects`` with their
``positions`` and ``states`` histories (one row per sample, ``seq`` its place in the time-sorted
history), ``events`` (interval, summary, room, mean camera position, the observation poses
packed in one column — a pose is never asked for alone), ``spatial_edges`` (interval and
relation) and ``event_edges`` (role and kind) — and ``sources`` records where each event came
from: (robot, dataset, source key), unique, so ingesting the same source twice adds nothing.
``meta`` holds the schema version, the scene timezone, the graph's attributes and the revision.

Every row that can change carries ``rev``, the store revision of the append that last wrote
it: a writer sharing a PostgreSQL store with others catches up by reading the rows newer than
its own revision.
"""

from __future__ import annotations

SCHEMA_VERSION = 1
"""The schema this eggraph writes; an older store is migrated on open, a newer one refused."""

TYPES = {
    "sqlite": {"INT": "INTEGER", "FLOAT": "REAL", "BYTES": "BLOB"},
    "postgresql": {"INT": "BIGINT", "FLOAT": "DOUBLE PRECISION", "BYTES": "BYTEA"},
}

_V1 = """
CREATE TABLE meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE nodes (id {INT} PRIMARY KEY, kind TEXT NOT NULL);
CREATE TABLE rooms (
    id {INT} PRIMARY KEY REFERENCES nodes(id), name TEXT NOT NULL UNIQUE,
    x {FLOAT} NOT NULL, y {FLOAT} NOT NULL, z {FLOAT} NOT NULL, bounds TEXT,
    layer TEXT NOT NULL, attributes TEXT NOT NULL, rev {INT} NOT NULL);
CREATE TABLE objects (
    id {INT} PRIMARY KEY REFERENCES nodes(id), name TEXT NOT NULL UNIQUE,
    object_class TEXT NOT NULL, caption TEXT NOT NULL, attributes TEXT NOT NULL,
    rev {INT} NOT NULL);
CREATE INDEX objects_rev ON objects(rev);
CREATE TABLE positions (
    object_id {INT} NOT NULL REFERENCES objects(id), seq {INT} NOT NULL, t {INT} NOT NULL,
    x {FLOAT} NOT NULL, y {FLOAT} NOT NULL, z {FLOAT} NOT NULL, PRIMARY KEY (object_id, seq));
CREATE TABLE states (
    object_id {INT} NOT NULL REFERENCES objects(id), seq {INT} NOT NULL, t {INT} NOT NULL,
    state TEXT NOT NULL, PRIMARY KEY (object_id, seq));
CREATE TABLE events (
    id {INT} PRIMARY KEY REFERENCES nodes(id), t_start {INT} NOT NULL, t_end {INT} NOT NULL,
    summary TEXT NOT NULL, room {INT} REFERENCES rooms(id),
    x {FLOAT}, y {FLOAT}, z {FLOAT}, poses {BYTES} NOT NULL, attributes TEXT,
    robot TEXT NOT NULL, rev {INT} NOT NULL, CHECK (t_end >= t_start));
CREATE INDEX events_rev ON events(rev);
CREATE INDEX events_robot ON events(robot, t_start);
CREATE TABLE spatial_edges (
    id {INT} PRIMARY KEY, parent {INT} NOT NULL REFERENCES nodes(id),
    child {INT} NOT NULL REFERENCES nodes(id), t_start {INT} NOT NULL, t_end {INT},
    relation TEXT NOT NULL, rev {INT} NOT NULL);
CREATE INDEX spatial_edges_rev ON spatial_edges(rev);
CREATE TABLE event_edges (
    id {INT} PRIMARY KEY, event {INT} NOT NULL REFERENCES events(id),
    node {INT} NOT NULL REFERENCES nodes(id), role TEXT NOT NULL, kind TEXT NOT NULL);
CREATE INDEX event_edges_event ON event_edges(event);
CREATE TABLE sources (
    robot TEXT NOT NULL, dataset TEXT NOT NULL, source_key TEXT NOT NULL,
    event {INT} NOT NULL REFERENCES events(id), digest TEXT NOT NULL,
    PRIMARY KEY (robot, dataset, source_key));
CREATE INDEX sources_event ON sources(event);
"""

MIGRATIONS: dict[int, str] = {1: _V1}
"""DDL that brings a store from version ``v - 1`` to ``v`` (version 0: an empty database)."""


def statements(version: int, engine: str) -> list[str]:
    """Return the DDL statements of migration ``version`` for ``engine``, one per item."""
    text = MIGRATIONS[version].format(**TYPES[engine])
    return [s.strip() for s in text.split(";") if s.strip()]

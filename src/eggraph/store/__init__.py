"""Durable, growing memories: one ``Store`` interface over SQLite (default) and PostgreSQL."""

from eggraph.store.engines import is_store, is_url
from eggraph.store.memory import StoredMemory, open_memory
from eggraph.store.schema import SCHEMA_VERSION
from eggraph.store.store import Source, Store

__all__ = ["SCHEMA_VERSION", "Source", "Store", "StoredMemory", "is_store", "is_url", "open_memory"]

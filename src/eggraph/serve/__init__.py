"""``egg serve``: the memory over HTTP for robots and planners, and a browser explorer for people."""

from eggraph.serve.app import Server, ServeSettings, create_app, open_host, serve
from eggraph.serve.host import MemoryHost

__all__ = ["MemoryHost", "ServeSettings", "Server", "create_app", "open_host", "serve"]

"""The browser explorer's files, shipped in the package and served from a fixed list.

The explorer is plain HTML, JavaScript and CSS (``eggraph/serve/static``): no CDN, no build
step, so it works on a robot with no network. Files are looked up in ``FILES`` by name — a
request never becomes a path on disk — and read once. The pages forbid every script, style and
connection not from this server (Content-Security-Policy), so a caption that holds markup
cannot run as code even if some rendering path missed escaping it.
"""

from __future__ import annotations

from functools import cache
from importlib.resources import files

from fastapi import APIRouter, HTTPException
from fastapi.responses import Response

FILES: dict[str, str] = {
    "index.html": "text/html; charset=utf-8",
    "explorer.js": "text/javascript; charset=utf-8",
    "explorer.css": "text/css; charset=utf-8",
    "favicon.svg": "image/svg+xml",
}

CSP = (
    "default-src 'none'; script-src 'self'; style-src 'self'; img-src 'self' data:; "
    "connect-src 'self'; base-uri 'none'; form-action 'none'; frame-ancestors 'none'"
)


@cache
def asset(name: str) -> bytes:
    """Return the bytes of the packaged file ``name`` (one of ``FILES``)."""
    return files("eggraph.serve").joinpath("static", name).read_bytes()


def _response(name: str) -> Response:
    return Response(
        asset(name),
        media_type=FILES[name],
        headers={
            "Content-Security-Policy": CSP,
            "X-Content-Type-Options": "nosniff",
            "Referrer-Policy": "no-referrer",
            "Cache-Control": "no-cache",
        },
    )


def assets_router() -> APIRouter:
    """Return the routes of the explorer: ``/`` and ``/static/<name>``."""
    router = APIRouter(include_in_schema=False)

    @router.get("/")
    async def index() -> Response:
        return _response("index.html")

    @router.get("/static/{name}")
    async def static(name: str) -> Response:
        if name not in FILES:
            raise HTTPException(404, "no such file")
        return _response(name)

    return router

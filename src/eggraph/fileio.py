"""Writing files safely: atomic replacement, with the permissions the user's umask gives.

``tempfile.mkstemp`` creates its file with mode 0600 so that no one else can read a temp file;
renaming it into place would keep that mode, and a graph or a report would then be readable by
its owner only. Every file eggraph writes gets the mode an ordinary ``open()`` would give it.
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path


def creation_mode() -> int:
    """Return the mode a new file gets from ``open()``: 0o666 without the process's umask.

    Linux reports the umask in ``/proc/self/status``; elsewhere it is read by setting it and
    setting it back (which another thread creating a file at that instant could notice).
    """
    try:
        for line in Path("/proc/self/status").read_text().splitlines():
            if line.startswith("Umask:"):
                return 0o666 & ~int(line.split()[1], 8)
    except (OSError, ValueError, IndexError):
        pass
    mask = os.umask(0o022)
    os.umask(mask)
    return 0o666 & ~mask


def write_atomic(path: str | Path, content: str | bytes) -> None:
    """Write ``content`` (text as UTF-8, or bytes) to ``path`` through a temp file and a rename.

    An interrupted write leaves the old file intact; readers never see half a file. A file
    that already exists keeps its mode; a new one gets ``creation_mode()``.
    """
    target = Path(path)
    target.parent.mkdir(parents=True, exist_ok=True)
    data = content.encode("utf-8") if isinstance(content, str) else content
    try:
        mode = target.stat().st_mode & 0o7777
    except OSError:
        mode = creation_mode()
    fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".tmp", dir=target.parent)
    try:
        with os.fdopen(fd, "wb") as handle:
            os.fchmod(handle.fileno(), mode)
            handle.write(data)
            handle.flush()
            os.fsync(handle.fileno())
        Path(tmp).replace(target)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise

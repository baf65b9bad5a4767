"""The one progress bar of long jobs (building, storing, reading a bag): to stderr, only on a
terminal, gone when done — so piped output and tests see nothing of it."""

from __future__ import annotations

from rich.console import Console
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeRemainingColumn


def counting_bar(label: str, progress: bool, *, eta: bool = True) -> Progress:
    """Return a bar that counts items ("measuring events 12/33"), with the time left if ``eta``."""
    console = Console(stderr=True)
    columns = [TextColumn(label), BarColumn(), MofNCompleteColumn()]
    if eta:
        columns.append(TimeRemainingColumn())
    return Progress(
        *columns,
        console=console,
        disable=not (progress and console.is_terminal),
        transient=True,
    )

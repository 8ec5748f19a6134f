"""The lines a deck prints as "TAG: name value name value ..." on the
engine's screen (screen.log): the derived contact model, a scene's
parameters, its results. Without numpy, so that the runner reads them
(workflow/run.py: the overlap peaks of every run) without importing it;
analysis.trajectory re-exports them."""
from __future__ import annotations

from pathlib import Path


class DataError(Exception):
    """A file a run wrote is missing, unfinished, truncated or malformed;
    the message names the file and what is wrong with it."""


def read_printed_lines(rundir: str | Path, tag: str) -> list[str]:
    """What a deck printed after "TAG:", one string per such line of
    screen.log, in order (none: an empty list)."""
    screen = Path(rundir) / "screen.log"
    if not screen.is_file():
        raise DataError(f"{screen}: missing engine output")
    return [line.split(":", 1)[1].strip()
            for line in screen.read_text(errors="replace").splitlines()
            if line.startswith(f"{tag}:")]


def read_printed_text(rundir: str | Path, tag: str) -> str:
    """What a deck printed after "TAG:" on the first such line of screen.log."""
    lines = read_printed_lines(rundir, tag)
    if not lines:
        raise DataError(f"{Path(rundir) / 'screen.log'}: no {tag} line")
    return lines[0]


def _numbers(text: str) -> dict[str, float]:
    words = text.split()
    return {k: float(v) for k, v in zip(words[::2], words[1::2])}


def read_printed(rundir: str | Path, tag: str) -> dict[str, float]:
    """The numbers a deck printed as one line "TAG: name value name value"
    (screen.log), e.g. the derived contact model or a scene's parameters."""
    return _numbers(read_printed_text(rundir, tag))


def read_printed_all(rundir: str | Path, tag: str) -> list[dict[str, float]]:
    """Every "TAG: name value ..." line of screen.log, as numbers, in order."""
    return [_numbers(text) for text in read_printed_lines(rundir, tag)]

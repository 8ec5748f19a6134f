"""What a deck declares, and which files it reads.

A deck's inputs are its `variable NAME index DEFAULT` lines and those of the
files it includes: LAMMPS and LIGGGHTS keep the first definition of an index
variable, so a `-var NAME VALUE` on the command line (which defines it
first) overrides the deck, and a scene that defines a shared input before
including the shared file sets its own default. Each input line carries an
annotation after `#:` that states its type and valid range:

    variable  e     index 0.95      #: real (0,1] [-]
    variable  side  index 30        #: int [1,inf) [-]
    variable  seed  index 15485863  #: seed
    variable  floor index moving    #: choice moving|stationary
    variable  bed   index bed.data  #: path
    variable  ck_t  index 0         #: internal      (set by the deck itself)

(types and ranges: workflow.schema). Variables of other styles (equal,
atom, string, loop) are derived by the deck, never inputs.

Includes are followed with `${decks}` and `${engine}` replaced, and every
other `${NAME}` replaced by the value given for NAME, if any; a file name
that still holds a variable is matched against every file it could be (a
glob), so `floor_${floor}.in` without a value for floor stands for
floor_moving.in and floor_stationary.in. Includes of files that are not
under decks/ (a run directory's checkpoint.in) are not followed.
"""
from __future__ import annotations

import hashlib
import re
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

DECKS = Path(__file__).resolve().parent.parent / "decks"
# set by the runner on every run: a user cannot give them
RESERVED = ("engine", "decks")

_VARIABLE = re.compile(r"^variable\s+(\S+)\s+(\S+)(?:\s+(.*))?$")
_INCLUDE = re.compile(r"^include\s+(\S+)")
_REFERENCE = re.compile(r"\$\{(\w+)\}|\$(\w)")
_DECKS_FILE = re.compile(r"(\$\{decks\}/[^\s'\"]+)")


@dataclass(frozen=True)
class Declaration:
    """One index variable: its default (the text after `index`, None for a
    variable declared with another style), the annotation after `#:` (None
    if there is none), and the file and line of its first definition."""

    name: str
    style: str
    default: str | None
    annotation: str | None
    path: Path
    line: int
    expression: str = ""        # what follows the style (an equal's formula)


def logical_lines(text: str):
    """(line number, command, annotation) of a deck's text: continuation
    lines (a trailing &) joined, comments removed; the annotation is the
    text after `#:` on the command's last physical line, or None."""
    pending, start = "", None
    for number, raw in enumerate(text.split("\n"), 1):
        annotation = None
        body = raw
        cut = _comment_start(raw)
        if cut is not None:
            comment = raw[cut:]
            body = raw[:cut]
            if comment.startswith("#:"):
                annotation = comment[2:].strip()
        body = body.rstrip()
        if start is None:
            start = number
        if body.endswith("&"):
            pending += body[:-1] + " "
            continue
        command = (pending + body).strip()
        pending = ""
        if command:
            yield start, command, annotation
        start = None


def file_lines(path: Path) -> tuple:
    """logical_lines of the file at `path`, read every time and parsed once
    per text (the parse, not the read, is what costs: a run's checks, its
    digest and the workflow's plan of every job read the same decks many
    times over). Keyed by the text itself, so an edit is never missed."""
    return _parsed(Path(path).read_text(errors="replace"))


@lru_cache(maxsize=1024)
def _parsed(text: str) -> tuple:
    return tuple(logical_lines(text))


def _comment_start(line: str) -> int | None:
    """Index of the # that starts a comment (not inside quotes), or None."""
    quote = None
    for i, ch in enumerate(line):
        if quote:
            if ch == quote:
                quote = None
        elif ch in "'\"":
            quote = ch
        elif ch == "#":
            return i
    return None


def _include_paths(target: str, engine: str | None, values: dict) -> list[Path]:
    """The files an include line may name (several when a variable in the
    name has no value here)."""
    def fill(match):
        name = match.group(1) or match.group(2)
        if name == "decks":
            return str(DECKS)
        if name == "engine" and engine:
            return engine
        if name in values:
            return str(values[name])
        return "\0"
    path = _REFERENCE.sub(fill, target)
    if "\0" not in path:
        found = deck_file(Path(path))
        return [found] if found is not None else []
    if not path.startswith(str(DECKS)):
        return []
    pattern = path.replace(str(DECKS) + "/", "", 1).replace("\0", "*")
    return sorted(p for p in DECKS.glob(pattern) if p.is_file())


@lru_cache(maxsize=4096)
def _resolved(path: Path) -> Path:
    """path.resolve(), once per path: a run's checks and digest walk the
    same includes several times, and each resolve asks the file system."""
    return path.resolve()


@lru_cache(maxsize=4096)
def deck_file(path: Path) -> Path | None:
    """The file `path` names, resolved, if it is a file under decks/
    (None otherwise): what an include or a command's ${decks}/... reads.
    The deck scans and the guards' walks (workflow.guards) ask it for the
    same paths many times over."""
    return _resolved(path) if path.is_file() and _resolved(path).is_relative_to(DECKS) \
        else None


def _walk(deck: Path, engine: str | None, values: dict, seen: list[Path], found: dict):
    deck = _resolved(deck)
    if deck not in seen:
        seen.append(deck)
    for number, command, annotation in file_lines(deck):
        if m := _VARIABLE.match(command):
            name, style, rest = m.group(1), m.group(2), m.group(3) or ""
            if name not in found:
                found[name] = Declaration(
                    name, style, rest.split()[0] if style == "index" and rest else None,
                    annotation if style == "index" else None, deck, number, rest.strip())
            elif style == "index" and annotation and found[name].annotation is None \
                    and found[name].style == "index":
                # the annotation may sit on a later definition of the same
                # input (a scene sets its own default, the shared file says
                # what the input is)
                d = found[name]
                found[name] = Declaration(d.name, d.style, d.default, annotation, d.path,
                                          d.line, d.expression)
        elif m := _INCLUDE.match(command):
            for path in _include_paths(m.group(1), engine, values):
                if _resolved(path) not in seen:
                    _walk(path, engine, values, seen, found)
        else:
            # a file under decks/ the command reads (a mesh, a data file)
            for ref in _DECKS_FILE.findall(command):
                for path in _include_paths(ref, engine, values):
                    if _resolved(path) not in seen:
                        seen.append(_resolved(path))


def scan(deck: Path, engine: str | None = None, values: dict | None = None
         ) -> tuple[dict[str, Declaration], list[Path]]:
    """(declarations by name, files read) of `deck` run on `engine` (None:
    either) with the input `values` given (they fix the includes whose names
    depend on them). The files read are the deck, its includes and every
    other file under decks/ a command names (${decks}/...: a mesh)."""
    found: dict[str, Declaration] = {}
    seen: list[Path] = []
    _walk(Path(deck), engine, dict(values or {}), seen, found)
    return found, seen


def inputs(deck: Path, engine: str | None = None) -> dict[str, Declaration]:
    """The index variables `deck` and every file it may include declare, but
    those annotated `internal` (set by the deck itself, never by a user)."""
    found, _ = scan(deck, engine)
    return {k: d for k, d in found.items()
            if d.style == "index" and d.annotation != "internal"}


def derived(deck: Path, engine: str | None = None) -> set[str]:
    """Names the deck defines with another style than index (or annotates
    as internal): giving one of them from outside would do nothing."""
    found, _ = scan(deck, engine)
    return {k for k, d in found.items() if d.style != "index" or d.annotation == "internal"}


def constant(deck: Path, name: str, engine: str | None = None) -> float:
    """The number a deck states as `variable NAME equal NUMBER` (a limit it
    enforces, such as the contact model's max_dt_over_tc)."""
    found, _ = scan(deck, engine)
    d = found.get(name)
    if d is None or d.style != "equal":
        raise KeyError(f"{deck}: no `variable {name} equal NUMBER`")
    try:
        return float(d.expression)
    except ValueError:
        raise KeyError(f"{deck}: {name} is a formula ({d.expression}), not a number") from None


def commands(text: str) -> str:
    """A deck's text as the engine executes it: its logical lines
    (`logical_lines`: continuations joined, comments and blank lines
    removed), runs of blanks made one."""
    return _joined(logical_lines(text))


def _joined(lines) -> str:
    return "\n".join(" ".join(command.split()) for _, command, _ in lines)


def digest(deck: Path, engine: str, values: dict | None = None) -> str:
    """sha256 of the commands (`commands`: a comment or an annotation
    changes no result) of the deck and of every file a run of it on
    `engine` with these input values reads, each with its path relative
    to decks/: it changes exactly when a command the run executes changes."""
    _, files = scan(deck, engine, values)
    h = hashlib.sha256()
    for path in sorted(files):
        try:
            label = str(path.relative_to(DECKS))
        except ValueError:
            label = path.name
        # a deck or include by its commands; any other file by its bytes
        body = _joined(file_lines(path)).encode() if path.suffix == ".in" else \
            path.read_bytes()
        h.update(label.encode() + b"\0" + body + b"\0")
    return h.hexdigest()[:16]

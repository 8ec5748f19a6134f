"""Resuming a killed run from the checkpoint its deck left behind.

A deck that checkpoints (decks/silo.in) writes, every so often, its state as
a data file named after its step, and then RUNDIR/checkpoint.in, written
aside and moved into place so that it is always whole. checkpoint.in holds
LAMMPS variable lines that the deck includes when it resumes, and that this
module reads:

    variable ck_step   index S            the step of the saved state
    variable ck_t      index T            its time [T]
    variable ck_data   index FILE         the data file of that state
    variable ck_dumps  string "a.dump b.dump"   dumps to cut back to step S
    variable ck_tables string "x.txt y.txt"     tables (time in the first
                                                column) to cut back to T
    variable ck_...    index VALUE        the deck's own counters

The runner (workflow/run.py) calls `prepare` before it starts the engine:
when the directory holds a checkpoint of the same deck, engine and
variables (attempt.json), the outputs are cut back to the checkpoint (what
the killed run wrote after it would be written again) and the run resumes
(-var resume 1); otherwise every checkpoint file is removed and the run
starts afresh. After a resumed run `finish` drops the frames the resumed
run wrote a second time at step S (the first copy is the one written before
the checkpoint: an exit frame written at S is empty when written again,
since its disks were parked before the state was saved) and removes the
checkpoint files of a finished run.

Every rewrite goes to a temporary file moved into place: a run killed while
it is being resumed loses nothing.
"""
from __future__ import annotations

import json
import os
import re
import shlex
from pathlib import Path

CHECKPOINT = "checkpoint.in"
ATTEMPT = "attempt.json"
VARIABLE = re.compile(r"^\s*variable\s+(\S+)\s+(index|string)\s+(.*?)\s*$")
# a time read back from a table may differ from step*dt in its last digits
TIME_SLACK = 1e-9


class CheckpointError(Exception):
    """A checkpoint that names what it does not have."""


def read(rundir: Path) -> dict | None:
    """The variables of RUNDIR/checkpoint.in (names without `ck_`), or None
    if there is none. Raises CheckpointError if a required one is missing
    or its data file is gone."""
    path = Path(rundir) / CHECKPOINT
    if not path.exists():
        return None
    out = {}
    for line in path.read_text().splitlines():
        if m := VARIABLE.match(line):
            name, value = m.group(1), m.group(3)
            words = shlex.split(value)
            out[name.removeprefix("ck_")] = " ".join(words)
    for key in ("step", "t", "data"):
        if key not in out:
            raise CheckpointError(f"{path}: no variable ck_{key}")
    out["step"], out["t"] = int(out["step"]), float(out["t"])
    out["dumps"] = out.get("dumps", "").split()
    out["tables"] = out.get("tables", "").split()
    if not (Path(rundir) / out["data"]).exists():
        raise CheckpointError(f"{path}: its data file {out['data']} is missing")
    return out


def _replace(path: Path, text: str) -> None:
    tmp = path.with_name(f".{path.name}.tmp{os.getpid()}")
    tmp.write_text(text)
    os.replace(tmp, path)


def dump_frames(text: str) -> list[tuple[int, str]]:
    """(timestep, text) of each complete frame of a LAMMPS/LIGGGHTS text
    dump; a frame cut short (fewer atom lines than it announces, or a last
    line without its newline) is left out."""
    frames = []
    for chunk in re.split(r"(?m)^(?=ITEM: TIMESTEP\n)", text):
        if not chunk.startswith("ITEM: TIMESTEP\n"):
            continue
        lines = chunk.split("\n")
        try:
            step = int(lines[1])
            n = int(lines[3])
            atoms_at = next(i for i, ln in enumerate(lines) if ln.startswith("ITEM: ATOMS"))
        except (IndexError, ValueError, StopIteration):
            continue
        body = lines[atoms_at + 1:]
        # complete: n atom lines, each ended by a newline (split leaves "")
        if len(body) >= n + 1 and all(body[:n]) and body[n] == "":
            frames.append((step, "\n".join(lines[:atoms_at + 1 + n]) + "\n"))
    return frames


def cut_dump(path: Path, last_step: int) -> None:
    """Keep the complete frames of dump `path` up to and including step
    last_step."""
    if path.exists():
        kept = [f for s, f in dump_frames(path.read_text(errors="replace")) if s <= last_step]
        _replace(path, "".join(kept))


def cut_table(path: Path, last_t: float) -> None:
    """Keep the comment lines of table `path` and its whole rows whose first
    column (the time) is at most last_t."""
    if not path.exists():
        return
    text = path.read_text(errors="replace")
    lines = text.split("\n")
    whole = lines[:-1]          # the part after the last newline is cut short
    limit = last_t * (1.0 + TIME_SLACK) + TIME_SLACK
    kept = []
    for line in whole:
        fields = line.split()
        if not fields or line.lstrip().startswith("#"):
            kept.append(line)
            continue
        try:
            if float(fields[0]) <= limit:
                kept.append(line)
        except ValueError:
            kept.append(line)
    _replace(path, "".join(ln + "\n" for ln in kept))


def drop_repeated_frames(path: Path) -> None:
    """Keep the first frame of each timestep of dump `path`."""
    if not path.exists():
        return
    seen, kept = set(), []
    for step, frame in dump_frames(path.read_text(errors="replace")):
        if step not in seen:
            seen.add(step)
            kept.append(frame)
    _replace(path, "".join(kept))


def remove(rundir: Path) -> None:
    """Remove checkpoint.in and every checkpoint data file of RUNDIR."""
    rundir = Path(rundir)
    (rundir / CHECKPOINT).unlink(missing_ok=True)
    for f in rundir.glob("checkpoint_*.data"):
        f.unlink()


def resumable(rundir: Path, signature: dict) -> bool:
    """Whether RUNDIR holds a whole checkpoint of an attempt with this
    signature (deck, engine, variables)."""
    rundir = Path(rundir)
    try:
        previous = json.loads((rundir / ATTEMPT).read_text())
    except (FileNotFoundError, json.JSONDecodeError):
        return False
    if previous != signature:
        return False
    try:
        return read(rundir) is not None
    except CheckpointError:
        return False


def prepare(rundir: Path, signature: dict) -> dict | None:
    """Before a run: the checkpoint to resume from (its outputs cut back to
    it), or None after clearing any checkpoint of another attempt. The
    signature (deck, engine, variables) is stored in attempt.json."""
    rundir = Path(rundir)
    attempt = rundir / ATTEMPT
    previous = None
    if attempt.exists():
        try:
            previous = json.loads(attempt.read_text())
        except json.JSONDecodeError:
            previous = None
    try:
        ck = read(rundir) if previous == signature else None
    except CheckpointError:
        ck = None               # a broken checkpoint: start afresh
    if ck is None:
        remove(rundir)
        _replace(attempt, json.dumps(signature, indent=2, sort_keys=True) + "\n")
        return None
    for name in ck["dumps"]:
        cut_dump(rundir / name, ck["step"])
    for name in ck["tables"]:
        cut_table(rundir / name, ck["t"])
    return ck


def finish(rundir: Path, ck: dict | None) -> None:
    """After a run that finished: drop the frames a resumed run repeated,
    and the checkpoint files."""
    rundir = Path(rundir)
    if ck:
        for name in ck["dumps"]:
            drop_repeated_frames(rundir / name)
    remove(rundir)

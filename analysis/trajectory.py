"""Read the trajectories and run records that the decks write.

Every deck writes ``traj.dump`` (LAMMPS text dump: id type x y z vx vy vz
radius, sorted by id) in its run directory, and the runner writes
``done.json`` when the run has finished. Dumps are read whole, in double
precision and without unit conversion: the decks use reduced units
(lengths in box sides L, times in L*sqrt(m/kT)).
"""
from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numba import njit


class DataError(Exception):
    """A file a run wrote is missing, unfinished, truncated or malformed;
    the message names the file and what is wrong with it."""


@dataclass(frozen=True)
class Trajectory:
    """Disk positions and velocities of every frame, in id order.

    steps: (F,) time-step numbers; ids: (N,) atom ids;
    pos, vel: (F, N, 2) x and y [L], [L/T];
    radius: (F, N) [L]; types: (F, N) atom types.
    """

    path: Path
    steps: np.ndarray
    ids: np.ndarray
    pos: np.ndarray
    vel: np.ndarray
    radius: np.ndarray
    types: np.ndarray

    @property
    def n_frames(self) -> int:
        return len(self.steps)

    @property
    def n_atoms(self) -> int:
        return len(self.ids)


# the columns decks/*/dump.in write, of which a Trajectory keeps these
DUMP_COLUMNS = ("id", "type", "x", "y", "vx", "vy", "radius")


def _frames(path: Path, lines: list[bytes]) -> tuple[int, int]:
    """(atoms per frame, frames) of a dump's lines, every frame checked to
    hold the same atoms and to be whole: a killed run's last frame is cut
    off, and reading it would misplace every later number."""
    if not lines or lines == [b""]:
        raise DataError(f"{path}: empty trajectory (no frame)")
    try:
        natoms = int(lines[3])
    except (IndexError, ValueError):
        raise DataError(f"{path}: not a LAMMPS dump (no atom count in line 4)") from None
    per_frame = 9 + natoms
    n_lines = len(lines) - (lines[-1] == b"")
    frames = -(-n_lines // per_frame)
    for k in range(frames):
        head = k * per_frame
        if head + 3 < n_lines and lines[head + 2].startswith(b"ITEM: NUMBER OF ATOMS") \
                and int(lines[head + 3]) != natoms:
            raise DataError(f"{path}: frame {k} has {int(lines[head + 3])} atoms, the first "
                            f"had {natoms}; every frame must hold every disk")
    if n_lines != frames * per_frame:
        raise DataError(
            f"{path}: truncated trajectory: {n_lines} lines for {frames} "
            f"frames of {natoms} atoms (expected {frames * per_frame})")
    return natoms, frames


@njit(cache=True)
def _is_space(byte) -> bool:
    return byte == 32 or byte == 9 or byte == 13 or byte == 10


@njit(cache=True)
def _parse_atoms(buf, ncols, out, hard):
    """The atom lines' numbers of every frame of a dump's bytes `buf` into
    out (frames, atoms, ncols), each frame's 9 header lines skipped.
    Decimal numbers as the decks write them (%.12g: a mantissa, then an
    exponent). A mantissa of at most 15 digits and a power of ten up to
    1e22 are exact in doubles, so their product or ratio is the correctly
    rounded value, as strtod's; any other number is left to the caller,
    its flat index into out and its first byte in a row of `hard` (as many
    as it holds). Returns (the index of a byte that is not part of such a
    number, or -1 when all were read; how many numbers were left)."""
    flat = out.reshape(-1)
    p, n, n_hard, k = 0, len(buf), 0, 0
    for f in range(out.shape[0]):
        skipped = 0
        while skipped < 9 and p < n:
            skipped += buf[p] == 10
            p += 1
        for _ in range(out.shape[1] * ncols):
            while p < n and _is_space(buf[p]):
                p += 1
            start = p
            sign = 1.0
            if p < n and (buf[p] == 45 or buf[p] == 43):
                sign = -1.0 if buf[p] == 45 else 1.0
                p += 1
            mant, digits, exp10, seen = 0, 0, 0, False
            while p < n and 48 <= buf[p] <= 57:
                if digits < 18:
                    mant = mant * 10 + (buf[p] - 48)
                    digits += mant > 0
                else:
                    exp10 += 1
                seen = True
                p += 1
            if p < n and buf[p] == 46:
                p += 1
                while p < n and 48 <= buf[p] <= 57:
                    if digits < 18:
                        mant = mant * 10 + (buf[p] - 48)
                        digits += mant > 0
                        exp10 -= 1
                    seen = True
                    p += 1
            if not seen:
                return start, n_hard
            if p < n and (buf[p] == 101 or buf[p] == 69):
                p += 1
                esign = 1
                if p < n and (buf[p] == 45 or buf[p] == 43):
                    esign = -1 if buf[p] == 45 else 1
                    p += 1
                e, eseen = 0, False
                while p < n and 48 <= buf[p] <= 57:
                    e = e * 10 + (buf[p] - 48)
                    eseen = True
                    p += 1
                if not eseen:
                    return start, n_hard
                exp10 += esign * e
            if p < n and not _is_space(buf[p]):
                return start, n_hard
            if digits <= 15 and 0 <= exp10 <= 22:
                flat[k] = sign * (mant * 10.0 ** exp10)
            elif digits <= 15 and -22 <= exp10 < 0:
                flat[k] = sign * (mant / 10.0 ** (-exp10))
            else:
                if n_hard < hard.shape[0]:
                    hard[n_hard, 0] = k
                    hard[n_hard, 1] = start
                n_hard += 1
            k += 1
        while p < n and buf[p] != 10:
            if not _is_space(buf[p]):
                return p, n_hard
            p += 1
        p += 1
    return -1, n_hard


def read_dump(path: str | Path) -> Trajectory:
    """Read a whole dump written by decks/*/dump.in into memory, in double
    precision, positions in box coordinates."""
    path = Path(path)
    if not path.is_file():
        raise DataError(f"{path}: missing trajectory file")
    raw = path.read_bytes()
    lines = raw.split(b"\n")
    natoms, n_frames = _frames(path, lines)
    per_frame = 9 + natoms
    columns = lines[8].decode().split()[2:]
    missing = [c for c in DUMP_COLUMNS if c not in columns]
    if missing or any(not lines[k * per_frame].startswith(b"ITEM: TIMESTEP")
                      or lines[k * per_frame + 8].decode().split()[2:] != columns
                      for k in range(n_frames)):
        raise DataError(f"{path}: not a dump of decks/*/dump.in (every frame's columns "
                        f"must be the first's, with {', '.join(DUMP_COLUMNS)})")
    data = np.empty((n_frames, natoms, len(columns)))
    buf = np.frombuffer(raw, dtype=np.uint8)
    hard = np.empty((1024, 2), dtype=np.int64)
    bad, n_hard = _parse_atoms(buf, len(columns), data, hard)
    if n_hard > len(hard):
        hard = np.empty((n_hard, 2), dtype=np.int64)
        bad, n_hard = _parse_atoms(buf, len(columns), data, hard)
    if bad >= 0:
        start = raw.rfind(b"\n", 0, bad) + 1
        text = raw[start:bad + 20].decode(errors="replace")
        raise DataError(f"{path}: line {raw[:bad].count(10) + 1}: "
                        f"not {len(columns)} numbers ({text!r})")
    flat = data.reshape(-1)
    for k, start in hard[:n_hard]:
        flat[k] = float(raw[start:start + 40].split()[0])
    col = {name: data[:, :, columns.index(name)] for name in DUMP_COLUMNS}
    ids = col["id"][0].astype(np.int64)
    if np.any(col["id"] != ids):
        raise DataError(f"{path}: frames list the disks in different orders (dump_modify sort id)")
    steps = np.array([int(lines[k * per_frame + 1]) for k in range(n_frames)], dtype=np.int64)
    return Trajectory(path, steps, ids, np.stack([col["x"], col["y"]], axis=-1),
                      np.stack([col["vx"], col["vy"]], axis=-1), col["radius"],
                      col["type"].astype(np.int64))


def read_json(path: Path) -> dict:
    """A JSON record the runner or the workflow wrote, or DataError."""
    try:
        return json.loads(Path(path).read_text())
    except json.JSONDecodeError as err:
        raise DataError(f"{path}: not whole JSON ({err.msg} at line {err.lineno})") from None
    except OSError as err:
        raise DataError(f"{path}: cannot read it ({err.strerror})") from None


def read_run(rundir: str | Path) -> dict:
    """The runner's record of a finished run (done.json), with `inputs`:
    the value of every input the run had (params.json's when the workflow
    made it, else the variables it was given). Refuses an unfinished run
    and one whose failure was recorded (a sweep's probe)."""
    done = Path(rundir) / "done.json"
    if not done.is_file():
        raise DataError(f"{rundir}: the run has not finished "
                        "(no done.json); its outputs may be partial")
    record = read_json(done)
    if record.get("failed"):
        raise DataError(f"{rundir}: the run failed: {record['failed'].splitlines()[0]}")
    params = Path(rundir) / "params.json"
    record["inputs"] = (read_json(params)["values"] if params.is_file()
                        else dict(record.get("variables", {})))
    return record


def final_step(rundir: str | Path) -> int | None:
    """The step the engine ended at: the first column of the thermo line
    it prints at the end of its last run command (every deck's thermo_style
    starts with step), or None if screen.log has no run."""
    screen = Path(rundir) / "screen.log"
    if not screen.is_file():
        return None
    lines = screen.read_text(errors="replace").splitlines()
    loops = [k for k, line in enumerate(lines) if line.startswith("Loop time of")]
    if not loops:
        return None
    for line in reversed(lines[:loops[-1]]):
        words = line.split()
        if words and words[0].isdigit():
            return int(words[0])
    return None


def load_run(rundir: str | Path) -> tuple[dict, Trajectory]:
    """The record and trajectory of a finished run. A trajectory cut at a
    frame boundary is whole as a file, so its last frame is checked against
    the step the engine ended at: frames every N steps end at the last
    multiple of N."""
    record = read_run(rundir)
    traj = read_dump(Path(rundir) / "traj.dump")
    end = final_step(rundir)
    if end is not None and traj.n_frames >= 2:
        every = int(np.min(np.diff(traj.steps)))
        expected = end - end % every if every > 0 else end
        if traj.steps[-1] < expected:
            raise DataError(f"{traj.path}: traj.dump ends at step {traj.steps[-1]}, but the "
                            f"run went on to step {end} (frames every {every} steps): "
                            "the trajectory was cut")
    return record, traj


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


@dataclass(frozen=True)
class TextDump:
    """Every row of every frame of a text dump whose frames may hold
    different numbers of atoms (exit logs, dumps of a window): `frame` is
    each row's frame index; steps: (F,) the frames' steps; columns: (K,)
    arrays by the dump's column names (id, x, y, vx, vy, ...)."""

    steps: np.ndarray
    frame: np.ndarray
    columns: dict

    @property
    def n_frames(self) -> int:
        return len(self.steps)

    def __getitem__(self, name: str) -> np.ndarray:
        return self.columns[name]


def read_text_dump(path: str | Path, what: str = "dump",
                   allow_empty: bool = False) -> TextDump:
    """Read a LAMMPS-style text dump frame by frame; a frame cut off by a
    killed run, or columns that change between frames, are refused with a
    DataError naming `what`. An empty file is an error unless
    allow_empty (an exit log of a run with no exit)."""
    path = Path(path)
    if not path.is_file():
        raise DataError(f"{path}: missing {what}")
    lines = path.read_text().splitlines()
    steps, counts, body, names = [], [], [], None
    k = 0
    while k < len(lines):
        if lines[k] != "ITEM: TIMESTEP" or k + 9 > len(lines):
            raise DataError(f"{path}: truncated or malformed {what} at "
                                  f"line {k + 1}")
        n = int(lines[k + 3])
        cols = lines[k + 8].split()[2:]
        if names is None:
            names = cols
        elif cols != names:
            raise DataError(f"{path}: columns change at line {k + 9}")
        rows = lines[k + 9:k + 9 + n]
        if len(rows) != n:
            raise DataError(f"{path}: truncated {what}: the frame at step "
                                  f"{lines[k + 1]} holds {len(rows)} of {n} rows")
        steps.append(int(lines[k + 1]))
        counts.append(n)
        body.extend(rows)
        k += 9 + n
    if names is None and not allow_empty:
        raise DataError(f"{path}: empty {what}")
    names = names or []
    table = np.loadtxt(body, ndmin=2) if body else np.empty((0, len(names)))
    frame = np.repeat(np.arange(len(steps)), counts)
    return TextDump(np.array(steps, dtype=int), frame,
                    {c: table[:, i] for i, c in enumerate(names)})


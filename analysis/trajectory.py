"""Read the trajectories and run records that the decks write.

Every deck writes ``traj.dump`` (LAMMPS text dump: id type x y z vx vy vz
radius, sorted by id) in its run directory, and the runner writes
``done.json`` when the run has finished. Dumps are read whole, in double
precision and without unit conversion: the decks use reduced units
(lengths in box sides L, times in L*sqrt(m/kT)).
"""
from __future__ import annotations

import io
import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

# the runner's readers of a run's printed lines, without numpy (re-exported)
from .printed import (DataError, read_printed, read_printed_all,  # noqa: F401
                      read_printed_lines, read_printed_text)


@dataclass(frozen=True)
class Trajectory:
    """Disk positions and velocities of every frame, in id order.

    steps: (F,) time-step numbers; ids: (N,) atom ids of the first frame;
    frame_ids: (F, N) those of every frame (the same row each, unless the
    scene creates disks: the silo's feed); pos, vel: (F, N, 2) x and y
    [L], [L/T]; radius: (F, N) [L]; types: (F, N) atom types.
    """

    path: Path
    steps: np.ndarray
    ids: np.ndarray
    frame_ids: np.ndarray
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


def _frames(path: Path, lines: list[bytes]) -> tuple[int, list[str], np.ndarray]:
    """(atoms per frame, the atom columns, (F,) steps) of a dump's lines,
    every frame's header checked in one pass: the same atom count and
    columns as the first frame's (with DUMP_COLUMNS), and the frame whole:
    a killed run's last frame is cut off, and reading it would misplace
    every later number."""
    if not lines or lines == [b""]:
        raise DataError(f"{path}: empty trajectory (no frame)")
    try:
        natoms = int(lines[3])
    except (IndexError, ValueError):
        raise DataError(f"{path}: not a LAMMPS dump (no atom count in line 4)") from None
    per_frame = 9 + natoms
    n_lines = len(lines) - (lines[-1] == b"")
    frames = -(-n_lines // per_frame)
    columns = lines[8].decode().split()[2:] if n_lines > 8 else []
    steps = []
    for k in range(frames):
        head = k * per_frame
        if head + 3 < n_lines and lines[head + 2].startswith(b"ITEM: NUMBER OF ATOMS") \
                and int(lines[head + 3]) != natoms:
            raise DataError(f"{path}: frame {k} has {int(lines[head + 3])} atoms, the first "
                            f"had {natoms}; every frame must hold every disk")
        if head + 8 >= n_lines:
            break  # a cut-off header: the line count below names it
        if (not lines[head].startswith(b"ITEM: TIMESTEP")
                or lines[head + 8].decode().split()[2:] != columns
                or any(c not in columns for c in DUMP_COLUMNS)):
            raise DataError(f"{path}: not a dump of decks/*/dump.in (every frame's columns "
                            f"must be the first's, with {', '.join(DUMP_COLUMNS)})")
        steps.append(int(lines[head + 1]))
    if n_lines != frames * per_frame:
        raise DataError(
            f"{path}: truncated trajectory: {n_lines} lines for {frames} "
            f"frames of {natoms} atoms (expected {frames * per_frame})")
    return natoms, columns, np.array(steps, dtype=np.int64)


def _atom_numbers(path: Path, lines: list[bytes], natoms: int, ncols: int,
                  n_frames: int) -> np.ndarray:
    """(frames, atoms, ncols): the numbers of every frame's atom lines (of
    the dump's `lines`, as _frames checked them), read frame by frame by
    numpy's compiled text reader, which reads each number as strtod does.
    (Our own numba kernel read a loaded dump about 3 times faster, but
    loading numba cost each process about a second, more than the few
    dumps a summary or a figure reads take.) A line that is not ncols
    finite numbers is refused with its line number."""
    per_frame = 9 + natoms
    data = np.empty((n_frames, natoms, ncols))
    for k in range(n_frames if natoms else 0):      # frames of no atom: nothing to read
        first = k * per_frame + 9                   # the frame's first atom line
        atom_lines = lines[first:first + natoms]
        try:
            rows = np.loadtxt(io.BytesIO(b"\n".join(atom_lines)), comments=None, ndmin=2)
        except ValueError:
            rows = None
        if rows is None or rows.shape != (natoms, ncols) or not np.isfinite(rows).all():
            raise DataError(_bad_line(path, atom_lines, first, ncols))
        data[k] = rows
    return data


def _bad_line(path: Path, atom_lines: list[bytes], first: int, ncols: int) -> str:
    """Which of a frame's atom lines (from the dump's line index `first`)
    is not ncols finite numbers."""
    for k, line in enumerate(atom_lines):
        words = line.split()
        try:
            ok = len(words) == ncols and all(np.isfinite(float(w)) for w in words)
        except ValueError:
            ok = False
        if not ok:
            return (f"{path}: line {first + k + 1}: not {ncols} numbers "
                    f"({line[:60].decode(errors='replace')!r})")
    return f"{path}: line {first + 1}: the atom lines from here are not {ncols} numbers each"


def read_dump(path: str | Path, same_disks: bool = True) -> Trajectory:
    """Read a whole dump written by decks/*/dump.in into memory, in double
    precision, positions in box coordinates. Row i of every frame is the
    same disk (refused otherwise), unless same_disks is False: a scene
    that deletes and creates disks (the silo puts its exits back on top
    as new atoms) keeps the same count, not the same ids."""
    path = Path(path)
    if not path.is_file():
        raise DataError(f"{path}: missing trajectory file")
    raw = path.read_bytes()
    lines = raw.split(b"\n")
    natoms, columns, steps = _frames(path, lines)
    data = _atom_numbers(path, lines, natoms, len(columns), len(steps))
    col = {name: data[:, :, columns.index(name)] for name in DUMP_COLUMNS}
    frame_ids = col["id"].astype(np.int64)
    if same_disks and np.any(frame_ids != frame_ids[0]):
        raise DataError(f"{path}: the frames hold different disks (ids), or in different "
                        "orders (dump_modify sort id); a scene that creates disks is read "
                        "with same_disks=False")
    return Trajectory(path, steps, frame_ids[0], frame_ids, np.stack([col["x"], col["y"]], axis=-1),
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


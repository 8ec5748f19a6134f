"""Read the trajectories and run records that the decks write.

Every deck writes ``traj.dump`` (LAMMPS text dump: id type x y z vx vy vz
radius, sorted by id) in its run directory, and the runner writes
``done.json`` when the run has finished. Dumps are read with MDAnalysis's
LAMMPSDUMP reader, without unit conversion: the decks use reduced units
(lengths in box sides L, times in L*sqrt(m/kT)).
"""
from __future__ import annotations

import json
import warnings
from dataclasses import dataclass
from pathlib import Path

import numpy as np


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


def _scan_headers(path: Path) -> tuple[int, np.ndarray]:
    """(atoms per frame, (F, 2) lower box bounds in x and y) of a dump.

    MDAnalysis indexes a dump by its line count and would fail, or silently
    misread, on a frame cut off by a killed run; this reads the headers and
    checks the line count. It also keeps the box's lower bounds, which
    MDAnalysis subtracts from every position.
    """
    frames, natoms, lines, lower = 0, None, 0, []
    with open(path) as fh:
        for line in fh:
            lines += 1
            if line.startswith("ITEM: BOX BOUNDS"):
                lower.append([float(next(fh).split()[0]),
                              float(next(fh).split()[0])])
                lines += 2
            elif line.startswith("ITEM: NUMBER OF ATOMS"):
                n = int(next(fh))
                lines += 1
                if natoms is None:
                    natoms = n
                elif n != natoms:
                    raise DataError(
                        f"{path}: frame {frames} has {n} atoms, the first "
                        f"had {natoms}; every frame must hold every disk")
                frames += 1
    if natoms is None:
        raise DataError(f"{path}: empty trajectory (no frame)")
    per_frame = 9 + natoms
    if lines != frames * per_frame or len(lower) != frames:
        raise DataError(
            f"{path}: truncated trajectory: {lines} lines for {frames} "
            f"frames of {natoms} atoms (expected {frames * per_frame})")
    return natoms, np.array(lower)


def read_dump(path: str | Path) -> Trajectory:
    """Read a whole dump written by decks/*/dump.in into memory."""
    import MDAnalysis as mda

    path = Path(path)
    if not path.is_file():
        raise DataError(f"{path}: missing trajectory file")
    _, lower = _scan_headers(path)
    n_frames = len(lower)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # MDAnalysis guesses masses etc.
        universe = mda.Universe(str(path), topology_format="LAMMPSDUMP",
                                format="LAMMPSDUMP", convert_units=False, dt=1.0,
                                additional_columns=["radius", "type"])
    traj = universe.trajectory
    if len(traj) != n_frames:
        raise DataError(f"{path}: MDAnalysis sees {len(traj)} frames, "
                              f"the file holds {n_frames}")
    steps = np.empty(n_frames, dtype=np.int64)
    n = universe.atoms.n_atoms
    pos = np.empty((n_frames, n, 2))
    vel = np.empty((n_frames, n, 2))
    radius = np.empty((n_frames, n))
    types = np.empty((n_frames, n), dtype=np.int64)
    for k, ts in enumerate(traj):
        steps[k] = ts.data["step"]
        pos[k] = ts.positions[:, :2] + lower[k]
        vel[k] = ts.velocities[:, :2]
        radius[k] = ts.data["radius"]
        types[k] = ts.data["type"]
    ids = np.asarray(universe.atoms.ids, dtype=np.int64)
    return Trajectory(path, steps, ids, pos, vel, radius, types)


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


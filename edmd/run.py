"""What every scene shares: the screen lines, the frame clock, events.txt,
checkpoints, the settled bed's reading and the closing lines.

Times: the integer step labels count ticks (input `tick` [T]); a frame
every steps_per_frame = ceil(1 / (frames_per_t tick)) ticks, as the decks
do with their dt; every time written is step * tick.
"""
from __future__ import annotations

import math
import os
import sys
import time
from pathlib import Path

import numpy as np

from . import __version__, io
from . import kernel as K


class GuardError(Exception):
    """A bad input found by a scene's own guard: printed as GUARD FAILED."""


def fmt(x) -> str:
    """A number as the decks print it (%.15g; whole numbers without a point)."""
    if isinstance(x, (int, np.integer)):
        return str(int(x))
    return "%.15g" % x


def say(line: str = ""):
    sys.stdout.write(line + "\n")
    sys.stdout.flush()


def banner() -> str:
    import numba
    return f"EDMD (hm-edmd {__version__}, numba {numba.__version__})"


def contact_model(v: dict) -> str:
    """The CONTACT MODEL line of a hard-disk run: `hard 1`, the restitutions,
    D, m, g, the TC model's t_c, dt (the tick of the step labels) and the
    collapse detector; no kn or tc: a hard contact lasts no time."""
    words = ["hard", 1, "e", v["e"], "e_t", v["e_t"], "e_t_wall", v["e_t_wall"],
             "D", v["D"], "m", v["m"], "g", v["g"], "t_c", v["t_c"], "dt", v["tick"],
             "collapse_dt", v["collapse_dt"], "collapse_n", v["collapse_n"],
             "wall_clearance", v["wall_clearance"],
             "mu", 0, "mu_wall", 0, "mu_roll", 0, "friction", 0,
             # as the soft decks say it: 1 the tangential restitution rule
             # is on (e_t or e_t_wall < 1), 0 none; disks never spin
             "tangential", int(v["e_t"] < 1.0 or v["e_t_wall"] < 1.0), "spin", 0]
    return "CONTACT MODEL: " + " ".join(fmt(w) if not isinstance(w, str) else w for w in words)


def steps_per_frame(frames_per_t: float, tick: float) -> int:
    return max(1, int(math.ceil(1.0 / (frames_per_t * tick) - 1e-9)))


class Thermo:
    """Progress lines like the decks' thermo output: a header, then rows
    that begin with the integer step."""

    def __init__(self, names):
        self.names = names
        say(f"{'Step':>12}" + "".join(f" {n:>21}" for n in names))

    def row(self, step, *values):
        say(f"{int(step):>12d}" + "".join(f" {fmt(v):>21}" for v in values))


EVENT_COLUMNS = ("t", "collisions_disk_disk", "collisions_disk_wall", "tc_elastic_disk_disk",
                 "tc_elastic_disk_wall", "collisions_floor", "events", "stale_events",
                 "cell_crossings", "floor_clamps")


class Events:
    """events.txt: per frame, t and the cumulative counts of the run
    (collisions between disks, with walls/floor/corners (all walls), those
    made elastic by the TC model, with the floor alone, all events, stale
    ones, cell crossings, stationary-floor clamps)."""

    def __init__(self, path: Path, append: bool = False):
        self.table = io.Table(path, EVENT_COLUMNS, append)

    def row(self, t, system):
        c = system.counters()
        self.table.row(t, c["disk_disk"], c["disk_wall"], c["tc_elastic_disk_disk"],
                       c["tc_elastic_disk_wall"], c["floor"], c["events"], c["stale"],
                       c["cell_crossings"], c["floor_clamps"])

    def close(self):
        self.table.close()


class Clock:
    """Wall time and events of the loop, for the closing lines."""

    def __init__(self, system, step0: int):
        self.system = system
        # the kernels compiled (or loaded from numba's cache) before the clock
        # starts, as LAMMPS's setup is outside its Loop time: zero events at
        # the present time, and the samplers the scenes call
        system.run(system.time, max_events=0)
        system.state()
        system.max_pair_overlap()
        self.t0 = time.perf_counter()
        self.events0 = system.counters()["events"]
        self.step0 = step0

    def finish(self, step: int, n_atoms: int):
        wall = time.perf_counter() - self.t0
        c = self.system.counters()
        events = c["events"] - self.events0
        say(f"Loop time of {wall:.6g} on 1 procs for {int(step) - self.step0} steps with "
            f"{n_atoms} atoms")
        rate = events / wall if wall > 0 else 0.0
        say(f"EDMD EVENTS: events {events} seconds {wall:.6g} events_per_second {rate:.6g} "
            f"collisions_disk_disk {c['disk_disk']} collisions_disk_wall {c['disk_wall']} "
            f"tc_elastic_disk_disk {c['tc_elastic_disk_disk']} tc_elastic_disk_wall "
            f"{c['tc_elastic_disk_wall']} collisions_floor {c['floor']} cell_crossings "
            f"{c['cell_crossings']} stale_events {c['stale']} exits {c['exits']} "
            f"floor_clamps {c['floor_clamps']} events_total {c['events']}")


# ---- the settled bed ----------------------------------------------------------------
def read_bed(path: str, D: float, m: float, dispersity: float = 0.0) -> dict:
    """A bed.data edmd wrote (first line names EDMD), checked as
    decks/common/bed_check.in checks it (mean diameter within 2% of D, no
    disk more than `dispersity` off D), with masses from area m (d/D)^2."""
    p = Path(path)
    if not p.is_file():
        raise GuardError(f"bed = {path}: no such file")
    try:
        bed = io.read_data(p)
    except (ValueError, IndexError) as err:
        raise GuardError(f"bed = {path}: not a data file edmd can read ({err})") from None
    if "EDMD" not in bed["first"]:
        raise GuardError(f"bed = {path}: not written by edmd (first line "
                         f"{bed['first'][:60]!r}): settle the bed on edmd")
    if not bed["has_velocities"]:
        raise GuardError(f"bed = {path}: the data file has no Velocities section")
    mean = float(np.mean(bed["diameter"]))
    if abs(mean / D - 1.0) > 0.02:
        raise GuardError(f"bed = {path}: the bed disks are {mean:.6g} across on average, "
                         f"but D = {fmt(D)}: settle a bed with this D")
    spread = float(np.max(np.abs(bed["diameter"] / D - 1.0)))
    if spread - dispersity > 1e-9:
        raise GuardError(f"bed = {path}: the bed holds disks {spread:.6g} of D off D, more "
                         f"than the dispersity = {fmt(dispersity)} of this scene: give the "
                         "dispersity of the bed")
    bed["mass"] = m * (bed["diameter"] / D) ** 2
    return bed


def data_header() -> str:
    """bed.data's first line: a LAMMPS data file, written by EDMD."""
    import numba
    return (f"LAMMPS data file via write_data, EDMD (hm-edmd {__version__}, "
            f"numba {numba.__version__})")


def write_bed(path: Path, step: int, box, system, t, ids, types, D: float, m: float):
    """bed.data of the disks at time t: density = mass / area (2D)."""
    st = system.state(t)
    d = 2.0 * system.radius
    density = system.mass / (np.pi * system.radius ** 2)
    io.write_data(path, data_header(), step, box, ids, types, d, density, st[:, :2],
                  st[:, 2:])


# ---- checkpoints (workflow/checkpoint.py reads checkpoint.in) --------------------------
CHECKPOINT = "checkpoint.in"


def write_checkpoint(system, step: int, t: float, dumps, tables, extra: dict):
    """checkpoint_STEP.data (numpy .npz of the state, the counters and the
    scene's own arrays) and checkpoint.in naming it, each written aside and
    moved into place; older checkpoint data are removed after."""
    name = f"checkpoint_{int(step)}.data"
    tmp = Path(f".{name}.tmp{os.getpid()}")
    with open(tmp, "wb") as fh:
        np.savez(fh, S=system.S, I=system.I, C=system.C, F=system.F, t=np.array(t),
                 step=np.array(int(step)), **{f"x_{k}": np.asarray(v) for k, v in extra.items()})
    os.replace(tmp, name)
    text = (f"variable ck_step index {int(step)}\n"
            f"variable ck_t index {float(t)!r}\n"
            f"variable ck_data index {name}\n"
            f"variable ck_dumps string '{' '.join(dumps)}'\n"
            f"variable ck_tables string '{' '.join(tables)}'\n")
    tmp = Path(f".{CHECKPOINT}.tmp{os.getpid()}")
    tmp.write_text(text)
    os.replace(tmp, CHECKPOINT)
    for old in Path(".").glob("checkpoint_*.data"):
        if old.name != name:
            old.unlink(missing_ok=True)


def remove_checkpoints():
    """A finished run needs no checkpoint (the runner removes them too)."""
    Path(CHECKPOINT).unlink(missing_ok=True)
    for old in Path(".").glob("checkpoint_*.data"):
        old.unlink(missing_ok=True)


def read_checkpoint() -> dict:
    """The checkpoint of this directory (step, t, and the saved arrays): the
    data file that checkpoint.in names (write_checkpoint's own line; the
    runner has cut the outputs back to that checkpoint, not to a newer data
    file a kill may have left beside it)."""
    path = Path(CHECKPOINT)
    if not path.is_file():
        raise GuardError("resume = 1 but this directory has no checkpoint.in")
    named = [line.split()[3] for line in path.read_text().splitlines()
             if line.startswith("variable ck_data ") and len(line.split()) == 4]
    if len(named) != 1 or not Path(named[0]).is_file():
        raise GuardError("resume = 1 but checkpoint.in names no checkpoint data file here")
    with np.load(named[0]) as z:
        arrays = {k: z[k].copy() for k in z.files}
    return {"step": int(arrays["step"]), "t": float(arrays["t"]), "S": arrays["S"],
            "I": arrays["I"], "C": arrays["C"], "F": arrays["F"],
            "extra": {k[2:]: v for k, v in arrays.items() if k.startswith("x_")}}


def restore(system, ck: dict):
    """Put a checkpoint's state into a System made for the same scene."""
    system.S[:] = ck["S"]
    system.I[:] = ck["I"]
    system.C[:] = ck["C"]
    system.F[:] = ck["F"]
    system.F[K.F_TIME] = ck["t"]
    system.rebuild(ck["t"])


class CheckpointClock:
    """Whether a checkpoint is due (every checkpoint_every_t of simulated
    time, 0: never)."""

    def __init__(self, every: float, t0: float):
        self.every = every
        self.next = t0 + every if every > 0 else math.inf

    def due(self, t: float) -> bool:
        if t + 1e-12 >= self.next:
            while self.next <= t + 1e-12:
                self.next += self.every
            return True
        return False

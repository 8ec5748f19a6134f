"""What a run cost: the engine's loop seconds and steps, and its CPU share.

The loop's cost is read from the engines' own "Loop time" lines of
screen.log, so that start-up and analysis are left out. Those are wall
seconds: on a machine shared with other jobs they grow with the load, so
the runner also records (done.json) the CPU seconds its engine processes
used and its wall seconds; `loop_cost` gives the loop's wall seconds per
unit simulated time and the same scaled by the run's CPU share (CPU seconds
/ (wall seconds * ranks), at most 1): what the loop would take on cores of
its own. Seconds are wall seconds, times in T.
"""
from __future__ import annotations

import json
import re
from pathlib import Path

from .trajectory import DataError

LOOP = re.compile(r"Loop time of ([\d.eE+-]+) on (\d+) procs for (\d+) steps "
                  r"with (\d+) atoms")
EDMD_EVENTS = re.compile(r"^EDMD EVENTS: (.*)$", flags=re.M)


def loop_lines(rundir: str | Path) -> list[tuple[float, int, int]]:
    """(loop seconds, steps, atoms) of each run command of a run."""
    screen = Path(rundir) / "screen.log"
    if not screen.is_file():
        raise DataError(f"{screen}: missing engine output")
    out = [(float(m.group(1)), int(m.group(3)), int(m.group(4)))
           for m in map(LOOP.search, screen.read_text(errors="replace").splitlines()) if m]
    if not out:
        raise DataError(f"{screen}: no Loop time line")
    return out


def first_run_from(steps: list[int], fraction: float) -> int:
    """Index of the first run command that starts at or after `fraction`
    (0 to 1) of a run's steps, given each run command's steps in order:
    the timed part of a run whose early steps are a transient (the
    silo's bed collapsing from its lattice). len(steps) when none does."""
    if not 0.0 <= fraction <= 1.0:
        raise ValueError(f"fraction = {fraction}: must be within [0, 1]")
    start, total = 0, sum(steps)
    for i, n in enumerate(steps):
        if start >= fraction * total:
            return i
        start += n
    return len(steps)


def event_counts(rundir: str | Path) -> dict:
    """The event-driven engine's closing line (EDMD EVENTS: name value
    pairs) as a dict of numbers: events, seconds (its loop's wall seconds,
    the kernels compiled before), events_per_second and the counts by kind
    (collisions_disk_disk, cell_crossings, stale_events, ...)."""
    screen = Path(rundir) / "screen.log"
    found = EDMD_EVENTS.findall(screen.read_text(errors="replace")) if screen.is_file() else []
    if not found:
        raise DataError(f"{screen}: no EDMD EVENTS line (not an edmd run, or unfinished)")
    words = found[-1].split()
    return {k: float(v) for k, v in zip(words[::2], words[1::2])}


def _done(rundir: Path) -> dict | None:
    path = Path(rundir) / "done.json"
    if not path.is_file():
        return None
    try:
        return json.loads(path.read_text())
    except json.JSONDecodeError:
        raise DataError(f"{path}: not whole JSON") from None


def cpu_share(rundir: str | Path) -> float | None:
    """CPU seconds / (wall seconds * ranks) of a finished run, at most 1
    (None when not recorded)."""
    rec = _done(Path(rundir))
    if not rec or not rec.get("wall_seconds") or rec.get("engine_cpu_seconds") is None:
        return None
    return min(1.0, rec["engine_cpu_seconds"] / (rec["wall_seconds"] * rec["np"]))


def loop_cost(rundir: str | Path, dt: float) -> dict:
    """Loop wall seconds and steps of a finished run (all its run commands),
    the simulated time, the loop's wall seconds per unit simulated time
    (loop_wall_s_per_tau), the run's CPU share, and cost_s_per_tau: the loop
    wall seconds per unit time scaled by the CPU share (equal to the wall
    seconds on an unloaded machine). A run that never printed a Loop time
    (it failed in its first run command) has None for these."""
    out = {"loop_seconds": None, "steps": None, "simulated_time": None,
           "loop_wall_s_per_tau": None, "cpu_share": cpu_share(rundir),
           "cost_s_per_tau": None, "steps_per_tau": 1.0 / dt}
    try:
        loops = loop_lines(rundir)
    except DataError:
        return out
    seconds = sum(s for s, _, _ in loops)
    steps = sum(n for _, n, _ in loops)
    if not steps:
        return out
    wall = seconds / (steps * dt)
    share = out["cpu_share"]
    out.update(loop_seconds=seconds, steps=steps, simulated_time=steps * dt,
               loop_wall_s_per_tau=wall,
               cost_s_per_tau=wall * share if share is not None else wall)
    return out


def totals(rundirs) -> dict:
    """Engine CPU seconds and wall seconds summed over finished runs (as
    they cost when they were made)."""
    cpu = wall = 0.0
    n = 0
    for d in rundirs:
        rec = _done(Path(d))
        if rec and rec.get("engine_cpu_seconds") is not None:
            cpu += rec["engine_cpu_seconds"]
            wall += rec["wall_seconds"]
            n += 1
    return {"runs": n, "engine_cpu_seconds": cpu, "run_wall_seconds": wall}


def parked_atom_steps(exit_steps, loops: list[tuple[float, int, int]]) -> int:
    """The atom-steps a discharge spent on disks it had parked: a disk
    logged as leaving at step s (exits.dump, at the exit check that parks
    it) is carried, at rest below the floor, through every step from s to
    the run's last, which the engines count among their atoms (`loops`:
    loop_lines, whose steps run from step 0 on). Not for the silo, which
    feeds its parked disks back into play."""
    last = sum(steps for _, steps, _ in loops)
    exit_steps = [int(s) for s in exit_steps]
    if any(s < 0 or s > last for s in exit_steps):
        raise DataError(f"an exit logged at a step outside the run's 0..{last}")
    return sum(last - s for s in exit_steps)

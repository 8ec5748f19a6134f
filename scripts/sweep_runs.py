"""Run many small deck runs side by side, each in its own directory, reusing
finished ones; shared by scripts/speed_accuracy.py and scripts/stability_map.py.

A job is one deck run (scripts/run.py's `run`) in its own run directory.
A directory with done.json is finished and is not run again. A run that
failed (the engine stopped: lost atoms, a guard) leaves failed.json, the
engine's error, written by this module, so that a rerun of a sweep that
maps where runs fail does not repeat them either (delete the directory, or
pass retry_failed, to run it again). Jobs may need another job's run
directory (a settled bed); they start once it has finished. `workers` jobs
run at a time, each on `np` ranks, the longest first.

The cost of a run is read from the engines' own "Loop time" lines
(scripts/bench.py's loop_lines), so start-up and analysis are left out.
Those are wall seconds: on a machine shared with other jobs they grow with
the load. Each run therefore also records (cpu.json) the CPU seconds its
engine processes used and its wall seconds, and `loop_cost` gives both the
loop's wall seconds per unit simulated time and the same scaled by the
run's CPU share (CPU seconds / (wall seconds * ranks), at most 1): the wall
seconds the loop would take on cores of its own.
"""
from __future__ import annotations

import concurrent.futures as cf
import json
import resource
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
from analysis import trajectory  # noqa: E402
from scripts import bench  # noqa: E402
from scripts import run as runner  # noqa: E402

FAILED = "failed.json"
CPU = "cpu.json"


@dataclass
class Job:
    """One run: `deck` (relative to decks/) in `rundir` on `engine`.

    needs: keys of jobs whose run directory must be finished first;
    bed_of: the key of a job whose bed.data is passed as -v bed;
    estimate: relative cost, to start the longest jobs first.
    """

    key: str
    deck: str
    rundir: Path
    engine: str = "lammps"
    np: int = 1
    variables: dict = field(default_factory=dict)
    needs: tuple = ()
    bed_of: str | None = None
    estimate: float = 1.0


def outcome(rundir: Path) -> dict | None:
    """{'ok': True} for a finished run, {'ok': False, 'error': ...} for a
    recorded failure, None for a run not (or not completely) made."""
    if (rundir / runner.DONE).exists():
        return {"ok": True, "error": None}
    if (rundir / FAILED).exists():
        return {"ok": False, "error": json.loads((rundir / FAILED).read_text())["error"]}
    return None


def _run(deck: str, rundir: str, engine: str, np_ranks: int,
         variables: dict, requires: list) -> tuple[bool, str | None, float]:
    """Worker: one run; (ok, error, seconds). Runs in its own process (the
    runner installs signal handlers, which only a main thread may)."""
    start = time.time()
    rundir = Path(rundir)
    for name in (FAILED, CPU):
        (rundir / name).unlink(missing_ok=True)
    # the engine (and mpirun) are this process's children: their CPU time
    # is in RUSAGE_CHILDREN once they have been waited for
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    error = None
    try:
        runner.run(runner.DECKS / deck, rundir, engine, np_ranks,
                   {k: str(v) for k, v in variables.items()},
                   requires=[Path(r) for r in requires], echo=None)
    except runner.RunError as err:
        error = str(err)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    wall = time.time() - start
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    if rundir.is_dir():
        runner.write_json_atomic(rundir / CPU, {"cpu_seconds": cpu, "wall_seconds": wall,
                                                "np": np_ranks})
    if error is not None:
        rundir.mkdir(parents=True, exist_ok=True)
        runner.write_json_atomic(rundir / FAILED, {
            "error": error, "variables": variables, "engine": engine,
            "deck": deck, "finished_at": time.strftime("%Y-%m-%dT%H:%M:%S%z")})
        return False, error, wall
    return True, None, wall


def execute(jobs: list[Job], workers: int = 2, retry_failed: bool = False,
            log=print) -> dict[str, dict]:
    """Run every job not yet made; return {key: outcome} for all of them."""
    by_key = {j.key: j for j in jobs}
    if len(by_key) != len(jobs):
        raise ValueError("two jobs share a key")
    results: dict[str, dict] = {}
    pending = []
    for j in jobs:
        done = outcome(j.rundir)
        if done is not None and (done["ok"] or not retry_failed):
            results[j.key] = {**done, "reused": True}
        else:
            pending.append(j)
    if pending:
        log(f"sweep: {len(pending)} run(s) to make, {len(results)} reused, "
            f"{workers} at a time")
    t0 = time.time()
    running: dict[cf.Future, Job] = {}
    with cf.ProcessPoolExecutor(max_workers=workers) as pool:
        while pending or running:
            for j in list(pending):
                bad = [k for k in j.needs if k in results and not results[k]["ok"]]
                if bad:
                    pending.remove(j)
                    results[j.key] = {"ok": False, "reused": False,
                                      "error": f"input run {bad[0]} failed"}
            ready = sorted((j for j in pending if all(
                k in results for k in j.needs)), key=lambda j: -j.estimate)
            while ready and len(running) < workers:
                j = ready.pop(0)
                pending.remove(j)
                variables = dict(j.variables)
                requires = [str(by_key[k].rundir) for k in j.needs]
                if j.bed_of:
                    variables["bed"] = str((by_key[j.bed_of].rundir / "bed.data").resolve())
                fut = pool.submit(_run, j.deck, str(j.rundir), j.engine, j.np,
                                  variables, requires)
                running[fut] = j
            if not running:
                if pending:  # needs that are not jobs of this sweep
                    raise ValueError(f"jobs wait for unknown inputs: "
                                     f"{[j.key for j in pending]}")
                break
            finished, _ = cf.wait(running, return_when=cf.FIRST_COMPLETED)
            for fut in finished:
                j = running.pop(fut)
                ok, error, seconds = fut.result()
                results[j.key] = {"ok": ok, "error": error, "reused": False}
                state = "done" if ok else "FAILED (" + (error or "").splitlines()[-1].strip()[:70] + ")"
                log(f"sweep: [{time.time() - t0:6.0f} s] {j.rundir} {state} "
                    f"in {seconds:.1f} s")
    return results


def totals(rundirs) -> dict:
    """Engine CPU seconds and runner wall seconds summed over runs (from
    their cpu.json, so reused runs count with what they cost when made)."""
    cpu = wall = 0.0
    n = 0
    for d in rundirs:
        path = Path(d) / CPU
        if path.exists():
            rec = json.loads(path.read_text())
            cpu += rec["cpu_seconds"]
            wall += rec["wall_seconds"]
            n += 1
    return {"runs": n, "engine_cpu_seconds": cpu, "run_wall_seconds": wall}


def cpu_share(rundir: Path) -> float | None:
    """CPU seconds / (wall seconds * ranks) of a run, at most 1 (None when
    not recorded)."""
    path = Path(rundir) / CPU
    if not path.exists():
        return None
    rec = json.loads(path.read_text())
    if rec["wall_seconds"] <= 0:
        return None
    return min(1.0, rec["cpu_seconds"] / (rec["wall_seconds"] * rec["np"]))


def loop_cost(rundir: Path, dt: float) -> dict:
    """Loop wall seconds and steps of a finished run (all its run commands),
    the simulated time, the loop's wall seconds per unit simulated time
    (loop_wall_s_per_tau), the run's CPU share, and cost_s_per_tau: the loop
    wall seconds per unit time scaled by the CPU share (equal to the wall
    seconds on an unloaded machine)."""
    out = {"loop_seconds": None, "steps": None, "simulated_time": None,
           "loop_wall_s_per_tau": None, "cpu_share": cpu_share(rundir),
           "cost_s_per_tau": None, "steps_per_tau": 1.0 / dt}
    try:
        loops = bench.loop_lines(rundir)
    except trajectory.TrajectoryError:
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


def parse_sweep_args(doc: str, stem_help: str, rundir_help: str,
                     tolerance_help: str, argv=None):
    """The command line the sweep figure scripts share: stem, rundir,
    --jobs, --np and --tolerance (a relative error, default 1%)."""
    import argparse
    parser = argparse.ArgumentParser(
        description=doc.split("\n\n")[0],
        formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("stem", help=stem_help)
    parser.add_argument("rundir", help=rundir_help)
    parser.add_argument("--jobs", type=int, default=2, help="runs at a time")
    parser.add_argument("--np", type=int, default=1, help="ranks per run")
    parser.add_argument("--tolerance", type=float, default=0.01, help=tolerance_help)
    args = parser.parse_args(argv)
    if args.jobs < 1 or args.np < 1:
        parser.error("--jobs and --np must be >= 1")
    return args


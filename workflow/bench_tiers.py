"""Benchmark `bench-tiers`: the wall time of each tier of the build, one
after another from an empty runs directory, as a fresh clone makes them.

    make bench-tiers [RUNS=runs] [TIER_ORDER="figures studies beverloo"]
    python -m workflow.bench_tiers [FIGURES/bench_tiers RUNS TIER...]
        (default: $FIGURES/bench_tiers $RUNS $TIER_ORDER, as make passes them)

Each tier is `python -m workflow.build TIER` on every core; a tier reuses
what an earlier one made (the studies read the paper's settled bed), as
they do on a fresh clone built in this order. Refuses a RUNS that already
holds any of the tiers' own runs (the times would be those of a partial
build), or lacks a run a tier reuses from an earlier tier not timed in the
same call (root_refusal): a later tier can be timed alone on a root that
holds the earlier ones. Writes
FIGURES/bench_tiers.json: per tier its wall seconds, the runs it made and
their engine CPU seconds, its work (`atom_steps`: steps times atoms of every
engine loop, the engines' own "Loop time" lines) and the loops' core
seconds (`loop_core_seconds`: loop seconds times ranks), the scheduling
efficiency (loop core seconds over wall seconds times cores: the share of
the machine the engines' loops kept busy), where the time went
(`profile`), and the machine's cores; the README's tier times are read from it. A tier timed
again replaces its own row; the other tiers' rows are kept.
"""
from __future__ import annotations

import json
import os
import subprocess
import sys
import time
from pathlib import Path

from analysis import cost
from analysis.hopper import read_exit_log
from analysis.results import plain
from workflow import build, figures


# the scenes whose exits stay parked to the end (the discharges; the silo
# feeds its parked disks back into play)
PARKING_SCENES = ("hopper", "fluid")
# what the paper tier should cost: its work in atom-steps, and its wall time
# over loop core-seconds / cores (the scheduling's loss)
PAPER_TIER_GOALS = {"atom_steps": 3e9, "wall_over_loop_per_core": 1.1}


def runs_made(root: Path) -> set[Path]:
    return {p.parent for p in root.glob("*/*/done.json")}


def job_seconds(tsv: Path) -> float | None:
    """The wall seconds Snakemake's benchmark of a job recorded."""
    try:
        lines = tsv.read_text().splitlines()
        return float(lines[1].split("\t")[0])
    except (OSError, IndexError, ValueError):
        return None


def profile(root: Path, runs: list[Path], figure_names: list[str],
            core_seconds: float) -> dict:
    """Where a tier's time went: per run the engine's loop (its Loop time
    lines), the engine's start-up and shut-down (its wall time less the
    loop), the runner and Python around it (the job's time less the
    engine's); per figure its script; the sums, the ten longest runs, and
    of the tier's `core_seconds` (wall seconds times cores) those no job
    held: the order's loss, beside the jobs' own overheads."""
    rows = []
    for d in runs:
        record = json.loads((d / "done.json").read_text())
        try:
            loops = cost.loop_lines(d)
        except cost.DataError:
            loops = []
        loop = sum(s for s, _, _ in loops)
        job = job_seconds(root / ".timing" / d.parent.name / f"{d.name}.tsv")
        parked = None
        if d.parent.name in PARKING_SCENES and loops and (d / "exits.dump").is_file():
            parked = cost.parked_atom_steps(read_exit_log(d / "exits.dump")[:, 0], loops)
        rows.append({"run": f"{d.parent.name}/{d.name}", "job_seconds": job,
                     "engine_seconds": record["wall_seconds"], "loop_seconds": loop,
                     "startup_seconds": record["wall_seconds"] - loop,
                     "runner_seconds": (job - record["wall_seconds"]) if job else None,
                     "atom_steps": sum(n * a for _, n, a in loops),
                     "parked_atom_steps": parked,
                     "loop_core_seconds": loop * record.get("np", 1),
                     "np": record.get("np", 1)})
    figs = {name: job_seconds(root / ".timing" / f"figure_{name}.tsv") for name in figure_names}
    figs = {k: v for k, v in figs.items() if v is not None}
    jobs = sum((r["job_seconds"] or 0.0) * r["np"] for r in rows) + sum(figs.values())
    total = lambda key: round(sum(r[key] or 0.0 for r in rows), 1)  # noqa: E731
    return {"atom_steps": sum(r["atom_steps"] for r in rows),
            "loop_core_seconds": total("loop_core_seconds"),
            "atom_steps_by_scene": by_scene(rows),
            "parked_atom_steps_by_scene": by_scene(rows, "parked_atom_steps"),
            "loop_seconds": total("loop_seconds"), "startup_seconds": total("startup_seconds"),
            "runner_seconds": total("runner_seconds"),
            "figure_seconds": figs, "idle_core_seconds": round(core_seconds - jobs, 1),
            # every job's seconds: what workflow/scheduling.py orders the next build by
            "job_seconds_by_run": {r["run"]: r["job_seconds"] for r in rows
                                   if r["job_seconds"] is not None},
            "longest_runs": sorted(rows, key=lambda r: -(r["job_seconds"] or 0))[:10]}


def by_scene(rows: list[dict], key: str = "atom_steps") -> dict:
    """The rows' `key` summed per scene, over the rows that have it."""
    out = {}
    for r in rows:
        if r.get(key) is not None:
            scene = r["run"].split("/")[0]
            out[scene] = out.get(scene, 0) + r[key]
    return out


def tier_runs(tier: str) -> list:
    """The runs a tier's figures read (not those they start from: a tier
    reuses the beds an earlier tier made)."""
    return [run for fig, _ in build.figure_targets([tier], {}, "figures")
            for run in figures.runs(fig, {})]


def made_by(runs: list, root: Path) -> set[Path]:
    """The directories in ROOT of RUNS and of the runs they start from."""
    out = set()
    for run in runs:
        while run is not None and run.path(root) not in out:
            out.add(run.path(root))
            run = run.upstream()
    return out


def root_refusal(root: Path, tiers: list[str]) -> str | None:
    """Why ROOT cannot time TIERS as a fresh clone builds them, or None.

    A tier's own runs are those that no tier before it (in TIER_TARGETS'
    order) reads or starts from; none may have finished in ROOT (the times would be those of a
    partial build). The runs it shares with an earlier tier are reused, as
    on a fresh clone: each must have finished in ROOT or belong to a tier
    timed before it in this call, so that a later tier is timed alone on
    the complete build of the earlier ones (e.g. `beverloo fidelity` on a
    root that holds the paper and studies tiers)."""
    order = [t for t in build.TIER_TARGETS if t != "all"]
    unknown = [t for t in tiers if t not in order]
    if unknown:
        return f"unknown tier {unknown[0]!r}: the tiers are {' '.join(order)}"
    if [t for t in order if t in tiers] != list(tiers) or len(set(tiers)) != len(tiers):
        return f"give the tiers once each, in the order {' '.join(order)} (given: {' '.join(tiers)})"
    paths = {t: made_by(tier_runs(t), root) for t in order[:order.index(tiers[-1]) + 1]}
    done = lambda p: (p / "done.json").exists()  # noqa: E731
    for tier in tiers:
        earlier = set().union(*(paths[t] for t in order[:order.index(tier)]))
        timed = set().union(*(paths[t] for t in tiers[:tiers.index(tier)]))
        made = sorted(p for p in paths[tier] - earlier if done(p))
        if made:
            return (f"{root} already holds {len(made)} of the {tier} tier's own runs (e.g. "
                    f"{made[0]}): the times would be those of a partial build; give a RUNS "
                    "without them")
        missing = sorted(p for p in paths[tier] & earlier if p not in timed and not done(p))
        if missing:
            first = next(t for t in order if missing[0] in paths[t])
            return (f"the {tier} tier reuses {len(missing)} runs of the {first} tier that "
                    f"{root} has not finished (e.g. {missing[0]}): time that tier first, "
                    "in the same call")
    return None


def cpu_model() -> str | None:
    """This machine's processor, as /proc/cpuinfo names it (None where it
    does not): a tier's row says where it was timed, since save keeps the
    rows of tiers timed earlier, perhaps elsewhere."""
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return None


def save(stem: Path, rows: list[dict]) -> None:
    """Write the tiers timed so far into STEM.json atomically, keeping the
    rows of tiers not timed in this run, and a completed tier's row where
    this run's build of it failed (its times are a partial build's, and the
    next build orders its jobs by the record: workflow/scheduling.py)."""
    stem.parent.mkdir(parents=True, exist_ok=True)
    target = stem.with_suffix(".json")
    order = [t for t in build.TIER_TARGETS if t != "all"]
    if target.exists():
        kept = {r["tier"]: r for r in json.loads(target.read_text())["tiers"]}
        for r in rows:
            if r["exit_status"] != 0 and kept.get(r["tier"], {}).get("exit_status") == 0:
                print(f"bench_tiers: {r['tier']} failed: {target} keeps its completed "
                      "timing", file=sys.stderr)
            else:
                kept[r["tier"]] = r
        rows = list(kept.values())
    rows = sorted(rows, key=lambda r: order.index(r["tier"]) if r["tier"] in order else len(order))
    tmp = stem.with_name(f".{stem.name}.json.tmp{os.getpid()}")
    tmp.write_text(json.dumps(plain({"cores": build.machine_cores(), "tiers": rows,
                                     "paper_tier_goals": PAPER_TIER_GOALS}),
                              indent=2, sort_keys=True) + "\n")
    os.replace(tmp, target)


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    if not argv:
        argv = [str(Path(os.environ.get("FIGURES") or "figures") / "bench_tiers"),
                os.environ.get("RUNS") or "runs",
                *(os.environ.get("TIER_ORDER") or "figures studies beverloo").split()]
    if len(argv) < 3:
        print("usage: python -m workflow.bench_tiers FIGURES/bench_tiers RUNS TIER...",
              file=sys.stderr)
        return 2
    stem, root, tiers = Path(argv[0]), Path(argv[1]), argv[2:]
    refused = root_refusal(root, tiers)
    if refused:
        print(f"bench_tiers: {refused}", file=sys.stderr)
        return 2
    rows = []
    for tier in tiers:
        before = runs_made(root) if root.exists() else set()
        start = time.time()
        done = subprocess.run([sys.executable, "-m", "workflow.build", tier,
                               "--runs", str(root)], check=False)
        wall = time.time() - start
        new = sorted(runs_made(root) - before)
        totals = cost.totals(new)
        names = [f.name for f, _ in build.figure_targets([tier], {}, "figures")]
        cores = build.machine_cores()
        prof = profile(root, new, names, wall * cores)
        rows.append({"tier": tier, "wall_seconds": round(wall, 1), "exit_status": done.returncode,
                     "cpu": cpu_model(),
                     "runs_made": len(new), "engine_cpu_seconds": round(totals["engine_cpu_seconds"], 1),
                     "atom_steps": prof["atom_steps"],
                     "loop_core_seconds": prof["loop_core_seconds"],
                     "scheduling_efficiency": prof["loop_core_seconds"] / (wall * cores),
                     "profile": prof})
        print(f"bench_tiers: {tier}: {wall:.0f} s wall, {len(new)} runs, "
              f"{totals['engine_cpu_seconds']:.0f} engine CPU s (exit {done.returncode})",
              flush=True)
        save(stem, rows)             # a tier's time is kept even if a later tier is cut off
        if done.returncode != 0:
            break
    return 0 if all(r["exit_status"] == 0 for r in rows) else 1


if __name__ == "__main__":
    sys.exit(main())

"""Benchmark `bench-tiers`: the wall time of each tier of the build, one
after another from an empty runs directory, as a fresh clone makes them.

    make bench-tiers [RUNS=runs] [TIERS="figures studies beverloo"]
    python -m scripts.bench_tiers FIGURES/bench_tiers RUNS TIER...

Each tier is `python -m workflow.build TIER` on every core; a tier reuses
what an earlier one made (the studies read the paper's settled bed), as
they do on a fresh clone built in this order. Refuses a RUNS that is not
empty (the times would be those of a partial build). Writes
FIGURES/bench_tiers.json: per tier its wall seconds, the runs it made and
their engine CPU seconds, and the machine's cores; the README's tier times
are read from it.
"""
from __future__ import annotations

import json
import os
import subprocess
import sys
import time
from pathlib import Path

from analysis import cost
from scripts import figio


def runs_made(root: Path) -> set[Path]:
    return {p.parent for p in root.glob("*/*/done.json")}


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    if len(argv) < 3:
        print("usage: python -m scripts.bench_tiers FIGURES/bench_tiers RUNS TIER...",
              file=sys.stderr)
        return 2
    stem, root, tiers = Path(argv[0]), Path(argv[1]), argv[2:]
    if root.exists() and any(root.glob("*/*/done.json")):
        print(f"bench_tiers: {root} already holds runs; give an empty RUNS", file=sys.stderr)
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
        rows.append({"tier": tier, "wall_seconds": round(wall, 1), "exit_status": done.returncode,
                     "runs_made": len(new), "engine_cpu_seconds": round(totals["engine_cpu_seconds"], 1)})
        print(f"bench_tiers: {tier}: {wall:.0f} s wall, {len(new)} runs, "
              f"{totals['engine_cpu_seconds']:.0f} engine CPU s (exit {done.returncode})",
              flush=True)
        if done.returncode != 0:
            break
    stem.parent.mkdir(parents=True, exist_ok=True)
    tmp = stem.with_name(f".{stem.name}.json.tmp{os.getpid()}")
    tmp.write_text(json.dumps(figio._plain({"cores": os.cpu_count(), "tiers": rows}),
                              indent=2, sort_keys=True) + "\n")
    os.replace(tmp, stem.with_suffix(".json"))
    return 0 if all(r["exit_status"] == 0 for r in rows) else 1


if __name__ == "__main__":
    sys.exit(main())

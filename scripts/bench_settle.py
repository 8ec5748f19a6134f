"""Benchmark `bench-settle`: the settling run on each engine, 1 and 2 ranks.

    python scripts/bench_settle.py FIGURES/bench_settle BENCHDIR [NAME=VALUE ...]

Runs decks/settle.in (paper parameters, or the deck variables given) one
configuration after another, so that no two share the cores, in
BENCHDIR/<engine>_np<ranks>. Prints a table of wall time, steps and
atom-steps per second (from the engines' own "Loop time" lines, so start-up
is left out) and saves the numbers and a bar chart.
"""
from __future__ import annotations

import os
import re
import sys
from pathlib import Path

import matplotlib.pyplot as plt

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
from analysis import trajectory  # noqa: E402
from scripts import figio  # noqa: E402
from scripts import run as runner  # noqa: E402

DECK = runner.DECKS / "settle.in"

LOOP = re.compile(r"Loop time of ([\d.eE+-]+) on (\d+) procs for (\d+) steps "
                  r"with (\d+) atoms")


def loop_totals(rundir: Path) -> tuple[float, int, float]:
    """(loop seconds, steps, atom-steps) summed over a run's run commands."""
    seconds = steps = atom_steps = 0
    for line in (rundir / "screen.log").read_text(errors="replace").splitlines():
        if m := LOOP.search(line):
            seconds += float(m.group(1))
            steps += int(m.group(3))
            atom_steps += int(m.group(3)) * int(m.group(4))
    return seconds, steps, atom_steps


def main(stem: str, benchdir: str, variables: dict[str, str]) -> None:
    rows = []
    for engine in runner.ENGINES:
        for np_ranks in (1, 2):
            d = Path(benchdir) / f"{engine}_np{np_ranks}"
            print(f"bench-settle: {engine} on {np_ranks} rank(s) ...", flush=True)
            runner.run(DECK, d, engine, np_ranks, variables, echo=None)
            rows.append(measure(Path(d)))
    report(stem, rows, variables)


def measure(d: Path) -> dict:
    record = trajectory.read_run(d)
    seconds, steps, atom_steps = loop_totals(d)
    return {"engine": record["engine"], "np": record["np"],
            "engine_version": record["engine_version"],
            "wall_seconds": record["wall_seconds"],
            "loop_seconds": seconds, "steps": steps,
            "atom_steps_per_second": atom_steps / seconds}


def report(stem: str, rows: list[dict], variables: dict) -> None:
    rows.sort(key=lambda r: -r["atom_steps_per_second"])
    print(f"{'engine':10s} {'ranks':>5s} {'wall s':>8s} {'loop s':>8s} "
          f"{'steps':>9s} {'atom-steps/s':>13s}")
    for r in rows:
        print(f"{r['engine']:10s} {r['np']:5d} {r['wall_seconds']:8.1f} "
              f"{r['loop_seconds']:8.1f} {r['steps']:9d} "
              f"{r['atom_steps_per_second']:13.3g}")
    print(f"fastest: {rows[0]['engine']} on {rows[0]['np']} rank(s)")
    fig, ax = plt.subplots(figsize=(6, 3.5), layout="constrained")
    labels = [f"{r['engine']}\n{r['np']} rank(s)" for r in rows]
    ax.bar(labels, [r["atom_steps_per_second"] for r in rows], color="C0")
    ax.set_ylabel("atom-steps per second")
    ax.set_title(f"settling run, 900 disks, {os.cpu_count()} cores", fontsize=10)
    figio.save(fig, stem, {"scene": "settle", "cores": os.cpu_count(),
                           "variables": variables,
                           "engines": figio.engines(rows), "runs": rows})


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2],
         dict(arg.split("=", 1) for arg in sys.argv[3:]))

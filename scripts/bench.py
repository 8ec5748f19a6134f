"""Benchmark `bench`: the scenes per atom-step, on both engines and 1 and 2
ranks, against LAMMPS's own benchmarks as published and this machine.

    make bench   (python -m workflow.build bench, one run at a time, rerun)

Roles (workflow/plans/bench.py): `LABEL/NP`, every configuration on 1 and 2
ranks: the settling run (LAMMPS gran/hooke, LAMMPS pair granular with the
same frictionless contact, LIGGGHTS hooke/stiffness), the constant-head
silo at the size of `make beverloo`, LAMMPS's bench/in.chute from a flowing
state, and bench/in.lj (the machine's calibration).
The figure: atom-steps per second from the engines' own "Loop time" lines
(start-up left out; for the chute only its timed run), each scene as a
ratio to the chute of the same bench, the chute and lj as ratios to their
published logs (PUBLISHED), with the neighbours per atom beside the
published ones, and the speed-up from 1 to 2 ranks with the timing
breakdown (Pair / Neigh / Comm / Output / Modify) of every run.
"""
from __future__ import annotations

import os
import re
from pathlib import Path

import matplotlib.pyplot as plt

from analysis import cost, trajectory
from scripts import figio

# LAMMPS's published 1-rank logs of the two benchmarks (lammps/lammps
# bench/log.15Jul25.chute.fixed.g++.1 and log.15Jul25.lj.fixed.g++.1)
PUBLISHED = {
    "chute": {"log": "bench/log.15Jul25.chute.fixed.g++.1", "atom_steps_per_second": 20.593e6,
              "neighbours_per_atom": 3.5979062, "neighbour_builds_per_100_steps": 2},
    "bench_lj": {"log": "bench/log.15Jul25.lj.fixed.g++.1", "atom_steps_per_second": 3.752e6,
                 "neighbours_per_atom": 37.588531, "neighbour_builds_per_100_steps": 5},
}
SECTIONS = ("Pair", "Neigh", "Comm", "Output", "Modify", "Other")


def breakdown(rundir: Path) -> dict | None:
    """Seconds per section of the engine's timing table, summed over the
    run commands timed (the chute: its last one). LAMMPS prints a table
    (`Pair | min | avg | ...`); LIGGGHTS 3.8 prints `Pair  time (%) = s (pct)`
    lines and has no Modify line (its fixes are in Other). None when the
    run printed no table (the silo's re-feed loop runs with `pre no post
    no`): no breakdown, rather than one of zeros."""
    text = (Path(rundir) / "screen.log").read_text(errors="replace")
    out = {k: 0.0 for k in SECTIONS}
    found = False
    for m in re.finditer(r"^(Pair|Neigh|Comm|Output|Modify|Other)\s*\|\s*([\d.eE+-]+)\s*\|"
                         r"\s*([\d.eE+-]+)?", text, flags=re.M):
        out[m.group(1)] += float(m.group(3) or m.group(2))
        found = True
    for m in re.finditer(r"^(Pair|Neigh|Comm|Outpt|Other)\s+time \(%\) = ([\d.eE+-]+)",
                         text, flags=re.M):
        out["Output" if m.group(1) == "Outpt" else m.group(1)] += float(m.group(2))
        found = True
    return out if found else None


def neighbours(rundir: Path) -> dict:
    """Neighbours per atom and list builds of the last run command."""
    text = (Path(rundir) / "screen.log").read_text(errors="replace")
    per_atom = re.findall(r"Ave neighs/atom = ([\d.eE+-]+)", text)
    builds = re.findall(r"Neighbor list builds = (\d+)", text)
    return {"neighbours_per_atom": float(per_atom[-1]) if per_atom else None,
            "neighbour_builds": int(builds[-1]) if builds else None}


def measure(rundir: Path, label: str) -> dict:
    record = trajectory.read_run(rundir)
    params = trajectory.read_json(Path(rundir) / "params.json")
    loops = cost.loop_lines(rundir)
    if params["scene"] in ("chute", "bench_lj"):
        loops = loops[-1:]          # the timed run alone
    seconds = sum(s for s, _, _ in loops)
    steps = sum(n for _, n, _ in loops)
    atom_steps = sum(n * a for _, n, a in loops)
    return {"configuration": f"{params['scene']}/{label}",
            "label": label,
            "scene": params["scene"], "engine": record["engine"],
            "engine_version": record["engine_version"], "np": record["np"],
            "atoms": round(atom_steps / steps), "steps": steps,
            "loop_seconds": seconds, "wall_seconds": record["wall_seconds"],
            "atom_steps_per_second": atom_steps / seconds,
            "timing_breakdown_seconds": breakdown(rundir), **neighbours(rundir),
            "run": params["name"]}


def speed_units(rows: list[dict]) -> dict:
    """The machine's calibration: its lj rate over the published one (both
    on 1 rank, measured in this bench), and the published chute's rate
    scaled by it: what LAMMPS's granular benchmark would do on this machine."""
    lj = next(r["atom_steps_per_second"] for r in rows
              if r["scene"] == "bench_lj" and r["np"] == 1)
    ratio = lj / PUBLISHED["bench_lj"]["atom_steps_per_second"]
    return {"lj_over_published": ratio,
            "chute_lj_scaled": PUBLISHED["chute"]["atom_steps_per_second"] * ratio}


def main(stem: str, runs: dict, facts: dict) -> None:
    rows = [measure(d, role.rsplit("/", 1)[0]) for role, d in runs.items()]
    chute = {r["np"]: r["atom_steps_per_second"] for r in rows if r["scene"] == "chute"}
    units = speed_units(rows)
    for r in rows:
        r["over_chute_same_ranks"] = r["atom_steps_per_second"] / chute[r["np"]] \
            if r["np"] in chute else None
        # the goal: every scene on one rank at least the chute's per-atom-step
        # speed, the published chute scaled by this machine's lj
        r["over_chute_lj_scaled"] = (r["atom_steps_per_second"] / units["chute_lj_scaled"]
                                     if r["np"] == 1 else None)
        pub = PUBLISHED.get(r["scene"])
        if pub and r["np"] == 1:
            r["over_published_1_rank"] = r["atom_steps_per_second"] / pub["atom_steps_per_second"]
    report(stem, rows, {**facts, "speed_units": units})


def report(stem: str, rows: list[dict], facts: dict) -> None:
    print(f"{'configuration':52s} {'ranks':>5s} {'loop s':>8s} {'steps':>9s} "
          f"{'atom-steps/s':>13s} {'/ chute':>8s} {'/ chute*lj':>10s} {'neigh/atom':>10s}")
    for scene in dict.fromkeys(r["scene"] for r in rows):
        ranked = sorted((r for r in rows if r["scene"] == scene),
                        key=lambda r: -r["atom_steps_per_second"])
        for r in ranked:
            print(f"{r['configuration']:52s} {r['np']:5d} {r['loop_seconds']:8.1f} "
                  f"{r['steps']:9d} {r['atom_steps_per_second']:13.3g} "
                  f"{r['over_chute_same_ranks'] or float('nan'):8.2f} "
                  f"{r['over_chute_lj_scaled'] or float('nan'):10.2f} "
                  f"{r['neighbours_per_atom'] or float('nan'):10.2f}")
        print(f"{scene}: fastest {ranked[0]['configuration']} on "
              f"{ranked[0]['np']} rank(s)")
    for config, gain in speed_ups(rows).items():
        print(f"{config}: 2 ranks / 1 rank = {gain:.2f}")
    for r in rows:
        if "over_published_1_rank" in r:
            pub = PUBLISHED[r["scene"]]
            print(f"{r['scene']}: {r['atom_steps_per_second']:.3g} atom-steps/s on 1 rank, "
                  f"{r['over_published_1_rank']:.2f} of the published "
                  f"{pub['atom_steps_per_second']:.4g} ({pub['log']}); neighbours per atom "
                  f"{r['neighbours_per_atom']:.3g} (published {pub['neighbours_per_atom']:.3g})")
    plot(stem, rows, facts)


def speed_ups(rows: list[dict]) -> dict:
    """Atom-steps/s on 2 ranks over 1, per configuration."""
    rate = {(r["configuration"], r["np"]): r["atom_steps_per_second"] for r in rows}
    return {c: rate[(c, 2)] / rate[(c, 1)] for c, n in rate if n == 1 and (c, 2) in rate}


def plot(stem: str, rows: list[dict], facts: dict) -> None:
    """Bars in run order, the settling configurations then the chute after a
    gap; one colour per configuration, 2 ranks hatched."""
    fig, ax = plt.subplots(figsize=(8, 4), layout="constrained")
    configs = list(dict.fromkeys(r["configuration"] for r in rows))
    x, pos, scene = [], 0.0, rows[0]["scene"]
    for r in rows:
        if r["scene"] != scene:
            pos += 0.8  # the gap between the scenes
            scene = r["scene"]
        x.append(pos)
        pos += 1.0
    legend = {}
    for xi, r in zip(x, rows):
        rate = r["atom_steps_per_second"]
        bars = ax.bar(xi, rate, width=0.9,
                      color=f"C{configs.index(r['configuration'])}",
                      hatch="//" if r["np"] > 1 else None, edgecolor="k",
                      lw=0.5)
        legend.setdefault(r["label"], bars)
        ax.text(xi, rate, f"{rate:.2g}", ha="center", va="bottom", fontsize=7)
    ax.set_xticks(x, [f"{r['np']} rank{'s' if r['np'] > 1 else ''}"
                      for r in rows], fontsize=8)
    ax.legend(legend.values(), legend.keys(), fontsize=7, loc="upper left",
              title=f"machine: {os.cpu_count()} cores", title_fontsize=7)
    ax.set_ylabel("atom-steps per second")
    ax.margins(y=0.35)
    for scene in dict.fromkeys(r["scene"] for r in rows):
        xs = [xi for xi, r in zip(x, rows) if r["scene"] == scene]
        atoms = next(r["atoms"] for r in rows if r["scene"] == scene)
        label = {"settle": f"settling run, {atoms} disks (2D)",
                 "silo": f"silo, {atoms} disks (2D)",
                 "chute": f"LAMMPS chute, {atoms} spheres (3D)",
                 "bench_lj": f"LAMMPS lj, {atoms} atoms (3D)"}.get(scene, scene)
        ax.text(sum(xs) / len(xs), 1.01, label, ha="center", va="bottom",
                fontsize=9, transform=ax.get_xaxis_transform())
    figio.save(fig, stem, {"cores": os.cpu_count(), **facts, "published": PUBLISHED,
                           "speed_up_1_to_2_ranks": speed_ups(rows),
                           "engines": figio.engines(rows), "runs": rows})


if __name__ == "__main__":
    figio.cli(main, "bench")

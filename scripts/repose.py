"""Figure `repose`: the angle of repose of the residual piles against the
rolling resistance, over seeds.

Roles (workflow/plans/repose.py): `rolling/MU_ROLL/SEED`, the polydisperse
bed of each seed drained with Coulomb friction and rolling resistance
MU_ROLL (0: none) until the flow stopped (analysis.drain). Per mu_roll: the
angle of repose (the mean of the pile's two flanks) over the seeds with
its 95% Student-t interval, both flanks apart, the jammed runs (an arch
while most of the bed was in it: no pile to read); between successive
mu_roll, the paired difference over the same beds and whether it is
resolved (its 95% interval excludes 0). Panels: the angles against mu_roll
beside the experiments the paper cites; the pile nearest the reported
15-20 degrees.
"""
from __future__ import annotations

from collections import defaultdict

import matplotlib.pyplot as plt
import numpy as np

from analysis import drain, hopper, paper
from analysis.results import mean_interval, paired_difference
from scripts import figio


def piles(runs: dict) -> dict:
    """{mu_roll: [(seed, run, extract, jammed)]} in seed order."""
    out = defaultdict(list)
    for role, d in runs.items():
        _, mr, seed = role.split("/")
        run = hopper.load(d)
        out[float(mr)].append((int(seed), run, drain.extract(run), drain.jammed(run)))
    return dict(sorted(out.items()))


def table(by_mu: dict) -> list[dict]:
    rows, before = [], None
    for mr, members in by_mu.items():
        angle = {s: (np.nan if j else r["repose_angle_deg"]) for s, _, r, j in members}
        flanks = {side: [np.nan if j else r["tips"][-1][side] for _, _, r, j in members]
                  for side in ("left", "right")}
        row = {"mu_roll": mr, "seeds": list(angle), "angles_deg": list(angle.values()),
               "repose_angle_deg": mean_interval(list(angle.values())),
               "left_flank_deg": mean_interval(flanks["left"]),
               "right_flank_deg": mean_interval(flanks["right"]),
               "jammed": sum(j for *_, j in members),
               "disks_left": [r["disks_left"] for _, _, r, _ in members]}
        if before is not None:
            seeds = [s for s in angle if s in before]
            row["change_from_previous"] = paired_difference(
                [before[s] for s in seeds], [angle[s] for s in seeds])
        rows.append(row)
        before = angle
    return rows


def draw_angles(ax, rows: list[dict]) -> None:
    mus = np.array([r["mu_roll"] for r in rows])
    for key, marker, colour, label in (("left_flank_deg", "<", "C0", "left flank"),
                                       ("right_flank_deg", ">", "C1", "right flank"),
                                       ("repose_angle_deg", "o", "k", "angle of repose")):
        mean = np.array([r[key]["mean"] for r in rows])
        lo = np.array([r[key]["interval"][0] for r in rows])
        hi = np.array([r[key]["interval"][1] for r in rows])
        shift = {"<": -0.004, ">": 0.004, "o": 0.0}[marker]
        ax.errorbar(mus + shift, mean, yerr=[mean - lo, hi - mean], fmt=marker + "-",
                    color=colour, capsize=3, ms=6, lw=1 if marker != "o" else 1.6, label=label)
        # a point over fewer beds than its mu_roll has (a jam, a flank too
        # short to fit) says how many
        for x, y, r in zip(mus + shift, mean, rows):
            if r[key]["n"] < len(r["seeds"]) and np.isfinite(y):
                ax.annotate(f"n = {r[key]['n']}", (x, y), textcoords="offset points",
                            xytext=(-34, 4), fontsize=7, color=colour)
    for (name, (lo, hi)), c in zip(paper.REPOSE_EXPERIMENTS.items(), ("C2", "C3")):
        ax.axhspan(lo - 0.5, hi + 0.5, color=c, alpha=0.2, label=f"{name}: "
                   + (f"{lo:g}-{hi:g}" if hi > lo else f"{lo:g}") + " deg")
    ax.set_xlabel("rolling resistance mu_roll (torque <= mu_roll R* Fn)")
    ax.set_ylabel("angle of the residual piles [deg] (95% intervals over the beds)")
    ax.set_ylim(0, 60)
    ax.legend(fontsize=7, loc="upper left")


def draw_pile(ax, by_mu: dict) -> None:
    """The pile whose angle is nearest the reported range's middle."""
    reported = np.mean(paper.REPOSE_EXPERIMENTS["reported (ref. [3])"])
    best = min(((mr, m) for mr, members in by_mu.items() for m in members
                if not m[3] and np.isfinite(m[2]["repose_angle_deg"])),
               key=lambda x: abs(x[1][2]["repose_angle_deg"] - reported))
    mr, (seed, run, res, _) = best
    L = run.scene["L"]
    play = run.traj.types[-1] == 1
    ax.scatter(*run.traj.pos[-1][play].T, s=6, color="C1")
    final = res["profiles"][-1]
    ax.plot(final["x"], final["h"], "k", lw=1)
    ax.set_xlim(0, L)
    ax.set_ylim(-0.02, 0.5 * L)
    ax.set_aspect("equal")
    ax.set_title(f"mu_roll = {mr:g}, bed {seed}: {res['disks_left']} disks left, "
                 f"flanks {res['tips'][-1]['left']:.0f} / {res['tips'][-1]['right']:.0f} deg",
                 fontsize=9)


def main(stem: str, runs: dict, facts: dict) -> None:
    by_mu = piles(runs)
    rows = table(by_mu)
    first = next(iter(by_mu.values()))[0][1]
    fig, (ax, ax_bed) = plt.subplots(1, 2, figsize=(13, 4.8), layout="constrained")
    draw_angles(ax, rows)
    draw_pile(ax_bed, by_mu)
    n = min(len(m) for m in by_mu.values())
    fig.suptitle(f"Angle of repose of the polydisperse bed, {n} beds per mu_roll (a point "
                 f"over fewer says n), drained "
                 f"through {first.a:g} D with mu = {first.model['mu']:g}", fontsize=11)
    figio.save(fig, stem, {
        "rows": rows, "a_over_D": first.a, "mu": first.model["mu"],
        "interval": "95% Student-t interval over the beds; change_from_previous: the "
                    "paired difference over the same beds, resolved when its interval "
                    "excludes 0",
        "experiments_repose_deg": paper.REPOSE_EXPERIMENTS,
        "engines": figio.engines([m[1].record for ms in by_mu.values() for m in ms]),
        "parameters": first.model,
    })


if __name__ == "__main__":
    figio.cli(main, "repose")

"""Figure `fig3` (paper figs 1b and 3): the free surface during discharge.

Roles (workflow/plans/fig3.py), each a decks/hopper.in run with friction,
so that a pile remains: `lattice` starts from the triangular packing of
decks/settle.in, `friction_bed` from a bed settled with friction, which
crystallizes less, `polydisperse` from a bed of polydisperse disks, which
cannot crystallize: it tells the lattice's 60 degrees from an angle that
belongs to the grains; `rolling/MU_ROLL` the polydisperse bed with rolling
resistance. For each: the free surface h(x) at a sequence of times, the
dip's tip angles fitted on both flanks, the residual pile's angle of repose,
and the boundary between the flowing and the resting disks while the bed
drains (analysis.drain); each bed's crystalline fraction at the opening of
the hole is reported with it. The angle of repose against the rolling
resistance, over seeds, is figure `repose`.
"""
from __future__ import annotations


import matplotlib.pyplot as plt
import numpy as np

from analysis import drain, hopper, paper
from scripts import figio

RUNS = {"lattice": "lattice bed", "friction_bed": "bed settled with friction",
        "polydisperse": "polydisperse bed"}


def tip_text(tip: dict) -> str:
    """A profile's dip in the legend: its flanks' angles, or that it has no
    dip (analysis.drain: shallower than MIN_DIP_D diameters) or no flank to
    fit."""
    if not tip["dips"]:
        return f"no dip (< {drain.MIN_DIP_D:g} D deep)"
    angle = [f"{a:.0f}" if np.isfinite(a) else "-" for a in (tip["left"], tip["right"])]
    return f"tip {angle[0]}/{angle[1]} deg"


def draw_bed(ax_p, ax_a, run, res, name) -> None:
    """One bed: its surface profiles with the tip angles, and the flowing
    and resting disks when the boundary is taken."""
    D, L = run.model["D"], run.scene["L"]
    cmap = plt.get_cmap("viridis")
    for i, (p, tip) in enumerate(zip(res["profiles"], res["tips"])):
        c = cmap(i / max(1, len(res["profiles"]) - 1))
        ax_p.plot(p["x"], p["h"], color=c,
                  label=f"t = {p['t']:.2f} ({p['out']} out): {tip_text(tip)}")
    lo, hi = run.scene["hole_lo"], run.scene["hole_hi"]
    ax_p.plot([0, lo], [0, 0], "k", [hi, L], [0, 0], "k", lw=2)
    for ax in (ax_p, ax_a):
        ax.set_xlim(0, L)
        ax.set_ylim(-0.02, 0.85 * L)
        ax.set_aspect("equal")
    ax_p.set_xlabel("x / L")
    ax_p.set_ylabel("free surface h / L")
    angle = (f"final angle of repose {res['repose_angle_deg']:.0f} deg"
             if np.isfinite(res["repose_angle_deg"]) else "no pile left to have an angle")
    ax_p.set_title(f"{name} ({100 * res['crystalline_fraction']:.0f}% crystalline): "
                   f"surface profiles;\n{angle}, {res['disks_left']} disks left", fontsize=9)
    ax_p.legend(fontsize=6, loc="upper right")
    act = res["active"]
    # the frame the boundary was read on (a drain that never had that many
    # out has none: its first frame)
    k = act["frame"] if act["frame"] is not None else 0
    play = run.traj.types[k] == 1
    speed = np.hypot(*run.traj.vel[k][play].T) / np.sqrt(run.model["g"] * D)
    sc = ax_a.scatter(*run.traj.pos[k][play].T, c=speed, s=8, cmap="magma",
                      vmin=0, vmax=np.percentile(speed, 95))
    ax_a.plot(act["left"], act["rows"], "c.-", act["right"], act["rows"], "c.-")
    ax_a.figure.colorbar(sc, ax=ax_a, label="speed / sqrt(g D)", shrink=0.8)
    ax_a.set_title(f"{name}, t = {act['t']:.2f}: flowing (> {drain.ACTIVE_SPEED} "
                   f"sqrt(gD)) vs resting; boundary {act['angle_left']:.0f} / "
                   f"{act['angle_right']:.0f} deg", fontsize=9)


def summary(runs, names, results, facts) -> dict:
    first = results[0]
    return {
        "times": [p["t"] for p in first["profiles"]],
        "profiles": [{"x": p["x"], "h": p["h"]} for p in first["profiles"]],
        "tip_angle_deg": [{"t": t["t"], "left": t["left"], "right": t["right"],
                           "dips": t["dips"]} for t in first["tips"]],
        "dip_depth": [t["depth"] for t in first["tips"]],
        "min_dip_D": drain.MIN_DIP_D,
        "repose_angle_deg": first["repose_angle_deg"],
        "active_boundary_angle_deg": drain.boundary_angle(first["active"]),
        "runs": [{"name": n, "repose_angle_deg": r["repose_angle_deg"],
                  "active_boundary_angle_deg": [r["active"]["angle_left"],
                                                r["active"]["angle_right"]],
                  "wall_drift": r["active"]["wall_drift"],
                  "tips": r["tips"], "disks_left": r["disks_left"],
                  "crystalline_fraction": r["crystalline_fraction"]}
                 for n, r in zip(names, results)],
        "engines": figio.engines([r.record for r in runs]),
        "parameters": runs[0].model, "a_over_D": runs[0].a,
        "active_speed_over_sqrt_gD": drain.ACTIVE_SPEED, "slow_run": drain.SLOW_RUN,
        "wall_band_D": drain.WALL_BAND_D, "experiments_repose_deg": paper.REPOSE_EXPERIMENTS,
        "paper_boundary_deg": paper.BOUNDARY_DEG, "dispersity": facts["dispersity"],
    }


def main(stem: str, runs: dict, facts: dict) -> None:
    beds = [(RUNS[role], hopper.load(d)) for role, d in runs.items() if role in RUNS]
    names, loaded = [n for n, _ in beds], [r for _, r in beds]
    results = [drain.extract(r) for r in loaded]
    fig, axes = plt.subplots(len(loaded), 2, figsize=(13, 4.6 * len(loaded)),
                             layout="constrained", squeeze=False)
    for (ax_p, ax_a), run, res, name in zip(axes, loaded, results, names):
        draw_bed(ax_p, ax_a, run, res, name)
    fig.suptitle(f"Free surface during discharge through {loaded[0].a:g} D, mu = "
                 f"{loaded[0].model['mu']:g}; paper: lattice 60 deg, experiment ~40 deg",
                 fontsize=11)
    figio.save(fig, stem, summary(loaded, names, results, facts))


if __name__ == "__main__":
    figio.cli(main, "fig3")

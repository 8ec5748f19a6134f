"""Figure `fig4` (paper fig 4): an arch blocks a small hole.

    make fig4

Its run (role `arch`, workflow/plans/fig4.py) is a decks/hopper.in run with
a small hole and friction that ended jammed. Its last frame is drawn whole and around the hole, with the
arch that analysis.arches finds in the contact network highlighted.
"""
from __future__ import annotations


import matplotlib.pyplot as plt
import numpy as np

from analysis import arches, hopper
from scripts import figio


def main(stem: str, runs: dict, facts: dict) -> None:
    run = hopper.load(runs["arch"])
    D, L = run.model["D"], run.scene["L"]
    lo, hi = run.scene["hole_lo"], run.scene["hole_hi"]
    play = run.traj.types[-1] == 1
    pos, radius = run.traj.pos[-1][play], run.traj.radius[-1][play]
    ids = run.traj.ids[play]
    arch = arches.find_arch(pos, radius, D, lo, hi)
    colours = np.full(len(pos), "#c8c8c8", dtype=object)
    if arch is not None:
        colours[arch.members] = "#d62728"
    jammed = int(run.result["ended"]) == hopper.JAMMED

    fig, (ax_all, ax_zoom) = plt.subplots(1, 2, figsize=(12, 5.6), layout="constrained")
    for ax in (ax_all, ax_zoom):
        figio.draw_disks(ax, pos, D, list(colours), edge=0.3)
        ax.plot([lo, 0, 0, L, L, hi], [0, 0, L, L, 0, 0], color="k", lw=1.5)
        ax.set_aspect("equal")
    ax_all.set_xlim(-0.02, L + 0.02)
    ax_all.set_ylim(-0.05, 0.85 * L)
    ax_all.set_title(f"(a) t = {run.t[-1]:.2f}: {len(run.exits)} disks out, "
                     f"{'jammed' if jammed else 'not jammed'}", fontsize=9)
    ax_zoom.set_xlim(0.5 * L - 6 * D, 0.5 * L + 6 * D)
    ax_zoom.set_ylim(-1.5 * D, 7 * D)
    ax_zoom.set_title("(b) around the hole: the arch (red)" if arch else
                      "(b) around the hole: no arch found", fontsize=9)
    fig.suptitle(f"Hole of {run.a:g} D, friction mu = {run.model['mu']:g} "
                 f"(walls {run.model['mu_wall']:g}), e = {run.model['e']:g}; "
                 f"{run.record['engine']}", fontsize=11)
    figio.save(fig, stem, {
        "a_over_D": run.a, "mu": run.model["mu"], "mu_wall": run.model["mu_wall"],
        "jammed": jammed, "disks_out": len(run.exits),
        "t_end": float(run.t[-1]),
        "arch_ids": ids[arch.members].tolist() if arch else [],
        "arch_size": arch.size if arch else 0,
        "arch_span_over_D": arch.span_over_D if arch else None,
        "arch_height_over_D": arch.height_over_D if arch else None,
        "engines": figio.engines([run.record]),
        "parameters": run.model,
    })


if __name__ == "__main__":
    figio.cli(main, "fig4")

"""Figure `fig4` (paper fig 4): an arch blocks a small hole.

    python scripts/fig4.py FIGURES/fig4 HOPPER_RUN

HOPPER_RUN is a decks/hopper.in run with a small hole and friction that
ended jammed. Its last frame is drawn whole and around the hole, with the
arch that analysis.arches finds in the contact network highlighted.
"""
from __future__ import annotations


import matplotlib.pyplot as plt
import numpy as np
from matplotlib.collections import EllipseCollection

from analysis import arches, hopper
from scripts import figio
from workflow.figures import Figure, Plan

# the arch needs friction: frictionless disks do not jam at 3 D (README)
ARCH = {"a": 3, "mu": 0.5, "mu_wall": 0.5, "t_max": 5, "t_quiet": 0.1}


def plan(settings: dict) -> list[Plan]:
    return [Plan("hopper", ARCH)]


FIGURE = Figure("fig4", "paper", plan, description="an arch blocks a 3 D hole (friction MU)")

JAMMED = 2  # HOPPER RESULT "ended" code of a run that stopped with disks left


def draw(ax, pos, D, colours):
    ax.add_collection(EllipseCollection(
        np.full(len(pos), D), np.full(len(pos), D), np.zeros(len(pos)),
        offsets=pos, units="x", offset_transform=ax.transData,
        facecolors=colours, edgecolors="k", linewidths=0.3))


def main(stem: str, rundirs: list[str]) -> None:
    rundir, = rundirs
    run = hopper.load(rundir)
    D, L = run.model["D"], run.scene["L"]
    lo, hi = run.scene["hole_lo"], run.scene["hole_hi"]
    play = run.traj.types[-1] == 1
    pos, radius = run.traj.pos[-1][play], run.traj.radius[-1][play]
    ids = run.traj.ids[play]
    arch = arches.find_arch(pos, radius, D, lo, hi)
    colours = np.full(len(pos), "#c8c8c8", dtype=object)
    if arch is not None:
        colours[arch.members] = "#d62728"
    jammed = int(run.result["ended"]) == JAMMED

    fig, (ax_all, ax_zoom) = plt.subplots(1, 2, figsize=(12, 5.6), layout="constrained")
    for ax in (ax_all, ax_zoom):
        draw(ax, pos, D, list(colours))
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
        "engine": run.record["engine"], "engine_version": run.record["engine_version"],
        "parameters": run.model,
    })


if __name__ == "__main__":
    figio.cli(main)

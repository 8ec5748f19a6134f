"""Figure `fig6` (paper fig 6): exit velocity against time for several holes.

Roles (workflow/plans/fig6.py): `hole/A/SEED`, one decks/hopper.in
discharge per hole of setting HOLES from each settled bed of SEEDS; a
hole's numbers are the mean over the beds, with the beds' standard error.
Panels: (a) the downward velocity of every exiting disk at the hole's plane
against time (the first bed), with its running mean and the stages, one row
per hole, and the steady mean over the beds; (b) exit velocity against the square root of the
fill height in the steady stage, with Torricelli's sqrt(2 g h); (c)
discharge rate; (d) density and alpha = m g D / T in the region above the
10 D hole (or the middle hole). The paper's velocities (analysis.paper) are
read as L/tau with tau = L sqrt(m/kT) = 1 and g = 40, the only g the paper
states.
"""
from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from analysis import contact, hopper, paper, results
from scripts import figio

WINDOW = 25


def draw_exits(ax, run, row, colour, label: str) -> None:
    """(a1, a2, ...) one hole's exit velocities (the first bed), running
    mean, stages, the steady mean over the beds and the paper's."""
    ex = run.exits
    ax.plot(ex.t, ex.speed, ".", ms=2, color=colour, alpha=0.5)
    ax.plot(ex.t, hopper.running_mean(ex.speed, WINDOW), color="k", lw=1,
            label=f"running mean of {WINDOW}")
    ax.axvspan(row["t1"], row["t2"], color=colour, alpha=0.08)
    ax.hlines(row["v_mean"], row["t1"], row["t2"], color=colour, lw=2,
              label=f"steady mean over {row['n_seeds']} beds {row['v_mean']:.2f} "
                    f"+- {row['v_sem']:.2f}")
    ref = paper.EXIT_VELOCITY.get(int(round(run.a)))
    if ref:
        ax.axhline(ref, color="grey", ls="--", lw=1, label=f"paper {ref}")
    ax.set_ylabel("exit velocity -vy")
    ax.set_title(f"({label}) a = {run.a:g} D, exits of the first bed; over the beds\n"
                 f"v/sqrt(ga) = {row['v_over_sqrt_ga']:.2f}, "
                 f"{100 * row['steady_fraction']:.0f}% out in the steady stage", fontsize=9)
    ax.legend(fontsize=7, loc="upper right")
    ax.set_ylim(0, None)


def draw_depth_and_rate(ax_h, ax_r, runs, rows) -> None:
    """(b) v against sqrt(h) in the steady stage, binned; (c) the rate."""
    for k, (run, row) in enumerate(zip(runs, rows)):
        colour = f"C{k}"
        b = row["depth_bins_first_bed"]
        ax_h.errorbar(b["sqrt_h"], b["v"], yerr=b["v_err"], marker="o", color=colour,
                      capsize=2, label=f"a = {run.a:g} D (first bed); slope over "
                                       f"{row['n_seeds']} beds {row['depth_slope']:.2f} "
                                       f"+- {row['depth_slope_err']:.2f}")
        edges = np.arange(0.0, run.exits.t[-1] + 0.05, 0.05)
        ax_r.step(edges[:-1], hopper.discharge_rate(run.exits.t, edges), where="post",
                  color=colour, label=f"a = {run.a:g} D")
    x = np.linspace(0, np.sqrt(runs[0].fill_heights.max()), 50)
    ax_h.plot(x, np.sqrt(2 * runs[0].model["g"]) * x, "k--", lw=1,
              label=f"fluid: sqrt(2 g h), slope {np.sqrt(2 * runs[0].model['g']):.2f}")
    ax_h.set_xlabel("sqrt(fill height h / L)")
    ax_h.set_ylabel("mean exit velocity (steady stage, binned by h)")
    ax_h.set_title("(b) depth dependence against Torricelli\n(points: the first bed's "
                   "steady stage binned by h)", fontsize=9)
    ax_h.legend(fontsize=7)
    ax_r.set_xlabel("t / tau")
    ax_r.set_ylabel("disks out per tau")
    ax_r.set_title("(c) discharge rate", fontsize=9)
    ax_r.legend(fontsize=7)


def draw_above(ax_s, above: dict) -> None:
    """(d) density and alpha above the middle hole as the bed drains (the
    first bed), with the paper's numbers: the density from 0.95 to 0.80 n_c
    by a third out, alpha about 0.5."""
    ax_s.plot(above["fraction_out"], above["density_over_nc"], color="C0",
              label="density / n_c")
    ax_s.plot([0.0, 1 / 3], [paper.DENSITY_ABOVE_HOLE_START,
                             paper.NUMBERS["density_third_out_10"].value],
              "s", color="C0", mfc="none", ms=8, label="the paper's density")
    ax_s.set_xlabel("fraction of disks out")
    ax_s.set_ylabel("density / n_c", color="C0")
    ax_s.axvline(1 / 3, color="grey", lw=0.8, ls=":")
    twin = ax_s.twinx()
    twin.semilogy(above["fraction_out"], above["alpha"], color="C3")
    twin.axhline(paper.NUMBERS["alpha_above_hole_10"].value, color="C3", lw=0.8, ls=":")
    twin.set_ylabel("alpha = m g D / T", color="C3")
    # the bed at rest before the flow reaches the region has alpha ~ 1e5:
    # off the scale, which would flatten the flowing part
    flowing = above["alpha"][above["fraction_out"] > 0.02]
    finite = flowing[np.isfinite(flowing)]
    if finite.size:
        twin.set_ylim(0.3 * finite.min(), 3.0 * finite.max())
    ax_s.legend(fontsize=7, loc="lower left")
    ax_s.set_title(f"(d) above the {above['a_over_D']:g} D hole (as wide, 5 D high), "
                   f"first bed; paper:\n0.95 -> 0.80 n_c by 1/3 out (squares), alpha ~ 0.5 "
                   f"(red dotted;\nalpha of the bed at rest is off the scale)", fontsize=9)


def paper_rows(rows: list[dict], D: float) -> None:
    """Each hole's row with the paper's velocity and v/sqrt(g a) beside it."""
    for row in rows:
        ref = paper.EXIT_VELOCITY.get(int(round(row["a_over_D"])))
        row["paper_v"] = ref
        row["paper_v_over_sqrt_ga"] = ref / np.sqrt(paper.G * row["a_over_D"] * D) \
            if ref else None
        # ours against the paper's (one run each, no error): over our beds
        row["v_over_paper"] = results.relative_to(row["v_mean_seeds"], ref) if ref else None


def by_hole(runs: dict) -> tuple[list, list]:
    """(the first bed's run per hole, the hole's ensemble row), holes in order."""
    groups = {}
    for role, d in runs.items():
        if role.startswith("hole/"):
            run = hopper.load(d)
            groups.setdefault(run.a, []).append((run, hopper.steady_summary(run, WINDOW)))
    holes = sorted(groups)
    return ([groups[a][0][0] for a in holes],
            [hopper.ensemble_summary([row for _, row in groups[a]]) for a in holes])


def main(stem: str, runs: dict, facts: dict) -> None:
    runs, rows = by_hole(runs)
    fig = plt.figure(figsize=(13, 3.0 * len(runs) + 1), layout="constrained")
    grid = fig.add_gridspec(len(runs), 3)
    ax_v = [fig.add_subplot(grid[k, 0]) for k in range(len(runs))]
    ax_h = fig.add_subplot(grid[:, 1])
    ax_r = fig.add_subplot(grid[: max(1, len(runs) // 2), 2])
    ax_s = fig.add_subplot(grid[max(1, len(runs) // 2):, 2]) if len(runs) > 1 else None
    for k, (run, row) in enumerate(zip(runs, rows)):
        row["depth_bins_first_bed"] = hopper.depth_bins(run, row)
        draw_exits(ax_v[k], run, row, f"C{k}", f"a{k + 1}")
    ax_v[-1].set_xlabel("t / tau")
    draw_depth_and_rate(ax_h, ax_r, runs, rows)
    above = hopper.above_hole_series(min(runs, key=lambda r: abs(r.a - 10)))
    if ax_s is not None:
        draw_above(ax_s, above)
    fig.suptitle(f"Exit velocity of disks with {contact.model_name(runs[0].model)}, "
                 f"g = {runs[0].model['g']:g}, D = {runs[0].model['D']:g} L, "
                 f"{runs[0].record['engine']}", fontsize=11)
    paper_rows(rows, runs[0].model["D"])
    for row in rows:
        print(f"a = {row['a_over_D']:g} D: v = {row['v_mean']:.2f} +- {row['v_sem']:.2f} "
              f"(paper {row['paper_v']}), v/sqrt(ga) {row['v_over_sqrt_ga']:.2f}, "
              f"depth slope {row['depth_slope']:.2f}, rate {row['rate']:.0f}")
    figio.save(fig, stem, {
        "holes": rows,
        "above_hole": above,
        "engines": figio.engines([r.record for r in runs]),
        "parameters": runs[0].model,
        "velocity_unit": "L/tau, tau = L sqrt(m/kT) = 1; the paper's values "
                         "are read in the same unit with g = 40",
    })


if __name__ == "__main__":
    figio.cli(main, "fig6")

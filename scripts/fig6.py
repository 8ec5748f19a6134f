"""Figure `fig6` (paper fig 6): exit velocity against time for several holes.

    python -m scripts.fig6 FIGURES/fig6 HOPPER_RUN ...

Panels: (a) the downward velocity of every exiting disk at the hole's plane
against time, with its running mean and the stages, one row per hole;
(b) exit velocity against the square root of the fill height in the steady
stage, with Torricelli's sqrt(2 g h); (c) discharge rate; (d) density and
alpha = m g D / T in the region above the 10 D hole (or the middle hole).
The paper's velocities (3.2, 3.6, 4.0 for 7, 10, 12 D) are read as L/tau
with tau = L sqrt(m/kT) = 1 and g = 40, the only g the paper states.
"""
from __future__ import annotations


import matplotlib.pyplot as plt
import numpy as np

from analysis import hopper, structure
from scripts import figio
from workflow.figures import Figure, Plan

PAPER_V = {7: 3.2, 10: 3.6, 12: 4.0}
PAPER_G = 40.0
WINDOW = 25


def plan(settings: dict) -> list[Plan]:
    """One discharge per hole (setting HOLES, in D)."""
    return [Plan("hopper", {"a": a}) for a in settings["holes"]]


FIGURE = Figure("fig6", "paper", plan, settings={"holes": (7.0, 10.0, 12.0)},
                description="exit velocity against time, holes HOLES (in D)")


def main(stem: str, rundirs: list[str]) -> None:
    runs = sorted((hopper.load(d) for d in rundirs), key=lambda r: r.a)
    rows = [hopper.steady_summary(r, WINDOW) for r in runs]
    fig = plt.figure(figsize=(13, 3.0 * len(runs) + 1), layout="constrained")
    grid = fig.add_gridspec(len(runs), 3)
    ax_v = [fig.add_subplot(grid[k, 0]) for k in range(len(runs))]
    ax_h = fig.add_subplot(grid[:, 1])
    ax_r = fig.add_subplot(grid[: max(1, len(runs) // 2), 2])
    ax_s = fig.add_subplot(grid[max(1, len(runs) // 2):, 2]) if len(runs) > 1 else None

    for k, (run, row) in enumerate(zip(runs, rows)):
        ex, colour = run.exits, f"C{k}"
        ax = ax_v[k]
        ax.plot(ex.t, ex.speed, ".", ms=2, color=colour, alpha=0.5)
        ax.plot(ex.t, hopper.running_mean(ex.speed, WINDOW), color="k", lw=1,
                label=f"running mean of {WINDOW}")
        ax.axvspan(row["t1"], row["t2"], color=colour, alpha=0.08)
        ax.hlines(row["v_mean"], row["t1"], row["t2"], color=colour, lw=2,
                  label=f"steady mean {row['v_mean']:.2f} +- {row['v_sem']:.2f}")
        paper = PAPER_V.get(int(round(run.a)))
        if paper:
            ax.axhline(paper, color="grey", ls="--", lw=1, label=f"paper {paper}")
        ax.set_ylabel("exit velocity -vy")
        ax.set_title(f"(a) a = {run.a:g} D: v/sqrt(ga) = {row['v_over_sqrt_ga']:.2f}, "
                     f"{100 * row['steady_fraction']:.0f}% out in the steady stage",
                     fontsize=9)
        ax.legend(fontsize=7, loc="upper right")
        ax.set_ylim(0, None)
        # (b) v against sqrt(h) in the steady stage, binned
        h = np.interp(ex.t, run.t, run.fill_heights)
        sel = (ex.t >= row["t1"]) & (ex.t < row["t2"])
        bins = np.array_split(np.argsort(h[sel]), 8)
        xs = [np.sqrt(h[sel][b]).mean() for b in bins if len(b)]
        ys = [ex.speed[sel][b].mean() for b in bins if len(b)]
        es = [ex.speed[sel][b].std() / np.sqrt(len(b)) for b in bins if len(b)]
        ax_h.errorbar(xs, ys, yerr=es, marker="o", color=colour, capsize=2,
                      label=f"a = {run.a:g} D: slope {row['depth_slope']:.2f} "
                            f"+- {row['depth_slope_err']:.2f}")
        # (c) rate
        edges = np.arange(0.0, ex.t[-1] + 0.05, 0.05)
        ax_r.step(edges[:-1], hopper.discharge_rate(ex.t, edges), where="post",
                  color=colour, label=f"a = {run.a:g} D")
    ax_v[-1].set_xlabel("t / tau")
    x = np.linspace(0, np.sqrt(runs[0].fill_heights.max()), 50)
    ax_h.plot(x, np.sqrt(2 * runs[0].model["g"]) * x, "k--", lw=1,
              label=f"fluid: sqrt(2 g h), slope {np.sqrt(2 * runs[0].model['g']):.2f}")
    ax_h.set_xlabel("sqrt(fill height h / L)")
    ax_h.set_ylabel("mean exit velocity (steady stage, binned by h)")
    ax_h.set_title("(b) depth dependence against Torricelli", fontsize=9)
    ax_h.legend(fontsize=7)
    ax_r.set_xlabel("t / tau")
    ax_r.set_ylabel("disks out per tau")
    ax_r.set_title("(c) discharge rate", fontsize=9)
    ax_r.legend(fontsize=7)

    middle = min(runs, key=lambda r: abs(r.a - 10))
    state = middle.above_hole()
    nc = structure.close_packing_density(middle.model["D"])
    frac_out = middle.out / middle.traj.n_atoms
    dens = np.array([s["density"] for s in state]) / nc
    temp = np.array([s["T"] for s in state])
    alpha = middle.model["g"] * middle.model["D"] / temp
    if ax_s is not None:
        ax_s.plot(frac_out, dens, color="C0", label="density / n_c")
        ax_s.set_xlabel("fraction of disks out")
        ax_s.set_ylabel("density / n_c", color="C0")
        ax_s.axvline(1 / 3, color="grey", lw=0.8, ls=":")
        twin = ax_s.twinx()
        twin.semilogy(frac_out, alpha, color="C3")
        twin.axhline(0.5, color="C3", lw=0.8, ls=":")
        twin.set_ylabel("alpha = m g D / T", color="C3")
        ax_s.set_title(f"(d) above the {middle.a:g} D hole, 5 D high;\n"
                       "paper: 0.95 -> 0.80 n_c by 1/3 out (dotted), alpha ~ 0.5",
                       fontsize=9)
    fig.suptitle(f"Exit velocity of frictionless disks, e = {runs[0].model['e']:g}, "
                 f"g = {runs[0].model['g']:g}, D = {runs[0].model['D']:g} L, "
                 f"{runs[0].record['engine']}", fontsize=11)

    print(f"{'a/D':>4s} {'v_mean':>7s} {'sem':>5s} {'paper':>6s} {'v/sqrt(ga)':>10s} "
          f"{'paper':>6s} {'slope':>6s} {'sqrt(2g)':>8s} {'rate':>6s}")
    for row in rows:
        p = PAPER_V.get(int(round(row["a_over_D"])))
        row["paper_v"] = p
        row["paper_v_over_sqrt_ga"] = p / np.sqrt(PAPER_G * row["a_over_D"] * runs[0].model["D"]) \
            if p else None
        print(f"{row['a_over_D']:4g} {row['v_mean']:7.2f} {row['v_sem']:5.2f} "
              f"{p if p else float('nan'):6.1f} {row['v_over_sqrt_ga']:10.2f} "
              f"{row['paper_v_over_sqrt_ga'] or float('nan'):6.2f} "
              f"{row['depth_slope']:6.2f} {row['torricelli_slope']:8.2f} {row['rate']:6.0f}")
    above = {"fraction_out": frac_out, "density_over_nc": dens, "T": temp,
             "alpha": alpha, "a_over_D": middle.a}
    figio.save(fig, stem, {
        "holes": rows,
        "above_hole": above,
        "engine": runs[0].record["engine"],
        "engine_version": runs[0].record["engine_version"],
        "parameters": runs[0].model,
        "velocity_unit": "L/tau, tau = L sqrt(m/kT) = 1; the paper's values "
                         "are read in the same unit with g = 40",
    })


if __name__ == "__main__":
    figio.cli(main)

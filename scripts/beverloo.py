"""Figure `beverloo`: the 2D Beverloo flow-rate law from constant-head
silos (decks/silo.in).

Roles (workflow/plans/beverloo.py): `A/SEED`, one silo run per hole and
seed; runs of the same hole are pooled (analysis.beverloo.hole_summary:
the steady window of a run is [t_skip, t_end) with t_skip = min(S
sqrt(A/g), t_end/2), A = a D; the JSON keeps the rates of each window's two
halves, to judge that it was steady). Panels: (a) flow rate W against the
hole width a with the Beverloo fits (C, k and the exponent free; exponent
3/2); (b) W^(2/3) against a, a straight line under the 3/2 law, with the
residuals of both fits below; (c) the exit-velocity profiles across the
outlet scaled by sqrt(g A), with sqrt(1 - xi^2); (d) packing fraction on
the outlet's line; (e) the centre velocity v0 against a, with the
sqrt(g A) scaling.
"""
from __future__ import annotations

from collections import defaultdict

import matplotlib.pyplot as plt
import numpy as np

from analysis import beverloo
from scripts import figio


def draw_rate(ax_w, ax_r, ax_l, fit: dict, n_b: float, g: float, D: float) -> None:
    """(a) W against a with both fits, their residuals, (b) linearised."""
    a, W, W_err = fit["a"], fit["W"], fit["W_err"]
    a_fine = np.linspace(max(0.0, a.min() * 0.8), a.max() * 1.05, 200)
    ax_w.errorbar(a, W, yerr=W_err, fmt="o", color="k", capsize=3, label="silo runs")
    for f, colour, name in ((fit["free"], "C0", "C, k, exponent free"),
                            (fit["fixed"], "C3", "exponent 3/2")):
        if f is None:
            continue
        ax_w.plot(a_fine, beverloo.beverloo(a_fine, f["C"], f["k"], f["exponent"],
                                            n_b, g, D), color=colour,
                  label=f"{name}: C = {f['C']:.3f} +- {f['C_err']:.3f}, "
                        f"k = {f['k']:.2f} +- {f['k_err']:.2f}, "
                        f"b = {f['exponent']:.3f} +- {f['exponent_err']:.3f}")
        ax_r.errorbar(a + (0.15 if colour == "C3" else -0.15), f["residuals"],
                      yerr=np.ones_like(a), fmt="o", color=colour, capsize=2,
                      label=f"{name}: chi2/dof = {f['chi2_dof']:.2f}")
    ax_w.set_xlabel("hole width a / D")
    ax_w.set_ylabel("flow rate W (disks per T)")
    ax_w.set_title(f"(a) W = C n_b sqrt(g) D^1.5 (a - k)^b,\nn_b = {n_b:.0f} / L^2 "
                   f"(packing fraction {n_b * np.pi * (0.5 * D) ** 2:.3f})", fontsize=9)
    ax_w.legend(fontsize=6.5, loc="lower right")
    ax_r.axhline(0, color="grey", lw=0.8)
    ax_r.set_xlabel("a / D")
    ax_r.set_ylabel("(W - fit) / W_err")
    ax_r.set_title("residuals of the fits", fontsize=9)
    if fit["free"] or fit["fixed"]:
        ax_r.legend(fontsize=7)
    lin = fit["linearised"]
    if lin is not None:
        ax_l.errorbar(a, lin["y"], yerr=lin["y_err"], fmt="o", color="k", capsize=3)
        ax_l.plot(a_fine, lin["slope"] * a_fine + lin["intercept"], color="C3",
                  label=f"straight line: k = {lin['k']:.2f}, C = {lin['C']:.3f}")
        ax_l.legend(fontsize=8)
    ax_l.set_xlabel("a / D")
    ax_l.set_ylabel("(W / (n_b sqrt(g) D^1.5))^(2/3)")
    ax_l.set_title("(b) linear in a under the 3/2 law", fontsize=9)


def draw_outlet(ax_v, ax_p, ax_s, holes: list[dict], fit: dict, g: float, D: float) -> None:
    """(c) velocity and (d) packing profiles across the outlet, (e) v0."""
    xi_f = np.linspace(-1, 1, 200)
    for k, h in enumerate(holes):
        c = f"C{k % 10}"
        ax_v.errorbar(h["xi"], h["v_profile_over_sqrt_gA"], yerr=h["v_profile_over_sqrt_gA_err"],
                      fmt=".-", color=c, lw=0.8, ms=3, label=f"a = {h['a_over_D']:g} D")
        ax_v.plot(xi_f, beverloo.arch_profile(xi_f, h["v0_over_sqrt_gA"]), color=c,
                  lw=0.6, ls=":")
        ax_p.plot(h["xi"], h["phi_profile"], ".-", color=c, lw=0.8, ms=3)
    ax_v.set_xlabel("xi = (x - centre) / (A/2)")
    ax_v.set_ylabel("-vy / sqrt(g A)")
    ax_v.set_title("(c) exit velocity at y = 0 (dotted: v0 sqrt(1 - xi^2))", fontsize=9)
    ax_v.legend(fontsize=6, ncol=2)
    ax_p.set_xlabel("xi")
    ax_p.set_ylabel("packing fraction on y = 0")
    ax_p.set_title("(d) packing fraction across the outlet", fontsize=9)
    a = fit["a"]
    ax_s.errorbar(a, fit["v0"] / np.sqrt(g * a * D), yerr=fit["v0_err"] / np.sqrt(g * a * D),
                  fmt="o", color="k", capsize=3)
    vscale = fit["velocity_scaling"]
    if vscale is not None:
        ax_s.set_title(f"(e) v0 ~ A^beta: beta = {vscale['beta']:.3f} +- "
                       f"{vscale['beta_err']:.3f} (sqrt(g A): 1/2)", fontsize=9)
    ax_s.set_xlabel("a / D")
    ax_s.set_ylabel("v0 / sqrt(g A)")


def title(holes: list[dict], first) -> str:
    widths = sorted({h["width_over_D"] for h in holes})
    width = (f"width {widths[0]:g} D" if len(widths) == 1 else
             "width " + ", ".join(f"{h['width_over_D']:g}" for h in holes) + " D (by hole)")
    counts = sorted({n for h in holes for n in h["N"]})
    return (f"2D Beverloo law: constant-head silo, {width}, "
            f"N = {'-'.join(str(n) for n in counts[::max(1, len(counts) - 1)])} disks, "
            f"e = {first.model['e']:g}, e_t = {first.model.get('e_t', 1.0):g}, "
            f"mu = {first.model['mu']:g}, "
            f"{first.record['engine']}")


def main(stem: str, runs: dict, facts: dict) -> None:
    by_hole = defaultdict(list)
    for d in runs.values():
        run = beverloo.load(d)
        by_hole[run.a].append(run)
    holes = [beverloo.hole_summary(by_hole[a]) for a in sorted(by_hole)]
    first = by_hole[min(by_hole)][0]
    g, D = first.model["g"], first.model["D"]
    fit = beverloo.law(holes, g, D)
    fig = plt.figure(figsize=(15, 9), layout="constrained")
    grid = fig.add_gridspec(3, 3, height_ratios=[1, 1, 0.6])
    draw_rate(fig.add_subplot(grid[0:2, 0]), fig.add_subplot(grid[2, 0:2]),
              fig.add_subplot(grid[0:2, 1]), fit, fit["n_b"], g, D)
    draw_outlet(fig.add_subplot(grid[0, 2]), fig.add_subplot(grid[1, 2]),
                fig.add_subplot(grid[2, 2]), holes, fit, g, D)
    fig.suptitle(title(holes, first), fontsize=11)
    for h in holes:
        print(f"a = {h['a_over_D']:g} D: W = {h['W']:.1f} +- {h['W_err']:.1f} "
              f"({h['n_runs']} runs, {h['n_exits']} exits), v0/sqrt(gA) "
              f"{h['v0_over_sqrt_gA']:.3f}, phi_b {h['phi_b']:.3f}")
    figio.save(fig, stem, result(fit, holes, by_hole, first))


def result(fit: dict, holes: list[dict], by_hole: dict, first) -> dict:
    records = [r.record for runs in by_hole.values() for r in runs]
    best = fit["free"] or fit["fixed"] or {}
    return {
        "a_over_D": fit["a"], "W": fit["W"], "W_err": fit["W_err"],
        "W_mass": [h["W_mass"] for h in holes], "W_mass_err": [h["W_mass_err"] for h in holes],
        "N": [h["N"] for h in holes],
        "C": best.get("C"), "C_err": best.get("C_err"),
        "k": best.get("k"), "k_err": best.get("k_err"),
        "exponent": best.get("exponent"), "exponent_err": best.get("exponent_err"),
        "fit_free_exponent": fit["free"], "fit_exponent_3_2": fit["fixed"],
        "fit_free_exponent_without": fit["free_without"],
        "linearised": fit["linearised"], "velocity_scaling": fit["velocity_scaling"],
        "n_b": fit["n_b"], "holes": holes, "skip_scale": beverloo.SKIP_SCALE,
        "n_blocks": beverloo.N_BLOCKS,
        "engines": figio.engines(records),
        # each hole's own contact model (vmax, hence kn and dt, follows the hole)
        "parameters": {"models": {f"{h:g}": by_hole[h][0].model for h in sorted(by_hole)},
                       "scene": first.scene},
        "units": "lengths in L (D = model.D L), times in T = L sqrt(m/kT); W in disks "
                 "per T, W_mass in M per T; a in D; the law W = C n_b sqrt(g) "
                 "D^1.5 (a - k)^exponent, n_b the bulk number density [1/L^2]",
    }


if __name__ == "__main__":
    figio.cli(main, "beverloo")

"""Figure `beverloo` (issue 9): the 2D Beverloo flow-rate law from
constant-head silos (decks/silo.in).

    python -m scripts.beverloo FIGURES/beverloo SILO_RUN ...

Each SILO_RUN is a finished run directory; runs of the same hole (seeds)
are pooled. The steady window of a run is [t_skip, t_end) with
t_skip = min(S sqrt(A/g), t_end/2), A = a D (S = SKIP_SCALE = 3:
the flow out of the fresh crystalline bed settled within about
sqrt(A/g) in small silos, a = 8-16 D); the JSON keeps the rates of each
window's two halves, to judge that it was steady. Panels: (a) flow rate W against the hole width a
with the Beverloo fits (C, k and the exponent free; exponent 3/2);
(b) W^(2/3) against a, a straight line under the 3/2 law, with the
residuals of both fits below; (c) the exit-velocity profiles across the
outlet scaled by sqrt(g A) (A = a D), with sqrt(1 - xi^2);
(d) packing fraction on the outlet's line; (e) the centre velocity v0
against a, with the sqrt(g A) scaling.
Writes FIGURES/beverloo.png and .json (scripts/figio.save).
"""
from __future__ import annotations

from collections import defaultdict

import matplotlib.pyplot as plt
import numpy as np

from analysis import beverloo, trajectory
from scripts import figio
from workflow.figures import Figure, Plan

# 20 175 disks in a silo 80 D wide: the holes' run lengths [T], long enough
# for a steady window after the start-up
T_RUN = {5: 1.75, 7: 1.1, 10: 0.75, 14: 0.6, 20: 0.55, 30: 0.55}
SILO = {"N": 20000, "width": 80, "steps_per_contact": 10}
SKIP_SCALE = 3.0
LATTICE_GAP = 0.01          # decks/silo.in's default: rows of disks 1.01 D apart


def t_run(a: float) -> float:
    """A hole's run length: the table's, or interpolated in log a."""
    holes = sorted(T_RUN)
    return float(f"{np.interp(np.log(a), np.log(holes), [T_RUN[h] for h in holes]):.3g}")


def per_row(width: float) -> int:
    """Disks per lattice row of a silo `width` D wide (decks/silo.in)."""
    return int(np.floor(width / (1.0 + LATTICE_GAP) - 0.5))


def silo_of(a: float, min_holes_across: float) -> dict:
    """The silo for hole a: 80 D wide, or min_holes_across holes wide if
    that is wider, with as many disks as keep the 80 D silo's rows (the
    same head), on 2 ranks (a wider silo has up to 3 times the disks)."""
    width = max(SILO["width"], min_holes_across * a)
    if width == SILO["width"]:
        return SILO
    rows = int(np.ceil(SILO["N"] / per_row(SILO["width"])))
    return {**SILO, "width": float(f"{width:g}"), "N": per_row(width) * rows, "np": 2}


def plan(settings: dict) -> list[Plan]:
    return [Plan("silo", {**silo_of(a, settings["min_holes_across"]), "a": a,
                          "t_run": t_run(a), "seed": seed})
            for seed in settings["seeds"] for a in settings["holes"]]


FIGURE = Figure("beverloo", "beverloo", plan, settings={
    "holes": tuple(float(h) for h in T_RUN), "seeds": (15485863, 32452843),
    "min_holes_across": 0.0},
    description="beyond the paper: the 2D Beverloo law from 2e4-disk silos (HOLES, SEEDS; "
                "MU=0.5 for the frictional silo; MIN_HOLES_ACROSS=8 widens the silo for "
                "the wide holes)")

N_BLOCKS = 10


def bulk_number_density(run: beverloo.SiloRun, t0: float) -> float:
    """Number density [1/L^2] of the bed between 40% and 70% of its height,
    in the middle half of the silo's width, over the frames after t0."""
    traj = trajectory.read_dump(run.path / "traj.dump")
    D, L, top = run.model["D"], run.scene["L"], run.scene["y_top"]
    R = 0.5 * D
    t = traj.steps * run.model["dt"]
    frames = np.flatnonzero(t >= t0) if np.any(t >= t0) else [traj.n_frames - 1]
    phi = [beverloo.packing_fraction_in_box(traj.pos[k][traj.types[k] == 1], R,
                                            0.25 * L, 0.75 * L, 0.4 * top, 0.7 * top)
           for k in frames]
    return float(np.mean(phi) / (np.pi * R ** 2))


def t_skip(run: beverloo.SiloRun, scale: float) -> float:
    """Start of the steady window [T]: scale sqrt(A/g), at most t_end/2."""
    A = run.a * run.model["D"]
    return float(min(scale * np.sqrt(A / run.model["g"]), 0.5 * run.t_end))


def summarise(runs: list[beverloo.SiloRun], scale: float) -> dict:
    """One hole: rates pooled over its runs (seeds), profiles averaged."""
    skips = [t_skip(r, scale) for r in runs]
    rows = [beverloo.run_summary(r, t0, N_BLOCKS) for r, t0 in zip(runs, skips)]
    pooled = beverloo.pooled_flow_rate([r.exits.t for r in runs],
                                       [(t0, r.t_end) for r, t0 in zip(runs, skips)],
                                       N_BLOCKS)
    m = runs[0].model["m"]
    nb = [bulk_number_density(r, t0) for r, t0 in zip(runs, skips)]
    v = np.array([row["v_profile_over_sqrt_gA"] for row in rows])
    ve = np.array([row["v_profile_over_sqrt_gA_err"] for row in rows])
    v0 = np.array([row["v0"] for row in rows])
    v0e = np.array([row["v0_err"] for row in rows])
    return {
        "a_over_D": runs[0].a, "N": [r.N for r in runs], "n_runs": len(runs),
        "width_over_D": float(runs[0].scene["width"]),
        "seeds": [int(r.scene["seed"]) for r in runs],
        "W": pooled["W"], "W_err": pooled["W_err"],
        "W_err_over_runs": pooled["W_err_over_runs"], "W_runs": pooled["W_runs"],
        "W_mass": m * pooled["W"], "W_mass_err": m * pooled["W_err"],
        "n_exits": pooled["n_exits"], "steady_duration": pooled["duration"],
        "halves": [row["halves"] for row in rows],
        "blocking": [beverloo.blocking_curve(r.exits.t, t0, r.t_end)
                     for r, t0 in zip(runs, skips)],
        "n_b": float(np.mean(nb)),
        "phi_b": float(np.mean(nb) * np.pi * (0.5 * runs[0].model["D"]) ** 2),
        "xi": rows[0]["xi"],
        "v_profile_over_sqrt_gA": np.nanmean(v, axis=0),
        "v_profile_over_sqrt_gA_err": np.sqrt(np.nansum(ve ** 2, axis=0)) / len(rows),
        "phi_profile": np.mean([row["phi_profile"] for row in rows], axis=0),
        "flux_profile": np.mean([row["flux_profile"] for row in rows], axis=0),
        "v0": float(np.mean(v0)), "v0_err": float(np.sqrt(np.sum(v0e ** 2)) / len(v0)),
        "v0_over_sqrt_gA": float(np.mean([row["v0_over_sqrt_gA"] for row in rows])),
        "exit_speed_over_sqrt_gA": float(np.mean([row["exit_speed_over_sqrt_gA"] for row in rows])),
        "W_from_profiles": float(np.mean([row["W_from_profiles"] for row in rows])),
        "peak_overlap_disk_disk_over_D": max(row["peak_overlap_disk_disk_over_D"] for row in rows),
        "peak_overlap_disk_wall_over_D": max(row["peak_overlap_disk_wall_over_D"] for row in rows),
        "t_skip": [row["t_skip"] for row in rows], "t_end": [row["t_end"] for row in rows],
    }


def fit_or_none(a, W, W_err, n_b, g, D, exponent):
    try:
        return beverloo.fit_beverloo(a, W, W_err, n_b, g, D, exponent=exponent)
    except (ValueError, RuntimeError) as err:
        print(f"beverloo: fit (exponent {exponent or 'free'}) skipped: {err}")
        return None


def main(stem: str, rundirs: list[str], skip_scale: float = SKIP_SCALE) -> None:
    by_hole = defaultdict(list)
    for d in rundirs:
        run = beverloo.load(d)
        by_hole[run.a].append(run)
    holes = [summarise(by_hole[a], skip_scale) for a in sorted(by_hole)]
    first = by_hole[min(by_hole)][0]
    g, D = first.model["g"], first.model["D"]
    a = np.array([h["a_over_D"] for h in holes])
    W = np.array([h["W"] for h in holes])
    W_err = np.array([h["W_err"] for h in holes])
    # one bulk density for the law: the mean over the holes (it differs
    # between holes by less than its scatter; see the JSON)
    n_b = float(np.mean([h["n_b"] for h in holes]))
    free = fit_or_none(a, W, W_err, n_b, g, D, None)
    fixed = fit_or_none(a, W, W_err, n_b, g, D, 1.5)
    lin = beverloo.linearised(a, W, W_err, n_b, g, D) if len(a) >= 2 else None
    v0 = np.array([h["v0"] for h in holes])
    v0_err = np.array([h["v0_err"] for h in holes])
    vscale = (beverloo.power_law_fit(a * D, v0, v0_err)
              if len(a) >= 3 and np.all(np.isfinite(v0)) else None)

    fig = plt.figure(figsize=(15, 9), layout="constrained")
    grid = fig.add_gridspec(3, 3, height_ratios=[1, 1, 0.6])
    ax_w = fig.add_subplot(grid[0:2, 0])
    ax_l = fig.add_subplot(grid[0:2, 1])
    ax_r = fig.add_subplot(grid[2, 0:2])
    ax_v = fig.add_subplot(grid[0, 2])
    ax_p = fig.add_subplot(grid[1, 2])
    ax_s = fig.add_subplot(grid[2, 2])
    a_fine = np.linspace(max(0.0, a.min() * 0.8), a.max() * 1.05, 200)

    ax_w.errorbar(a, W, yerr=W_err, fmt="o", color="k", capsize=3, label="silo runs")
    for fit, colour, name in ((free, "C0", "C, k, exponent free"),
                              (fixed, "C3", "exponent 3/2")):
        if fit is None:
            continue
        ax_w.plot(a_fine, beverloo.beverloo(a_fine, fit["C"], fit["k"], fit["exponent"],
                                            n_b, g, D), color=colour,
                  label=f"{name}: C = {fit['C']:.3f} +- {fit['C_err']:.3f}, "
                        f"k = {fit['k']:.2f} +- {fit['k_err']:.2f}, "
                        f"b = {fit['exponent']:.3f} +- {fit['exponent_err']:.3f}")
        ax_r.errorbar(a + (0.15 if colour == "C3" else -0.15), fit["residuals"],
                      yerr=np.ones_like(a), fmt="o", color=colour, capsize=2,
                      label=f"{name}: chi2/dof = {fit['chi2_dof']:.2f}")
    ax_w.set_xlabel("hole width a / D")
    ax_w.set_ylabel("flow rate W (disks per T)")
    ax_w.set_title(f"(a) W = C n_b sqrt(g) D^1.5 (a - k)^b,\nn_b = {n_b:.0f} / L^2 "
                   f"(packing fraction {n_b * np.pi * (0.5 * D) ** 2:.3f})", fontsize=9)
    ax_w.legend(fontsize=6.5, loc="lower right")
    ax_r.axhline(0, color="grey", lw=0.8)
    ax_r.set_xlabel("a / D")
    ax_r.set_ylabel("(W - fit) / W_err")
    ax_r.set_title("residuals of the fits", fontsize=9)
    if free or fixed:
        ax_r.legend(fontsize=7)

    if lin is not None:
        ax_l.errorbar(a, lin["y"], yerr=lin["y_err"], fmt="o", color="k", capsize=3)
        ax_l.plot(a_fine, lin["slope"] * a_fine + lin["intercept"], color="C3",
                  label=f"straight line: k = {lin['k']:.2f}, C = {lin['C']:.3f}")
        ax_l.legend(fontsize=8)
    ax_l.set_xlabel("a / D")
    ax_l.set_ylabel("(W / (n_b sqrt(g) D^1.5))^(2/3)")
    ax_l.set_title("(b) linear in a under the 3/2 law", fontsize=9)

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
    ax_s.errorbar(a, v0 / np.sqrt(g * a * D), yerr=v0_err / np.sqrt(g * a * D), fmt="o",
                  color="k", capsize=3)
    if vscale is not None:
        ax_s.set_title(f"(e) v0 ~ A^beta: beta = {vscale['beta']:.3f} +- "
                       f"{vscale['beta_err']:.3f} (sqrt(g A): 1/2)", fontsize=9)
    ax_s.set_xlabel("a / D")
    ax_s.set_ylabel("v0 / sqrt(g A)")
    widths = sorted({h["width_over_D"] for h in holes})
    width = (f"width {widths[0]:g} D" if len(widths) == 1 else
             "width " + ", ".join(f"{h['width_over_D']:g}" for h in holes) + " D (by hole)")
    counts = sorted({n for h in holes for n in h["N"]})
    fig.suptitle(f"2D Beverloo law: constant-head silo, {width}, "
                 f"N = {'-'.join(str(n) for n in counts[::max(1, len(counts) - 1)])} disks, "
                 f"e = {first.model['e']:g}, mu = {first.model['mu']:g}, "
                 f"{first.record['engine']}", fontsize=11)

    print(f"{'a/D':>5s} {'W':>9s} {'err':>7s} {'runs':>4s} {'exits':>6s} "
          f"{'v0/sqrt(gA)':>11s} {'phi_b':>6s}")
    for h in holes:
        print(f"{h['a_over_D']:5g} {h['W']:9.1f} {h['W_err']:7.1f} {h['n_runs']:4d} "
              f"{h['n_exits']:6d} {h['v0_over_sqrt_gA']:11.3f} {h['phi_b']:6.3f}")
    for name, fit in (("free", free), ("b = 3/2", fixed)):
        if fit:
            print(f"fit {name}: C = {fit['C']:.4f} +- {fit['C_err']:.4f}, k = {fit['k']:.3f} "
                  f"+- {fit['k_err']:.3f}, exponent = {fit['exponent']:.3f} +- "
                  f"{fit['exponent_err']:.3f}, chi2/dof = {fit['chi2_dof']:.2f}")

    records = [r.record for runs in by_hole.values() for r in runs]
    best = free or fixed or {}
    figio.save(fig, stem, {
        "a_over_D": a, "W": W, "W_err": W_err,
        "W_mass": [h["W_mass"] for h in holes], "W_mass_err": [h["W_mass_err"] for h in holes],
        "N": [h["N"] for h in holes],
        "C": best.get("C"), "C_err": best.get("C_err"),
        "k": best.get("k"), "k_err": best.get("k_err"),
        "exponent": best.get("exponent"), "exponent_err": best.get("exponent_err"),
        "fit_free_exponent": free, "fit_exponent_3_2": fixed,
        "linearised": lin, "velocity_scaling": vscale,
        "n_b": n_b, "holes": holes, "skip_scale": skip_scale, "n_blocks": N_BLOCKS,
        "engine": figio.engines(records),
        "engine_version": sorted(set(figio.engines(records).values())),
        # each hole's own contact model (vmax, hence kn and dt, follows the hole)
        "parameters": {"models": {f"{h:g}": by_hole[h][0].model for h in sorted(by_hole)},
                       "scene": first.scene},
        "units": "lengths in L (D = model.D L), times in T = L sqrt(m/kT); W in disks "
                 "per T, W_mass in M per T; a in D; the law W = C n_b sqrt(g) "
                 "D^1.5 (a - k)^exponent, n_b the bulk number density [1/L^2]",
    })


if __name__ == "__main__":
    figio.cli(main)

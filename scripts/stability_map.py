"""Figure `stability_map`: where in the (stiffness, dt/tc) plane the soft
disks are stable and accurate, stable but inaccurate, or unstable, and where
the contact model's guards sit.

Roles (workflow/plans/stability_map.py): `map/KN_SCALE/SPC`, short settling
runs with the guards off; `reference/SEED`, the reference setting's other
seeds; `collision/SPC`, one collision per dt/tc; `guarded/KN_SCALE/SPC`,
every point outside the guards again with the guards on. Each run is
measured by its own job (analysis.stability.measure, the summaries).

Classes (analysis.sweep.classify):
  unstable            the engine lost atoms, the kinetic + potential energy
                      grew (> 1% of its first value), or an overlap passed
                      D/2 (disks passing through each other or a wall);
  stable, inaccurate  an overlap beyond the tolerance overlap_tol D, the
                      restitution of one collision at this dt/tc off by
                      more than the tolerance, single collisions that gain
                      energy (e > 1 at some phase), or the energy dissipated
                      between t_energy and t_max off the reference's by more
                      than the tolerance and NOISE_BOUND times its noise
                      (analysis.sweep, analysis.stability.reference_noise);
  stable, accurate    none of these.
The reference is the stiffest, finest setting, the mean over three lattice
seeds; their scatter is the noise (a 0.3 tau bed is chaotic: runs that
differ in nothing but the seed, or in a digit of kn, dissipate a few % more
or less). The figure and the JSON say whether each unstable point was
refused by the guards before its first step (its done.json's `refused`).
"""
from __future__ import annotations

import json
import math

import matplotlib.pyplot as plt
import numpy as np

from analysis import cost, stability, sweep
from scripts import figio

COLOURS = {sweep.ACCURATE: "#2ca02c", sweep.INACCURATE: "#ff9f1c",
           sweep.UNSTABLE: "#d62728"}
X_RANGE = (0.02, 0.8)       # the dt/tc axes


# ---- the figure ---------------------------------------------------------------------
DT_TICKS = ([0.025, 0.05, 0.1, 0.2, 0.333, 0.5, 0.667],
            ["0.025", "0.05", "0.1", "0.2", "0.33", "0.5", "0.67"])


def plot_map(ax, points, guards, meta, facts) -> None:
    """(a) the classes over (dt/tc, kn), the guards and the Verlet limit."""
    kn_imp, kn_load = guards["kn_impact"], guards["kn_load"]
    x_lo, x_hi = X_RANGE
    ax.fill_between([x_lo, guards["max_dt_over_tc"]], [kn_imp, kn_imp], [1e12, 1e12],
                    color="#2ca02c", alpha=0.08, lw=0, label="what the guards let through")
    for cls, c in COLOURS.items():
        pts = [p for p in points if p["class"] == cls]
        ax.scatter([p["dt_over_tc"] for p in pts], [p["kn"] for p in pts], s=150,
                   marker="s", color=c, edgecolor="k", lw=0.5, label=cls, zorder=3)
    for p in points:
        if p["class"] == sweep.UNSTABLE:
            first = p["why"][0]
            tag = "L" if first == "lost atoms" else ("E" if "energy" in first else "P")
            tag += "" if p.get("refused_by_guards") else "!"
        else:
            m = p["measured_overlap_over_tol"]
            tag = f"{m:.2g}" if m is not None else "?"
        ax.text(p["dt_over_tc"], p["kn"], tag, ha="center", va="center", fontsize=6,
                zorder=4)
    ax.axvline(guards["max_dt_over_tc"], color="k", ls="--", lw=1.4,
               label=f"time-step guard: dt/tc = {guards['max_dt_over_tc']:g}")
    ax.axhline(kn_imp, color="k", ls="-.", lw=1.4,
               label=f"impact guard: overlap at vmax = {facts['tol']:g} D (kn {kn_imp:.3g})")
    ax.axhline(kn_load, color="k", ls=":", lw=1.4,
               label=f"load guard: static overlap under {guards['load_layers']:.0f} layers = {facts['tol']:g} D "
                     f"(kn {kn_load:.3g})")
    ax.axvline(sweep.VERLET_LIMIT, color="r", lw=0.8,
               label="Verlet limit of one contact, dt/tc = 2/pi")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlim(x_lo, x_hi)
    kns = [p["kn"] for p in points]
    ax.set_ylim(min(kns) / 400, max(kns) * 2)  # room below for the legend
    ax.set_xticks(*DT_TICKS)
    ax.minorticks_off()
    ax.set_xlabel("dt / tc (tc: disk-disk contact time)")
    ax.set_ylabel("spring stiffness kn [m / tau^2]")
    sec = ax.secondary_yaxis("right", functions=(
        lambda k: guards["vmax"] * np.sqrt(1.0 / np.maximum(k, 1e-30)) / (facts['tol'] * guards["D"]),
        lambda r: (guards["vmax"] / (np.maximum(r, 1e-30) * facts['tol'] * guards["D"])) ** 2))
    sec.set_ylabel(f"overlap at vmax / tolerance {facts['tol']:g} D (what the impact guard computes)")
    ax.legend(fontsize=6.5, loc="lower left", framealpha=0.95, ncol=2)
    ax.set_title(f"(a) {meta['side'] ** 2:.0f}-disk settling, t = 0-{meta['t_max']:g}, guards "
                 f"off. In a stable square: the largest overlap measured / {facts['tol']:g} D;\n"
                 "unstable: L lost atoms, E energy "
                 "gain, P disks passing through (a '!' would mark one the guards let through)",
                 fontsize=8.5)



def plot_overlaps(ax_ov, points, facts) -> None:
    """(b) the largest overlap measured against the impact guard's."""
    stable = [p for p in points if p["class"] != sweep.UNSTABLE]
    for spc, mk in zip(facts['steps'], "os^vD<>p"):
        pts = sorted((p for p in stable if p["steps_per_contact"] == spc), key=lambda p: p["kn"])
        if pts:
            ax_ov.plot([p["overlap_over_tol"] for p in pts],
                       [p["measured_overlap_over_tol"] for p in pts], marker=mk, ms=4,
                       lw=0.8, label=f"dt/tc {1 / spc:.2g}")
    r = np.logspace(-0.7, 3, 10)
    ax_ov.plot(r, r, color="k", lw=0.8, ls="--", label="= the guard's prediction")
    ax_ov.axhline(1.0, color="grey", lw=0.8)
    ax_ov.axhline(sweep.PASS_THROUGH / facts['tol'], color="r", lw=0.8)
    ax_ov.text(0.3, sweep.PASS_THROUGH / facts['tol'] * 1.1, "D/2", color="r", fontsize=7)
    ax_ov.set_xscale("log")
    ax_ov.set_yscale("log")
    ax_ov.set_xlabel("overlap at vmax predicted by the impact guard / tolerance")
    ax_ov.set_ylabel("largest overlap measured / tolerance")
    ax_ov.legend(fontsize=6)
    ax_ov.set_title("(b) stable runs: the guard's overlap is an upper bound\n"
                    "(vmax is a worst case the settling bed does not reach)", fontsize=8.5)



def plot_energy(ax_en, points, guards, reference, noise, tolerance, restitution,
                facts) -> None:
    """(c) the dissipated energy's error and one collision's restitution
    error against dt/tc."""
    stable = [p for p in points if p["class"] != sweep.UNSTABLE]
    kn_list = sorted({p["kn"] for p in stable}, reverse=True)
    cmap = plt.get_cmap("viridis")
    for i, kn in enumerate(kn_list):
        pts = sorted((p for p in stable if p["kn"] == kn and np.isfinite(p["energy_error"])),
                     key=lambda p: p["dt_over_tc"])
        if pts:
            ax_en.plot([p["dt_over_tc"] for p in pts],
                       [max(p["energy_error"], 1e-5) for p in pts], marker="o", ms=3, lw=0.8,
                       color=cmap(i / max(1, len(kn_list) - 1)),
                       label=f"bed energy, kn {kn:.3g}" + (" (default)" if math.isclose(
                           kn, guards["kn_default"]) else ""))
    spcs = sorted(restitution, reverse=True)
    for k, ls, lab in ((0, "-", "phase mean"), (1, "--", "worst phase")):
        x = [1 / s for s in spcs if np.isfinite(restitution[s][k])]
        y = [max(restitution[s][k], 1e-5) for s in spcs if np.isfinite(restitution[s][k])]
        ax_en.plot(x, y, color="k", ls=ls, lw=2, marker="s", ms=4,
                   label=f"restitution of one collision, {lab}")
    ax_en.axhline(tolerance, color="grey", ls="--", lw=1)
    if np.isfinite(noise):
        ax_en.axhspan(1e-5, noise, color="grey", alpha=0.12, lw=0)
    ax_en.axvline(guards["max_dt_over_tc"], color="k", ls="--", lw=1)
    ax_en.set_xscale("log")
    ax_en.set_yscale("log")
    ax_en.set_xticks(*DT_TICKS)
    ax_en.minorticks_off()
    ax_en.set_xlim(*X_RANGE)
    ax_en.set_xlabel("dt / tc")
    ax_en.set_ylabel("relative error")
    ax_en.legend(fontsize=5.5, ncol=2, loc="upper left")
    ax_en.set_title(f"(c) accuracy: bed energy dissipated (t = {facts['t_energy']:g}-{facts['t_max']:g}) vs the\n"
                    f"mean of {len(facts['seeds'])} seeds at {reference[0]:.3g} x the derived kn, dt = tc/"
                    f"{reference[1]:g} (shaded: 2 sigma seed noise);\nrestitution of one "
                    f"collision (black); -- {100 * tolerance:g}%", fontsize=8.5)


def plot_collapse(ax, collapse: list[dict], facts: dict) -> None:
    """Where the event-driven hard disks fail: the cooling gas over (e, eta),
    without the TC model (left of each cell) and with its default t_c
    (right): finished (o), inelastic collapse (x, at t), event budget spent
    (triangle)."""
    style = {"finished": ("o", "C2"), "collapse": ("x", "C3"), "budget": ("^", "C1"),
             "failed": ("s", "k")}
    t_c0 = facts["collapse"]["t_c_default"]
    seen = set()
    for p in collapse:
        marker, colour = style[p["outcome"]]
        dx = -0.008 if p["t_c"] == 0 else 0.008
        label = f"{p['outcome']}, t_c = {p['t_c']:g}"
        ax.scatter(p["eta"] + dx, p["e"], marker=marker, color=colour if p["t_c"] == 0
                   else "none", edgecolor=colour, s=60,
                   label=None if label in seen else label)
        seen.add(label)
        if p["outcome"] == "collapse":
            ax.annotate(f"{p['t_collapse']:.2g}", (p["eta"] + dx, p["e"]),
                        textcoords="offset points", xytext=(-18, 6), fontsize=6)
    ax.set_xlabel("area fraction eta")
    ax.set_ylabel("restitution e (= e_t, the paper's rule)")
    ax.set_title("(d) event-driven hard disks, cooling from kT = 1 for "
                 f"{facts['collapse']['t_run']:g} tau:\nfilled t_c = 0 (x: collapse, at t), "
                 f"open: the TC model at t_c = {t_c0:g}", fontsize=8.5)
    # below the panel: inside, it hid a cell's marker
    ax.legend(fontsize=6.5, loc="upper center", bbox_to_anchor=(0.5, -0.14), ncol=2)


def plot(stem, points, guards, reference, noise, tolerance, meta, restitution, facts,
         collapse):
    fig, (ax, ax_ov, ax_en, ax_c) = plt.subplots(
        1, 4, figsize=(23, 6.4), layout="constrained",
        gridspec_kw={"width_ratios": [1.5, 1, 1, 1]})
    plot_map(ax, points, guards, meta, facts)
    plot_overlaps(ax_ov, points, facts)
    plot_energy(ax_en, points, guards, reference, noise, tolerance, restitution, facts)
    plot_collapse(ax_c, collapse, facts)
    fig.suptitle("Stability map of the soft (Hooke) disks: the settling scene, "
                 f"overlap_tol {facts['tol']:g}, vmax {guards['vmax']:.3g}", fontsize=10)
    for p in points:
        p.pop("t", None)
        p.pop("energy", None)
    figio.save(fig, stem, {**meta, "guards": guards, "reference": {
        "kn_scale": reference[0], "steps_per_contact": reference[1]},
        "energy_noise": noise, "noise_bound": sweep.NOISE_BOUND, "tolerance": tolerance, "points": points,
        "hard_disk_collapse": {**facts["collapse"], "points": collapse}})


def summaries(runs: dict, facts: dict) -> dict:
    """{kind: [summary]} of the runs, in their roles' order."""
    out = {"map": [], "collision": [], "guarded": [], "collapse": []}
    for role, d in runs.items():
        s = json.loads(facts["summaries"][role].read_text())
        s["rundir"] = d
        out[s["kind"]].append(s)
    return out


def classify_all(pts: list[dict], restitution: dict, ref_mean: float, noise: float,
                 D: float, facts: dict) -> None:
    for p in pts:
        p["energy_error"] = sweep.relative_error(p["dissipated"], ref_mean)
        r = restitution[p["steps_per_contact"]]
        p["restitution_error"], p["restitution_worst_phase_error"], p["restitution_max"] = r
        over = [None if p[k] is None else p[k] * D for k in ("overlap_dd_over_D",
                                                              "overlap_dw_over_D")]
        p["class"], p["why"] = sweep.classify(
            p["failure"], p["t"] if p["t"] is not None else [],
            p["energy"] if p["energy"] is not None else [], over[0], over[1], D,
            facts["tol"], p["energy_error"], facts["tolerance"], noise,
            restitution_error=r[0], restitution_max=r[2])


def guard_summary(map_pts, guarded, default_pt, facts) -> dict:
    sp, model = default_pt["spring"], default_pt["model"]
    D = model["D"]
    verdicts = {(g["kn_scale"], g["steps_per_contact"]): g for g in guarded}
    for p in map_pts:
        v = verdicts.get((p["kn_scale"], p["steps_per_contact"]))
        if v is not None:
            p["refused_by_guards"], p["guard_message"] = v["refused"], v["guard_message"]
    unstable = [p for p in map_pts if p["class"] == sweep.UNSTABLE]
    return {"max_dt_over_tc": sp["max_dt_over_tc"], "overlap_tol": facts["tol"],
            "kn_impact": sp["kn_impact"], "kn_load": sp["kn_load"], "kn_default": sp["kn"],
            "vmax": model["vmax"],
            "load_layers": float(sp["kn_load"] * facts["tol"] * D / model["g"]),
            "D": D, "g": model["g"], "unstable_points": len(unstable),
            "unstable_refused": sum(bool(p.get("refused_by_guards")) for p in unstable),
            "unstable_inside_guards": [(p["kn"], p["dt_over_tc"]) for p in unstable
                                       if p["inside_guards"]],
            "accurate_outside_guards": [(p["kn"], p["dt_over_tc"]) for p in map_pts
                                        if p["class"] == sweep.ACCURATE
                                        and not p["inside_guards"]],
            "inaccurate_inside_guards": [(p["kn"], p["dt_over_tc"], p["why"]) for p in map_pts
                                         if p["class"] == sweep.INACCURATE
                                         and p["inside_guards"]]}


def meta_of(s: dict, map_pts, refs, ref_mean, sigma, noise, restitution, facts) -> dict:
    return {"description": "stability map of decks/common/contact_model.in on "
                           "decks/settle.in, guards off",
            "t_max": facts["t_max"], "side": s["map"][0]["scene"]["side"],
            "e": s["map"][0]["model"]["e"], "seeds": facts["seeds"],
            "grid": {"kn_scale": sorted({p["kn_scale"] for p in map_pts}),
                     "kn": sorted({p["kn"] for p in map_pts}), "steps_per_contact": facts["steps"],
                     "max_relative_cost": facts["max_relative_cost"]},
            "skipped": facts["skipped"],
            "run_totals": {"map": cost.totals([p["rundir"] for p in s["map"]]),
                           "guard_checks": cost.totals([g["rundir"] for g in s["guarded"]])},
            "engines": figio.engines([p["run_record"] for p in s["map"]]),
            "energy_reference": {"runs": [{k: p[k] for k in ("kn", "steps_per_contact", "seed",
                                                             "dissipated")} for p in refs],
                                 "mean": ref_mean, "relative_sigma": sigma,
                                 "noise_threshold": noise},
            "restitution_by_steps_per_contact": {
                f"{spc:g}": {"dt_over_tc": 1 / spc, "phase_mean_error": r[0],
                             "worst_phase_error": r[1], "e_max": r[2]}
                for spc, r in sorted(restitution.items(), reverse=True)}}


def main(stem: str, runs: dict, facts: dict) -> None:
    s = summaries(runs, facts)
    pts = s["map"]
    restitution = {c["steps_per_contact"]: tuple(c["restitution"]) for c in s["collision"]}
    refs, ref_mean, sigma, noise = stability.reference_noise(pts, facts["reference"])
    default_pt = next(p for p in pts if p["kn_scale"] == 1.0)
    classify_all(pts, restitution, ref_mean, noise, default_pt["model"]["D"], facts)
    map_pts = [p for p in pts if p["seed"] == facts["seeds"][0]]
    guards = guard_summary(map_pts, s["guarded"], default_pt, facts)
    meta = meta_of(s, map_pts, refs, ref_mean, sigma, noise, restitution, facts)
    for p in pts:
        for key in ("model", "spring", "scene", "run_record", "rundir", "kind"):
            p.pop(key, None)
    plot(stem, map_pts, guards, facts["reference"], noise, facts["tolerance"], meta,
         restitution, facts, [{k: v for k, v in p.items() if k != "rundir"}
                              for p in s["collapse"]])
    print(f"stability_map: {len(map_pts)} points, {guards['unstable_points']} unstable, "
          f"{guards['unstable_refused']} of them refused by the guards; "
          f"unstable inside the guards: {guards['unstable_inside_guards']}")


if __name__ == "__main__":
    figio.cli(main, "stability_map")

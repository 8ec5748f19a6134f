"""Figure `stability_map`: where in the (stiffness, dt/tc) plane the soft
disks are stable and accurate, stable but inaccurate, or unstable, and where
the contact model's guards sit.

    python -m scripts.stability_map FIGURES/stability_map RUNDIR...

Each point is a short settling run (decks/settle.in, 900 disks, paper
parameters, t_max T_MAX: the lattice falls and the bed takes its load in
that time) with the guards switched off (allow_unstable_dt 1,
allow_soft_spring 1), the spring kn_scale times the one the deck derives
and overlap_tol at the contact model's default, so that the guards' verdict
is that of a default run with
this kn. kn runs from sqrt(10) times the impact guard's stiffness (the
stiffness derived at overlap_tol 0.01) down by 5.5 decades in half-decade
steps; dt/tc = 1/steps_per_contact from 0.025 to 0.67, past the Verlet limit
2/pi = 0.64. Points costing more than MAX_RELATIVE_COST times the default
are skipped.

Classes (analysis.sweep.classify):
  unstable            the engine lost atoms, the kinetic + potential energy
                      grew (> 1% of its first value), or an overlap passed
                      D/2 (disks passing through each other or a wall);
  stable, inaccurate  an overlap beyond the tolerance overlap_tol D, the
                      restitution of one collision at this dt/tc
                      (decks/collision.in, two disks, 16 contact phases,
                      phase mean) off by more than --tolerance, single
                      collisions that gain energy (e > 1 at some phase), or the
                      energy dissipated between t = 0.04 and T_MAX off the
                      reference's by more than --tolerance and twice its
                      noise;
  stable, accurate    none of these.
The reference is the stiffest, finest setting (kn = sqrt(10) x the guard's,
dt = tc/20), the mean over three lattice seeds; their scatter is the noise
(a 0.3 tau bed is chaotic: runs that differ in nothing but the seed, or in
a digit of kn, dissipate a few % more or less). Every point the map calls unstable is then run again with the
guards on (RUNDIR/map/guarded/...): the figure and the JSON say whether
each was refused with GUARD FAILED before its first step.

Output: FIGURES/stability_map.png, .json (`points`: kn, overlap relative to
the tolerance (predicted at vmax and measured), dt_over_tc, class, why,
guard verdict; `guards`: where they sit).
"""
from __future__ import annotations

import math
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

from analysis import collision, contact, cost, settling, sweep, trajectory
from scripts import figio
from scripts import run as runner
from workflow import schema
from workflow.figures import Figure, Plan

T_MAX = 0.3
SEEDS = (int(schema.specs("settle")["seed"].default), 32452843, 49979687)
COLLISION = {"kind": "pair", "v": 5.0, "vmax": 15.0, "copies": 16}
KN_HALF_DECADES = range(1, -11, -1)           # kn = kn_guard * 10^(k/2)
STEPS = (40, 20, 10, 5, 3, 2.5, 2, 1.5)       # dt/tc 0.025 ... 0.67
MAX_RELATIVE_COST = 2.0   # the default spring at tc/40
T_ENERGY = 0.04  # the dissipated energy is counted from here to T_MAX
TOLERANCE = 0.01  # relative error of the dissipated energy allowed
COLOURS = {sweep.ACCURATE: "#2ca02c", sweep.INACCURATE: "#ff9f1c",
           sweep.UNSTABLE: "#d62728"}
# the contact model's defaults: the map's overlap_tol and the reference dt
TOL = float(schema.specs("settle")["overlap_tol"].default)
DEFAULT_SPC = float(schema.specs("collision")["steps_per_contact"].default)


def scale(k: int) -> float:
    """kn_scale of half-decade k: the spring over the one the deck derives
    (the stiffer of its impact and load requirements at overlap_tol TOL)."""
    return float(f"{10 ** (k / 2):.4g}")


def grid() -> list[tuple[float, float]]:
    """(kn_scale, steps_per_contact) of the map, costly corner skipped."""
    return [(scale(k), spc) for k in KN_HALF_DECADES for spc in STEPS
            if math.sqrt(scale(k)) * spc / DEFAULT_SPC <= MAX_RELATIVE_COST + 1e-9]


def reference_setting() -> tuple[float, float]:
    return scale(max(KN_HALF_DECADES)), DEFAULT_SPC


def default_setting() -> tuple[float, float]:
    return 1.0, DEFAULT_SPC


def point(kn_scale: float, spc: float, seed: int, guards_off: bool = True) -> dict:
    v = {"kn_scale": kn_scale, "steps_per_contact": spc, "overlap_tol": TOL, "t_max": T_MAX,
         "seed": seed, "overlap_every": max(1, int(spc // 4)), "record_failure": 1}
    if guards_off:
        v.update(allow_unstable_dt=1, allow_soft_spring=1)
    return v


def outside_guards(kn_scale: float, spc: float) -> bool:
    """Would a run with the guards on refuse this point? (kn_scale < 1 is a
    spring softer than one of the two the deck derives; the guards read the
    same numbers back, and the map checks that they refuse it.)"""
    return kn_scale < 1.0 or spc < DEFAULT_SPC / 2 - 1e-9


def plan(settings: dict) -> list[Plan]:
    """The map (guards off), the reference's two more seeds, one collision
    per dt/tc, and every point outside the guards again with the guards on
    (each must be refused before its first step)."""
    pin = frozenset({"kn_scale", "steps_per_contact", "overlap_tol", "engine",
                     "allow_unstable_dt", "allow_soft_spring"})
    out = [Plan("settle", point(k, s, SEEDS[0]), pin) for k, s in grid()]
    out += [Plan("settle", point(*reference_setting(), seed), pin) for seed in SEEDS[1:]]
    out += [Plan("collision", {**COLLISION, "steps_per_contact": s, "allow_unstable_dt": 1,
                               "record_failure": 1}, pin) for s in STEPS]
    out += [Plan("settle", point(k, s, SEEDS[0], guards_off=False), pin)
            for k, s in grid() if outside_guards(k, s)]
    return out


FIGURE = Figure("stability_map", "studies", plan,
                description="stable / inaccurate / unstable over (kn, dt/tc); the guards")


# ---- measuring one run --------------------------------------------------------------
def records(d: Path, g: float):
    """(t, E, overlap_dd max, overlap_dw max) of a run, finished or not;
    E = kinetic + potential energy per disk (m = 1)."""
    t = energy = None
    dd = dw = None
    try:
        en = settling.read_columns(d / "energy.txt", 3)
        t, energy = en[:, 0], en[:, 1] + g * en[:, 2]
    except trajectory.DataError:
        pass
    try:
        ov = settling.read_columns(d / "overlap.txt", 3)
        dd, dw = float(np.nanmax(ov[:, 1])), float(np.nanmax(ov[:, 2]))
    except trajectory.DataError:
        pass
    return t, energy, dd, dw


def dissipated(t, energy) -> float:
    """Energy per disk lost between T_ENERGY and T_MAX (nan if the record
    does not reach T_MAX)."""
    if t is None or len(t) < 2 or t[-1] < T_MAX - 1e-9 or not np.all(np.isfinite(energy)):
        return float("nan")
    return float(np.interp(T_ENERGY, t, energy) - np.interp(T_MAX, t, energy))


def spring(d: Path) -> dict:
    """What the contact model derived and its guards judged (its CONTACT
    SPRING line, printed before the guards: a refused run has it too)."""
    return trajectory.read_printed(d, "CONTACT SPRING")


def measure(d: Path) -> dict:
    """One map run: its spring, class inputs, cost, or its failure."""
    params = trajectory.read_json(d / runner.PARAMS)["values"]
    record = trajectory.read_json(d / runner.DONE)
    sp = spring(d)
    model = contact.read_contact_model(d)
    D, tol = model["D"], sp["overlap_tol"]
    t, energy, dd, dw = records(d, model["g"])
    p = {"kn": sp["kn"], "kn_scale": sp["kn_scale"],
         "steps_per_contact": float(params["steps_per_contact"]),
         "dt_over_tc": sp["dt_over_tc"], "seed": int(params["seed"]),
         "dt": model["dt"], "overlap_tol": tol,
         "overlap_over_tol": sp["impact_over_tol"],
         "load_overlap_over_tol": sp["load_over_tol"],
         "measured_overlap_over_tol": (max(x for x in (dd, dw) if x is not None) / (tol * D)
                                       if dd is not None else None),
         "overlap_dd_over_D": dd / D if dd is not None else None,
         "overlap_dw_over_D": dw / D if dw is not None else None,
         "inside_guards": bool(sp["dt_over_tc"] <= sp["max_dt_over_tc"] + 1e-12
                               and sp["impact_over_tol"] <= 1.000001
                               and sp["load_over_tol"] <= 1.000001),
         "failure": (record.get("failed") or "").strip().splitlines()[-1][:200]
         if record.get("failed") else None,
         "dissipated": dissipated(t, energy), "t": t, "energy": energy}
    p.update(cost.loop_cost(d, model["dt"]) if not record.get("failed")
             else {"cost_s_per_tau": None, "steps_per_tau": 1.0 / model["dt"]})
    return p


def restitution_errors(rundir: Path) -> tuple[float, float, float]:
    """(|phase-mean e / e - 1|, worst phase, largest e) of a collision run;
    inf when it failed (the disks blew apart)."""
    record = trajectory.read_json(rundir / runner.DONE)
    if record.get("failed"):
        return float("inf"), float("inf"), float("inf")
    record, traj = trajectory.load_run(rundir)
    model = contact.read_contact_model(rundir)
    try:
        hits = collision.measure(traj, "pair", int(record["inputs"]["copies"]), model["dt"])
    except trajectory.DataError:
        return float("inf"), float("inf"), float("inf")
    e = np.array([h.e for h in hits])
    err = e / model["e"] - 1
    return float(abs(err.mean())), float(np.abs(err).max()), float(e.max())


# ---- the figure ---------------------------------------------------------------------
DT_TICKS = ([0.025, 0.05, 0.1, 0.2, 0.333, 0.5, 0.667],
            ["0.025", "0.05", "0.1", "0.2", "0.33", "0.5", "0.67"])


def plot(stem, points, guards, reference, noise, tolerance, meta, restitution):
    kn_imp, kn_load = guards["kn_impact"], guards["kn_load"]
    fig, (ax, ax_ov, ax_en) = plt.subplots(1, 3, figsize=(18, 6.4), layout="constrained",
                                           gridspec_kw={"width_ratios": [1.5, 1, 1]})
    x_lo, x_hi = 0.02, 0.8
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
               label=f"impact guard: overlap at vmax = {TOL:g} D (kn {kn_imp:.3g})")
    ax.axhline(kn_load, color="k", ls=":", lw=1.4,
               label=f"load guard: static overlap under {guards['load_layers']:.0f} layers = {TOL:g} D "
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
        lambda k: guards["vmax"] * np.sqrt(1.0 / np.maximum(k, 1e-30)) / (TOL * guards["D"]),
        lambda r: (guards["vmax"] / (np.maximum(r, 1e-30) * TOL * guards["D"])) ** 2))
    sec.set_ylabel(f"overlap at vmax / tolerance {TOL:g} D (what the impact guard computes)")
    ax.legend(fontsize=6.5, loc="lower left", framealpha=0.95, ncol=2)
    ax.set_title(f"(a) {meta['side'] ** 2:.0f}-disk settling, t = 0-{meta['t_max']:g}, guards "
                 f"off. In a stable square: the largest overlap measured / {TOL:g} D;\n"
                 "unstable: L lost atoms, E energy "
                 "gain, P disks passing through (a '!' would mark one the guards let through)",
                 fontsize=8.5)

    stable = [p for p in points if p["class"] != sweep.UNSTABLE]
    for spc, mk in zip(STEPS, "os^vD<>p"):
        pts = sorted((p for p in stable if p["steps_per_contact"] == spc), key=lambda p: p["kn"])
        if pts:
            ax_ov.plot([p["overlap_over_tol"] for p in pts],
                       [p["measured_overlap_over_tol"] for p in pts], marker=mk, ms=4,
                       lw=0.8, label=f"dt/tc {1 / spc:.2g}")
    r = np.logspace(-0.7, 3, 10)
    ax_ov.plot(r, r, color="k", lw=0.8, ls="--", label="= the guard's prediction")
    ax_ov.axhline(1.0, color="grey", lw=0.8)
    ax_ov.axhline(sweep.PASS_THROUGH / TOL, color="r", lw=0.8)
    ax_ov.text(0.3, sweep.PASS_THROUGH / TOL * 1.1, "D/2", color="r", fontsize=7)
    ax_ov.set_xscale("log")
    ax_ov.set_yscale("log")
    ax_ov.set_xlabel("overlap at vmax predicted by the impact guard / tolerance")
    ax_ov.set_ylabel("largest overlap measured / tolerance")
    ax_ov.legend(fontsize=6)
    ax_ov.set_title("(b) stable runs: the guard's overlap is an upper bound\n"
                    "(vmax is a worst case the settling bed does not reach)", fontsize=8.5)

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
    ax_en.set_xlim(x_lo, x_hi)
    ax_en.set_xlabel("dt / tc")
    ax_en.set_ylabel("relative error")
    ax_en.legend(fontsize=5.5, ncol=2, loc="upper left")
    ax_en.set_title(f"(c) accuracy: bed energy dissipated (t = {T_ENERGY:g}-{T_MAX:g}) vs the\n"
                    f"mean of {len(SEEDS)} seeds at {reference[0]:.3g} x the derived kn, dt = tc/"
                    f"{reference[1]:g} (shaded: 2 sigma seed noise);\nrestitution of one "
                    f"collision (black); -- {100 * tolerance:g}%", fontsize=8.5)
    fig.suptitle("Stability map of the soft (Hooke) disks: the settling scene, "
                 f"overlap_tol {TOL:g}, vmax {guards['vmax']:.3g}", fontsize=10)
    for p in points:
        p.pop("t", None)
        p.pop("energy", None)
    figio.save(fig, stem, {**meta, "guards": guards, "reference": {
        "kn_scale": reference[0], "steps_per_contact": reference[1]},
        "energy_noise": noise, "tolerance": tolerance, "points": points})


def main(stem: str, rundirs: list[str]) -> None:
    runs = [Path(d) for d in dict.fromkeys(rundirs)]
    scene = {d: trajectory.read_json(d / runner.PARAMS) for d in runs}
    collisions = [d for d in runs if scene[d]["scene"] == "collision"]
    settles = [d for d in runs if scene[d]["scene"] == "settle"]
    guarded = [d for d in settles if scene[d]["values"]["allow_unstable_dt"] == "0"]
    mapped = [d for d in settles if d not in guarded]
    pts = [measure(d) for d in mapped]
    restitution = {float(scene[d]["values"]["steps_per_contact"]): restitution_errors(d)
                   for d in collisions}
    ref_scale, ref_spc = reference_setting()
    refs = [p for p in pts if math.isclose(p["kn_scale"], ref_scale)
            and p["steps_per_contact"] == ref_spc]
    ref_values = np.array([p["dissipated"] for p in refs])
    ref_mean = float(np.mean(ref_values))
    sigma = float(np.std(ref_values, ddof=1) / ref_mean) if len(refs) > 1 else float("nan")
    # one run against the mean of len(refs): the difference scatters by
    # sigma sqrt(1 + 1/n); an error within twice that is noise
    noise = 2.0 * sigma * math.sqrt(1.0 + 1.0 / len(refs))
    model = contact.read_contact_model(next(d for d, p in zip(mapped, pts)
                                            if p["kn_scale"] == 1.0))
    D = model["D"]
    for p in pts:
        p["energy_error"] = sweep.relative_error(p["dissipated"], ref_mean)
        r = restitution[p["steps_per_contact"]]
        p["restitution_error"], p["restitution_worst_phase_error"], p["restitution_max"] = r
        cls, why = sweep.classify(p["failure"], p["t"] if p["t"] is not None else [],
                                  p["energy"] if p["energy"] is not None else [],
                                  None if p["overlap_dd_over_D"] is None else p["overlap_dd_over_D"] * D,
                                  None if p["overlap_dw_over_D"] is None else p["overlap_dw_over_D"] * D,
                                  D, TOL, p["energy_error"], TOLERANCE, noise,
                                  restitution_error=r[0], restitution_max=r[2])
        p["class"], p["why"] = cls, why
    map_pts = [p for p in pts if p["seed"] == SEEDS[0]]
    # every point outside the guards, run again with the guards on: refused?
    verdicts = {}
    for d in guarded:
        v = scene[d]["values"]
        failure = trajectory.read_json(d / runner.DONE).get("failed") or ""
        verdicts[(float(v["kn_scale"]), float(v["steps_per_contact"]))] = (
            "refused its input" in failure,
            failure.split("refused its input:", 1)[1].strip() if "refused its input" in failure
            else None)
    for p in map_pts:
        key = (p["kn_scale"], p["steps_per_contact"])
        if key in verdicts:
            p["refused_by_guards"], p["guard_message"] = verdicts[key]
    unstable = [p for p in map_pts if p["class"] == sweep.UNSTABLE]
    sp = spring(next(d for d, p in zip(mapped, pts) if p["kn_scale"] == 1.0))
    settle_scene = trajectory.read_printed(mapped[0], "SETTLE PARAMETERS")
    guards = {"max_dt_over_tc": sp["max_dt_over_tc"], "overlap_tol": TOL,
              "kn_impact": sp["kn_impact"], "kn_load": sp["kn_load"], "kn_default": sp["kn"],
              "vmax": model["vmax"], "load_layers": float(sp["kn_load"] * TOL * D / model["g"]),
              "D": D, "g": model["g"],
              "unstable_points": len(unstable),
              "unstable_refused": sum(bool(p.get("refused_by_guards")) for p in unstable),
              "unstable_inside_guards": [(p["kn"], p["dt_over_tc"]) for p in unstable
                                         if p["inside_guards"]],
              "accurate_outside_guards": [(p["kn"], p["dt_over_tc"]) for p in map_pts
                                          if p["class"] == sweep.ACCURATE
                                          and not p["inside_guards"]],
              "inaccurate_inside_guards": [(p["kn"], p["dt_over_tc"], p["why"]) for p in map_pts
                                           if p["class"] == sweep.INACCURATE
                                           and p["inside_guards"]]}
    meta = {"description": "stability map of decks/common/contact_model.in on "
                           "decks/settle.in, guards off",
            "t_max": T_MAX, "side": settle_scene["side"], "e": model["e"], "seeds": SEEDS,
            "grid": {"kn_scale": sorted({p["kn_scale"] for p in map_pts}),
                     "kn": sorted({p["kn"] for p in map_pts}), "steps_per_contact": STEPS,
                     "max_relative_cost": MAX_RELATIVE_COST},
            "skipped": [(scale(k), s) for k in KN_HALF_DECADES for s in STEPS
                        if (scale(k), s) not in grid()],
            "run_totals": {"map": cost.totals(mapped), "guard_checks": cost.totals(guarded)},
            "engines": figio.engines([trajectory.read_json(d / runner.DONE) for d in mapped]),
            "energy_reference": {"runs": [{k: p[k] for k in ("kn", "steps_per_contact", "seed",
                                                             "dissipated")} for p in refs],
                                 "mean": ref_mean, "relative_sigma": sigma,
                                 "noise_threshold": noise},
            "restitution_by_steps_per_contact": {
                f"{spc:g}": {"dt_over_tc": 1 / spc, "phase_mean_error": r[0],
                             "worst_phase_error": r[1], "e_max": r[2]}
                for spc, r in sorted(restitution.items(), reverse=True)}}
    plot(stem, map_pts, guards, reference_setting(), noise, TOLERANCE, meta, restitution)
    print(f"stability_map: {len(map_pts)} points, {len(unstable)} unstable, "
          f"{guards['unstable_refused']} of them refused by the guards; "
          f"unstable inside the guards: {guards['unstable_inside_guards']}")


if __name__ == "__main__":
    figio.cli(main)

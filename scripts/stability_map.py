"""Figure `stability_map`: where in the (stiffness, dt/tc) plane the soft
disks are stable and accurate, stable but inaccurate, or unstable, and where
the contact model's guards sit.

    python scripts/stability_map.py FIGURES/stability_map RUNDIR [--jobs 2]
                                    [--np 1] [--tolerance 0.01]

Each point is a short settling run (decks/settle.in, 900 disks, paper
parameters, t_max T_MAX: the lattice falls and the bed takes its load in
that time) with the guards switched off (allow_unstable_dt 1,
allow_soft_spring 1), the spring kn given directly and overlap_tol at its
default 0.01, so that the guards' verdict is that of a default run with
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
import os
import sys
import time
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
from analysis import collision, contact, settling, sweep, trajectory  # noqa: E402
from scripts import figio, sweep_runs  # noqa: E402

T_MAX = 0.3
E = 0.95
D = 0.03
G = 40.0
SIDE = 30
TOL = sweep.DEFAULT_OVERLAP_TOL
VMAX = math.sqrt(2 * G * 1.0) + 3.0          # decks/settle.in's vmax_scene
LOAD_LAYERS = math.ceil(SIDE * SIDE * D / 1.0)  # decks/settle.in's layers_scene
SEEDS = (15485863, 32452843, 49979687)
COLLISION = {"kind": "pair", "v": 5.0, "vmax": 15.0, "copies": 16}
KN_HALF_DECADES = range(1, -11, -1)           # kn = kn_guard * 10^(k/2)
STEPS = (40, 20, 10, 5, 3, 2.5, 2, 1.5)       # dt/tc 0.025 ... 0.67
MAX_RELATIVE_COST = 2.05  # (2: the default spring at tc/40; 0.05 for the 3-digit rounding of kn)
T_ENERGY = 0.04  # the dissipated energy is counted from here to T_MAX
COLOURS = {sweep.ACCURATE: "#2ca02c", sweep.INACCURATE: "#ff9f1c",
           sweep.UNSTABLE: "#d62728"}


def kn_guard() -> tuple[float, float]:
    """(impact, load) stiffness the deck derives at overlap_tol 0.01."""
    delta = TOL * D
    return VMAX**2 / delta**2, LOAD_LAYERS * G / delta


def knfmt(kn: float) -> str:
    return f"{kn:.3g}".replace("e+0", "e").replace("e+", "e")


def grid() -> list[tuple[float, float]]:
    kn_g = max(kn_guard())
    out = []
    for k in KN_HALF_DECADES:
        kn = float(f"{kn_g * 10 ** (k / 2):.3g}")
        for spc in STEPS:
            rel = math.sqrt(kn / kn_g) * spc / sweep.DEFAULT_STEPS_PER_CONTACT
            if rel <= MAX_RELATIVE_COST:
                out.append((kn, spc))
    return out


def reference_setting() -> tuple[float, float]:
    kn_g = max(kn_guard())
    return float(f"{kn_g * 10 ** (max(KN_HALF_DECADES) / 2):.3g}"), sweep.DEFAULT_STEPS_PER_CONTACT


def default_setting() -> tuple[float, float]:
    return float(f"{max(kn_guard()):.3g}"), sweep.DEFAULT_STEPS_PER_CONTACT


def variables(kn: float, spc: float, seed: int, guards_off: bool = True) -> dict:
    v = {"kn": kn, "steps_per_contact": spc, "overlap_tol": TOL, "t_max": T_MAX,
         "seed": seed, "overlap_every": max(1, int(spc // 4))}
    if guards_off:
        v.update(allow_unstable_dt=1, allow_soft_spring=1)
    return v


def name(kn: float, spc: float, seed: int) -> str:
    return f"lammps_kn{knfmt(kn)}_spc{spc:g}_t{T_MAX:g}_seed{seed}"


def inside_guards(kn: float, spc: float) -> bool:
    """Would a default run (overlap_tol 0.01, guards on) accept this point?"""
    return (1.0 / spc <= sweep.MAX_DT_OVER_TC + 1e-12
            and sweep.impact_overlap_over_tol(kn, VMAX, TOL, D) <= 1.000001
            and sweep.load_overlap_over_tol(kn, LOAD_LAYERS, G, TOL, D) <= 1.000001)


# ---- measuring one run --------------------------------------------------------------
def records(d: Path):
    """(t, E, overlap_dd max, overlap_dw max) of a run, finished or not;
    E = kinetic + potential energy per disk (m = 1)."""
    t = energy = None
    dd = dw = None
    try:
        en = settling.read_columns(d / "energy.txt", 3)
        t, energy = en[:, 0], en[:, 1] + G * en[:, 2]
    except trajectory.TrajectoryError:
        pass
    try:
        ov = settling.read_columns(d / "overlap.txt", 3)
        dd, dw = float(np.nanmax(ov[:, 1])), float(np.nanmax(ov[:, 2]))
    except trajectory.TrajectoryError:
        pass
    return t, energy, dd, dw


def dissipated(t, energy) -> float:
    """Energy per disk lost between T_ENERGY and T_MAX (nan if the record
    does not reach T_MAX)."""
    if t is None or len(t) < 2 or t[-1] < T_MAX - 1e-9 or not np.all(np.isfinite(energy)):
        return float("nan")
    return float(np.interp(T_ENERGY, t, energy) - np.interp(T_MAX, t, energy))


def measure(kn, spc, seed, job, result) -> dict:
    d = job.rundir
    t, energy, dd, dw = records(d)
    dt = sweep.time_step(kn, spc, E)
    p = {"kn": kn, "steps_per_contact": spc, "dt_over_tc": 1.0 / spc, "seed": seed,
         "dt": dt, "overlap_tol": TOL,
         "overlap_over_tol": sweep.impact_overlap_over_tol(kn, VMAX, TOL, D),
         "load_overlap_over_tol": sweep.load_overlap_over_tol(kn, LOAD_LAYERS, G, TOL, D),
         "measured_overlap_over_tol": (max(x for x in (dd, dw) if x is not None) / (TOL * D)
                                       if dd is not None else None),
         "overlap_dd_over_D": dd / D if dd is not None else None,
         "overlap_dw_over_D": dw / D if dw is not None else None,
         "inside_guards": inside_guards(kn, spc), "rundir": str(d),
         "failure": None if result["ok"] else
         (result["error"] or "").strip().splitlines()[-1][:200],
         "dissipated": dissipated(t, energy), "t": t, "energy": energy}
    if result["ok"]:
        model = contact.read_contact_model(d)
        p["kn"], p["dt"] = model["kn"], model["dt"]
        p.update(sweep_runs.loop_cost(d, model["dt"]))
    else:
        p.update(cost_s_per_tau=None, steps_per_tau=1.0 / dt)
    return p


def restitution_errors(rundir: Path, result: dict) -> tuple[float, float, float]:
    """(|phase-mean e / e - 1|, worst phase, largest e) of a collision run;
    inf when it failed (the disks blew apart)."""
    if not result["ok"]:
        return float("inf"), float("inf"), float("inf")
    record, traj = trajectory.load_run(rundir)
    model = contact.read_contact_model(rundir)
    try:
        hits = collision.measure(traj, "pair", int(record["variables"]["copies"]), model["dt"])
    except trajectory.TrajectoryError:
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
    ax.fill_between([x_lo, sweep.MAX_DT_OVER_TC], [kn_imp, kn_imp], [1e12, 1e12],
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
    ax.axvline(sweep.MAX_DT_OVER_TC, color="k", ls="--", lw=1.4,
               label=f"time-step guard: dt/tc = {sweep.MAX_DT_OVER_TC:g}")
    ax.axhline(kn_imp, color="k", ls="-.", lw=1.4,
               label=f"impact guard: overlap at vmax = 0.01 D (kn {kn_imp:.3g})")
    ax.axhline(kn_load, color="k", ls=":", lw=1.4,
               label=f"load guard: static overlap under {LOAD_LAYERS} layers = 0.01 D "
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
        lambda k: VMAX * np.sqrt(1.0 / np.maximum(k, 1e-30)) / (TOL * D),
        lambda r: (VMAX / (np.maximum(r, 1e-30) * TOL * D)) ** 2))
    sec.set_ylabel("overlap at vmax / tolerance 0.01 D (what the impact guard computes)")
    ax.legend(fontsize=6.5, loc="lower left", framealpha=0.95, ncol=2)
    ax.set_title("(a) 900-disk settling, t = 0-0.3, guards off. In a stable square: the "
                 "largest overlap measured / 0.01 D;\nunstable: L lost atoms, E energy "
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
    ax_en.axvline(sweep.MAX_DT_OVER_TC, color="k", ls="--", lw=1)
    ax_en.set_xscale("log")
    ax_en.set_yscale("log")
    ax_en.set_xticks(*DT_TICKS)
    ax_en.minorticks_off()
    ax_en.set_xlim(x_lo, x_hi)
    ax_en.set_xlabel("dt / tc")
    ax_en.set_ylabel("relative error")
    ax_en.legend(fontsize=5.5, ncol=2, loc="upper left")
    ax_en.set_title(f"(c) accuracy: bed energy dissipated (t = {T_ENERGY:g}-{T_MAX:g}) vs the\n"
                    f"mean of {len(SEEDS)} seeds at kn {reference[0]:.3g}, dt = tc/"
                    f"{reference[1]:g} (shaded: 2 sigma seed noise);\nrestitution of one "
                    f"collision (black); -- {100 * tolerance:g}%", fontsize=8.5)
    fig.suptitle("Stability map of the soft (Hooke) disks: the settling scene, "
                 f"overlap_tol {TOL:g}, vmax {VMAX:.3g}", fontsize=10)
    for p in points:
        p.pop("t", None)
        p.pop("energy", None)
    figio.save(fig, stem, {**meta, "guards": guards, "reference": {
        "kn": reference[0], "steps_per_contact": reference[1]},
        "energy_noise": noise, "tolerance": tolerance, "points": points})


def main(argv=None) -> None:
    args = sweep_runs.parse_sweep_args(
        __doc__, "FIGURES/stability_map: writes .png and .json",
        "where the run directories go (RUNDIR/map/...)",
        "relative error of the dissipated energy allowed (1%%)", argv)
    root = Path(args.rundir) / "map"
    t0 = time.time()
    load_before = os.getloadavg()
    settings = [(kn, spc, SEEDS[0]) for kn, spc in grid()]
    settings += [(*reference_setting(), seed) for seed in SEEDS[1:]]
    jobs = []
    for kn, spc, seed in settings:
        rel = math.sqrt(kn) * spc
        jobs.append(sweep_runs.Job(name(kn, spc, seed), "settle.in", root / name(kn, spc, seed),
                                   "lammps", args.np, variables(kn, spc, seed), estimate=rel))
    # one collision per dt/tc: the contact model's own restitution error
    # (a linear spring's e depends on dt/tc only, not on kn)
    for spc in STEPS:
        jobs.append(sweep_runs.Job(f"collision/{spc:g}", "collision.in",
                                   root / "collision" / f"lammps_pair_v5_spc{spc:g}", "lammps", 1,
                                   {**COLLISION, "steps_per_contact": spc,
                                    "allow_unstable_dt": 1}, estimate=0.0))
    results = sweep_runs.execute(jobs, workers=args.jobs)
    by_key = {j.key: j for j in jobs}
    pts = [measure(kn, spc, seed, by_key[name(kn, spc, seed)], results[name(kn, spc, seed)])
           for kn, spc, seed in settings]
    restitution = {spc: restitution_errors(by_key[f"collision/{spc:g}"].rundir,
                                           results[f"collision/{spc:g}"])
                   for spc in STEPS}

    refs = [p for p in pts if (p["kn"], p["steps_per_contact"]) == reference_setting()]
    ref_values = np.array([p["dissipated"] for p in refs])
    ref_mean = float(np.mean(ref_values))
    sigma = float(np.std(ref_values, ddof=1) / ref_mean) if len(refs) > 1 else float("nan")
    # one run against the mean of len(refs): the difference scatters by
    # sigma sqrt(1 + 1/n); an error within twice that is noise
    noise = 2.0 * sigma * math.sqrt(1.0 + 1.0 / len(refs))
    for p in pts:
        p["energy_error"] = sweep.relative_error(p["dissipated"], ref_mean)
        r = restitution[p["steps_per_contact"]]
        p["restitution_error"], p["restitution_worst_phase_error"], p["restitution_max"] = r
        cls, why = sweep.classify(p["failure"], p["t"] if p["t"] is not None else [],
                                  p["energy"] if p["energy"] is not None else [],
                                  None if p["overlap_dd_over_D"] is None else p["overlap_dd_over_D"] * D,
                                  None if p["overlap_dw_over_D"] is None else p["overlap_dw_over_D"] * D,
                                  D, TOL, p["energy_error"], args.tolerance, noise,
                                  restitution_error=r[0], restitution_max=r[2])
        p["class"], p["why"] = cls, why
    map_pts = [p for p in pts if p["seed"] == SEEDS[0]]

    # every unstable point again, guards on: each must be refused
    guarded = []
    for p in map_pts:
        if p["class"] == sweep.UNSTABLE:
            kn, spc = p["kn"], p["steps_per_contact"]
            guarded.append(sweep_runs.Job(
                f"guarded/{name(kn, spc, SEEDS[0])}", "settle.in",
                root / "guarded" / name(kn, spc, SEEDS[0]), "lammps", 1,
                variables(kn, spc, SEEDS[0], guards_off=False)))
    checks = sweep_runs.execute(guarded, workers=args.jobs)
    for p in map_pts:
        key = f"guarded/{name(p['kn'], p['steps_per_contact'], SEEDS[0])}"
        if key in checks:
            err = checks[key]["error"] or ""
            p["refused_by_guards"] = (not checks[key]["ok"]) and "GUARD FAILED" in err
            p["guard_message"] = next((ln.strip() for ln in err.splitlines()
                                       if "GUARD FAILED" in ln), None)
    unstable = [p for p in map_pts if p["class"] == sweep.UNSTABLE]
    kn_imp, kn_load = kn_guard()
    guards = {"max_dt_over_tc": sweep.MAX_DT_OVER_TC, "overlap_tol": TOL,
              "kn_impact": kn_imp, "kn_load": kn_load, "kn_default": default_setting()[0],
              "vmax": VMAX, "load_layers": LOAD_LAYERS,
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
            "t_max": T_MAX, "side": SIDE, "e": E, "seeds": SEEDS,
            "grid": {"kn": sorted({p["kn"] for p in map_pts}), "steps_per_contact": STEPS,
                     "max_relative_cost": MAX_RELATIVE_COST},
            "skipped": [(float(f"{max(kn_guard()) * 10 ** (k / 2):.3g}"), s)
                        for k in KN_HALF_DECADES for s in STEPS
                        if (float(f"{max(kn_guard()) * 10 ** (k / 2):.3g}"), s) not in grid()],
            "cores": os.cpu_count(), "ranks_per_run": args.np, "runs_at_a_time": args.jobs,
            "load_average_before": load_before, "load_average_after": os.getloadavg(),
            "wall_seconds_now": time.time() - t0,
            "run_totals": {"map": sweep_runs.totals(j.rundir for j in jobs),
                           "guard_checks": sweep_runs.totals(j.rundir for j in guarded)},
            "engines": figio.engines([trajectory.read_run(j.rundir) for j in jobs
                                      if results[j.key]["ok"]]),
            "energy_reference": {"runs": [{k: p[k] for k in ("kn", "steps_per_contact", "seed",
                                                             "dissipated")} for p in refs],
                                 "mean": ref_mean, "relative_sigma": sigma,
                                 "noise_threshold": noise},
            "restitution_by_steps_per_contact": {
                f"{spc:g}": {"dt_over_tc": 1 / spc, "phase_mean_error": r[0],
                             "worst_phase_error": r[1], "e_max": r[2]}
                for spc, r in restitution.items()}}
    plot(args.stem, map_pts, guards, reference_setting(), noise, args.tolerance, meta,
         restitution)
    print(f"stability_map: {len(map_pts)} points, {len(unstable)} unstable, "
          f"{guards['unstable_refused']} of them refused by the guards; "
          f"unstable inside the guards: {guards['unstable_inside_guards']}; "
          f"{time.time() - t0:.0f} s")


if __name__ == "__main__":
    main()

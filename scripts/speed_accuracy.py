"""Figure `speed_accuracy`: what the soft contact model's two knobs cost and
how far each setting is from the hard-disk limit.

    python -m scripts.speed_accuracy FIGURES/speed_accuracy RUNDIR...

The knobs: the spring stiffness kn, set through overlap_tol (kn =
m (vmax / (overlap_tol D))^2 with the scene's vmax, so overlap_tol is the
softness s: the overlap at vmax in D), and the time step dt/tc =
1/steps_per_contact. The scenes (LAMMPS; the collision also on LIGGGHTS):

  collision  decks/collision.in: two disks head-on at v = 5 (the stiffness
             derived for vmax = 15, as `make contact`), 16 contact phases; restitution (exact target: the input e; the
             phase mean and the worst phase) and peak overlap (target: the
             exact continuous-time peak of the spring-dashpot);
  settle     decks/settle.in (900 disks, paper parameters, t_max 1.5):
             density of the bottom 5 layers, the ordered layers and the top
             (the mean packing) of the settled bed, and the time it takes
             to come to rest;
  hopper     decks/hopper.in, a = 10 D, t_max 0.6, from the default settled
             bed: mean exit velocity and discharge rate over t = 0.15-0.6;
  vibrate    decks/vibrate.in, Gamma = 3 (omega = 50, A from the deck's D), t_run
             0.6, moving floor, from the default settled bed: the rise of
             the bed's centre of mass over the last two floor periods (a
             bed thrown up as a slug has no free surface at some phases).

Grid: overlap_tol in TOLS (kn over three decades) and steps_per_contact in
STEPS (dt/tc = 0.01 ... 0.67, past the blow-up), plus one stiffer spring
(STIFF_TOL) at the default dt for the settling bed and the discharge.
Points that would cost more than MAX_RELATIVE_COST times the default are
skipped (the stiff, fine corner). Every run has 1 rank (plan: the
workflow makes them); points past the time-step guard record their
failure (record_failure) when they blow up.

Errors: against the exact target (collision) or against the stiff limit
(the others): a straight-line fit of the observable against the softness
over the points with dt/tc <= FIT_MAX_DT_OVER_TC and overlap_tol <=
FIT_MAX_TOL, extrapolated to s = 0, with its standard error. The noise of an
observable is the standard deviation over three members at the default
setting (settling: three lattice seeds; discharge: the default run and two
with a velocity jitter of JITTER sqrt(g D); vibration: the beds of the
three settling seeds), or the scatter of the fitted points about the fit
if that is larger (runs that differ only in a digit of dt decorrelate as
two seeds do); an error below it is labelled "noise". Cost: wall
seconds of the engine's loop (its "Loop time" lines) per unit simulated
time, and steps per unit time.

"The default" above is the contact model's (REFERENCE: overlap_tol and
steps_per_contact as decks/common/contact_model.in sets them). Each scene's deck then takes the setting this chart chooses
(choose_defaults: within the tolerance or the noise, inside the time-step
guard, and for the settling bed no softer than the scenes that read it);
the stars mark the deck's setting as it stands.

Output: FIGURES/speed_accuracy.png, .json (`points`, `defaults`: per scene
the cheapest setting whose headline error stays within the tolerance, or
below the noise, and the deck's and the contact model's defaults with their
errors; `fits`, `noise`, the grid and what was skipped).
"""
from __future__ import annotations

import concurrent.futures as cf
import json
import math
import os
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

from analysis import (collision, contact, cost, hopper, settling, sweep,
                      trajectory, vibration)
from scripts import figio
from scripts import run as runner
from workflow import decks, schema
from workflow.figures import Figure, Plan

# ---- the grid ------------------------------------------------------------------
TOLS = (0.01, 0.0316, 0.1, 0.316)     # overlap_tol: kn over 10^3
STIFF_TOL = 0.00562                    # one stiffer spring (kn x 3.2), default dt
STEPS = (100, 40, 20, 10, 5, 3, 2, 1.5)  # steps_per_contact: dt/tc 0.01 ... 0.67
LIGGGHTS_TOLS = (0.01, 0.1)
MAX_RELATIVE_COST = 1.5                # skip points costing more x the default
SCENES = ("collision", "settle", "hopper", "vibrate")


def contact_default(name: str) -> float:
    """A contact-model input's default (decks/common/contact_model.in: the
    collision deck sets neither of the two knobs itself)."""
    return float(schema.specs("collision")[name].default)


# the contact model's own default: where the noise members run, the
# baseline of the speed-ups, and the slices of panels (e) and (f)
REFERENCE = (contact_default("overlap_tol"), contact_default("steps_per_contact"))
# the time-step guard of the contact model
MAX_DT_OVER_TC = decks.constant(schema.scene("collision").deck_path, "max_dt_over_tc")
SEEDS = (int(schema.specs("settle")["seed"].default), 32452843, 49979687)  # primes > 10000
JITTER = 0.5                            # hopper noise members: jitter in sqrt(g D)
                                        # (the clogging ensembles'; 0.1 left the runs correlated)
JITTER_SEEDS = (100003, 100019)
FIT_MAX_DT_OVER_TC = 0.05
FIT_MAX_TOL = 0.1
# the scenes' settings in the sweep
COLLISION = {"kind": "pair", "v": 5.0, "vmax": 15.0, "copies": 16}
SETTLE = {"t_max": 1.5}
HOPPER_T_MAX = 0.6
HOPPER = {"a": 10, "t_max": HOPPER_T_MAX}
HOPPER_WINDOW = (0.15, HOPPER_T_MAX)
# the vibrated bed at Gamma = A omega^2 / g = 3, A in units of the deck's D
VIBRATE_GAMMA, VIBRATE_OMEGA = 3.0, 50.0
_VIB = {k: float(schema.specs("vibrate")[k].default) for k in ("D", "g")}
_A_D = VIBRATE_GAMMA * _VIB["g"] / (VIBRATE_OMEGA ** 2 * _VIB["D"])
VIBRATE = {"A_D": float(f"{_A_D:.4g}"), "omega": VIBRATE_OMEGA, "t_run": 0.6, "H": 1.5,
           "floor": "moving"}
VIB_PERIODS = 2   # the rise is averaged over the last 2 floor periods
OBSERVABLES = {
    "collision": ("e_mean", "e_worst", "peak_overlap"),
    "settle": ("bottom_density", "ordered_layers", "top_height", "rest_time"),
    "hopper": ("v_exit", "rate"),
    "vibrate": ("com_expansion",),
}
# the observables a setting must get right (the settling bed's time to rest
# is reported, not asked: it costs time, it is no property of the bed)
HEADLINE = {"collision": ("e_mean", "e_worst"),
            "settle": ("bottom_density", "ordered_layers", "top_height"),
            "hopper": ("v_exit", "rate"), "vibrate": ("com_expansion",)}
LABELS = {
    "e_mean": "restitution, phase mean", "e_worst": "restitution, worst phase",
    "peak_overlap": "peak overlap vs exact", "bottom_density": "bottom packing",
    "ordered_layers": "ordered layers", "top_height": "top of the bed",
    "rest_time": "time to rest (not asked)", "v_exit": "mean exit velocity",
    "rate": "discharge rate",
    "com_expansion": "centre-of-mass rise",
}
COLOURS = {"e_mean": "C0", "e_worst": "C1", "peak_overlap": "C2",
           "bottom_density": "C0", "ordered_layers": "C1", "top_height": "C2",
           "rest_time": "C7", "v_exit": "C0", "rate": "C1",
           "com_expansion": "C1"}
ERROR_FLOOR = 1e-6  # errors of exactly 0 are drawn here
RANK_BY_STEPS = {"collision"}


def fmt(x: float) -> str:
    return f"{x:g}"


def relative_cost(tol: float, spc: float) -> float:
    """Steps per unit time relative to the default: kn ~ tol^-2, dt ~ 1/spc."""
    return (REFERENCE[0] / tol) * (spc / REFERENCE[1])


def grid(scene: str, engine: str = "lammps") -> list[tuple[float, float]]:
    """(overlap_tol, steps_per_contact) of a scene's sweep."""
    tols = LIGGGHTS_TOLS if engine == "liggghts" else TOLS
    pts = [(t, s) for t in tols for s in STEPS
           if scene == "collision" or relative_cost(t, s) <= MAX_RELATIVE_COST]
    if scene in ("settle", "hopper") or (scene == "collision" and engine == "lammps"):
        pts.append((STIFF_TOL, REFERENCE[1]))
    return pts


def skipped() -> dict:
    out = {}
    for scene in ("settle", "hopper", "vibrate"):
        out[scene] = [{"overlap_tol": t, "steps_per_contact": s,
                       "relative_cost": relative_cost(t, s)}
                      for t in TOLS for s in STEPS
                      if relative_cost(t, s) > MAX_RELATIVE_COST]
    out["vibrate"].append({"overlap_tol": STIFF_TOL, "steps_per_contact": REFERENCE[1],
                           "relative_cost": relative_cost(STIFF_TOL, REFERENCE[1])})
    return out


# ---- the runs ------------------------------------------------------------------
def knobs(tol: float, spc: float) -> dict:
    """The two knobs of a point; past the time-step guard the guard is
    switched off and the run may blow up: its failure is its result."""
    beyond = 1.0 / spc > MAX_DT_OVER_TC + 1e-12
    return {"overlap_tol": tol, "steps_per_contact": spc,
            **({"allow_unstable_dt": 1, "record_failure": 1} if beyond else {})}


def plan(settings: dict) -> list[Plan]:
    """Every sweep point, and the noise members at the contact model's
    default (REFERENCE): two more lattice seeds (settle), two velocity
    jitters (hopper), the beds of the two seeds (vibrate). LAMMPS, but the
    collision on both engines (pinned)."""
    pin = frozenset({"engine", "overlap_tol", "steps_per_contact"})
    out = []
    for engine in schema.ENGINES:
        out += [Plan("collision", {**COLLISION, "engine": engine, **knobs(t, s)}, pin)
                for t, s in grid("collision", engine)]
    out += [Plan("settle", {**SETTLE, **knobs(t, s)}, pin) for t, s in grid("settle")]
    out += [Plan("settle", {**SETTLE, **knobs(*REFERENCE), "seed": seed}, pin)
            for seed in SEEDS[1:]]
    out += [Plan("hopper", {**HOPPER, **knobs(t, s)}, pin) for t, s in grid("hopper")]
    out += [Plan("hopper", {**HOPPER, **knobs(*REFERENCE), "jitter": JITTER,
                            "jitter_seed": js}, pin) for js in JITTER_SEEDS]
    out += [Plan("vibrate", {**VIBRATE, **knobs(t, s)}, pin) for t, s in grid("vibrate")]
    out += [Plan("vibrate", {**VIBRATE, **knobs(*REFERENCE), "bed.seed": seed}, pin)
            for seed in SEEDS[1:]]
    return out


FIGURE = Figure("speed_accuracy", "studies", plan,
                description="error against cost over stiffness and dt/tc, per scene")


def describe(rundir: Path) -> dict:
    """A point of the sweep: scene, engine, knobs and which member it is,
    read from the run's params.json."""
    params = trajectory.read_json(Path(rundir) / runner.PARAMS)
    values = params["values"]
    member = "sweep"
    up = (params.get("upstream") or {}).get("given", {})
    if params["scene"] == "settle" and int(values["seed"]) != SEEDS[0]:
        member = f"seed {values['seed']}"
    elif params["scene"] == "hopper" and float(values["jitter"]) > 0:
        member = f"jitter seed {values['jitter_seed']}"
    elif params["scene"] == "vibrate" and int(up.get("seed", SEEDS[0])) != SEEDS[0]:
        member = f"bed seed {up['seed']}"
    return {"scene": params["scene"], "engine": params["engine"],
            "overlap_tol": float(values["overlap_tol"]),
            "steps_per_contact": float(values["steps_per_contact"]), "member": member,
            "rundir": str(rundir)}


# ---- measurements -------------------------------------------------------------
def measure_collision(d: Path, model: dict) -> dict:
    record, traj = trajectory.load_run(d)
    var = record["inputs"]
    hits = collision.measure(traj, "pair", int(var["copies"]), model["dt"])
    e = np.array([h.e for h in hits])
    peaks = np.array([h.peak_overlap for h in hits])
    theory = contact.peak_overlap(float(var["v"]), model["kn"], model["m"] / 2, model["e"])
    return {"e_mean": float(e.mean()), "e_min": float(e.min()), "e_max": float(e.max()),
            "peak_overlap_over_D": float(peaks.max() / model["D"]),
            "peak_overlap_over_theory": float(peaks.max() / theory),
            "peak_overlap_over_tol": float(peaks.max() / (model["overlap_tol"] * model["D"])),
            "errors": {"e_mean": abs(e.mean() / model["e"] - 1),
                       "e_worst": float(np.max(np.abs(e / model["e"] - 1))),
                       "peak_overlap": float(np.max(np.abs(peaks / theory - 1)))}}


def measure_settle(d: Path, model: dict) -> dict:
    _, traj = trajectory.load_run(d)
    scene = trajectory.read_printed(d, "SETTLE PARAMETERS")
    result = trajectory.read_printed(d, "SETTLE RESULT")
    overlap = settling.read_columns(d / "overlap.txt", 3)
    bed = settling.bed_summary(traj.pos[-1], traj.radius[-1], model["D"], scene["L"])
    return {"bottom_density": bed["bottom_density_over_nc"],
            "ordered_layers": float(bed["ordered_layers"]),
            "top_height": bed["top_height_over_L"],
            "rest_time": result["t"] if result["settled"] else float("nan"),
            "settled": bool(result["settled"]), "t_end": result["t"],
            "max_overlap_over_D": float(np.nanmax(overlap[:, 1:]) / model["D"])}


def measure_hopper(d: Path, model: dict) -> dict:
    run = hopper.load(d)
    lo, hi = HOPPER_WINDOW
    sel = (run.exits.t >= lo) & (run.exits.t < hi)
    v = run.exits.speed[sel]
    return {"v_exit": float(v.mean()) if v.size else float("nan"),
            "v_exit_sem": float(v.std() / np.sqrt(v.size)) if v.size > 1 else float("nan"),
            "rate": float(sel.sum() / (hi - lo)),
            "n_window": int(sel.sum()), "n_out": len(run.exits)}


def measure_vibrate(d: Path, model: dict) -> dict:
    """The rise of the bed's centre of mass above the floor, over the last
    VIB_PERIODS floor periods, relative to t = 0. Not the free-surface
    expansion: at Gamma = 3 the bed is thrown up as a slug and is, at some
    phases, nowhere half close-packed, so it has no free surface
    (analysis.vibration.bed_height gives nan there)."""
    _, traj = trajectory.load_run(d)
    scene = trajectory.read_printed(d, "VIBRATE PARAMETERS")
    record = vibration.read_record(d / "vibrate.txt")
    t = (traj.steps - traj.steps[0]) * model["dt"]
    t_from = scene["t_run"] - VIB_PERIODS * scene["period"]
    frames = np.concatenate([[0], np.flatnonzero(t >= t_from)])
    y_w = np.interp(t, record["t"], record["floor_y"])
    com = traj.pos[frames, :, 1].mean(axis=1) - y_w[frames]
    overlap = settling.read_columns(d / "overlap.txt", 3)
    return {"com_expansion": float(com[1:].mean() / com[0] - 1.0),
            "window": [float(t[frames[1]]), float(t[frames[-1]])],
            "max_overlap_over_D": float(np.nanmax(overlap[:, 1:]) / model["D"])}


MEASURE = {"collision": measure_collision, "settle": measure_settle,
           "hopper": measure_hopper, "vibrate": measure_vibrate}


ANALYSIS_VERSION = 2   # bump when a MEASURE function changes: cached values are redone
CACHE = "speed_accuracy.json"


def outcome(rundir: Path) -> tuple[bool, str | None]:
    """(finished cleanly, the recorded failure) of a sweep run."""
    record = trajectory.read_json(Path(rundir) / runner.DONE)
    return not record.get("failed"), record.get("failed")


def measure(point: dict) -> dict:
    """Fill a point with its model, cost and values (or its failure). The
    values of a finished run are cached in its directory (CACHE) and reused
    while its done.json is older than the cache."""
    scene, d = point["scene"], Path(point["rundir"])
    ok, failure = outcome(d)
    # the model line comes before the first step: a run that blew up has it
    model = contact.read_contact_model(d)
    record = trajectory.read_json(d / runner.DONE)
    point.update(kn=model["kn"], dt=model["dt"], dt_over_tc=model["dt_over_tc"],
                 tc_dd=model["tc_dd"], vmax=model["vmax"], ok=ok, failure=None,
                 values={}, errors={}, engine_version=record["engine_version"],
                 np=record["np"])
    if not ok:
        # a failed run has no cost per unit time: its last run command
        # never printed its Loop time
        point.update(cost_s_per_tau=None, steps_per_tau=1.0 / model["dt"],
                     cpu_share=cost.cpu_share(d))
        point["failure"] = (failure or "").strip().splitlines()[-1][:200]
        return point
    point.update(cost.loop_cost(d, model["dt"]))
    cache = d / CACHE
    if (cache.exists() and cache.stat().st_mtime >= (d / runner.DONE).stat().st_mtime):
        cached = json.loads(cache.read_text())
        if cached.get("version") == ANALYSIS_VERSION:
            point.update(cached["point"])
            return point
    try:
        values = MEASURE[scene](d, model)
        found = {"errors": values.pop("errors", {}), "values": values}
    except (trajectory.DataError, ValueError) as err:
        found = {"ok": False, "failure": f"analysis: {err}"}
    point.update(found)
    runner.write_json_atomic(cache, {"version": ANALYSIS_VERSION,
                                     "point": json.loads(json.dumps(figio._plain(found)))})
    return point


def measure_all(rundirs: list[str], workers: int) -> list[dict]:
    """measure() every run, `workers` at a time (reading trajectories and
    finding free surfaces is most of the analysis)."""
    points = [describe(Path(d)) for d in rundirs]
    with cf.ProcessPoolExecutor(max_workers=workers) as pool:
        return list(pool.map(measure, points, chunksize=1))


# ---- references, noise, errors ----------------------------------------------------
def references(points: list[dict]) -> tuple[dict, dict, dict]:
    """(fits, noise, reference) per scene and observable, and set every
    point's errors and labels."""
    fits, noise, ref = {}, {}, {}
    for scene in ("settle", "hopper", "vibrate"):
        pts = [p for p in points if p["scene"] == scene and p["ok"]]
        members = [p for p in pts if is_setting(p, REFERENCE)]
        for obs in OBSERVABLES[scene]:
            vals = np.array([p["values"][obs] for p in members], dtype=float)
            sigma = float(np.std(vals, ddof=1)) if len(vals) > 1 else float("nan")
            fit_pts = [p for p in pts if p["dt_over_tc"] <= FIT_MAX_DT_OVER_TC + 1e-12
                       and p["overlap_tol"] <= FIT_MAX_TOL + 1e-12]
            fit = sweep.stiff_limit([p["overlap_tol"] for p in fit_pts],
                                    [p["values"][obs] for p in fit_pts], sigma)
            fit["points"] = [[p["overlap_tol"], p["dt_over_tc"], p["values"][obs]]
                             for p in fit_pts]
            fits[f"{scene}/{obs}"] = fit
            spread = float(np.nanmax([sigma, fit["scatter"]]))
            rel = sweep.relative_noise(spread, fit["y0"], fit["y0_err"])
            noise[f"{scene}/{obs}"] = {
                "seed_sigma": sigma, "fit_scatter": fit["scatter"], "sigma": spread,
                "members": vals, "relative_noise": rel,
                "member_labels": [p["member"] for p in members],
                "definition": "max(seed sigma, fit scatter) and the stiff limit's "
                              "standard error in quadrature, over |stiff limit|"}
            ref[f"{scene}/{obs}"] = fit["y0"]
            for p in pts:
                err = sweep.relative_error(p["values"][obs], fit["y0"])
                p["errors"][obs] = err
    for p in points:
        p["labels"] = {}
        for obs in OBSERVABLES[p["scene"]]:
            n = noise.get(f"{p['scene']}/{obs}", {}).get("relative_noise", 0.0)
            err = p["errors"].get(obs, float("nan")) if p["ok"] else float("nan")
            p["errors"][obs] = err
            p["labels"][obs] = sweep.label(err, n)
    return fits, noise, ref


# the scenes that start from the settled bed at rest: its spring must be no
# softer than theirs, or the overlaps its weight made in the softer spring
# spring apart in the stiffer one and kick the bed before the hole opens
# (settled at overlap_tol 0.1 and read at 0.0316: about sqrt(g D)). The
# vibrated bed is not one: the floor shakes it from the first period.
BED_READERS = ("hopper",)


def scene_default(scene: str) -> tuple[float, float]:
    """(overlap_tol, steps_per_contact) the scene's deck runs with."""
    spec = schema.specs(scene)
    return float(spec["overlap_tol"].default), float(spec["steps_per_contact"].default)


def is_setting(p: dict, setting: tuple[float, float]) -> bool:
    return (math.isclose(p["overlap_tol"], setting[0])
            and math.isclose(p["steps_per_contact"], setting[1]))


def choose_defaults(points: list[dict], noise: dict, tolerance: float) -> dict:
    """Per scene and engine: the cheapest swept setting whose headline
    errors all stay within the tolerance (or below their noise), with
    dt/tc inside the contact model's guard (the restitution of one
    collision: the collision panel) and, for the settling bed, a spring no
    softer than those of the chosen settings of the scenes that read the bed
    (BED_READERS); beside it the deck's default and the contact model's
    (REFERENCE)."""
    out = {}
    order = [s for s in OBSERVABLES if s != "settle"] + ["settle"]
    for scene in order:
        for engine in ("lammps", "liggghts"):
            pts = [p for p in points if p["scene"] == scene and p["engine"] == engine
                   and p["member"] == "sweep"]
            if not pts:
                continue
            heads = HEADLINE[scene]
            nz = {o: noise.get(f"{scene}/{o}", {}).get("relative_noise", 0.0) for o in heads}

            def ok(p):
                return p["ok"] and all(sweep.within(p["errors"][o], tolerance, nz[o])
                                       for o in heads)

            def brief(p):
                return None if p is None else {
                    k: p.get(k) for k in ("overlap_tol", "steps_per_contact", "kn",
                                          "dt_over_tc", "cost_s_per_tau", "steps_per_tau")
                } | {"errors": {o: p["errors"][o] for o in heads},
                     "labels": {o: p["labels"][o] for o in heads},
                     "values": p["values"]} | ({
                         "rest_time": p["values"].get("rest_time"),
                         "cost_to_rest_s": p["cost_s_per_tau"] * p["values"]["rest_time"]}
                         if scene == "settle" and p["cost_s_per_tau"] else {})
            kn_floor = 0.0
            if scene == "settle":
                kn_floor = max((out[r]["cheapest_within_tolerance"]["kn"] for r in BED_READERS
                                if out.get(r, {}).get("cheapest_within_tolerance")),
                               default=0.0)
            good = [p for p in pts if ok(p) and p["cost_s_per_tau"]
                    and p["dt_over_tc"] <= MAX_DT_OVER_TC + 1e-12
                    and p["kn"] >= kn_floor]
            # a collision run's timing is its start-up and every-step dump of
            # 32 disks, milliseconds that the load scrambles: rank it by steps
            cost = ((lambda p: p["steps_per_tau"]) if scene in RANK_BY_STEPS
                    else (lambda p: p["cost_s_per_tau"]))
            cheapest = min(good, key=cost) if good else None
            by_steps = min(good, key=lambda p: p["steps_per_tau"]) if good else None
            beyond = [p for p in pts if ok(p) and p["cost_s_per_tau"]]
            deck = scene_default(scene)
            current = next((p for p in pts if is_setting(p, deck)), None)
            reference = next((p for p in pts if is_setting(p, REFERENCE)), None)
            entry = {
                "headline": list(heads), "tolerance": tolerance,
                "rule": "every headline error <= max(tolerance, its relative noise), "
                        f"dt/tc <= {MAX_DT_OVER_TC:g} (the time-step guard)"
                        + (", kn >= the bed readers' chosen kn" if scene == "settle" else "")
                        + "; cheapest by " + ("steps per unit time" if scene in RANK_BY_STEPS
                                              else "cost_s_per_tau"),
                "relative_noise": nz,
                "resolved": all(nz[o] < tolerance for o in heads),
                "deck": schema.scene(scene).deck,
                "current_default": brief(current),
                "current_default_within": bool(current and ok(current)),
                "current_default_is_the_choice": bool(current and cheapest
                                                      and current is cheapest),
                "contact_model_default": brief(reference),
                "cheapest_within_tolerance": brief(cheapest),
                "fewest_steps_within_tolerance": brief(by_steps),
                "cheapest_ignoring_the_guard": brief(min(beyond, key=cost) if beyond else None),
            }
            if kn_floor:
                entry["kn_floor"] = kn_floor
            if cheapest and reference and reference["cost_s_per_tau"]:
                entry["speedup_over_default"] = reference["cost_s_per_tau"] / cheapest["cost_s_per_tau"]
                entry["step_ratio_over_default"] = reference["steps_per_tau"] / cheapest["steps_per_tau"]
            out[f"{scene}" if engine == "lammps" else f"{scene} ({engine})"] = entry
    return {k: out[k] for k in sorted(out, key=lambda k: list(OBSERVABLES).index(k.split()[0]))}


# ---- the figure ------------------------------------------------------------------
def plot_scene(ax, scene: str, points: list[dict], noise: dict, defaults: dict,
               tolerance: float, letter: str) -> None:
    top = 3.0
    for engine, marker, ls in (("lammps", "o", "-"), ("liggghts", "^", "--")):
        pts = [p for p in points if p["scene"] == scene and p["engine"] == engine
               and p["member"] == "sweep"]
        if not pts:
            continue
        ok = [p for p in pts if p["ok"] and p["cost_s_per_tau"]]
        for obs in OBSERVABLES[scene]:
            c = COLOURS[obs]
            cost = np.array([p["cost_s_per_tau"] for p in ok])
            err = np.array([max(p["errors"][obs], ERROR_FLOOR) for p in ok])
            noisy = np.array([p["labels"][obs] == "noise" for p in ok])
            name = LABELS[obs] + ("" if engine == "lammps" else f" ({engine})")
            ax.scatter(cost[~noisy], err[~noisy], marker=marker, color=c, s=18,
                       label=name, zorder=3)
            ax.scatter(cost[noisy], err[noisy], marker=marker, facecolor="none",
                       edgecolor=c, s=18, zorder=3)
            front = sweep.pareto_front(cost, err)
            ax.plot(cost[front], err[front], ls=ls, color=c, lw=1.2, drawstyle="steps-post")
            dflt = [p for p in ok if is_setting(p, scene_default(scene))]
            if dflt:
                ax.scatter([dflt[0]["cost_s_per_tau"]],
                           [max(dflt[0]["errors"][obs], ERROR_FLOOR)], marker="*",
                           s=160, color=c, edgecolor="k", zorder=5)
            n = noise.get(f"{scene}/{obs}", {}).get("relative_noise")
            if n and engine == "lammps":
                ax.axhline(n, color=c, ls=":", lw=1)
        # failed runs at the top, at the cost their step count would have had
        rate = np.median([p["cost_s_per_tau"] / p["steps_per_tau"] for p in ok]) if ok else np.nan
        bad = [p for p in pts if not p["ok"]]
        if bad:
            ax.scatter([p["steps_per_tau"] * rate for p in bad], [top] * len(bad),
                       marker="x", color="k" if engine == "lammps" else "grey", s=30,
                       zorder=4, clip_on=False,
                       label=f"failed ({engine}): " + ", ".join(sorted(
                           {f"dt/tc {p['dt_over_tc']:.2g}" for p in bad})))
    ax.axhline(tolerance, color="grey", ls="--", lw=1)
    ax.set_xscale("log")
    ax.set_yscale("log")
    shown = [max(p["errors"][o], ERROR_FLOOR) for p in points if p["scene"] == scene
             and p["ok"] for o in OBSERVABLES[scene] if np.isfinite(p["errors"][o])]
    low = 10 ** np.floor(np.log10(min(shown))) if shown else ERROR_FLOOR
    ax.set_ylim(low / 2, top * 1.5)
    ax.set_xlabel("cost: loop seconds per unit simulated time, 1 rank on a core of its own")
    ax.set_ylabel("relative error")
    d = defaults.get(scene, {})
    ch = d.get("cheapest_within_tolerance")
    text = ""
    if ch:
        text = (f"cheapest within {100 * tolerance:g}%"
                f"{'' if d.get('resolved') else ' (or noise)'}: overlap_tol "
                f"{ch['overlap_tol']:g}, dt/tc {ch['dt_over_tc']:.3g}:\n"
                f"{d.get('speedup_over_default', float('nan')):.3g}x cheaper than tol 0.01, tc/20 "
                f"({d.get('step_ratio_over_default', float('nan')):.3g}x fewer steps)")
        cur = d.get("current_default")
        if cur and scene != "collision":   # the collision sets the guard; no deck runs it
            text += (f"; deck (star): {cur['overlap_tol']:g}, dt/tc {cur['dt_over_tc']:.3g}"
                     + ("" if d.get("current_default_is_the_choice") else " (NOT the choice)"))
    ax.set_title(f"({letter}) {scene}\n{text}", fontsize=8.5)
    ax.legend(fontsize=6, loc="lower left")


def plot_slices(ax_dt, ax_kn, points: list[dict], fits: dict, noise: dict) -> None:
    """(e) headline observables / stiff limit against dt/tc at the default
    spring; (f) against the softness at the default dt, with the fits; error
    bars: the noise of one run."""
    styles = {"settle/bottom_density": "C0", "settle/top_height": "C1",
              "hopper/v_exit": "C2", "hopper/rate": "C3", "vibrate/com_expansion": "C5"}
    for k, (key, c) in enumerate(styles.items()):
        scene, obs = key.split("/")
        fit = fits.get(key)
        if not fit:
            continue
        y0 = fit["y0"]
        sig = noise[key]["sigma"] / abs(y0)
        shift = 1.0 + 0.025 * (k - 2.5)   # side by side, not on top of each other
        pts = [p for p in points if p["scene"] == scene and p["ok"] and p["member"] == "sweep"]
        sl = sorted((p for p in pts if math.isclose(p["overlap_tol"], REFERENCE[0])),
                    key=lambda p: p["dt_over_tc"])
        ax_dt.errorbar([p["dt_over_tc"] * shift for p in sl],
                       [p["values"][obs] / y0 for p in sl], yerr=sig, marker="o", ms=4,
                       color=c, capsize=2, lw=1, label=f"{scene}: {LABELS[obs]}")
        sk = sorted((p for p in pts if p["dt_over_tc"] <= FIT_MAX_DT_OVER_TC + 1e-12),
                    key=lambda p: p["overlap_tol"])
        ax_kn.errorbar([p["overlap_tol"] * shift for p in sk],
                       [p["values"][obs] / y0 for p in sk], yerr=sig, marker="o", ms=4,
                       ls="none", color=c, capsize=2, label=f"{scene}: {LABELS[obs]}")
        s = np.linspace(0, FIT_MAX_TOL, 50)
        if np.isfinite(fit["slope"]):
            ax_kn.plot(s, (y0 + fit["slope"] * s) / y0, color=c, lw=1)
        ax_kn.errorbar([0.0035 * shift], [1.0], yerr=[fit["y0_err"] / abs(y0)], color=c,
                       capsize=3, marker="_")
    for ax in (ax_dt, ax_kn):
        ax.axhline(1.0, color="grey", lw=0.8)
        ax.set_xscale("log")
        ax.set_ylabel("value / stiff limit (bars: the noise of one run)")
        ax.legend(fontsize=6)
    ax_dt.axvline(MAX_DT_OVER_TC, color="k", ls="--", lw=1)
    ax_dt.axvline(1 / REFERENCE[1], color="k", ls=":", lw=1)
    ax_dt.set_xlabel("dt / tc")
    ax_dt.set_title(f"(e) at the default spring (overlap_tol {REFERENCE[0]:g}); "
                    "-- guard, : default", fontsize=8.5)
    ax_kn.axvline(REFERENCE[0], color="k", ls=":", lw=1)
    ax_kn.axvline(FIT_MAX_TOL, color="grey", ls="-.", lw=0.8)
    ax_kn.set_xlabel("softness: overlap_tol (overlap at vmax / D; kn ~ 1/overlap_tol^2)")
    ax_kn.set_title(f"(f) at dt/tc <= {FIT_MAX_DT_OVER_TC:g}: straight-line fits "
                    f"(overlap_tol <= {FIT_MAX_TOL:g}), stiff limit +- 1 s.e. at left",
                    fontsize=8.5)


TOLERANCE = 0.01   # the relative error a setting may make


def main(stem: str, rundirs: list[str]) -> None:
    points = measure_all(list(dict.fromkeys(rundirs)), workers=os.cpu_count() or 1)
    fits, noise, _ = references(points)
    defaults = choose_defaults(points, noise, TOLERANCE)

    fig, axes = plt.subplots(2, 3, figsize=(17, 10), layout="constrained")
    for ax, scene, letter in zip(axes.ravel()[:4], OBSERVABLES, "abcd"):
        plot_scene(ax, scene, points, noise, defaults, TOLERANCE, letter)
    plot_slices(axes[1, 1], axes[1, 2], points, fits, noise)
    skipped_text = "; ".join(
        f"{scene}: " + ", ".join(f"{p['overlap_tol']:g} at tc/{p['steps_per_contact']:g}"
                                 for p in pts)
        for scene, pts in skipped().items() if pts)
    fig.suptitle("Speed against accuracy of the soft (Hooke) disks: stars = the "
                 "scene deck's default, lines = Pareto "
                 f"fronts, open = below the noise (dotted), dashed grey = "
                 f"{100 * TOLERANCE:g}%, x = blew up (lost atoms)\n"
                 f"grid: overlap_tol {', '.join(map(fmt, TOLS))} (+ {fmt(STIFF_TOL)} at "
                 f"tc/{fmt(REFERENCE[1])} for settle, hopper) x steps_per_contact "
                 f"{', '.join(map(fmt, STEPS))}\n"
                 f"skipped (costing > {MAX_RELATIVE_COST:g}x the default): {skipped_text}",
                 fontsize=9.5)
    for p in points:
        p.pop("rundir", None)
    figio.save(fig, stem, {
        "description": "speed-accuracy sweep of decks/common/contact_model.in "
                       "(overlap_tol -> kn, steps_per_contact -> dt/tc)",
        "ranks_per_run": 1,
        "run_totals_note": "cost_s_per_tau: the engines' Loop time (wall) per unit "
                           "simulated time times the run's CPU share (engine CPU seconds / "
                           "wall seconds): the loop's wall time on a core of its own. "
                           "steps_per_tau = 1/dt. The collision's cost is that of its "
                           "every-step dump of 32 disks (it times the step count, not the "
                           "physics).",
        "runs": len(points),
        "tolerance": TOLERANCE,
        "grid": {"overlap_tol": TOLS, "stiff_overlap_tol": STIFF_TOL,
                 "steps_per_contact": STEPS, "liggghts_overlap_tol": LIGGGHTS_TOLS,
                 "max_relative_cost": MAX_RELATIVE_COST},
        "skipped": skipped(),
        "scenes": {"collision": COLLISION, "settle": {**SETTLE, "seeds": SEEDS},
                   "hopper": {**HOPPER, "window": HOPPER_WINDOW, "jitter": JITTER,
                              "jitter_seeds": JITTER_SEEDS},
                   "vibrate": {**VIBRATE, "Gamma": VIBRATE_GAMMA,
                               "averaged_over_periods": VIB_PERIODS}},
        "fit": {"max_dt_over_tc": FIT_MAX_DT_OVER_TC, "max_overlap_tol": FIT_MAX_TOL},
        "engines": figio.engines([{"engine": p["engine"],
                                   "engine_version": p.get("engine_version")}
                                  for p in points if p["ok"]]),
        "fits": fits, "noise": noise, "defaults": defaults, "points": points,
    })
    for scene, d in defaults.items():
        ch, cur = d["cheapest_within_tolerance"], d["current_default"]
        print(f"  {scene}: default errors {cur and cur['errors']}; cheapest within: "
              f"{ch and (ch['overlap_tol'], ch['steps_per_contact'], ch['errors'])}")


if __name__ == "__main__":
    figio.cli(main)

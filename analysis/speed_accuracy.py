"""The speed-accuracy rule of the soft contact model (figure
`speed_accuracy`): each run's observables and cost, the stiff
(hard-disk) limit and noise of every observable, and each scene's choice
of its two knobs (overlap_tol, steps_per_contact).

The knobs: the spring stiffness kn, set through overlap_tol (kn = m (vmax /
(overlap_tol D))^2 with the scene's vmax, so overlap_tol is the softness s:
the overlap at vmax in D), and the time step dt/tc = 1/steps_per_contact.
The scenes:
  collision  two disks head-on at v = 5 (the stiffness derived for vmax =
             15), 16 contact phases; restitution (exact target: the input
             e; the phase mean and the worst phase) and peak overlap
             (target: the exact continuous-time peak of the spring-dashpot);
  settle     the paper's settling bed: density of the bottom 5 layers, the
             ordered layers and the top of the settled bed, and the time it
             takes to come to rest (reported, not asked: it costs time, it is
             no property of the bed);
  hopper     a = 10 D from the default settled bed: mean exit velocity and
             discharge rate over the window;
  vibrate    Gamma = 3 on a moving floor: the rise of the bed's centre of
             mass over the last floor periods;
  vibrate_fast  fig 7's omega = 3000, A = 0.1 D on the paper's stationary
             floor: the centre of mass's rise and the granular temperature
             over the second half of the run;
  silo       a small constant-head silo (a = 10 D): the flow rate and the
             outlet's centre velocity over the steady window.
A point's `scene` is its case (the figure's role names it); `run_scene` the
deck's scene.
Errors: against the exact target (collision) or against the stiff limit
(the others): a straight-line fit of the observable against the softness
over the points with dt/tc <= FIT_MAX_DT_OVER_TC and overlap_tol <=
FIT_MAX_TOL, extrapolated to s = 0, with its standard error. The noise of
an observable is the standard deviation over three members at the contact
model's default (the facts' `reference`), or the scatter of the fitted
points about the fit if that is larger. Cost: the engine's loop seconds
(its "Loop time" lines) per unit simulated time on a core of its own, and
steps per unit time.

The rule (choose_defaults): per scene, the cheapest swept setting whose
headline errors all stay within TOLERANCE (or below sweep.NOISE_BOUND
times their noise: not resolved), inside
the time-step guard, and for the settling bed a spring no softer than those
of the scenes that read the bed (BED_READERS).
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from . import (collision, contact, cost, hopper, results, settling, sweep, trajectory,
               vibration)

OBSERVABLES = {
    "collision": ("e_mean", "e_worst", "peak_overlap"),
    "settle": ("bottom_density", "ordered_layers", "top_height", "rest_time"),
    "hopper": ("v_exit", "rate"),
    "vibrate": ("com_expansion",),
    "vibrate_fast": ("com_late", "T_late"),
    "silo": ("W", "v0"),
}
HEADLINE = {"collision": ("e_mean", "e_worst"),
            "settle": ("bottom_density", "ordered_layers", "top_height"),
            "hopper": ("v_exit", "rate"), "vibrate": ("com_expansion",),
            "vibrate_fast": ("com_late", "T_late"), "silo": ("W", "v0")}
FIT_MAX_DT_OVER_TC = 0.05
FIT_MAX_TOL = 0.1
TOLERANCE = 0.01   # the relative error a setting may make
RANK_BY_STEPS = {"collision"}


# ---- one run ---------------------------------------------------------------------
def measure_collision(d: Path, model: dict, facts: dict) -> dict:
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


def measure_settle(d: Path, model: dict, facts: dict) -> dict:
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


def measure_hopper(d: Path, model: dict, facts: dict) -> dict:
    run = hopper.load(d)
    lo, hi = facts["scenes"]["hopper"]["window"]
    sel = (run.exits.t >= lo) & (run.exits.t < hi)
    v = run.exits.speed[sel]
    return {"v_exit": float(v.mean()) if v.size else float("nan"),
            "v_exit_sem": float(v.std() / np.sqrt(v.size)) if v.size > 1 else float("nan"),
            "rate": float(sel.sum() / (hi - lo)),
            "n_window": int(sel.sum()), "n_out": len(run.exits)}


def measure_vibrate(d: Path, model: dict, facts: dict) -> dict:
    """The rise of the bed's centre of mass above the floor, over the last
    facts' averaged_over_periods floor periods (or the run's second half
    where they hold fewer than two frames), relative to t = 0. Not the free-surface
    expansion: at Gamma = 3 the bed is thrown up as a slug and is, at some
    phases, nowhere half close-packed, so it has no free surface
    (analysis.vibration.bed_height gives nan there)."""
    _, traj = trajectory.load_run(d)
    scene = trajectory.read_printed(d, "VIBRATE PARAMETERS")
    record = vibration.read_record(d / "vibrate.txt")
    t = (traj.steps - traj.steps[0]) * model["dt"]
    t_from = scene["t_run"] - facts["scenes"]["vibrate"]["averaged_over_periods"] * scene["period"]
    late = np.flatnonzero(t >= t_from)
    if late.size < 2:
        # a fast floor (omega = 3000: periods far shorter than the frames'
        # spacing) has no two frames in those periods: its second half,
        # many periods, instead
        late = np.flatnonzero(t >= 0.5 * scene["t_run"])
    frames = np.concatenate([[0], late])
    y_w = np.interp(t, record["t"], record["floor_y"])
    com = traj.pos[frames, :, 1].mean(axis=1) - y_w[frames]
    overlap = settling.read_columns(d / "overlap.txt", 3)
    s = vibration.summary(traj, record, model, scene, 0.5 * scene["t_run"])
    return {"com_expansion": float(com[1:].mean() / com[0] - 1.0),
            "window": [float(t[frames[1]]), float(t[frames[-1]])],
            "com_late": s["com_expansion"], "T_late": s["T_final"],
            "max_overlap_over_D": float(np.nanmax(overlap[:, 1:]) / model["D"])}


def measure_silo(d: Path, model: dict, facts: dict) -> dict:
    """The flow rate and the outlet's centre velocity over the steady window
    (analysis.beverloo.hole_summary of the one run)."""
    from . import beverloo
    h = beverloo.hole_summary([beverloo.load(d)])
    return {"W": h["W"], "v0": h["v0"], "W_err": h["W_err"],
            "max_overlap_over_D": max(h["peak_overlap_disk_disk_over_D"],
                                      h["peak_overlap_disk_wall_over_D"])}




MEASURE = {"collision": measure_collision, "settle": measure_settle,
           "hopper": measure_hopper, "vibrate": measure_vibrate, "silo": measure_silo}


def measure(rundir: Path, facts: dict) -> dict:
    """A sweep point: its scene, engine, knobs, contact model, cost and
    values (or its failure). A run that failed (past the time-step guard)
    has its model line (printed before the first step) but no cost."""
    d = Path(rundir)
    params = trajectory.read_json(d / "params.json")
    values = params["values"]
    record = trajectory.read_json(d / "done.json")
    if record.get("refused"):       # refused by its deck before it started
        return {"scene": params["scene"], "run_scene": params["scene"],
                "engine": params["engine"], "overlap_tol": float(values["overlap_tol"]),
                "steps_per_contact": float(values["steps_per_contact"]), "ok": False,
                "refused": record["refused"], "failure": f"refused: {record['refused']}",
                "values": {}, "errors": {}}
    model = contact.read_contact_model(d)
    if model.get("hard"):
        return measure_hard(d, params, model, record, facts)
    point = {"scene": params["scene"], "run_scene": params["scene"], "engine": params["engine"],
             "overlap_tol": float(values["overlap_tol"]),
             "steps_per_contact": float(values["steps_per_contact"]),
             "kn": model["kn"], "dt": model["dt"], "dt_over_tc": model["dt_over_tc"],
             "tc_dd": model["tc_dd"], "vmax": model["vmax"], "ok": not record.get("failed"),
             "failure": None, "values": {}, "errors": {},
             "engine_version": record["engine_version"], "np": record["np"]}
    if not point["ok"]:
        point.update(cost_s_per_tau=None, steps_per_tau=1.0 / model["dt"],
                     cpu_share=cost.cpu_share(d))
        point["failure"] = (record["failed"] or "").strip().splitlines()[-1][:200]
        return point
    point.update(cost.loop_cost(d, model["dt"]))
    try:
        found = MEASURE[point["run_scene"]](d, model, facts)
        point.update(errors=found.pop("errors", {}), values=found)
    except (trajectory.DataError, ValueError) as err:
        point.update(ok=False, failure=f"analysis: {err}")
    return point


def measure_hard(d: Path, params: dict, model: dict, record: dict, facts: dict) -> dict:
    """A hard-disk reference run (edmd): its values and cost; no knobs (its
    overlap_tol and steps_per_contact are 0: no spring, no time step)."""
    point = {"scene": params["scene"], "run_scene": params["scene"], "engine": params["engine"],
             "overlap_tol": 0.0, "steps_per_contact": 0.0, "hard": True,
             "ok": not record.get("failed"), "failure": None, "values": {}, "errors": {},
             "engine_version": record["engine_version"], "np": record["np"]}
    point.update(cost.loop_cost(d, model["dt"]))
    try:
        found = MEASURE[point["run_scene"]](d, model, facts)
        found.pop("errors", None)
        point["values"] = found
    except (trajectory.DataError, ValueError) as err:
        point.update(ok=False, failure=f"analysis: {err}")
    return point


# ---- references, noise, errors ----------------------------------------------------
def is_setting(p: dict, setting) -> bool:
    return (math.isclose(p["overlap_tol"], setting[0])
            and math.isclose(p["steps_per_contact"], setting[1]))


def references(points: list[dict], reference) -> tuple[dict, dict, dict]:
    """(fits, noise, reference) per scene and observable, and set every
    point's errors and labels."""
    fits, noise, ref = {}, {}, {}
    cases = [c for c in dict.fromkeys(p["scene"] for p in points) if c != "collision"]
    for scene in cases:
        pts = [p for p in points if p["scene"] == scene and p["ok"] and not p.get("hard")]
        if not pts:
            continue
        members = [p for p in pts if is_setting(p, reference)]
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
        if p.get("hard"):
            continue
        for obs in OBSERVABLES[p["scene"]]:
            n = noise_bound(noise, f"{p['scene']}/{obs}")
            err = p["errors"].get(obs, float("nan")) if p["ok"] else float("nan")
            p["errors"][obs] = err
            p["labels"][obs] = sweep.label(err, n)
    return fits, noise, ref


def noise_bound(noise: dict, key: str) -> float:
    """The relative error below which an observable's error is noise:
    sweep.NOISE_BOUND times its relative noise (0 without a noise)."""
    return sweep.NOISE_BOUND * noise.get(key, {}).get("relative_noise", 0.0)


def exact_pass(noise: dict) -> dict:
    """How often one run of an exact setting passes the rule's noise bound
    on one headline observable: for a noise known exactly, at the bound and
    at one noise; and (`measured_noise`, on `dof` degrees of freedom) for a
    noise that is the scatter of the fewest finite members any observable's
    noise has. That last is about a lower bound: the rule's noise is the
    larger of the members' scatter and the fit's, with the stiff limit's
    error added, and a swept point that is itself a fit point lies closer
    to the fit than a fresh run. With two independent observables an exact
    setting passes with about the square."""
    counts = [int(np.isfinite(np.asarray(n.get("members", []), dtype=float)).sum())
              for n in noise.values()]
    fewest = min((c for c in counts if c > 1), default=None)
    out = {"known_noise": results.coverage_level(sweep.NOISE_BOUND),
           "known_noise_at_one_noise": results.coverage_level(1.0),
           "members": fewest, "dof": fewest - 1 if fewest else None}
    if fewest:
        out["measured_noise"] = results.coverage_level(sweep.NOISE_BOUND, fewest - 1)
    return out


def gap_from_hard(fit: dict, hard: dict) -> dict:
    """The stiff limit's gap from the hard-disk mean, relative to it, with
    its error (the difference's two standard errors in quadrature, over
    the hard mean: the test of y0 = hard; a ratio's linearised error,
    scaled by y0/hard, would shrink with the gap it tests) and its 95%
    interval on the Welch-Satterthwaite degrees of freedom of the two
    errors (the fit's: its points less its parameters; the hard runs':
    n - 1), resolved where the interval excludes 0. fit: stiff_limit's
    dict; hard: results.mean_interval's, over at least two runs."""
    from scipy import stats
    rel = fit["y0"] / hard["mean"] - 1
    a, b = fit["y0_err"] ** 2, hard["sem"] ** 2
    fit_dof = fit["n"] - (1 if fit.get("model") == "mean" else 2)
    terms = (a * a / fit_dof if fit_dof > 0 else float("inf")) + b * b / (hard["n"] - 1)
    dof = (a + b) ** 2 / terms if terms > 0 else float(hard["n"] - 1)
    err = math.sqrt(a + b) / abs(hard["mean"])
    half = float(stats.t.ppf(0.975, dof) * err) if np.isfinite(err) else float("nan")
    return {"value": rel, "error": err, "interval_95": [rel - half, rel + half],
            "dof": dof, "resolved": bool(abs(rel) > half)}


def hard_reference(points: list[dict], fits: dict) -> dict:
    """Per case and observable with hard-disk runs (edmd): their mean and
    95% interval over the members; the soft stiff limit's gap from it
    (gap_from_hard: the model's own error, which no setting of the knobs
    removes), where at least two hard runs give it an error; every soft
    point's error against it (`errors_vs_hard`); and the hard runs' cost."""
    out = {}
    for scene in dict.fromkeys(p["scene"] for p in points if p.get("hard")):
        hard = [p for p in points if p["scene"] == scene and p.get("hard") and p["ok"]]
        if not hard:
            continue
        entry = {"cost_s_per_tau": results.mean_interval([p["cost_s_per_tau"] for p in hard]),
                 "observables": {}}
        for obs in OBSERVABLES[scene]:
            h = results.mean_interval([p["values"][obs] for p in hard])
            row = {"hard": h}
            fit = fits.get(f"{scene}/{obs}")
            if fit and np.isfinite(h["mean"]) and h["mean"] != 0 and h["n"] > 1:
                row["stiff_limit_over_hard_minus_1"] = gap_from_hard(fit, h)
            entry["observables"][obs] = row
            for p in points:
                if p["scene"] == scene and not p.get("hard") and p["ok"]:
                    p.setdefault("errors_vs_hard", {})[obs] = sweep.relative_error(
                        p["values"][obs], h["mean"])
        out[scene] = entry
    return out


# the scenes that start from the settled bed at rest: its spring must be no
# softer than theirs, or the overlaps its weight made in the softer spring
# spring apart in the stiffer one and kick the bed before the hole opens
# (settled at overlap_tol 0.1 and read at 0.0316: about sqrt(g D)). The
# vibrated bed is not one: the floor shakes it from the first period.
BED_READERS = ("hopper",)


def choose_defaults(points: list[dict], noise: dict, tolerance: float, facts: dict) -> dict:
    """Per scene and engine: the cheapest swept setting whose headline
    errors all stay within the tolerance (or below their noise bound,
    noise_bound), with
    dt/tc inside the contact model's guard (the restitution of one
    collision: the collision panel) and, for the settling bed, a spring no
    softer than those of the chosen settings of the scenes that read the bed
    (BED_READERS); beside it the deck's default and the contact model's
    (the facts' reference)."""
    max_dt = facts["max_dt_over_tc"]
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
            bound = {o: noise_bound(noise, f"{scene}/{o}") for o in heads}

            def ok(p):
                return p["ok"] and all(sweep.within(p["errors"][o], tolerance, bound[o])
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
                    and p["dt_over_tc"] <= max_dt + 1e-12
                    and p["kn"] >= kn_floor]
            # a collision run's timing is its start-up and every-step dump of
            # 32 disks, milliseconds that the load scrambles: rank it by steps
            cost = ((lambda p: p["steps_per_tau"]) if scene in RANK_BY_STEPS
                    else (lambda p: p["cost_s_per_tau"]))
            cheapest = min(good, key=cost) if good else None
            by_steps = min(good, key=lambda p: p["steps_per_tau"]) if good else None
            beyond = [p for p in pts if ok(p) and p["cost_s_per_tau"]]
            deck = facts["scene_defaults"][scene]
            current = next((p for p in pts if is_setting(p, deck)), None)
            reference = next((p for p in pts if is_setting(p, facts["reference"])), None)
            entry = {
                "headline": list(heads), "tolerance": tolerance,
                "rule": f"every headline error <= max(tolerance, {sweep.NOISE_BOUND:g} x its "
                        "relative noise), "
                        f"dt/tc <= {max_dt:g} (the time-step guard)"
                        + (", kn >= the bed readers' chosen kn" if scene == "settle" else "")
                        + "; cheapest by " + ("steps per unit time" if scene in RANK_BY_STEPS
                                              else "cost_s_per_tau"),
                "relative_noise": nz,
                "noise_bound": bound,
                # the sweep resolves the tolerance where no noise bound exceeds it
                "resolved": all(bound[o] < tolerance for o in heads),
                "deck": facts["decks"][scene],
                "current_default": brief(current),
                "current_default_within": bool(current and ok(current)),
                "current_default_is_the_choice": bool(current and cheapest
                                                      and current is cheapest),
                "contact_model_default": brief(reference),
                "cheapest_within_tolerance": brief(cheapest),
                "fewest_steps_within_tolerance": brief(by_steps),
                # every accepted setting, [overlap_tol, steps_per_contact,
                # cost_s_per_tau], for a deck that several cases share
                "accepted": sorted([p["overlap_tol"], p["steps_per_contact"],
                                    p["cost_s_per_tau"]] for p in good),
                "cheapest_ignoring_the_guard": brief(min(beyond, key=cost) if beyond else None),
            }
            if kn_floor:
                entry["kn_floor"] = kn_floor
            if cheapest and reference and reference["cost_s_per_tau"]:
                entry["speedup_over_default"] = reference["cost_s_per_tau"] / cheapest["cost_s_per_tau"]
                entry["step_ratio_over_default"] = reference["steps_per_tau"] / cheapest["steps_per_tau"]
            out[f"{scene}" if engine == "lammps" else f"{scene} ({engine})"] = entry
    return {k: out[k] for k in sorted(out, key=lambda k: list(OBSERVABLES).index(k.split()[0]))}




def deck_choices(defaults: dict, decks_of: dict) -> dict:
    """Per deck, the setting its default must be. A deck run by one case
    takes that case's cheapest setting within the tolerance. A deck run by
    several (vibrate and vibrate_fast share decks/vibrate.in) takes the
    setting that every one of its cases swept and accepted, the cheapest by
    their summed cost; where they share none, the choice is None and the
    reason says so (taking the stiffest spring of one case and the finest
    step of another would give a setting that no case swept).
    Beside it, whether the deck's default is accepted by every case.
    {deck: {overlap_tol, steps_per_contact, cases, default,
    default_accepted[, reason]}}."""
    cases_of: dict = {}
    for case, entry in defaults.items():
        if " (" in case or case == "collision":
            continue        # another engine's row; the collision sets no deck
        cases_of.setdefault(decks_of[case], []).append(case)
    out = {}
    for deck, cases in cases_of.items():
        accepted = [{tuple(s[:2]): s[2] for s in defaults[c].get("accepted", [])}
                    for c in cases]
        common = set(accepted[0]).intersection(*accepted[1:])
        mine = {"cases": cases, "overlap_tol": None, "steps_per_contact": None,
                # the deck's own default, accepted by every case that runs it:
                # at the 1% tolerance the sweep's errors are near its noise,
                # and the cheapest accepted point moves between rebuilds
                "default_accepted": all(defaults[c]["current_default_within"] for c in cases),
                "default": defaults[cases[0]]["current_default"] and [
                    defaults[cases[0]]["current_default"][k]
                    for k in ("overlap_tol", "steps_per_contact")]}
        if common:
            tol, spc = min(common, key=lambda k: sum(a[k] for a in accepted))
            mine |= {"overlap_tol": tol, "steps_per_contact": spc}
        else:
            mine["reason"] = ("no swept setting is within the tolerance for every case: "
                              + "; ".join(f"{c} accepts {sorted(a) or 'none'}"
                                          for c, a in zip(cases, accepted)))
        out[deck] = mine
    return out

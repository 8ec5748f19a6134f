"""Our numbers beside every number the paper reports (analysis.paper), run
by run and then over seeds, at each disk diameter D (the paper states only
its range): the paper table (figure `paper_table`).

Each run gives the numbers of its scene: a settled bed its ordered layers,
bottom density and top (the top is also where fig 5 opens the hole); a
frictionless discharge its steady exit velocity, v / sqrt(g a) and steady
fraction, and for the 10 D hole the density and alpha above the hole when a
third is out and the flowing/resting boundary's angle, which the paper reads
on its fig 5 (analysis.drain); a vibrated bed its expansion, collision rate
(contacts that begin, per disk per unit time) and the temperature after the
paper's count of collisions,
dated by that rate; an event-driven (edmd) bed also when its own count of
collisions from t = 0 reaches the paper's, and its temperature then.
Values are dimensionless or in the paper's units (L, tau, kT).
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from . import drain, hopper, paper, results, settling, structure, trajectory, vibration


def settle_numbers(d: Path) -> dict:
    _, traj = trajectory.load_run(d)
    scene = trajectory.read_printed(d, "SETTLE PARAMETERS")
    D = float(trajectory.read_run(d)["inputs"]["D"])
    bed = settling.bed_summary(traj.pos[-1], traj.radius[-1], D, scene["L"])
    return {"ordered_layers": (float(bed["ordered_layers"]), None),
            "bottom_density_over_nc": (bed["bottom_density_over_nc"], None),
            "top_height_over_L": (bed["top_height_over_L"], None),
            "top_height_at_opening_over_L": (bed["top_height_over_L"], None)}


def hopper_numbers(d: Path) -> dict:
    run = hopper.load(d)
    row = hopper.steady_summary(run)
    a = int(round(run.a))
    out = {f"v_exit_{a}": (row["v_mean"], row["v_sem"]),
           f"v_over_sqrt_ga_{a}": (row["v_over_sqrt_ga"], None),
           f"steady_fraction_{a}": (row["steady_fraction"], None)}
    if a == 10:
        # fig 5's discharge, where the paper reads its flowing/resting boundary
        out["boundary_angle_deg"] = (drain.boundary_angle(drain.active_boundary_at(run)), None)
        k = hopper.first_frame_out(run.out, run.traj.n_atoms, 1.0 / 3.0)
        if k is None:   # never a third out: neither number is measured
            out["density_third_out_10"] = out["alpha_above_hole_10"] = (float("nan"), None)
        else:
            state = run.above_hole()[k]
            nc = structure.close_packing_density(run.model["D"])
            out["density_third_out_10"] = (state["density"] / nc, None)
            out["alpha_above_hole_10"] = (run.model["g"] * run.model["D"] / state["T"]
                                          if state["T"] > 0 else float("nan"), None)
    return out


def regime_key(values: dict) -> str:
    """The key of the paper's numbers for its vibrated regime at these
    omega and A_D (analysis/paper.py: "3000_0.1", "3000_0.2", "22");
    KeyError for a regime the paper has no numbers of."""
    omega, A = float(values["omega"]), float(values["A_D"])
    ref = paper.VIBRATED.get(omega)
    if ref is None or A not in ref["A_over_D"]:
        raise KeyError(f"the paper has no vibrated regime omega = {omega:g}, A = {A:g} D")
    return "22" if omega == 22 else f"{omega:g}_{A:g}"


def paper_collisions(values: dict) -> int | None:
    """The paper's count of collisions after which it quotes the final
    temperature of its vibrated run at these omega and A_D; None at any
    other omega or A_D (a run of none of the paper's regimes)."""
    try:
        return paper.VIBRATED_COLLISIONS[regime_key(values)]
    except KeyError:
        return None


def vibrate_numbers(d: Path) -> dict:
    key = regime_key(trajectory.read_run(d)["inputs"])
    count = paper.VIBRATED_COLLISIONS[key]
    s, traj, model, scene = vibration.load(d)
    rate, n_bed = vibration.window_collision_rate(d, traj, s["floor_y"], model["D"])
    t_count, T_at = vibration.at_collision_count(s["t"], s["temperature"], float(scene["omega"]),
                                                 count, n_bed, rate)
    out = {f"expansion_{key}": (s["expansion"], None), f"rate_{key}": (rate, None),
           f"T_{count}_{key}": (T_at, None), f"T_initial_{key}": (s["T_initial"], None),
           f"t_count_{key}": (t_count, None)}
    if (Path(d) / "events.txt").is_file():
        # the hard disks count their collisions themselves: when the paper's
        # count is reached from t = 0, every collision and the inelastic
        # ones, and the bed's temperature at the latter (nan past the run)
        window = trajectory.read_printed(d, "VIBRATE COLLISIONS")["window"]
        hard = vibration.hard_collision_counts(d, count, traj.n_atoms, window)
        for kind, t_at in hard.items():
            out[f"{kind}_{key}"] = (t_at, None)
        out[f"T_at_inelastic_count_{key}"] = (vibration.over_a_period(
            s["t"], s["temperature"], hard["t_count_inelastic"], float(scene["omega"])), None)
    return out


def run_numbers(d: Path) -> tuple[float, dict]:
    """(D, {number: (value, its own standard error or None)}) of one run."""
    record = trajectory.read_run(d)
    values = record["inputs"]
    scene = trajectory.read_json(Path(d) / "params.json")["scene"]
    if scene == "settle":
        found = settle_numbers(d)
    elif scene == "hopper":
        found = hopper_numbers(d)
    elif scene == "vibrate":
        found = vibrate_numbers(d)
    else:
        raise trajectory.DataError(f"{d}: a {scene} run has none of the paper's numbers")
    return float(values["D"]), found


def collect(rundirs: list[Path]) -> dict:
    """{number: {D: {value, runs, error}}}: the mean over seeds, each
    seed's value, and the error, the larger of the seed spread of the mean
    and the runs' own standard error."""
    by_D: dict[float, dict[str, list]] = {}
    sem: dict[float, dict[str, list]] = {}
    for d in dict.fromkeys(rundirs):
        D, found = run_numbers(d)
        for k, (v, e) in found.items():
            by_D.setdefault(D, {}).setdefault(k, []).append(v)
            if e is not None:
                sem.setdefault(D, {}).setdefault(k, []).append(e)
    out = {}
    for D, numbers in by_D.items():
        for k, vals in numbers.items():
            vals = np.array(vals, dtype=float)
            spread = float(np.std(vals, ddof=1) / np.sqrt(len(vals))) if len(vals) > 1 else 0.0
            stat = sem.get(D, {}).get(k)
            stat = float(np.sqrt(np.mean(np.square(stat))) / np.sqrt(len(vals))) if stat else 0.0
            out.setdefault(k, {})[D] = {"value": float(np.nanmean(vals)), "runs": vals,
                                        "error": max(spread, stat)}
    return out


def deviation_interval(value: float, error: float, n_runs: int, ref: float,
                       level: float = 0.95) -> tuple[float, float]:
    """The interval of |ours / paper - 1| (dimensionless) at `level`: the
    deviation of the mean `value` +- its `error` scaled by Student's t on
    n_runs - 1 degrees of freedom (the normal quantile for one run, whose
    error is the run's own)."""
    k = results.coverage_factor(level, n_runs - 1 if n_runs > 1 else None)
    dev = abs(value / ref - 1.0)
    half = k * error / abs(ref)
    return float(dev - half), float(dev + half)


def rows(ours: dict, diameters: list[float]) -> list[dict]:
    """One row per paper number we have: the paper's value and words, ours
    at each D, ours / the paper's, the pull (in units of our error), the
    nearest D in value and whether it agrees there within two errors, the
    95% interval of |ours / paper - 1| at each D, and whether the nearest D
    is resolved: its interval lies below every other D's."""
    out = []
    for key, (ref, where) in paper.table().items():
        if key not in ours:
            continue
        at = {D: ours[key][D] for D in diameters if D in ours[key]}
        pulls = {D: (v["value"] - ref) / v["error"] if v["error"] > 0 else
                 (np.inf if v["value"] != ref else 0.0) for D, v in at.items()}
        best = min(at, key=lambda D: abs(at[D]["value"] - ref)
                   if np.isfinite(at[D]["value"]) else np.inf)
        band = {D: deviation_interval(v["value"], v["error"], len(v["runs"]), ref)
                for D, v in at.items()}
        resolved = all(band[best][1] < band[D][0] for D in at if D != best)
        out.append({"number": key, "paper": ref, "paper_says": where,
                    "ours": {f"{D:g}": at[D] for D in at},
                    "ratio_to_paper": {f"{D:g}": at[D]["value"] / ref for D in at},
                    "pull": {f"{D:g}": pulls[D] for D in at}, "best_D": best,
                    "consistent_at_best_D": bool(abs(pulls[best]) <= 2.0),
                    "deviation_95": {f"{D:g}": list(band[D]) for D in at},
                    "best_D_resolved": bool(resolved)})
    return out


def least_dof(parts: list[tuple[float, int]]) -> int | None:
    """The degrees of freedom to read a sum of errors [(standard error, its
    degrees of freedom)] with: the fewest among its terms. Conservative on
    purpose: a scene's numbers can share runs (a vibrated regime's
    temperature, rate and expansion come from the same beds), so the terms
    are not independent and Welch-Satterthwaite's count, which assumes
    they are, would overstate them. An error of dof 0 or less (one run's
    own, from its many blocks) counts as known; None (the normal
    quantile) when every error is known."""
    counted = [d for _, d in parts if d > 0]
    return min(counted) if counted else None


def group_fits(table: list[dict], diameters: list[float], level: float = 0.95) -> dict:
    """Per scene (paper.GROUPS): the mean |ours / paper - 1| of its numbers
    at each D with its standard error (each number's error over |paper|,
    added in quadrature over the numbers as if independent: where numbers
    share runs the error is understated, which the t on least_dof below
    offsets in part only), the
    D where it is least, whether that D is resolved (its mean below every
    other D's by more than the `level` interval of the difference: Student's
    t on least_dof of the errors, each number's counting its seeds' n - 1,
    as the rows' own intervals do, and a one-run error, the run's own, as
    known; `resolved_dof`; against each other D alone, `resolved_against`),
    and the numbers whose own nearest D is that one. Dimensionless."""
    by_name = {r["number"]: r for r in table}
    out = {}
    for scene, names in paper.GROUPS.items():
        mine = [by_name[n] for n in names if n in by_name]
        if not mine:
            continue
        dev, err, parts = {}, {}, {}
        for D in diameters:
            key = f"{D:g}"
            ok = [r for r in mine if np.isfinite(r["ratio_to_paper"][key])]
            dev[key] = float(np.mean([abs(r["ratio_to_paper"][key] - 1) for r in ok])) if ok \
                else float("nan")
            # each number's share of the mean's error, with its degrees of freedom
            parts[key] = [(r["ours"][key]["error"] / abs(r["paper"]) / len(ok),
                           len(r["ours"][key]["runs"]) - 1) for r in ok]
            err[key] = float(np.sqrt(sum(c * c for c, _ in parts[key]))) if ok \
                else float("nan")
        best = min(dev, key=lambda k: dev[k] if np.isfinite(dev[k]) else np.inf)
        dofs = {k: least_dof(parts[k] + parts[best]) for k in dev if k != best}
        against = {k: bool(dev[k] - dev[best] > results.coverage_factor(level, dofs[k])
                           * np.hypot(err[k], err[best])) for k in dofs}
        resolved = all(against.values())
        out[scene] = {"numbers": [r["number"] for r in mine], "mean_abs_deviation": dev,
                      "mean_abs_deviation_err": err, "best_D": float(best),
                      "best_D_resolved": bool(resolved), "resolved_dof": dofs,
                      "resolved_against": against,
                      "agreeing": [r["number"] for r in mine if f"{r['best_D']:g}" == best]}
    return out

"""Figure `paper_table` (issue 16): every number the paper reports, beside
ours at each disk diameter D of its range, 0.02-0.03 L.

    make paper-table   (python -m scripts.paper_table FIGURES/paper_table RUNDIR...)

The paper says "D ranged from 0.02 to 0.03" and never says which D a
figure used; everything else (N = 900, e, g = 40, kT = 1, the holes in D,
A in D, omega) it states, and is kept. So each of its figures is rebuilt
at D = 0.02, 0.025 and 0.03 (setting DIAMETERS) with nothing else changed,
SEEDS lattice seeds each (their spread is the error of a run; the steady
exit velocity's is its standard error, the larger of the two):

  settling   ordered layers, bottom density / n_c, top of the bed / L (the
             paper's settled bed, and the bed its fig 5 opens the hole under)
  fig 6      steady exit velocity at 7, 10 and 12 D, v / sqrt(g a), the
             fraction out in the steady stage, the density above the 10 D
             hole when a third is out, alpha = m g D / T there
  fig 3      the flowing/resting boundary at 30% out (lattice bed, mu 0.5)
  fig 7      omega = 3000 at A = 0.1 D and 0.2 D (text and caption) over the
             5 D hole the text mentions, omega = 22 at A = 11.5 D, on the
             paper's stationary floor: expansion,
             kT after the paper's 30 000 and 150 000 collisions, and the
             collision rate counted as the paper counts collisions (contacts
             that begin, per disk per unit time; contacts_window)

For each number: the paper's value, ours at each D with its error, the D
whose value lies nearest (`best_D`) and whether it agrees there within two
errors (`consistent_at_best_D`); per scene (GROUPS), the D where its
numbers lie nearest on average. Figure:
ours / the paper's against D, one line per number.
"""
from __future__ import annotations

from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

from analysis import hopper, settling, structure, trajectory, vibration
from scripts import fig3, figio
from scripts import run as runner
from workflow.figures import Figure, Plan

# the paper's numbers (Hong & McLennan 1992), each with where it says it
PAPER = {
    "ordered_layers": (27, "clear ordering through about 27 layers (settling)"),
    "bottom_density_over_nc": (0.97, "density near the bottom within a few percent of n_c"),
    "top_height_over_L": (0.85, "the top most particles lie about 85% of the way up"),
    "top_height_at_opening_over_L": (0.5, "fig 5: the hole is opened once the disks occupy "
                                          "approximately the half of the box"),
    "v_exit_7": (3.2, "mean exit velocity, 7 D hole (fig 6)"),
    "v_exit_10": (3.6, "mean exit velocity, 10 D hole (fig 6)"),
    "v_exit_12": (4.0, "mean exit velocity, 12 D hole (fig 6)"),
    "steady_fraction_10": (0.70, "most (about 70%) of the emptying in the second stage"),
    "density_third_out_10": (0.80, "density near the bottom ~95% -> ~80% of close packing "
                                   "by a third removed"),
    "alpha_above_hole_10": (0.5, "alpha above the hole, 5 D high, drops to about 0.5"),
    "boundary_angle_deg": (60.0, "the active/passive boundary angle, 60 degrees (fig 5)"),
    "expansion_3000_0.1": (0.15, "omega = 3000, A = 0.1 D: volume expansion about 15%"),
    "T_30000_3000_0.1": (4.4795, "omega = 3000: T 1.403 -> 4.4795 after 30 000 collisions"),
    "T_30000_3000_0.2": (4.4795, "the same run, A = 0.2 D as the caption says"),
    "rate_3000_0.1": (332.0, "omega = 3000: 1/tau = 332"),
    "rate_3000_0.2": (332.0, "the same, A = 0.2 D"),
    "T_150000_22": (7.327, "omega = 22, A = 11.5 D: T 3.10 -> 7.327 after 150 000 collisions"),
    "rate_22": (279.0, "omega = 22: 1/tau = 279"),
}
# the paper's numbers by the figure (scene) they describe: a scene's D is
# judged on its own numbers
GROUPS = {
    "settling": ("ordered_layers", "bottom_density_over_nc", "top_height_over_L"),
    "discharge": ("top_height_at_opening_over_L", "v_exit_7", "v_exit_10", "v_exit_12",
                  "steady_fraction_10", "density_third_out_10", "alpha_above_hole_10"),
    "free surface": ("boundary_angle_deg",),
    "vibrated floor": ("expansion_3000_0.1", "T_30000_3000_0.1", "T_30000_3000_0.2",
                       "rate_3000_0.1", "rate_3000_0.2", "T_150000_22", "rate_22"),
}
HOLES = (7, 10, 12)
# the paper's stationary floor in its unit box (H = L = 1)
VIBRATED = {"e": 0.97, "H": 1, "floor": "stationary", "contacts_window": 0.02}
# omega = 3000 as the paper ran it, with the 5 D hole its text mentions
REGIMES = {"3000_0.1": {"A_D": 0.1, "omega": 3000, "t_run": 0.5, "kT_start": 1.4, "a": 5},
           "3000_0.2": {"A_D": 0.2, "omega": 3000, "t_run": 0.5, "kT_start": 1.4, "a": 5},
           "22": {"A_D": 11.5, "omega": 22, "t_run": 2, "kT_start": 3.1}}
COLLISIONS = {"3000_0.1": 30000, "3000_0.2": 30000, "22": 150000}
DRAIN = fig3.DRAIN


def plan(settings: dict) -> list[Plan]:
    out = []
    for D in settings["diameters"]:
        for seed in settings["seeds"]:
            bed = {"bed.seed": seed}
            out.append(Plan("settle", {"D": D, "seed": seed}))
            out += [Plan("hopper", {"D": D, "a": a, **bed}) for a in HOLES]
            out += [Plan("vibrate", {"D": D, **VIBRATED, **regime, "bed.seed": seed})
                    for regime in REGIMES.values()]
        out.append(Plan("hopper", {"D": D, **DRAIN}, frozenset({"bed.dispersity"})))
    return out


FIGURE = Figure("paper_table", "fidelity", plan, settings={
    "diameters": (0.02, 0.025, 0.03), "seeds": (15485863, 32452843)},
    description="every number the paper reports, beside ours at D = 0.02, 0.025, 0.03")


def inputs(rundir: Path) -> dict:
    return trajectory.read_json(Path(rundir) / runner.PARAMS)


def settle_numbers(d: Path) -> dict:
    _, traj = trajectory.load_run(d)
    scene = trajectory.read_printed(d, "SETTLE PARAMETERS")
    D = float(inputs(d)["values"]["D"])
    bed = settling.bed_summary(traj.pos[-1], traj.radius[-1], D, scene["L"])
    # the hopper's runs start from this bed: its top is where fig 5 opens the hole
    return {"ordered_layers": float(bed["ordered_layers"]),
            "bottom_density_over_nc": bed["bottom_density_over_nc"],
            "top_height_over_L": bed["top_height_over_L"],
            "top_height_at_opening_over_L": bed["top_height_over_L"]}


def hopper_numbers(d: Path) -> dict:
    run = hopper.load(d)
    row = hopper.steady_summary(run)
    a = int(round(run.a))
    out = {f"v_exit_{a}": (row["v_mean"], row["v_sem"]),
           f"v_over_sqrt_ga_{a}": (row["v_over_sqrt_ga"], None),
           f"steady_fraction_{a}": (row["steady_fraction"], None)}
    if a == 10:
        state = run.above_hole()
        nc = structure.close_packing_density(run.model["D"])
        frac = run.out / run.traj.n_atoms
        k = int(np.argmax(frac >= 1.0 / 3.0))
        temp = state[k]["T"]
        out["density_third_out_10"] = (state[k]["density"] / nc, None)
        out["alpha_above_hole_10"] = (run.model["g"] * run.model["D"] / temp
                                      if temp > 0 else float("nan"), None)
    return out


def vibrate_numbers(d: Path, key: str) -> dict:
    s, traj, model, scene = vibration.load(d)
    frames, frame_dt, n = vibration.read_contact_pairs(d)
    rate = vibration.collision_events_rate(frames, frame_dt, n)
    # the paper's count of collisions, each of two disks: N rate / 2 per T
    t_count = COLLISIONS[key] / (0.5 * n * rate) if rate > 0 else float("nan")
    T_at = float(np.interp(t_count, s["t"], s["temperature"])) \
        if t_count <= s["t"][-1] else float("nan")
    return {f"expansion_{key}": (s["expansion"], None), f"rate_{key}": (rate, None),
            f"T_{COLLISIONS[key]}_{key}": (T_at, None), f"T_initial_{key}": (s["T_initial"], None),
            f"t_count_{key}": (t_count, None)}


def regime_key(values: dict) -> str:
    omega, A = float(values["omega"]), float(values["A_D"])
    return "22" if omega == 22 else f"3000_{A:g}"


def collect(rundirs: list[str]) -> dict:
    """{D: {number: [values over seeds]}} and the single-run errors."""
    by_D: dict[float, dict[str, list]] = {}
    sem: dict[float, dict[str, list]] = {}
    for d in map(Path, dict.fromkeys(rundirs)):
        p = inputs(d)
        D = float(p["values"]["D"])
        found = {}
        if p["scene"] == "settle":
            found = {k: (v, None) for k, v in settle_numbers(d).items()}
        elif p["scene"] == "hopper" and float(p["values"]["mu"]) > 0:
            result = fig3.extract(hopper.load(d))
            angles = [result["active"]["angle_left"], result["active"]["angle_right"]]
            found = {"boundary_angle_deg": (float(np.nanmean(angles)),
                                            float(np.nanstd(angles)))}
        elif p["scene"] == "hopper":
            found = hopper_numbers(d)
        elif p["scene"] == "vibrate":
            found = vibrate_numbers(d, regime_key(p["values"]))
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


def group_fits(rows: list[dict], diameters: list[float]) -> dict:
    """Per scene (GROUPS): the mean |ours / paper - 1| of its numbers at
    each D, the D where it is least, and the numbers whose own nearest D
    is that one."""
    by_name = {r["number"]: r for r in rows}
    out = {}
    for scene, names in GROUPS.items():
        mine = [by_name[n] for n in names if n in by_name]
        if not mine:
            continue
        dev = {f"{D:g}": float(np.nanmean([abs(r["ratio_to_paper"][f"{D:g}"] - 1)
                                            for r in mine])) for D in diameters}
        best = min(dev, key=dev.get)
        out[scene] = {"numbers": [r["number"] for r in mine], "mean_abs_deviation": dev,
                      "best_D": float(best),
                      "agreeing": [r["number"] for r in mine if f"{r['best_D']:g}" == best]}
    return out


def main(stem: str, rundirs: list[str]) -> None:
    ours = collect(rundirs)
    diameters = sorted({D for v in ours.values() for D in v})
    rows = []
    for key, (paper, where) in PAPER.items():
        if key not in ours:
            continue
        at = {D: ours[key][D] for D in diameters if D in ours[key]}
        pulls = {D: (v["value"] - paper) / v["error"] if v["error"] > 0 else
                 (np.inf if v["value"] != paper else 0.0) for D, v in at.items()}
        # nearest in value; the pull (in units of our error) says whether
        # the nearest is also consistent with the paper's number
        best = min(at, key=lambda D: abs(at[D]["value"] - paper)
                   if np.isfinite(at[D]["value"]) else np.inf)
        rows.append({"number": key, "paper": paper, "paper_says": where,
                     "ours": {f"{D:g}": at[D] for D in at},
                     "ratio_to_paper": {f"{D:g}": at[D]["value"] / paper for D in at},
                     "pull": {f"{D:g}": pulls[D] for D in at}, "best_D": best,
                     "consistent_at_best_D": bool(abs(pulls[best]) <= 2.0)})
    extra = {k: {f"{D:g}": v for D, v in ours[k].items()} for k in ours if k not in PAPER}
    groups = group_fits(rows, diameters)

    fig = plt.figure(figsize=(18, 9), layout="constrained")
    left, right = fig.subfigures(1, 2, width_ratios=[1, 1.3])
    axes = left.subplots(2, 2, sharex=True).ravel()
    by_name = {row["number"]: row for row in rows}
    for ax, (scene, names) in zip(axes, GROUPS.items()):
        mine = [by_name[n] for n in names if n in by_name]
        for k, row in enumerate(mine):
            ratio = [row["ratio_to_paper"][f"{D:g}"] for D in diameters]
            err = [row["ours"][f"{D:g}"]["error"] / row["paper"] for D in diameters]
            ax.errorbar(np.array(diameters) + 0.0002 * (k - len(mine) / 2), ratio, yerr=err,
                        marker="o", ms=4, capsize=2, lw=1, label=row["number"],
                        color=f"C{k}")
        ax.axhline(1.0, color="k", lw=1)
        ax.set_xticks(diameters)
        ax.set_ylabel("ours / the paper's")
        best = groups[scene]["best_D"] if scene in groups else None
        ax.set_title(f"{scene}" + (f": fits best at D = {best:g}" if best else ""), fontsize=10)
        ax.legend(fontsize=7, loc="best")
    for ax in axes[2:]:
        ax.set_xlabel("disk diameter D [L] (the paper: 0.02 to 0.03)")
    left.suptitle("Every number the paper reports, rebuilt at each D of its range\n"
                  "(nothing else changed; bars: the error of our value)", fontsize=10)
    ax_t = right.subplots()
    cells = [[row["number"], f"{row['paper']:g}"]
             + [f"{row['ours'][f'{D:g}']['value']:.3g} +- {row['ours'][f'{D:g}']['error']:.2g}"
                for D in diameters] + [f"{row['best_D']:g}"] for row in rows]
    ax_t.axis("off")
    table = ax_t.table(cellText=cells, colLabels=["number", "paper"]
                       + [f"D = {D:g}" for D in diameters] + ["nearest D"],
                       loc="center", cellLoc="center")
    table.auto_set_font_size(False)
    table.set_fontsize(8)
    table.scale(1.0, 1.35)
    figio.save(fig, stem, {
        "description": "the paper's numbers beside ours at each D; error: the larger of "
                       "the seed spread of the mean and the runs' own standard error",
        "rows": rows, "groups": groups, "other_numbers": extra, "diameters": diameters,
        "holes": HOLES, "vibrated": VIBRATED, "regimes": REGIMES,
        "collisions_counted": COLLISIONS,
        "engine": figio.engines([trajectory.read_run(d) for d in dict.fromkeys(rundirs)]),
    })
    for row in rows:
        vals = "  ".join(f"{D:g}: {row['ours'][f'{D:g}']['value']:.3g}+-"
                         f"{row['ours'][f'{D:g}']['error']:.2g}" for D in diameters)
        print(f"{row['number']:24s} paper {row['paper']:<8g} {vals}  nearest D {row['best_D']:g}")


if __name__ == "__main__":
    figio.cli(main)

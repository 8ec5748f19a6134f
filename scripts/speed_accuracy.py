"""Figure `speed_accuracy`: what the soft contact model's two knobs cost and
how far each setting is from the hard-disk limit.

Roles (workflow/plans/speed_accuracy.py): `SCENE/ENGINE/MEMBER/TOL/SPC`,
every point of the sweep and the noise members; each run measured by its
own job (analysis.speed_accuracy.measure, the summaries), the fits, noise
and each scene's choice by analysis.speed_accuracy. Panels (a)-(d): error
against cost per scene, with the Pareto fronts and the deck's setting
(stars); (e) the headline observables against dt/tc at the default spring,
(f) against the softness at the default dt, with the fits.
"""
from __future__ import annotations

import json
import math
import textwrap

import matplotlib.pyplot as plt
import numpy as np

from analysis import speed_accuracy as rule
from analysis import sweep
from scripts import figio

LABELS = {
    "e_mean": "restitution, phase mean", "e_worst": "restitution, worst phase",
    "peak_overlap": "peak overlap vs exact", "bottom_density": "bottom packing",
    "ordered_layers": "ordered layers", "top_height": "top of the bed",
    "rest_time": "time to rest (not asked)", "v_exit": "mean exit velocity",
    "rate": "discharge rate",
    "com_expansion": "centre-of-mass rise",
    "com_late": "centre-of-mass rise, second half", "T_late": "granular temperature, late",
    "W": "silo flow rate", "v0": "outlet centre velocity",
}
COLOURS = {"e_mean": "C0", "e_worst": "C1", "peak_overlap": "C2",
           "bottom_density": "C0", "ordered_layers": "C1", "top_height": "C2",
           "rest_time": "C7", "v_exit": "C0", "rate": "C1",
           "com_expansion": "C1", "com_late": "C1", "T_late": "C3", "W": "C0", "v0": "C1"}
ERROR_FLOOR = 1e-6  # errors of exactly 0 are drawn here


def fmt(x: float) -> str:
    return f"{x:g}"


# ---- the figure ------------------------------------------------------------------
def plot_engine(ax, scene: str, pts: list[dict], engine: str, noise: dict, facts: dict,
                top: float) -> None:
    """One engine's points of a scene: error against cost per observable,
    the Pareto fronts, the deck's setting (star), the noise bound (dotted), and
    the failed runs at the top, at the cost their step count would have had."""
    marker, ls = {"lammps": ("o", "-"), "liggghts": ("^", "--")}[engine]
    ok = [p for p in pts if p["ok"] and p["cost_s_per_tau"]]
    for obs in rule.OBSERVABLES[scene]:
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
        dflt = [p for p in ok if rule.is_setting(p, facts["scene_defaults"][scene])]
        if dflt:
            ax.scatter([dflt[0]["cost_s_per_tau"]],
                       [max(dflt[0]["errors"][obs], ERROR_FLOOR)], marker="*",
                       s=160, color=c, edgecolor="k", zorder=5)
        n = rule.noise_bound(noise, f"{scene}/{obs}")
        if n and engine == "lammps":
            ax.axhline(n, color=c, ls=":", lw=1)
    rate = np.median([p["cost_s_per_tau"] / p["steps_per_tau"] for p in ok]) if ok else np.nan
    bad = [p for p in pts if not p["ok"]]
    if bad:
        ax.scatter([p["steps_per_tau"] * rate for p in bad], [top] * len(bad),
                   marker="x", color="k" if engine == "lammps" else "grey", s=30,
                   zorder=4, clip_on=False,
                   label=f"failed ({engine}): " + ", ".join(sorted(
                       {f"dt/tc {p['dt_over_tc']:.2g}" for p in bad})))


def scene_title(scene: str, d: dict, tolerance: float) -> str:
    ch = d.get("cheapest_within_tolerance")
    if not ch:
        return ""
    text = (f"cheapest within {100 * tolerance:g}%"
            f"{'' if d.get('resolved') else f' (or below {sweep.NOISE_BOUND:g} x noise)'}: "
            f"overlap_tol "
            f"{ch['overlap_tol']:g}, dt/tc {ch['dt_over_tc']:.3g}:\n"
            f"{d.get('speedup_over_default', float('nan')):.3g}x cheaper than tol 0.01, tc/20 "
            f"({d.get('step_ratio_over_default', float('nan')):.3g}x fewer steps)")
    cur = d.get("current_default")
    if cur and scene != "collision":   # the collision sets the guard; no deck runs it
        text += (f"; deck (star): {cur['overlap_tol']:g}, dt/tc {cur['dt_over_tc']:.3g}"
                 + ("" if d.get("current_default_is_the_choice")
                    else " (accepted, not the cheapest)" if d.get("current_default_within")
                    else " (NOT accepted)"))
    return text


def plot_scene(ax, scene: str, points: list[dict], noise: dict, defaults: dict,
               tolerance: float, letter: str, facts: dict, hard: dict) -> None:
    top = 3.0
    if scene in hard:
        c = hard[scene]["cost_s_per_tau"]
        ax.axvline(c["mean"], color="k", lw=1.5, ls="-.",
                   label=f"edmd, the hard disks themselves: {c['mean']:.3g} s per tau")
    for engine in ("lammps", "liggghts"):
        pts = [p for p in points if p["scene"] == scene and p["engine"] == engine
               and p["member"] == "sweep"]
        if pts:
            plot_engine(ax, scene, pts, engine, noise, facts, top)
    ax.axhline(tolerance, color="grey", ls="--", lw=1)
    ax.set_xscale("log")
    ax.set_yscale("log")
    shown = [max(p["errors"][o], ERROR_FLOOR) for p in points if p["scene"] == scene
             and p["ok"] and not p.get("hard") for o in rule.OBSERVABLES[scene]
             if np.isfinite(p["errors"][o])]
    low = 10 ** np.floor(np.log10(min(shown))) if shown else ERROR_FLOOR
    ax.set_ylim(low / 2, top * 1.5)
    ax.set_xlabel("cost: loop seconds per unit simulated time, 1 rank on a core of its own")
    ax.set_ylabel("relative error")
    title = textwrap.fill(scene_title(scene, defaults.get(scene, {}), tolerance), 70)
    ax.set_title(f"({letter}) {scene}\n{title}", fontsize=8)
    ax.legend(fontsize=6, loc="lower left")


def plot_slices(ax_dt, ax_kn, points: list[dict], fits: dict, noise: dict, facts: dict,
                hard: dict) -> None:
    """(g) headline observables / stiff limit against dt/tc at the default
    spring; (h) against the softness at the default dt, with the fits; error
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
        sl = sorted((p for p in pts if math.isclose(p["overlap_tol"], facts["reference"][0])),
                    key=lambda p: p["dt_over_tc"])
        ax_dt.errorbar([p["dt_over_tc"] * shift for p in sl],
                       [p["values"][obs] / y0 for p in sl], yerr=sig, marker="o", ms=4,
                       color=c, capsize=2, lw=1, label=f"{scene}: {LABELS[obs]}")
        sk = sorted((p for p in pts if p["dt_over_tc"] <= rule.FIT_MAX_DT_OVER_TC + 1e-12),
                    key=lambda p: p["overlap_tol"])
        ax_kn.errorbar([p["overlap_tol"] * shift for p in sk],
                       [p["values"][obs] / y0 for p in sk], yerr=sig, marker="o", ms=4,
                       ls="none", color=c, capsize=2, label=f"{scene}: {LABELS[obs]}")
        s = np.linspace(0, rule.FIT_MAX_TOL, 50)
        if np.isfinite(fit["slope"]):
            ax_kn.plot(s, (y0 + fit["slope"] * s) / y0, color=c, lw=1)
        ax_kn.errorbar([0.0035 * shift], [1.0], yerr=[fit["y0_err"] / abs(y0)], color=c,
                       capsize=3, marker="_")
        h = hard.get(scene, {}).get("observables", {}).get(obs, {}).get("hard")
        if h and np.isfinite(h["mean"]):
            lo, hi = h["interval"]
            ax_kn.errorbar([0.0025 * shift], [h["mean"] / y0],
                           yerr=[[(h["mean"] - lo) / abs(y0)], [(hi - h["mean"]) / abs(y0)]],
                           color=c, mec="k", capsize=3, marker="*", ms=9)
    for ax in (ax_dt, ax_kn):
        ax.axhline(1.0, color="grey", lw=0.8)
        ax.set_xscale("log")
        ax.set_ylabel("value / stiff limit (bars: the noise of one run)")
        ax.legend(fontsize=6)
    ax_dt.axvline(facts["max_dt_over_tc"], color="k", ls="--", lw=1)
    ax_dt.axvline(1 / facts["reference"][1], color="k", ls=":", lw=1)
    ax_dt.set_xlabel("dt / tc")
    ax_dt.set_title(f"(g) at the default spring (overlap_tol {facts['reference'][0]:g}); "
                    "-- guard, : default", fontsize=8.5)
    ax_kn.axvline(facts["reference"][0], color="k", ls=":", lw=1)
    ax_kn.axvline(rule.FIT_MAX_TOL, color="grey", ls="-.", lw=0.8)
    ax_kn.set_xlabel("softness: overlap_tol (overlap at vmax / D; kn ~ 1/overlap_tol^2)")
    ax_kn.set_title(f"(h) at dt/tc <= {rule.FIT_MAX_DT_OVER_TC:g}: straight-line fits "
                    f"(overlap_tol <= {rule.FIT_MAX_TOL:g}), stiff limit +- 1 s.e. at left; "
                    "stars: edmd's hard disks (95%)",
                    fontsize=8.5)


def points_of(runs: dict, facts: dict) -> tuple[list[dict], list[dict]]:
    """(every run's measurement, with the case and member its role names;
    the points their deck refused, apart)."""
    out, refused = [], []
    for role in runs:
        point = json.loads(facts["summaries"][role].read_text())
        point["scene"], _, point["member"] = role.split("/")[:3]
        if point.get("refused"):
            refused.append(point)
            continue
        # JSON keeps a missing number as null; the rule computes with nan
        for key in ("values", "errors"):
            point[key] = {k: float("nan") if v is None else v for k, v in point[key].items()}
        out.append(point)
    return out, refused


def main(stem: str, runs: dict, facts: dict) -> None:
    points, refused = points_of(runs, facts)
    fits, noise, _ = rule.references(points, facts["reference"])
    defaults = rule.choose_defaults(points, noise, rule.TOLERANCE, facts)
    fig, axes = plt.subplots(3, 3, figsize=(17, 14.5), layout="constrained")
    hard = rule.hard_reference(points, fits)
    for ax, scene, letter in zip(axes.ravel()[:6], rule.OBSERVABLES, "abcdef"):
        plot_scene(ax, scene, points, noise, defaults, rule.TOLERANCE, letter, facts, hard)
    plot_slices(axes[2, 0], axes[2, 1], points, fits, noise, facts, hard)
    axes[2, 2].axis("off")
    grid = facts["grid"]
    skipped_text = "; ".join(
        f"{scene}: " + ", ".join(f"{p['overlap_tol']:g} at tc/{p['steps_per_contact']:g}"
                                 for p in pts)
        for scene, pts in facts["skipped"].items() if pts)
    fig.suptitle("Speed against accuracy of the soft (Hooke) disks: stars = the "
                 "scene deck's default, lines = Pareto "
                 f"fronts, open = below {sweep.NOISE_BOUND:g} x the noise (dotted), dashed grey = "
                 f"{100 * rule.TOLERANCE:g}%, x = blew up (lost atoms)\n"
                 f"grid: overlap_tol {', '.join(map(fmt, grid['overlap_tol']))} (+ "
                 f"{fmt(grid['stiff_overlap_tol'])} at tc/{fmt(facts['reference'][1])} for "
                 f"settle, hopper) x steps_per_contact "
                 f"{', '.join(map(fmt, grid['steps_per_contact']))}\n"
                 + textwrap.fill(f"skipped (costing > {grid['max_relative_cost']:g}x the "
                                 f"default): {skipped_text}", 200), fontsize=9.5)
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
        "runs": len(points), "tolerance": rule.TOLERANCE, "noise_bound": sweep.NOISE_BOUND,
        "exact_pass": rule.exact_pass(noise), "grid": grid,
        "skipped": facts["skipped"], "scenes": facts["scenes"],
        "fit": {"max_dt_over_tc": rule.FIT_MAX_DT_OVER_TC, "max_overlap_tol": rule.FIT_MAX_TOL},
        "engines": figio.engines([{"engine": p["engine"],
                                   "engine_version": p.get("engine_version")}
                                  for p in points if p["ok"]]),
        "fits": fits, "noise": noise, "defaults": defaults, "points": points,
        "hard": hard,
        "refused": refused,
        "deck_choices": rule.deck_choices(defaults, facts["decks"]),
    })
    for scene, d in defaults.items():
        ch, cur = d["cheapest_within_tolerance"], d["current_default"]
        print(f"  {scene}: default errors {cur and cur['errors']}; cheapest within: "
              f"{ch and (ch['overlap_tol'], ch['steps_per_contact'], ch['errors'])}")


if __name__ == "__main__":
    figio.cli(main, "speed_accuracy")

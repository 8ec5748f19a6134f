"""Figure `contact`: the soft contact model against hard-disk collisions.

Roles (workflow/plans/contact.py): `dt/ENGINE/KIND/SPC`, decks/collision.in
runs with dt/tc swept at v = 5, and `v/ENGINE/KIND/V`, the impact speed
swept at the contact model's default steps per contact; both engines, both
contact kinds; `angle/ENGINE/KIND/ANGLE`, the paper's rule on oblique
collisions at one relative speed. Panels:
(a) restitution against dt/tc, the mean over contact phases and the range
of single collisions, per engine and contact kind, with the guard's limit
and the default; (b) e against impact speed at the default dt;
(c) contact time and (d) peak overlap against theory; (e) the paper's rule:
the normal and the tangential restitution against the impact angle, and
(f) the energy lost against the rule's.
"""
from __future__ import annotations

from collections import defaultdict

import matplotlib.pyplot as plt
import numpy as np

from analysis import collision
from scripts import figio

STYLE = {("lammps", "pair"): ("C0", "o"), ("lammps", "wall"): ("C1", "s"),
         ("liggghts", "pair"): ("C2", "^"), ("liggghts", "wall"): ("C3", "v")}


def draw_groups(axes, rows: list[dict], default: float) -> None:
    """(a) restitution error, (c) contact time, (d) peak overlap against
    dt/tc at v = 5, and (b) e against the speed at the default dt, per
    engine and contact kind."""
    ax_dt, ax_v, ax_tc, ax_ov = axes
    groups = defaultdict(list)
    for r in rows:
        groups[(r["engine"], r["kind"])].append(r)
    for (engine, kind), rs in sorted(groups.items()):
        colour, marker = STYLE[(engine, kind)]
        label = f"{engine}, {'disk-disk' if kind == 'pair' else 'disk-floor'}"
        sweep = sorted((r for r in rs if r["v"] == 5.0),
                       key=lambda r: -r["steps_per_contact"])
        x = np.array([1 / r["steps_per_contact"] for r in sweep])
        e_t = sweep[0]["e_target"]
        ax_dt.plot(x, [abs(r["e_mean"] / e_t - 1) for r in sweep], marker=marker,
                   color=colour, label=f"{label}: phase mean")
        ax_dt.plot(x, [max(r["e_max"] / e_t - 1, 1 - r["e_min"] / e_t) for r in sweep],
                   marker=marker, color=colour, ls=":", mfc="none",
                   label=f"{label}: worst collision")
        speeds = sorted((r for r in rs if r["steps_per_contact"] == default),
                        key=lambda r: r["v"])
        ax_v.errorbar([r["v"] for r in speeds], [r["e_mean"] for r in speeds],
                      yerr=[[r["e_mean"] - r["e_min"] for r in speeds],
                            [r["e_max"] - r["e_mean"] for r in speeds]],
                      marker=marker, color=colour, capsize=3, label=label)
        ax_tc.plot(x, [r["contact_time_over_theory"] for r in sweep],
                   marker=marker, color=colour, label=label)
        ax_ov.plot(x, [r["peak_overlap_over_theory"] for r in sweep],
                   marker=marker, color=colour, label=label)


def label_axes(axes, rows: list[dict], default: float, limit: float) -> None:
    ax_dt, ax_v, ax_tc, ax_ov = axes
    for ax in (ax_dt, ax_tc, ax_ov):
        ax.set_xscale("log")
        ax.set_xticks([0.02, 0.05, 0.1, 0.2, 0.5], ["0.02", "0.05", "0.1", "0.2", "0.5"])
        ax.minorticks_off()
        ax.axvline(limit, color="k", ls="--", lw=1)
        ax.axvline(1 / default, color="k", ls=":", lw=1)
        ax.axvline(2 / np.pi, color="r", ls="-", lw=0.8)
        ax.set_xlabel("dt / tc (tc: disk-disk contact; disk-floor lasts sqrt(2) longer)")
    ax_dt.set_yscale("log")
    ax_dt.axhline(1e-3, color="grey", lw=0.8)
    ax_dt.axhline(1.0 / rows[0]["e_target"] - 1, color="r", lw=0.8, ls="-.")
    ax_dt.set_ylabel("|e measured / e asked - 1|")
    ax_dt.set_title("(a) restitution error; grey 0.1%, red -. e = 1 (energy gain)\n"
                    "-- guard limit, : default, red |: Verlet limit dt = 2/w0 = 0.64 tc",
                    fontsize=9)
    ax_dt.legend(fontsize=6, ncol=2)
    ax_v.axhline(rows[0]["e_target"], color="grey", lw=0.8)
    ax_v.set_xlabel("impact speed v")
    ax_v.set_ylabel("e (mean, range over phases)")
    ax_v.set_title(f"(b) e against speed at dt = tc/{default:.0f} "
                   "(the engines agree to print precision)", fontsize=9)
    ax_tc.axhline(1.0, color="grey", lw=0.8)
    ax_tc.set_ylabel("contact time / theory")
    ax_tc.set_title("(c) contact time", fontsize=9)
    ax_ov.axhline(1.0, color="grey", lw=0.8)
    ax_ov.set_ylabel("peak overlap / theory")
    ax_ov.set_title("(d) peak overlap", fontsize=9)


def draw_rule(ax_e, ax_w, rows: list[dict]) -> None:
    """(e) e and e_t measured over asked, (f) energy lost over the rule's,
    against the impact angle."""
    groups = defaultdict(list)
    for r in rows:
        groups[(r["engine"], r["kind"])].append(r)
    for (engine, kind), rs in sorted(groups.items()):
        colour, marker = STYLE[(engine, kind)]
        rs = sorted(rs, key=lambda r: r["impact_angle"])
        angle = [r["impact_angle"] for r in rs]
        label = f"{engine}, {'disk-disk' if kind == 'pair' else 'disk-floor'}"
        ax_e.plot(angle, [r["e_mean"] / r["e_target"] - 1 for r in rs], marker=marker,
                  color=colour, label=f"{label}: normal")
        ax_e.plot(angle, [r["e_t_mean"] / r["e_t_target"] - 1 for r in rs], marker=marker,
                  color=colour, ls=":", mfc="none", label=f"{label}: tangential")
        ax_w.plot(angle, [r["energy_lost_over_rule"] - 1 for r in rs], marker=marker,
                  color=colour, label=label)
    for ax in (ax_e, ax_w):
        ax.axhline(0.0, color="grey", lw=0.8)
        ax.set_xlabel("impact angle [deg] (relative speed 5 = vmax / 3)")
    ax_e.axhspan(-0.005, 0.005, color="grey", alpha=0.15, lw=0)
    ax_e.set_ylabel("restitution measured / asked - 1 (phase mean)")
    ax_e.set_title("(e) the paper's rule v' = e (v - 2 n (n.v)), no spin:\n"
                   "normal (solid) and tangential (dotted) restitution; grey: 0.5%", fontsize=9)
    ax_e.legend(fontsize=6, ncol=2)
    ax_w.set_ylabel("energy lost / the rule's - 1")
    ax_w.set_title("(f) energy lost against (1 - e^2) of the relative kinetic energy",
                   fontsize=9)
    ax_w.legend(fontsize=6)


def main(stem: str, runs: dict, facts: dict) -> None:
    by_dir = {d: collision.run_summary(d) for d in dict.fromkeys(runs.values())}
    oblique = [by_dir[d] for role, d in runs.items() if role.startswith("angle/")]
    rows = [by_dir[d] for d in dict.fromkeys(d for role, d in runs.items()
                                             if not role.startswith("angle/"))]
    # the speed sweep runs at the contact model's default steps per contact
    default = next(by_dir[d]["steps_per_contact"] for role, d in runs.items()
                   if role.startswith("v/"))
    limit = rows[0]["max_dt_over_tc"]
    fig, axes = plt.subplots(2, 3, figsize=(16, 8.5))
    draw_groups(axes[:, :2].ravel(), rows, default)
    label_axes(axes[:, :2].ravel(), rows, default, limit)
    draw_rule(axes[0, 2], axes[1, 2], oblique)
    fig.suptitle("Hooke spring-dashpot disks, e = %.2f: how well a soft contact "
                 "reproduces a hard collision" % rows[0]["e_target"])
    fig.tight_layout()
    figio.save(fig, stem, {
        "description": "collision tests of decks/common/contact_model.in "
                       "(16 contact phases per point)",
        "default_steps_per_contact": default,
        "max_dt_over_tc": limit,
        "engines": figio.engines([{"engine": r["engine"],
                                   "engine_version": r["engine_version"]} for r in rows]),
        "points": rows, "rule_points": oblique,
    })


if __name__ == "__main__":
    figio.cli(main, "contact")

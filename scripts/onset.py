"""Figure `onset`: the onset of fluidization, A omega^2 > g, reached two ways.

Roles (workflow/plans/onset.py): `PATH/FLOOR/GAMMA`, decks/vibrate.in runs
on two paths through Gamma = A omega^2 / g (fixed_omega: omega fixed, A
rising; fixed_A: A fixed, omega rising, on to omega above the collision
rate), each on the moving and on the paper's stationary floor, each 1 tau
from the settled bed stirred to a small kT (the stationary floor cannot set
a bed at rest in motion: it kicks a disk only when its contact with the
floor ends; and the moving floor's bed cools back to rest within a few
hundredths of tau below Gamma = 1). A bed is fluid where its late kT is at
least AT_REST_T; the onset at each of KT_CUTS is in the JSON as well.
Panels: bed expansion, granular temperature and omega tau_c (omega over
the collisions that begin in the run's last contacts_window) against
Gamma, and the centre of mass's rise against the floor's top speed A
omega.
"""
from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from analysis import trajectory, vibration
from scripts import figio

FLOOR_COLOURS = {"moving": "#d62728", "stationary": "#1f77b4"}
PATH_STYLES = {"fixed_omega": ("o", "-"), "fixed_A": ("s", "--")}
# below this late kT the bed counts as at rest [M L^2/T^2]: half the stirred
# start's kT (workflow/plans/onset.py's KT_START), a choice; the onset moves
# with it, so the figure's JSON gives the onset at each of KT_CUTS too
AT_REST_T = 0.05
KT_CUTS = (0.001, 0.005, AT_REST_T, 0.2)


def curve(pts: list) -> dict:
    """One path on one floor, in Gamma order: what the panels plot."""
    gamma = np.array([p[2]["Gamma"] for p in pts])
    return {"Gamma": gamma, "expansion": np.array([p[2]["expansion"] for p in pts]),
            "T": np.array([p[2]["T_final"] for p in pts]),
            "omega_tau_c": np.array([p[2]["omega_tau_c"] for p in pts]),
            # omega over the collisions that begin in the last contacts_window
            "collision_events_rate": np.array([p[2]["collision_events_rate"] for p in pts]),
            "omega_tau_c_events": np.array([p[3]["omega"] / p[2]["collision_events_rate"]
                                            if p[2]["collision_events_rate"] > 0
                                            else np.inf for p in pts]),
            "com_expansion": np.array([p[2]["com_expansion"] for p in pts]),
            # the floor's top speed in units of a fall through one diameter
            "floor_speed_over_sqrt_gD": np.array([p[3]["A"] * p[3]["omega"] for p in pts])
            / np.sqrt(pts[0][4]["g"] * pts[0][4]["D"]),
            "collision_rate": [p[2]["collision_rate_mean"] for p in pts],
            "omega": [p[3]["omega"] for p in pts], "A_over_D": [p[3]["A_D"] for p in pts],
            "t_run": [p[3]["t_run"] for p in pts], "e": pts[0][4]["e"],
            "g": pts[0][4]["g"], "H": pts[0][3]["H"]}


def draw_curve(axes, c: dict, path: str, floor: str, facts: dict) -> None:
    ax_x, ax_T, ax_w, ax_v = axes
    marker, ls = PATH_STYLES[path]
    label = (f"{floor}, omega = {facts['omega']:g}" if path == "fixed_omega"
             else f"{floor}, A = {facts['A_over_D']:g} D")
    kw = dict(color=FLOOR_COLOURS[floor], marker=marker, ls=ls, label=label)
    ax_x.plot(c["Gamma"], 100 * c["expansion"], **kw)
    ax_T.plot(c["Gamma"], c["T"], **kw)
    moving = c["T"] >= AT_REST_T
    ax_w.plot(c["Gamma"][moving], c["omega_tau_c_events"][moving], **kw)
    ax_v.plot(c["floor_speed_over_sqrt_gD"], 100 * c["com_expansion"], **kw)
    ax_w.plot(c["Gamma"][~moving], c["omega_tau_c_events"][~moving],
              color=FLOOR_COLOURS[floor], marker=marker, ls="none", mfc="none")


def label_axes(axes, window: float) -> None:
    ax_x, ax_T, ax_w, ax_v = axes
    ax_v.set_xlabel("floor top speed A omega / sqrt(g D)")
    ax_v.set_ylabel("centre-of-mass rise [%] (second half)")
    ax_v.set_title("the centre of mass's rise against the floor's top speed", fontsize=9)
    for ax in (ax_x, ax_T, ax_w):
        ax.set_xscale("log")
        ax.axvline(1.0, color="0.5", lw=0.8)
        ax.set_xlabel("Gamma = A omega^2 / g")
    ax_x.set_ylabel("bed expansion [%] (second half of the run)")
    ax_T.set_ylabel("granular temperature kT (second half)")
    ax_T.set_yscale("log")
    ax_w.set_ylabel(f"omega tau_c = omega / collision rate (last {window:g} tau)")
    ax_w.set_yscale("log")
    ax_w.axhline(1.0, color="k", lw=0.8, ls=":")
    ax_x.legend(fontsize=7)
    ax_x.set_title("De Gennes' criterion: Gamma = 1 (grey line)", fontsize=9)
    ax_w.set_title("omega tau_c = 1 (dotted): below it, the paper expects, instability can "
                   f"set in;\nopen: bed at rest (late kT < {AT_REST_T})", fontsize=9)


def main(stem: str, runs: dict, facts: dict) -> None:
    rows, windows = [], set()
    for role, d in runs.items():
        path, floor, _ = role.split("/")
        s, _, model, scene = vibration.load(d)
        s["collision_events_rate"] = vibration.window_collision_rate(d)[0]
        windows.add(trajectory.read_printed(d, "VIBRATE CONTACTS")["window"])
        if scene["floor"] != floor:
            raise trajectory.DataError(f"{d}: role {role} is a {floor} floor, the run's is "
                                       f"{scene['floor']}")
        rows.append((path, floor, s, scene, model, trajectory.read_run(d)))
    if len(windows) != 1:
        raise trajectory.DataError(f"the onset runs count collisions over different windows: "
                                   f"{sorted(windows)}")
    window = windows.pop()
    fig, axes = plt.subplots(1, 4, figsize=(21, 4.8), layout="constrained")
    data = {"fixed_omega": facts["omega"], "fixed_A_over_D": facts["A_over_D"],
            "contacts_window": window,
            "at_rest_T": AT_REST_T, "kT_cuts": list(KT_CUTS),
            "curves": {}, "engines": figio.engines([r[5] for r in rows])}
    for path in PATH_STYLES:
        for floor in FLOOR_COLOURS:
            pts = sorted((r for r in rows if r[0] == path and r[1] == floor),
                         key=lambda r: r[2]["Gamma"])
            if not pts:
                continue
            c = curve(pts)
            draw_curve(axes, c, path, floor, facts)
            data["curves"][f"{path}/{floor}"] = {
                **c, "at_rest": c["T"] < AT_REST_T,
                "onset": vibration.onset_bracket(c["Gamma"], c["T"] >= AT_REST_T),
                "onset_by_cut": {f"{cut:g}": vibration.onset_bracket(c["Gamma"], c["T"] >= cut)
                                 for cut in KT_CUTS}}
    label_axes(axes, window)
    fig.suptitle("Onset of fluidization along fixed omega and fixed A", fontsize=11)
    figio.save(fig, stem, data)


if __name__ == "__main__":
    figio.cli(main, "onset")

"""Figure `fig7` (paper fig 7): a bed fluidized by a vibrated floor, with
omega far above and far below the collision rate.

    python -m scripts.fig7 FIGURES/fig7 VIBRATE_RUN...

Each VIBRATE_RUN is a decks/vibrate.in run; runs with the same omega and A
form one regime (a row), one run per floor model. Each row shows the last
frame on the paper's stationary floor and on a moving one, the density and
temperature profiles (at t = 0 and averaged over the second half of the
run), and the bed height against time.
"""
from __future__ import annotations


import matplotlib.pyplot as plt
import numpy as np
from matplotlib.collections import EllipseCollection

from analysis import trajectory, vibration
from scripts import figio
from workflow.figures import Figure, Plan

FLOOR_COLOURS = {"stationary": "#1f77b4", "moving": "#d62728"}
# the paper's reported runs (fig 7 caption and text), for the JSON
PAPER = {3000.0: {"A_over_D": [0.1, 0.2], "T_initial": 1.403, "T_final": 4.4795,
                  "collision_rate": 332, "expansion": 0.15},
         22.0: {"A_over_D": [11.5], "T_initial": 3.10, "T_final": 7.327,
                "collision_rate": 279}}


# the paper's two regimes, with its e = 0.97, in a box tall enough for the
# 11.5 D stroke, each from the paper's initial temperature (its beds start
# hot; the stationary floor cannot set a bed at rest in motion)
# omega = 3000 at both amplitudes the paper gives (text: 0.1 D, caption:
# 0.2 D); collisions counted over the last 0.02 tau as the paper counts
# them, contacts that begin (analysis.vibration.collision_events_rate)
REGIMES = ({"A_D": 0.1, "omega": 3000, "t_run": 0.5, "kT_start": 1.4},
           {"A_D": 0.2, "omega": 3000, "t_run": 0.5, "kT_start": 1.4},
           {"A_D": 11.5, "omega": 22, "t_run": 2, "kT_start": 3.1})
FLOORS = ("stationary", "moving")
# the paper's box is its unit square, L = H = 1 (its stationary floor does
# not move); the moving floor's box is 2 L tall, room for its 11.5 D stroke
BOX = {"e": 0.97, "contacts_window": 0.02}
HEIGHT = {"stationary": 1, "moving": 2}
# the paper's omega = 3000 run "with hole size a = 5" (its text): on its
# stationary floor, a 5 D hole in the floor (disks that fall through leave
# the bed)
HOLE = 5
HOLED = "stationary, 5 D hole"


def plan(settings: dict) -> list[Plan]:
    return [Plan("vibrate", {**BOX, **regime, "floor": floor, "H": HEIGHT[floor]})
            for floor in FLOORS for regime in REGIMES] + \
        [Plan("vibrate", {**BOX, **regime, "floor": "stationary", "H": HEIGHT["stationary"],
                          "a": HOLE})
         for regime in REGIMES if regime["omega"] == 3000]


def floor_of(run) -> str:
    """The floor model, and whether it has the paper's hole."""
    record = trajectory.read_run(run[4])
    return HOLED if float(record["inputs"].get("a", 0) or 0) > 0 else run[3]["floor"]


FIGURE = Figure("fig7", "paper", plan,
                description="vibrated floor, omega >> and << the collision rate")


def draw(ax, pos, D, colour):
    ax.add_collection(EllipseCollection(
        np.full(len(pos), D), np.full(len(pos), D), np.zeros(len(pos)),
        offsets=pos, units="x", offset_transform=ax.transData,
        facecolors=colour, edgecolors="k", linewidths=0.2))


def main(stem: str, rundirs: list[str]) -> None:
    runs = [vibration.load(d) + (d,) for d in rundirs]
    regimes = sorted({(r[3]["omega"], r[3]["A_D"]) for r in runs}, reverse=True)
    fig, axes = plt.subplots(len(regimes), 5, figsize=(19, 4.3 * len(regimes)),
                             layout="constrained", squeeze=False,
                             gridspec_kw={"width_ratios": [1, 1, 1, 1, 1.4]})
    data = {"regimes": [], "engines": figio.engines([trajectory.read_run(r[4]) for r in runs])}
    for row, (omega, A_D) in zip(axes, regimes):
        mine = {floor_of(r): r for r in runs if (r[3]["omega"], r[3]["A_D"]) == (omega, A_D)}
        entry = {"omega": omega, "A_over_D": A_D, "paper": PAPER.get(omega), "floors": {}}
        ax_prof_n, ax_prof_T, ax_time = row[2], row[3], row[4]
        if HOLED in mine:   # its numbers and its bed height; no snapshot
            s, traj, model, scene, d = mine[HOLED]
            frames, frame_dt, n = vibration.read_contact_pairs(d)
            events = vibration.collision_events_rate(frames, frame_dt, n)
            row[4].plot(s["t"], s["bed_height"], color="#2ca02c", label=f"{HOLED}: bed height")
            entry["floors"][HOLED] = {
                "Gamma": s["Gamma"], "collision_rate": s["collision_rate_mean"],
                "collision_events_rate": events, "expansion": s["expansion"],
                "com_expansion": s["com_expansion"], "T_initial": s["T_initial"],
                "T_final": s["T_final"], "disks_out": s["disks_out"], "a_over_D": HOLE,
                "t": s["t"], "bed_height": s["bed_height"], "temperature": s["temperature"]}
        for k, floor in enumerate(("stationary", "moving")):
            if floor not in mine:
                row[k].set_visible(False)
                continue
            s, traj, model, scene, _ = mine[floor]
            D, L, H = model["D"], scene["L"], scene["H"]
            ax = row[k]
            draw(ax, traj.pos[-1], D, FLOOR_COLOURS[floor])
            yw = s["floor_y"][-1]
            ax.plot([0, 0, L, L, 0], [H, yw, yw, H, H], color="k", lw=1)
            ax.set_xlim(-0.02, L + 0.02)
            ax.set_ylim(-0.02, H + 0.02)
            ax.set_aspect("equal")
            ax.set_title(f"{floor} floor, t = {s['t'][-1]:.2f}\n"
                         + (f"expansion {100 * s['expansion']:.0f}%, "
                            if np.isfinite(s["expansion"]) else
                            f"no free surface, centre of mass +{100 * s['com_expansion']:.0f}%, ")
                         + f"kT {s['T_initial']:.2g} -> {s['T_final']:.2g}", fontsize=9)
            late = np.flatnonzero(s["t"] >= 0.5 * scene["t_run"])
            prof = vibration.profiles(traj, s["floor_y"], late, D, L, H)
            prof0 = vibration.profiles(traj, s["floor_y"], np.array([0]), D, L, H)
            c = FLOOR_COLOURS[floor]
            if k == 0:
                ax_prof_n.plot(prof0["density"], prof0["y"], color="0.5", lw=1, label="t = 0")
            ax_prof_n.plot(prof["density"], prof["y"], color=c, label=f"{floor}, late")
            ax_prof_T.plot(prof["temperature"], prof["y"], color=c, label=floor)
            ax_time.plot(s["t"], s["bed_height"], color=c, label=f"{floor}: bed height")
            ax_time.plot(s["t"], s["com_height"], color=c, ls=":", label=f"{floor}: centre of mass")
            frames, frame_dt, n = vibration.read_contact_pairs(mine[floor][4])
            events = vibration.collision_events_rate(frames, frame_dt, n)
            entry["floors"][floor] = {
                "Gamma": s["Gamma"], "omega_tau_c": s["omega_tau_c"],
                "collision_rate": s["collision_rate_mean"],
                "collision_events_rate": events,
                "omega_tau_c_events": scene["omega"] / events if events > 0 else float("inf"),
                "expansion": s["expansion"], "com_expansion": s["com_expansion"],
                "T_initial": s["T_initial"], "T_final": s["T_final"],
                "e": model["e"], "g": model["g"], "D": D, "L": L, "H": H,
                "t_run": scene["t_run"], "kn": model["kn"], "dt": model["dt"],
                "t": s["t"], "bed_height": s["bed_height"], "com_height": s["com_height"],
                "temperature": s["temperature"],
                "profile_y": prof["y"], "profile_density": prof["density"],
                "profile_temperature": prof["temperature"],
                "profile_density_t0": prof0["density"]}
        # the regime's headline numbers: the paper's (stationary) floor model
        headline = entry["floors"].get("stationary") or next(iter(entry["floors"].values()))
        entry.update({k: headline[k] for k in
                      ("Gamma", "omega_tau_c", "expansion", "T_initial", "T_final",
                       "collision_events_rate")})
        s0 = headline
        ax_prof_n.set_xlabel("n / n_c")
        ax_prof_n.set_ylabel("height above the floor [L]")
        ax_prof_n.legend(fontsize=7)
        ax_prof_T.set_xlabel("granular temperature kT")
        ax_prof_T.legend(fontsize=7)
        ax_time.set_xlabel("t [tau]")
        ax_time.set_ylabel("height above the floor [L]")
        ax_time.legend(fontsize=7, ncol=2)
        paper = PAPER.get(omega) or {}
        ax_time.set_title(f"omega = {omega:g}, A = {A_D:g} D: Gamma = {s0['Gamma']:.3g}\n"
                          f"collisions per disk per tau, stationary floor: "
                          f"{s0['collision_events_rate']:.0f}"
                          + (f" (paper {paper['collision_rate']:g})" if paper else ""),
                          fontsize=9)
        data["regimes"].append(entry)
    fig.suptitle("Vibrated floor (paper fig 7): omega = 3000 >> the collision rate at the "
                 "text's A = 0.1 D and the caption's 0.2 D; omega = 22 << it", fontsize=11)
    figio.save(fig, stem, data)


if __name__ == "__main__":
    figio.cli(main)

"""Figure `fig7` (paper fig 7): a bed fluidized by a vibrated floor, with
omega far above and far below the collision rate.

Roles (workflow/plans/fig7.py): `FLOOR/OMEGA/A/SEED` for each regime on
the paper's stationary floor and on a moving one, `holed/OMEGA/A/SEED` for
the stationary floor with the 5 D hole, one run per settled bed (SEED). A
floor's numbers are the mean over its beds with their standard error; its
pictures are of the first bed. Each row (regime) shows the last frame on
both floors, the density and temperature profiles (at t = 0 and averaged
over the second half of the run), and the bed height against time.
"""
from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from analysis import fidelity, paper, trajectory, vibration
from analysis.results import ensemble
from scripts import figio

FLOOR_COLOURS = {"stationary": "#1f77b4", "moving": "#d62728"}
HOLED = "stationary, 5 D hole"
# the numbers a floor's beds are averaged over
AVERAGED = ("collision_events_rate", "T_initial", "T_final", "expansion", "com_expansion",
            "collision_rate", "t_paper_count", "T_at_paper_count")


def load(runs: dict) -> dict:
    """{(omega, A_D): {floor label: [(summary, traj, model, scene, dir), ...
    one per bed]}}."""
    out = {}
    for role, d in runs.items():
        floor = role.split("/")[0]
        loaded = vibration.load(d) + (d,)
        scene = loaded[3]
        label = HOLED if floor == "holed" else scene["floor"]
        if floor != "holed" and floor != scene["floor"]:
            raise trajectory.DataError(f"{d}: role {role} is a {floor} floor, the run's is "
                                       f"{scene['floor']}")
        out.setdefault((scene["omega"], scene["A_D"]), {}).setdefault(label, []).append(loaded)
    return out


def averaged(members: list, count: int | None) -> dict:
    """A floor's numbers over its beds (analysis.results.ensemble), with
    each bed's temperature after the paper's `count` of collisions (at its
    own collision rate, analysis.vibration.at_collision_count): the paper
    quotes its final temperatures so, not as late means (nan where the
    regime is none of the paper's: count None)."""
    rows = []
    for s, traj, model, scene, d in members:
        rate, n_bed = vibration.window_collision_rate(d, traj, s["floor_y"], model["D"])
        t_count, T_count = (vibration.at_collision_count(s["t"], s["temperature"],
                                                         float(scene["omega"]), count,
                                                         n_bed, rate)
                            if count else (float("nan"), float("nan")))
        rows.append({**s, "collision_events_rate": rate,
                     "collision_rate": s["collision_rate_mean"],
                     "t_paper_count": t_count, "T_at_paper_count": T_count})
    return ensemble(rows, AVERAGED)


def holed_entry(ax_time, members: list, count: int | None) -> dict:
    """The holed floor's numbers (over its beds) and the first bed's height
    (no snapshot)."""
    s, traj, model, scene, d = members[0]
    ax_time.plot(s["t"], s["bed_height"], color="#2ca02c", label=f"{HOLED}: bed height")
    hole = float(trajectory.read_run(d)["inputs"]["a"])
    return {"Gamma": s["Gamma"], "disks_out": [m[0]["disks_out"] for m in members],
            "a_over_D": int(hole) if hole.is_integer() else hole,
            "t": s["t"], "bed_height": s["bed_height"], "temperature": s["temperature"],
            **averaged(members, count)}


def mean_text(mean: dict, key: str, scale: float = 1.0) -> str:
    """A floor's number over its beds: the mean, with +- its standard
    error (to two figures, the mean to as many decimals) where there are two
    beds or more."""
    value, sem = scale * mean[key], scale * mean[f"{key}_sem"]
    if not (np.isfinite(sem) and sem > 0):
        return f"{value:.3g}" if abs(value) < 1000 else f"{value:.0f}"
    decimals = int(max(0, 1 - np.floor(np.log10(sem))))
    return f"{value:.{decimals}f} +- {sem:.{decimals}f}"


def draw_floor(ax, loaded, floor: str, mean: dict) -> None:
    """The first bed's last frame, titled with the floor's numbers over its
    beds (mean: averaged)."""
    s, traj, model, scene, _ = loaded
    D, L, H = model["D"], scene["L"], scene["H"]
    figio.draw_disks(ax, traj.pos[-1], D, FLOOR_COLOURS[floor])
    yw = s["floor_y"][-1]
    ax.plot([0, 0, L, L, 0], [H, yw, yw, H, H], color="k", lw=1)
    ax.set_xlim(-0.02, L + 0.02)
    ax.set_ylim(-0.02, H + 0.02)
    ax.set_aspect("equal")
    n = mean["n_seeds"]
    surface = (f"expansion {mean_text(mean, 'expansion', 100)}%"
               if np.isfinite(mean["expansion"]) else
               f"no free surface, centre of mass +{mean_text(mean, 'com_expansion', 100)}%")
    ax.set_title(f"{floor} floor, t = {s['t'][-1]:.2f} "
                 + ("(one bed)" if n == 1 else f"(first of {n} beds);\nmeans over the beds: ")
                 + ("\n" if n == 1 else "")
                 + f"{surface},\nkT {mean['T_initial']:.2g} -> {mean_text(mean, 'T_final')}",
                 fontsize=8)


def floor_entry(row, k: int, members: list, floor: str, count: int | None) -> dict:
    """One floor of a regime: the first bed's snapshot, profiles and bed
    height drawn, its numbers (over the beds) returned."""
    loaded = members[0]
    s, traj, model, scene, d = loaded
    D, L, H = model["D"], scene["L"], scene["H"]
    mean = averaged(members, count)
    draw_floor(row[k], loaded, floor, mean)
    late = np.flatnonzero(s["t"] >= 0.5 * scene["t_run"])
    prof = vibration.profiles(traj, s["floor_y"], late, D, L, H)
    prof0 = vibration.profiles(traj, s["floor_y"], np.array([0]), D, L, H)
    c = FLOOR_COLOURS[floor]
    if k == 0:
        row[2].plot(prof0["density"], prof0["y"], color="0.5", lw=1, label="t = 0")
    row[2].plot(prof["density"], prof["y"], color=c, label=f"{floor}, late")
    row[3].plot(prof["temperature"], prof["y"], color=c, label=floor)
    row[4].plot(s["t"], s["bed_height"], color=c, label=f"{floor}: bed height")
    row[4].plot(s["t"], s["com_height"], color=c, ls=":", label=f"{floor}: centre of mass")
    events = mean["collision_events_rate"]
    if floor == "stationary" and np.isfinite(mean["T_at_paper_count"]):
        row[4].axvline(mean["t_paper_count"], color="k", ls="--", lw=0.8,
                       label=f"{count} collisions (stationary): kT "
                             f"{mean_text(mean, 'T_at_paper_count')}")
    return {"Gamma": s["Gamma"], "omega_tau_c": s["omega_tau_c"],
            "omega_tau_c_events": scene["omega"] / events if events > 0 else float("inf"),
            **mean, "e": model["e"], "e_t": model["e_t"], "g": model["g"],
            "D": D, "L": L, "H": H, "N": traj.n_atoms,
            "lid_gap_D": (gap := vibration.lid_gap(s["bed_height"], s["floor_y"], H, D)),
            "reaches_lid": vibration.reaches_lid(gap), "lid_reach_D": vibration.LID_REACH_D,
            "t_run": scene["t_run"], "kn": model.get("kn"), "dt": model["dt"],
            "t": s["t"], "bed_height": s["bed_height"], "com_height": s["com_height"],
            "temperature": s["temperature"],
            "profile_y": prof["y"], "profile_density": prof["density"],
            "profile_temperature": prof["temperature"],
            "profile_density_t0": prof0["density"]}


def label_row(row, omega: float, A_D: float, headline: dict) -> None:
    row[2].set_xlabel("n / n_c")
    row[2].set_ylabel("height above the floor [L]")
    row[2].legend(fontsize=7)
    row[3].set_xlabel("granular temperature kT")
    row[3].legend(fontsize=7)
    row[4].set_xlabel("t [tau]")
    row[4].set_ylabel("height above the floor [L]")
    # below the panel: inside, it hides the curves of one regime or another
    row[4].legend(fontsize=7, ncol=2, loc="upper center", bbox_to_anchor=(0.5, -0.16))
    ref = paper.VIBRATED.get(omega) or {}
    row[4].set_title(f"omega = {omega:g}, A = {A_D:g} D: Gamma = {headline['Gamma']:.3g}\n"
                     f"collisions per disk per tau, stationary floor: "
                     f"{mean_text(headline, 'collision_events_rate')} "
                     f"({headline['n_seeds']} beds)"
                     + (f" (paper {ref['collision_rate']:g})" if ref else ""), fontsize=9)


def regime_entry(row, omega: float, A_D: float, mine: dict) -> dict:
    count = fidelity.paper_collisions({"omega": omega, "A_D": A_D})
    entry = {"omega": omega, "A_over_D": A_D, "paper": paper.VIBRATED.get(omega),
             "paper_collisions": count, "floors": {}}
    if HOLED in mine:
        entry["floors"][HOLED] = holed_entry(row[4], mine[HOLED], count)
    for k, floor in enumerate(("stationary", "moving")):
        if floor not in mine:
            row[k].set_visible(False)
            continue
        entry["floors"][floor] = floor_entry(row, k, mine[floor], floor, count)
    # the regime's headline numbers: the paper's (stationary) floor model
    headline = entry["floors"].get("stationary") or next(iter(entry["floors"].values()))
    entry.update({k: headline[k] for k in
                  ("Gamma", "omega_tau_c", "expansion", "T_initial", "T_final",
                   "collision_events_rate")})
    label_row(row, omega, A_D, headline)
    return entry


def main(stem: str, runs: dict, facts: dict) -> None:
    by_regime = load(runs)
    regimes = sorted(by_regime, reverse=True)
    fig, axes = plt.subplots(len(regimes), 5, figsize=(19, 4.3 * len(regimes)),
                             layout="constrained", squeeze=False,
                             gridspec_kw={"width_ratios": [1, 1, 1, 1, 1.4]})
    data = {"regimes": [regime_entry(row, omega, A_D, by_regime[(omega, A_D)])
                        for row, (omega, A_D) in zip(axes, regimes)],
            "engines": figio.engines([trajectory.read_run(d) for d in runs.values()])}
    fig.suptitle("Vibrated floor (paper fig 7): omega = 3000 >> the collision rate at the "
                 "text's A = 0.1 D and the caption's 0.2 D; omega = 22 << it", fontsize=11)
    figio.save(fig, stem, data)


if __name__ == "__main__":
    figio.cli(main, "fig7")

"""Figure `onset`: the onset of fluidization, A omega^2 > g, reached two ways.

    python -m scripts.onset FIGURES/onset VIBRATE_RUN...

The runs (decks/vibrate.in) lie on two paths through Gamma = A omega^2 / g:
omega fixed at OMEGA with A rising, and A fixed at A_D (in D) with omega
rising (to omega above the collision rate); each on the moving and on the
paper's stationary floor, each 1 tau from the settled bed stirred to
kT = KT_START (the stationary floor cannot set a bed at rest in motion: it
kicks a disk only when its contact with the floor ends; and the moving
floor's bed cools back to rest within a few hundredths of tau below
Gamma = 1). Panels:
bed expansion, granular temperature and omega tau_c (omega over the
measured collision rate) against Gamma, and the centre of mass's rise
against the floor's top speed A omega.
"""
from __future__ import annotations


import matplotlib.pyplot as plt
import numpy as np

from analysis import trajectory, vibration
from scripts import figio
from workflow import schema
from workflow.figures import Figure, Plan

OMEGA = 50.0                 # the paper's omega for the onset
A_D_PATH = 0.1               # the paper's fig 7 amplitude, in D
GAMMA = (0.5, 1, 2, 4, 8)
GAMMA_HIGH = (32, 128)       # fixed A only: on to omega tau_c ~ 1
KT_START = 0.1
RUN = {"H": 1.5, "t_run": 1, "kT_start": KT_START}


def _number(settings: dict, name: str) -> float:
    return float(settings.get(name, schema.specs("vibrate")[name].default))


def plan(settings: dict) -> list[Plan]:
    """A (in D) and omega from Gamma with the runs' own D and g."""
    D, g = _number(settings, "D"), _number(settings, "g")
    out = []
    for floor in FLOOR_COLOURS:
        for G in GAMMA:
            out.append(Plan("vibrate", {**RUN, "floor": floor, "omega": OMEGA,
                                        "A_D": float(f"{G * g / (OMEGA**2 * D):.4g}")},
                            frozenset({"omega", "A_D"})))
        for G in GAMMA + GAMMA_HIGH:
            out.append(Plan("vibrate", {**RUN, "floor": floor, "A_D": A_D_PATH,
                                        "omega": float(f"{(G * g / (A_D_PATH * D)) ** 0.5:.4g}")},
                            frozenset({"omega", "A_D"})))
    return out


FIGURE = Figure("onset", "studies", plan,
                description="expansion and temperature against Gamma: fixed A vs fixed omega")

FLOOR_COLOURS = {"moving": "#d62728", "stationary": "#1f77b4"}
PATH_STYLES = {"fixed_omega": ("o", "-"), "fixed_A": ("s", "--")}
# below this kT the bed is at rest: z / tc then counts enduring contacts,
# not collisions, and omega tau_c is only a lower bound
AT_REST_T = 0.05


def main(stem: str, rundirs: list[str]) -> None:
    omega, A_D = OMEGA, A_D_PATH
    rows = []
    for d in rundirs:
        s, _, model, scene = vibration.load(d)
        if np.isclose(scene["omega"], omega):
            path = "fixed_omega"
        elif np.isclose(scene["A_D"], A_D):
            path = "fixed_A"
        else:
            raise trajectory.DataError(f"{d}: on neither path (omega {omega}, A {A_D} D)")
        rows.append((path, scene["floor"], s, scene, model, trajectory.read_run(d)))

    fig, (ax_x, ax_T, ax_w, ax_v) = plt.subplots(1, 4, figsize=(21, 4.8), layout="constrained")
    data = {"fixed_omega": omega, "fixed_A_over_D": A_D, "curves": {},
            "engines": figio.engines([r[5] for r in rows])}
    for path in PATH_STYLES:
        for floor in FLOOR_COLOURS:
            pts = sorted((r for r in rows if r[0] == path and r[1] == floor),
                         key=lambda r: r[2]["Gamma"])
            if not pts:
                continue
            gamma = np.array([p[2]["Gamma"] for p in pts])
            expansion = np.array([p[2]["expansion"] for p in pts])
            temp = np.array([p[2]["T_final"] for p in pts])
            wtc = np.array([p[2]["omega_tau_c"] for p in pts])
            marker, ls = PATH_STYLES[path]
            label = (f"{floor}, omega = {omega:g}" if path == "fixed_omega"
                     else f"{floor}, A = {A_D:g} D")
            kw = dict(color=FLOOR_COLOURS[floor], marker=marker, ls=ls, label=label)
            ax_x.plot(gamma, 100 * expansion, **kw)
            ax_T.plot(gamma, temp, **kw)
            moving = temp >= AT_REST_T
            ax_w.plot(gamma[moving], wtc[moving], **kw)
            # the floor's top speed in units of a fall through one diameter
            speed = np.array([p[3]["A"] * p[3]["omega"] for p in pts]) / np.sqrt(
                pts[0][4]["g"] * pts[0][4]["D"])
            com = np.array([p[2]["com_expansion"] for p in pts])
            ax_v.plot(speed, 100 * com, **kw)
            ax_w.plot(gamma[~moving], wtc[~moving], color=FLOOR_COLOURS[floor],
                      marker=marker, ls="none", mfc="none")
            data["curves"][f"{path}/{floor}"] = {
                "Gamma": gamma, "expansion": expansion, "T": temp, "omega_tau_c": wtc,
                "com_expansion": com, "floor_speed_over_sqrt_gD": speed,
                "collision_rate": [p[2]["collision_rate_mean"] for p in pts],
                "omega": [p[3]["omega"] for p in pts], "A_over_D": [p[3]["A_D"] for p in pts],
                "at_rest": temp < AT_REST_T,
                "t_run": [p[3]["t_run"] for p in pts], "e": pts[0][4]["e"],
                "g": pts[0][4]["g"], "H": pts[0][3]["H"]}
    ax_v.set_xlabel("floor top speed A omega / sqrt(g D)")
    ax_v.set_ylabel("centre-of-mass rise [%] (second half)")
    ax_v.set_title("against the floor's speed the two paths come close", fontsize=9)
    for ax in (ax_x, ax_T, ax_w):
        ax.set_xscale("log")
        ax.axvline(1.0, color="0.5", lw=0.8)
        ax.set_xlabel("Gamma = A omega^2 / g")
    ax_x.set_ylabel("bed expansion [%] (second half of the run)")
    ax_T.set_ylabel("granular temperature kT (second half)")
    ax_T.set_yscale("log")
    ax_w.set_ylabel("omega tau_c = omega / collision rate")
    ax_w.set_yscale("log")
    ax_w.axhline(1.0, color="k", lw=0.8, ls=":")
    ax_x.legend(fontsize=7)
    ax_x.set_title("De Gennes' criterion: Gamma = 1 (grey line)", fontsize=9)
    ax_w.set_title("omega tau_c = 1 (dotted): the paper's second criterion;\n"
                   f"open: bed at rest (kT < {AT_REST_T}), z/tc counts enduring contacts",
                   fontsize=9)
    fig.suptitle("Onset of fluidization along fixed omega and fixed A", fontsize=11)
    figio.save(fig, stem, data)


if __name__ == "__main__":
    figio.cli(main)

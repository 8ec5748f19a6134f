"""Figure `settle`: the square lattice settles into a triangular packing.

Roles (workflow/plans/settle.py): `settled`, decks/settle.in at the paper's
parameters; `elastic`, the same deck with e = 1, run as long. Panels: the
initial lattice, the settled bed and the elastic gas coloured by |psi6|;
density and order per layer; kinetic energy against time.
"""
from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.collections import EllipseCollection

from analysis import paper, settling, structure, trajectory
from analysis.trajectory import DataError
from scripts import figio


def draw_bed(ax, pos, D, L, colour, title):
    disks = EllipseCollection(np.full(len(pos), D), np.full(len(pos), D),
                              np.zeros(len(pos)), offsets=pos, units="x",
                              offset_transform=ax.transData, cmap="viridis",
                              edgecolors="none")
    disks.set_array(colour)
    disks.set_clim(0, 1)
    ax.add_collection(disks)
    ax.plot([0, 0, L, L, 0], [L, 0, 0, L, L], color="k", lw=1)
    ax.set_xlim(-0.02, L + 0.02)
    ax.set_ylim(-0.02, L + 0.02)
    ax.set_aspect("equal")
    ax.set_title(title, fontsize=9)
    return disks


def draw_beds(axes, run: dict, gas: dict, t_settle: float):
    """(a) the lattice at t = 0, (b) the settled bed, (c) the elastic gas,
    coloured by |psi6|."""
    ax_init, ax_bed, ax_gas = axes
    D, L = run["D"], run["L"]
    initial = run["traj"].pos[0]
    draw_bed(ax_init, initial, D, L, np.abs(structure.hexatic_order(initial, D)),
             f"(a) t = 0: {len(initial)} disks on a square lattice, kT = 1")
    disks = draw_bed(ax_bed, run["traj"].pos[-1], D, L, np.abs(run["final"]["psi6"]),
                     f"(b) e = {run['model']['e']:g}, settled at t = {t_settle:.2f}")
    gas_time = (gas["traj"].steps[-1] - gas["traj"].steps[0]) * gas["model"]["dt"]
    draw_bed(ax_gas, gas["traj"].pos[-1], D, L, np.abs(gas["final"]["psi6"]),
             f"(c) e = {gas['model']['e']:g} at t = {gas_time:.2f}: hot and expanded,\n"
             "crystalline only where the column compresses it")
    ax_gas.figure.colorbar(disks, ax=ax_gas, label="|psi6|", shrink=0.8)
    return gas_time


def draw_profiles(axes, run: dict, gas: dict, stats: tuple[dict, dict],
                  t_settle: float) -> None:
    """(d) density and (e) order per layer, (f) kinetic energy; `stats` the
    two beds' settling.statistics (their smooth density profiles)."""
    ax_den, ax_ord, ax_ke = axes
    L = run["L"]
    for case, stat, style, label in ((run, stats[0], "C0", f"e = {run['model']['e']:g}"),
                                     (gas, stats[1], "C3", f"e = {gas['model']['e']:g}")):
        lay = case["final"]["layers"]
        ax_den.plot(stat["density_profile_over_nc"], stat["density_profile_y_over_L"],
                    color=style, label=label)
        ax_den.step(lay.density, lay.y / L, where="mid", color=style, lw=0.6, alpha=0.5)
        ax_ord.plot(lay.crystalline, lay.y / L, marker=".", color=style,
                    label=f"{label}: crystalline fraction")
        ax_ord.plot(lay.order, lay.y / L, ls=":", color=style,
                    label=f"{label}: mean |psi6|")
        t, ke = case["energy"][:, 0], case["energy"][:, 1]
        ax_ke.semilogy(t, ke, color=style, label=label)
    ax_den.axvline(1.0, color="grey", lw=0.8)
    ax_den.set_xlabel("number density / n_c (kernel one D wide; faint: per layer band)")
    ax_den.set_ylabel("height y / L")
    ax_den.set_title(f"(d) density; bottom 5 layers, away from walls:\n"
                     f"{run['final']['bottom_density_over_nc']:.3f} n_c", fontsize=9)
    ax_den.legend(fontsize=8)
    ax_ord.axvline(structure.ORDERED_FRACTION, color="grey", ls="--", lw=0.8)
    ax_ord.set_xlabel("per layer")
    ax_ord.set_ylabel("height y / L")
    ax_ord.set_title(f"(e) order: {run['final']['ordered_layers']} vs "
                     f"{gas['final']['ordered_layers']} ordered layers (from the floor "
                     f"without a break:\n{run['final']['ordered_from_floor']} vs "
                     f"{gas['final']['ordered_from_floor']}); "
                     f"top at {run['final']['top_height_over_L']:.3f} L", fontsize=9)
    ax_ord.set_xlim(0, 1.02)
    ax_ord.legend(fontsize=7, loc="upper left")
    ke_limit = run["result"]["ke_limit"]
    ax_ke.axhline(ke_limit, color="grey", ls="--", lw=0.8)
    ax_ke.axvline(t_settle, color="C0", ls=":", lw=0.8)
    ax_ke.set_xlabel("t / tau")
    ax_ke.set_ylabel("kinetic energy per disk / kT")
    ax_ke.set_title(f"(f) energy; at rest below {ke_limit:.2g}\n"
                    f"= {run['scene']['ke_rest']:g} m g D", fontsize=9)
    ax_ke.legend(fontsize=8)


def load_bed(rundir) -> dict:
    """settling.load, or a DataError naming the run where its disks form
    no bed (too few of them to touch: a lattice side too small)."""
    try:
        return settling.load(rundir)
    except ValueError as err:
        side = int(float(trajectory.read_run(rundir)["inputs"]["side"]))
        raise DataError(f"{rundir}: {err}: a lattice side of {side} ({side * side} disks) "
                        "is too few disks for a bed; the figure needs a larger SIDE") from None


def main(stem: str, runs: dict, facts: dict) -> None:
    run, gas = load_bed(runs["settled"]), load_bed(runs["elastic"])
    if gas["model"]["e"] != 1.0:
        raise DataError(f"{runs['elastic']}: the elastic contrast must have e = 1, not "
                        f"{gas['model']['e']:g}")
    D = run["D"]
    t_settle = run["result"]["t"] if run["result"]["settled"] else float("nan")
    frame_times = (run["traj"].steps - run["traj"].steps[0]) * run["model"]["dt"]
    fig = plt.figure(figsize=(13, 9), layout="constrained")
    grid = fig.add_gridspec(2, 3)
    gas_time = draw_beds([fig.add_subplot(grid[0, k]) for k in range(3)], run, gas, t_settle)
    settled, elastic = settling.statistics(run), settling.statistics(gas)
    draw_profiles([fig.add_subplot(grid[1, k]) for k in range(3)], run, gas,
                  (settled, elastic), t_settle)
    fig.suptitle(f"Settling under gravity, g = {run['model']['g']:g}, D = {D:g} L "
                 f"(alpha = mgD/kT = {run['model']['g'] * D:g}); "
                 f"{run['record']['engine']}", fontsize=11)
    figio.save(fig, stem, {
        **{k: settled[k] for k in ("bottom_density_over_nc", "ordered_layers",
                                   "ordered_from_floor", "top_height_over_L")},
        "settle_time": t_settle,
        "engines": figio.engines([run["record"]]),
        "np": run["record"]["np"],
        "parameters": {**run["scene"], **run["model"]},
        "paper": paper.SETTLED,
        "hard_disk_phases": structure.HARD_DISK_PHASES,
        "order_criterion": {"coherence": structure.COHERENCE,
                            "min_abs_psi6": structure.MIN_PSI6,
                            "min_solid_bonds": structure.MIN_SOLID_BONDS,
                            "ordered_fraction": structure.ORDERED_FRACTION},
        "settled": settled,
        "elastic": elastic | {"e": gas["model"]["e"], "t_end": gas_time},
        "frame_times": frame_times,
    })


if __name__ == "__main__":
    figio.cli(main, "settle")

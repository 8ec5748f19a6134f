"""Figure `paper_table`: every number the paper reports, beside ours at
each disk diameter D of its range, 0.02-0.03 L.

The paper says "D ranged from 0.02 to 0.03" and never says which D a
figure used; everything else (N = 900, e, g = 40, kT = 1, the holes in D,
A in D, omega) it states, and is kept. So each of its figures is rebuilt at
each D of setting DIAMETERS with nothing else changed, SEEDS lattice seeds
each (roles `D/settle/SEED`, `D/hole/A/SEED`, `D/vibrate/REGIME/SEED`,
`D/drain`: workflow/plans/paper_table.py; the numbers: analysis.fidelity).
For each number: the paper's value, ours at each D with its error, the D
whose value lies nearest (`best_D`) and whether it agrees there within two
errors (`consistent_at_best_D`); per scene, the D where its numbers lie
nearest on average. Figure: ours / the paper's against D, one line per
number, and the table.
"""
from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from analysis import fidelity, paper, trajectory
from scripts import figio


def draw_groups(axes, table: list[dict], groups: dict, diameters: list[float]) -> None:
    by_name = {row["number"]: row for row in table}
    for ax, (scene, names) in zip(axes, paper.GROUPS.items()):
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


def draw_table(ax_t, table: list[dict], diameters: list[float]) -> None:
    cells = [[row["number"], f"{row['paper']:g}"]
             + [f"{row['ours'][f'{D:g}']['value']:.3g} +- {row['ours'][f'{D:g}']['error']:.2g}"
                for D in diameters] + [f"{row['best_D']:g}"] for row in table]
    ax_t.axis("off")
    cell_table = ax_t.table(cellText=cells, colLabels=["number", "paper"]
                            + [f"D = {D:g}" for D in diameters] + ["nearest D"],
                            loc="center", cellLoc="center")
    cell_table.auto_set_font_size(False)
    cell_table.set_fontsize(8)
    cell_table.scale(1.0, 1.35)


def main(stem: str, runs: dict, facts: dict) -> None:
    ours = fidelity.collect(list(runs.values()))
    diameters = sorted({D for v in ours.values() for D in v})
    table = fidelity.rows(ours, diameters)
    extra = {k: {f"{D:g}": v for D, v in ours[k].items()} for k in ours
             if k not in paper.NUMBERS}
    groups = fidelity.group_fits(table, diameters)
    fig = plt.figure(figsize=(18, 9), layout="constrained")
    left, right = fig.subfigures(1, 2, width_ratios=[1, 1.3])
    axes = left.subplots(2, 2, sharex=True).ravel()
    draw_groups(axes, table, groups, diameters)
    left.suptitle("Every number the paper reports, rebuilt at each D of its range\n"
                  "(nothing else changed; bars: the error of our value)", fontsize=10)
    draw_table(right.subplots(), table, diameters)
    figio.save(fig, stem, {
        "description": "the paper's numbers beside ours at each D; error: the larger of "
                       "the seed spread of the mean and the runs' own standard error",
        "rows": table, "groups": groups, "other_numbers": extra, "diameters": diameters,
        "holes": facts["holes"], "vibrated": facts["vibrated"], "regimes": facts["regimes"],
        "collisions_counted": paper.VIBRATED_COLLISIONS,
        "engines": figio.engines([trajectory.read_run(d) for d in dict.fromkeys(runs.values())]),
    })
    for row in table:
        vals = "  ".join(f"{D:g}: {row['ours'][f'{D:g}']['value']:.3g}+-"
                         f"{row['ours'][f'{D:g}']['error']:.2g}" for D in diameters)
        print(f"{row['number']:24s} paper {row['paper']:<8g} {vals}  nearest D {row['best_D']:g}")


if __name__ == "__main__":
    figio.cli(main, "paper_table")

"""Figure `paper_table`: every number the paper reports, beside ours at
each disk diameter D of its range, 0.02-0.03 L.

The paper says "D ranged from 0.02 to 0.03" and never says which D a
figure used; everything else (N = 900, e, g = 40, kT = 1, the holes in D,
A in D, omega) it states, and is kept. So each of its figures is rebuilt at
each D of setting DIAMETERS with nothing else changed, SEEDS lattice seeds
each, for each tangential model (roles `MODEL/D/settle/SEED`,
`MODEL/D/hole/A/SEED`, `MODEL/D/vibrate/REGIME/SEED`:
workflow/plans/paper_table.py; the numbers: analysis.fidelity).
For each number: the paper's value, ours at each D with its error, the D
whose value lies nearest (`best_D`) and whether it agrees there within two
errors (`consistent_at_best_D`); per scene, the D where its numbers lie
nearest on average. Figure: ours / the paper's against D, one line per
number, and the table.
"""
from __future__ import annotations

import matplotlib.pyplot as plt
import matplotlib.ticker as mticker
import numpy as np

from analysis import fidelity, paper, trajectory
from scripts import figio


def draw_groups(axes, tables: dict, groups: dict, diameters: list[float]) -> None:
    """Ours / the paper's against D, a panel per scene, a line per number,
    the paper's rule solid and the other models dashed."""
    styles = {"rule": "-", "frictionless": "--"}
    for ax, (scene, names) in zip(axes, paper.GROUPS.items()):
        for model, table in tables.items():
            by_name = {row["number"]: row for row in table}
            mine = [by_name[n] for n in names if n in by_name]
            for k, row in enumerate(mine):
                ratio = [row["ratio_to_paper"][f"{D:g}"] for D in diameters]
                err = [row["ours"][f"{D:g}"]["error"] / row["paper"] for D in diameters]
                ax.errorbar(np.array(diameters) + 0.0002 * (k - len(mine) / 2), ratio,
                            yerr=err, marker="o", ms=4, capsize=2, lw=1, color=f"C{k}",
                            ls=styles.get(model, ":"),
                            label=row["number"] if model == "rule" else None)
        ax.axhline(1.0, color="k", lw=1)
        # ratios: a factor of two above and below the paper's lie alike
        ax.set_yscale("log")
        ax.yaxis.set_major_formatter(mticker.FormatStrFormatter("%g"))
        ax.yaxis.set_minor_formatter(mticker.FormatStrFormatter("%g"))
        ax.set_xticks(diameters)
        ax.set_ylabel("ours / the paper's")
        best = {m: g[scene]["best_D"] for m, g in groups.items() if scene in g}
        ax.set_title(f"{scene}, fits best at\n" + ", ".join(f"D = {b:g} ({m})"
                                                            for m, b in best.items()),
                     fontsize=9)
        ax.legend(fontsize=7, loc="best")
    for ax in axes[2:]:
        ax.set_xlabel("disk diameter D [L] (the paper: 0.02 to 0.03)")


def draw_table(ax_t, table: list[dict], diameters: list[float]) -> None:
    cells = [[row["number"], f"{row['paper']:g}"]
             + [f"{row['ours'][f'{D:g}']['value']:.3g} +- {row['ours'][f'{D:g}']['error']:.2g}"
                for D in diameters]
             + [f"{row['best_D']:g}" + ("" if row["best_D_resolved"] else " (not resolved)")]
             for row in table]
    ax_t.axis("off")
    ax_t.set_title("the paper's rule", fontsize=10)
    cell_table = ax_t.table(cellText=cells, colLabels=["number", "paper"]
                            + [f"D = {D:g}" for D in diameters] + ["nearest D"],
                            loc="upper center", cellLoc="center")
    cell_table.auto_set_font_size(False)
    cell_table.set_fontsize(8)
    cell_table.scale(1.0, 1.35)


def by_model(runs: dict) -> dict:
    """{model: [run directories]}, by the roles' first part."""
    out = {}
    for role, d in runs.items():
        out.setdefault(role.split("/")[0], []).append(d)
    return out


def main(stem: str, runs: dict, facts: dict) -> None:
    tables, groups, extras = {}, {}, {}
    for model, dirs in by_model(runs).items():
        ours = fidelity.collect(dirs)
        diameters = sorted({D for v in ours.values() for D in v})
        tables[model] = fidelity.rows(ours, diameters)
        groups[model] = fidelity.group_fits(tables[model], diameters)
        extras[model] = {k: {f"{D:g}": v for D, v in ours[k].items()} for k in ours
                         if k not in paper.NUMBERS}
    fig = plt.figure(figsize=(20, 9), layout="constrained")
    left, right = fig.subfigures(1, 2, width_ratios=[1.2, 1.3])
    draw_groups(left.subplots(2, 2, sharex=True).ravel(), tables, groups, diameters)
    left.suptitle("Every number the paper reports, rebuilt at each D of its range\n"
                  "(nothing else changed; bars: the error of our value; solid: the "
                  "paper's rule, dashed: frictionless)", fontsize=10)
    draw_table(right.subplots(), tables.get("rule", next(iter(tables.values()))), diameters)
    figio.save(fig, stem, {
        "description": "the paper's numbers beside ours at each D, per tangential model; "
                       "error: the larger of the seed spread of the mean and the runs' own "
                       "standard error",
        "models": {m: {"rows": tables[m], "groups": groups[m], "other_numbers": extras[m]}
                   for m in tables},
        "diameters": diameters,
        "holes": facts["holes"], "vibrated": facts["vibrated"], "regimes": facts["regimes"],
        "collisions_counted": paper.VIBRATED_COLLISIONS,
        "engines": figio.engines([trajectory.read_run(d) for d in dict.fromkeys(runs.values())]),
    })
    for model, table in tables.items():
        for row in table:
            vals = "  ".join(f"{D:g}: {row['ours'][f'{D:g}']['value']:.3g}+-"
                             f"{row['ours'][f'{D:g}']['error']:.2g}" for D in diameters)
            print(f"{model:12s} {row['number']:24s} paper {row['paper']:<8g} {vals}  "
                  f"nearest D {row['best_D']:g}")


if __name__ == "__main__":
    figio.cli(main, "paper_table")

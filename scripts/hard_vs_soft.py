"""Figure `hard_vs_soft`: soft disks (LAMMPS, LIGGGHTS) against the paper's
own method, event-driven hard disks (edmd), on the same scenes.

    make hard-vs-soft

Roles (workflow/plans/hard_vs_soft.py): `scenes/ENGINE/rule/D/...` the
paper_table runs of the paper's rule (settled bed, fig 6's holes, fig 7's
regimes on the stationary floor) per lattice seed; `arches/ENGINE/rule/A/
SEED` fig 4's discharges; `tc/edmd/T_C/...` the hard disks at other t_c of
the TC model, and `tc/edmd/0/hole/3` the plain inelastic model (t_c = 0);
`gas/ENGINE/OVERLAP_TOL/ETA` the elastic gas (decks/gas.in; 0: hard).
Panels: (a) the equation of state Z(eta), Luding's and ours; (b) the soft
pressure deficit against overlap_tol; (c) the paper's numbers, soft /
hard - 1 with its 95% interval, per soft engine; (d) fig 4's jamming
probability per engine (95% Wilson); (e) the hard disks against t_c; (f)
the wall seconds of a run per scene and engine.
"""
from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from analysis import gas, hard_vs_soft, trajectory
from scripts import figio

COLOURS = {"lammps": "C0", "liggghts": "C1", "edmd": "k"}
TC_NUMBERS = ("ordered_layers", "bottom_density_over_nc", "top_height_over_L", "v_exit_10")


def group(runs: dict) -> dict:
    """{kind: {engine: [(rest of the role, run directory)]}}."""
    out: dict = {}
    for role, d in runs.items():
        kind, engine, rest = role.split("/", 2)
        out.setdefault(kind, {}).setdefault(engine, []).append((rest, d))
    return out


def eos_table(gas_runs: dict) -> dict:
    """{engine: {overlap_tol: [{eta, Z, Z_err, Z_luding, peak overlap}]}}."""
    out: dict = {}
    for engine, members in gas_runs.items():
        for rest, d in members:
            tol, _ = rest.split("/")
            row = gas.run_summary(d)
            out.setdefault(engine, {}).setdefault(tol, []).append(row)
    for engine in out:
        for tol in out[engine]:
            out[engine][tol].sort(key=lambda r: r["eta"])
    return out


def draw_eos(ax_z, ax_d, eos: dict, deficits: dict, hard: str) -> None:
    """(a) Z(eta) with Luding's EoS; (b) soft Z / hard Z - 1 against
    overlap_tol, a line per eta (hard_vs_soft.eos_deficits, in overlap_tol
    order)."""
    eta = np.linspace(0.05, 0.7, 200)
    ax_z.plot(eta, [gas.luding_Z(x) for x in eta], color="grey", lw=1,
              label="Luding (2001), hard disks")
    markers = {"0.01": "o", "0.003": "s", "0.001": "^"}
    for engine, by_tol in eos.items():
        for tol, rows in by_tol.items():
            x = [r["eta"] for r in rows]
            ax_z.errorbar(x, [r["Z"] for r in rows], yerr=[r["Z_err"] for r in rows],
                          ls="none", marker="*" if engine == hard else markers.get(tol, "d"),
                          ms=7 if engine == hard else 4, color=COLOURS.get(engine, "C3"),
                          label=f"{engine}" + ("" if engine == hard else f", overlap_tol {tol}"))
    ax_z.set_yscale("log")
    ax_z.set_xlabel("area fraction eta")
    ax_z.set_ylabel("Z = P A / (N kT)")
    ax_z.set_title("(a) equation of state, elastic disks", fontsize=9)
    ax_z.legend(fontsize=6.5)
    for engine, by_eta in deficits.items():
        for k, (eta_key, pts) in enumerate(sorted(by_eta.items())):
            ax_d.errorbar([p["overlap_tol"] for p in pts], [p["relative"] for p in pts],
                          yerr=[1.96 * p["error"] for p in pts], marker="o", capsize=2,
                          color=f"C{k}", ls="-" if engine == "lammps" else "--",
                          label=f"eta {eta_key}, {engine}")
    ax_d.axhline(0, color="k", lw=1)
    ax_d.set_xscale("log")
    ax_d.set_xlabel("overlap_tol (the spring's overlap at its fastest impact, in D)")
    ax_d.set_ylabel("Z soft / Z hard - 1 (95%)")
    ax_d.set_title("(b) the pressure error of quasi-hard disks", fontsize=9)
    ax_d.legend(fontsize=6, ncol=2)


def draw_forest(ax, comparisons: dict) -> None:
    """(c) soft / hard - 1 of each paper number, 95% Welch interval."""
    names = sorted({k for c in comparisons.values() for k in c})
    y = {n: k for k, n in enumerate(names)}
    for j, (engine, comp) in enumerate(comparisons.items()):
        for row in hard_vs_soft.relative_rows(comp):
            lo, hi = row["interval"]
            yy = y[row["number"]] + (j - 0.5) * 0.3
            ax.errorbar(row["relative"], yy, xerr=[[row["relative"] - lo], [hi - row["relative"]]],
                        marker="o", mfc=COLOURS[engine] if row["resolved"] else "white",
                        color=COLOURS[engine], capsize=2, ls="none",
                        label=engine if row["number"] == names[0] else None)
    ax.axvline(0, color="k", lw=1)
    ax.set_yticks(range(len(names)), names, fontsize=6.5)
    ax.set_xlabel("soft / hard - 1 (95% Welch; filled: resolved)")
    ax.set_title("(c) the paper's numbers: soft against hard", fontsize=9)
    ax.legend(fontsize=7)


def draw_jams(ax, jams: dict) -> None:
    """(d) fig 4's jamming probability per engine and hole (95% Wilson)."""
    for j, (engine, table) in enumerate(jams.items()):
        for row in table.values():
            p, (lo, hi) = row["jam_probability"], row["interval_95"]
            ax.errorbar(row["a_over_D"] + (j - 1) * 0.15, p, yerr=[[p - lo], [hi - p]],
                        marker="o", capsize=3, color=COLOURS[engine], ls="none",
                        label=engine if row is next(iter(table.values())) else None)
            ax.annotate(f"{row['jammed']}/{row['n_seeds']}", (row["a_over_D"] + (j - 1) * 0.15, p),
                        textcoords="offset points", xytext=(4, 4), fontsize=7)
    n_stop = sorted({row["n_stop"] for table in jams.values() for row in table.values()})
    ax.set_ylim(-0.03, 1.03)
    ax.set_xlabel("hole width a / D")
    ax.set_ylabel(f"P(jam before {' or '.join(map(str, n_stop))} disks are out)")
    ax.set_title("(d) fig 4: does the paper's rule jam? (95% Wilson)", fontsize=9)
    ax.legend(fontsize=7)


def draw_tc(ax, tc: dict, soft: dict, t_c_default: float) -> None:
    """(e) the hard disks' numbers against t_c, relative to their value at
    the default t_c; the soft engines' values as lines at the right."""
    for k, (key, series) in enumerate(tc.items()):
        ref = series[f"{t_c_default:g}"]["mean"]
        x = sorted(float(t) for t in series)
        m = [series[f"{t:g}"]["mean"] / ref - 1 for t in x]
        lo = [series[f"{t:g}"]["interval"][0] / ref - 1 for t in x]
        hi = [series[f"{t:g}"]["interval"][1] / ref - 1 for t in x]
        ax.errorbar(x, m, yerr=[np.subtract(m, lo), np.subtract(hi, m)], marker="o",
                    capsize=2, color=f"C{k}", label=key)
        for engine, comp in soft.items():
            if key in comp:
                ax.axhline(comp[key]["soft"]["mean"] / ref - 1, color=f"C{k}", lw=0.8,
                           ls="--" if engine == "lammps" else ":")
    ax.axvline(t_c_default, color="grey", lw=0.8)
    ax.set_xscale("log")
    ax.set_xlabel("t_c of the TC model [tau] (grey: the default)")
    ax.set_ylabel("hard value / at the default t_c - 1 (95%)")
    ax.set_title("(e) the hard disks against t_c; lines: soft (dashed LAMMPS, dotted "
                 "LIGGGHTS)", fontsize=8)
    ax.legend(fontsize=6.5)


def scene_kinds(members: list) -> dict:
    """{scene kind (settle, hole, vibrate): [run directories]} of one
    engine's scene runs."""
    by_kind: dict = {}
    for rest, d in members:
        by_kind.setdefault(rest.split("/")[2], []).append(d)
    return by_kind


def costs(groups: dict) -> dict:
    """{scene kind: {engine: mean_interval of the runs' wall seconds}} of the
    paper's scenes (one core each)."""
    out: dict = {}
    for engine, members in groups.get("scenes", {}).items():
        for kind, walls in hard_vs_soft.wall_seconds(scene_kinds(members)).items():
            out.setdefault(kind, {})[engine] = walls
    return out


def draw_costs(ax, cost: dict) -> None:
    """(f) the wall time of a run per scene and engine (one core)."""
    kinds = sorted(cost)
    engines = sorted({e for c in cost.values() for e in c})
    width = 0.8 / max(len(engines), 1)
    for j, engine in enumerate(engines):
        x = np.arange(len(kinds)) + (j - (len(engines) - 1) / 2) * width
        m = [cost[k].get(engine, {}).get("mean", np.nan) for k in kinds]
        ax.bar(x, m, width, color=COLOURS.get(engine, "C3"), label=engine)
    ax.set_xticks(range(len(kinds)), [f"{k} run" for k in kinds])
    ax.set_yscale("log")
    ax.set_ylabel("wall seconds per run, one core (mean over its runs)")
    ax.set_title("(f) the cost of a run of each scene", fontsize=9)
    ax.legend(fontsize=7)


def main(stem: str, runs: dict, facts: dict) -> None:
    hard = facts["hard_engine"]
    groups = group(runs)
    scenes = {e: hard_vs_soft.numbers_over_seeds([d for _, d in m])
              for e, m in groups.get("scenes", {}).items()}
    comparisons = {e: hard_vs_soft.compare(scenes[e], scenes[hard])
                   for e in scenes if e != hard and hard in scenes}
    jams = {e: hard_vs_soft.jam_counts([d for _, d in m])
            for e, m in groups.get("arches", {}).items()}
    jam_diff = {e: hard_vs_soft.jam_difference(jams[e], jams[hard])
                for e in jams if e != hard and hard in jams}
    tc_members = groups.get("tc", {}).get(hard, [])
    by_tc = {facts["t_c_default"]: [d for r, d in groups.get("scenes", {}).get(hard, [])
                                    if "/settle/" in f"/{r}" or "/hole/10/" in f"/{r}"]}
    for rest, d in tc_members:
        t_c = float(rest.split("/")[0])
        if t_c > 0:
            by_tc.setdefault(t_c, []).append(d)
    tc = hard_vs_soft.tc_series(by_tc, TC_NUMBERS)
    collapse = [hard_vs_soft.collapse(d) for rest, d in tc_members if rest.startswith("0/")]
    eos = eos_table(groups.get("gas", {}))

    fig, axes = plt.subplots(2, 3, figsize=(18, 10), layout="constrained")
    deficits = hard_vs_soft.eos_deficits(eos, hard)
    draw_eos(axes[0, 0], axes[0, 1], eos, deficits, hard)
    draw_forest(axes[0, 2], comparisons)
    draw_jams(axes[1, 0], jams)
    draw_tc(axes[1, 1], tc, comparisons, facts["t_c_default"])
    cost = costs(groups)
    draw_costs(axes[1, 2], cost)
    fig.suptitle("Soft disks against event-driven hard disks, the paper's rule, "
                 f"D = {facts['D']:g} L ((c), (e): "
                 f"{len(next(iter(scenes.values()))['ordered_layers'])} lattice seeds per "
                 "engine; (a), (b): one run a point; (d): the beds each point counts)",
                 fontsize=11)
    # the engines' versions from every finished run (a recorded collapse too)
    records = [trajectory.read_json(d / "done.json") for d in dict.fromkeys(runs.values())]
    figio.save(fig, stem, {
        "description": "soft (LAMMPS, LIGGGHTS at the decks' settings) against event-driven "
                       "hard disks (edmd) on the same inputs; differences soft - hard with "
                       "95% Welch intervals over the lattice seeds",
        "D": facts["D"], "scenes": comparisons, "numbers": scenes,
        "not_compared": list(hard_vs_soft.INPUT_DRAWS),
        "hard_collision_counts": hard_vs_soft.hard_collision_counts(scenes.get(hard, {})),
        "arches": {"jams": jams, "soft_minus_hard": jam_diff, "interval": "95% Wilson; "
                   "differences: Newcombe's hybrid score interval"},
        "tc": {"series": tc, "t_c_default": facts["t_c_default"], "collapse_at_t_c_0": collapse,
               "moves": hard_vs_soft.tc_moves(by_tc, TC_NUMBERS, facts["t_c_default"])},
        "eos": {"table": eos, "soft_over_hard_minus_1": deficits},
        "wall_seconds_per_run": cost,
        "contact_settings": {e: hard_vs_soft.contact_settings(scene_kinds(m))
                             for e, m in groups.get("scenes", {}).items() if e != hard},
        "engines": figio.engines(records)})


if __name__ == "__main__":
    figio.cli(main, "hard_vs_soft")

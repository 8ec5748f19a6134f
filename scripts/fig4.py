"""Figure `fig4` (paper fig 4): does an arch block a small hole?

    make fig4

Roles (workflow/plans/fig4.py): `rule/A/SEED`, decks/hopper.in discharges
of the paper's disks (its collision rule, no spin) through holes of A D,
each ended jammed or once n_stop disks were out; `arch`, the discharge with
Coulomb friction at 3 D, run until the flow stopped. Panels: (a) the
jamming probability of the paper's rule per hole with its 95% Wilson
interval; (b) around the 3 D hole, the last frame of a discharge of the
paper's rule (one that jammed, if any did); (c) the frictional bed's last
frame around the hole with the arch analysis.arches finds in its contact
network highlighted: the variant it is, not the paper's model.
"""
from __future__ import annotations

from collections import defaultdict

import matplotlib.pyplot as plt
import numpy as np

from analysis import arches, clogging, contact, hopper
from scripts import figio

Z95 = 1.96


def arch_of(run) -> tuple:
    """(disks in play, their ids, the arch or None) of a run's last frame."""
    D = run.model["D"]
    play = run.traj.types[-1] == 1
    pos, radius = run.traj.pos[-1][play], run.traj.radius[-1][play]
    arch = arches.find_arch(pos, radius, D, run.scene["hole_lo"], run.scene["hole_hi"])
    return pos, run.traj.ids[play], arch


def draw_hole(ax, run, pos, arch, title: str) -> None:
    D, L = run.model["D"], run.scene["L"]
    lo, hi = run.scene["hole_lo"], run.scene["hole_hi"]
    colours = np.full(len(pos), "#c8c8c8", dtype=object)
    if arch is not None:
        colours[arch.members] = "#d62728"
    figio.draw_disks(ax, pos, D, list(colours), edge=0.3)
    ax.plot([lo, 0, 0, L, L, hi], [0, 0, L, L, 0, 0], color="k", lw=1.5)
    ax.set_aspect("equal")
    ax.set_xlim(0.5 * L - 6 * D, 0.5 * L + 6 * D)
    ax.set_ylim(-1.5 * D, 7 * D)
    ax.set_title(title, fontsize=9)


def rule_table(runs: dict) -> tuple[dict, dict]:
    """Per hole: jams of the paper's rule (95% Wilson interval), disks out;
    and one loaded run per hole to draw (a jammed one if any)."""
    by_hole, shown = defaultdict(list), {}
    for role, d in runs.items():
        if role.startswith("rule/"):
            run = hopper.load(d)
            by_hole[run.a].append(run)
    for a, members in by_hole.items():
        shown[a] = next((r for r in members if int(r.result["ended"]) == hopper.JAMMED),
                        members[0])
    return clogging.hole_jams(by_hole, Z95), shown


def draw_probability(ax, table: dict) -> None:
    a = np.array([row["a_over_D"] for row in table.values()])
    p = np.array([row["jam_probability"] for row in table.values()])
    lo = np.array([row["interval_95"][0] for row in table.values()])
    hi = np.array([row["interval_95"][1] for row in table.values()])
    ax.errorbar(a, p, yerr=[p - lo, hi - p], marker="o", capsize=4, color="#1f77b4",
                ls="none")
    for row in table.values():
        ax.annotate(f"{row['jammed']} of {row['n_seeds']}", (row["a_over_D"],
                    row["jam_probability"]), textcoords="offset points", xytext=(8, 4),
                    fontsize=8)
    ax.set_xlim(a.min() - 1, a.max() + 1)
    ax.set_ylim(-0.03, 1.03)
    ax.set_xlabel("hole width a / D")
    ax.set_ylabel(f"P(jam before {next(iter(table.values()))['n_stop']} disks are out)")
    ax.set_title("(a) the paper's rule: jamming probability (95% Wilson)", fontsize=9)


def main(stem: str, runs: dict, facts: dict) -> None:
    table, shown = rule_table(runs)
    arch_run = hopper.load(runs["arch"])
    pos, ids, arch = arch_of(arch_run)
    fig, (ax_p, ax_rule, ax_arch) = plt.subplots(1, 3, figsize=(16, 5.2),
                                                 layout="constrained")
    draw_probability(ax_p, table)
    small = shown[min(shown)]
    rule_pos, _, rule_arch = arch_of(small)
    rule_jammed = int(small.result["ended"]) == hopper.JAMMED
    draw_hole(ax_rule, small, rule_pos, rule_arch,
              f"(b) the paper's rule at {small.a:g} D, t = {small.t[-1]:.2f}: "
              f"{len(small.exits)} out, " + ("jammed" if rule_jammed else "still flowing"))
    jammed = int(arch_run.result["ended"]) == hopper.JAMMED
    draw_hole(ax_arch, arch_run, pos, arch,
              f"(c) variant, {contact.model_name(arch_run.model)}: {len(arch_run.exits)} out, "
              + ("jammed, the arch in red" if jammed and arch else
                 "jammed, no arch found" if jammed else "not jammed"))
    never = all(row["jammed"] == 0 for row in table.values())
    n_runs = "/".join(sorted({str(row["n_seeds"]) for row in table.values()}))
    fig.suptitle("Arches above a small hole (paper fig 4), e = "
                 f"{small.model['e']:g}: "
                 + (f"the paper's rule jammed in none of its {n_runs} runs per hole; "
                    "the arch shown is the Coulomb-friction variant's"
                    if never else "the paper's rule jams too"), fontsize=11)
    figio.save(fig, stem, {
        "rule": {"holes": table, "model": contact.model_name(small.model),
                 "never_jammed": never, "interval": "95% Wilson score interval"},
        "arch": {"a_over_D": arch_run.a, "model": contact.model_name(arch_run.model),
                 "mu": arch_run.model["mu"], "mu_wall": arch_run.model["mu_wall"],
                 "jammed": jammed, "disks_out": len(arch_run.exits),
                 "t_end": float(arch_run.t[-1]),
                 "arch_ids": ids[arch.members].tolist() if arch else [],
                 "arch_size": arch.size if arch else 0,
                 "arch_span_over_D": arch.span_over_D if arch else None,
                 "arch_height_over_D": arch.height_over_D if arch else None},
        "engines": figio.engines([arch_run.record, small.record]),
        "parameters": small.model,
    })


if __name__ == "__main__":
    figio.cli(main, "fig4")

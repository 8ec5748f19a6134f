"""Figure `clogging`: how often a hole jams, and the avalanches between jams.

Roles (workflow/plans/clogging.py): `member/MU/A/SEED`, decks/hopper.in
runs without taps, an ensemble per hole width and friction (a run counts as
jammed if its flow stopped before n_stop disks were out), and
`tapped/SEED`, runs tapped after each jam (n_stirs > 0), whose avalanche
sizes (disks out between two jams) are pooled.
"""
from __future__ import annotations

from collections import defaultdict

import matplotlib.pyplot as plt
import numpy as np

from analysis import clogging, trajectory
from scripts import figio

COLOURS = {0.0: "#1f77b4", 0.5: "#d62728"}


def ensembles_of(members: list) -> tuple[dict, int, list]:
    """({(mu, a): [Outcome]}, the members' common n_stop, their records)."""
    limits = {int(trajectory.read_run(d)["inputs"]["n_stop"]) for d in members}
    if len(limits) > 1:
        raise trajectory.DataError(f"the ensemble members end at different n_stop: {limits}")
    ensembles = defaultdict(list)
    for d in members:
        a = trajectory.read_printed(d, "HOPPER PARAMETERS")["a"]
        mu = trajectory.read_printed(d, "CONTACT MODEL")["mu"]
        ensembles[(mu, a)].append(clogging.read_outcome(d))
    return ensembles, (limits.pop() if limits else 0), [trajectory.read_run(d) for d in members]


def draw_jams(ax_p, data: dict) -> None:
    for mu, p, interval in zip(data["mu"], data["jam_probability"],
                               data["jam_probability_interval"]):
        lo, hi = interval[:, 0], interval[:, 1]
        ax_p.errorbar(data["a_over_D"], p, yerr=[p - lo, hi - p], marker="o", capsize=3,
                      color=COLOURS.get(mu), label=f"mu = {mu:g}")
    ax_p.set_xlabel("hole width a / D")
    ax_p.set_ylabel(f"P(jam before {data['n_limit']} disks are out)")
    ax_p.set_ylim(-0.03, 1.03)
    ax_p.legend()
    ax_p.set_title(f"{min(min(data['n_seeds']))} or more runs per point "
                   "(68% Wilson intervals)", fontsize=9)


def draw_avalanches(ax_s, data: dict) -> None:
    sizes = data["avalanche_sizes"]
    if len(sizes) >= 2:
        mean, err = data["mean_avalanche"], data["mean_avalanche_err"]
        s, P = clogging.survival(sizes)
        ax_s.semilogy(s, P, "o", color="k", label=f"{len(sizes)} avalanches")
        grid = np.linspace(0, s.max(), 100)
        ax_s.semilogy(grid, np.exp(-grid / mean), color="0.4",
                      label=f"exponential, mean {mean:.1f} +- {err:.1f}")
        ax_s.legend()
        ax_s.set_title(f"tapped after each jam: a = {data['stir_a_over_D']:g} D, "
                       f"mu = {data['stir_mu']:g}", fontsize=9)
    ax_s.set_xlabel("avalanche size s [disks]")
    ax_s.set_ylabel("P(size >= s)")


def main(stem: str, runs: dict, facts: dict) -> None:
    members = [d for role, d in runs.items() if role.startswith("member/")]
    tapped = [d for role, d in runs.items() if role.startswith("tapped/")]
    ensembles, n_limit, records = ensembles_of(members)
    data = clogging.jam_table(ensembles, n_limit)
    data.update(clogging.avalanche_table([clogging.read_outcome(d) for d in tapped]))
    records += [trajectory.read_run(d) for d in tapped]
    if tapped:
        data.update({"stir_a_over_D": trajectory.read_printed(tapped[0],
                                                              "HOPPER PARAMETERS")["a"],
                     "stir_mu": trajectory.read_printed(tapped[0], "CONTACT MODEL")["mu"]})
    fig, (ax_p, ax_s) = plt.subplots(1, 2, figsize=(12, 4.8), layout="constrained")
    draw_jams(ax_p, data)
    draw_avalanches(ax_s, data)
    data["engines"] = figio.engines(records)
    fig.suptitle("Clogging of the hole: jamming probability and avalanches", fontsize=11)
    figio.save(fig, stem, data)


if __name__ == "__main__":
    figio.cli(main, "clogging")

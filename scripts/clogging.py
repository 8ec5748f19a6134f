"""Figure `clogging`: how often a hole jams, and the avalanches between jams.

Roles (workflow/plans/clogging.py): `member/MODEL/A/SEED`, decks/hopper.in
runs without taps, an ensemble per hole width and tangential model (the
paper's rule, frictionless disks, Coulomb friction; a run counts as jammed
if its flow stopped before n_stop disks were out: the count depends on that
cut-off, since a hole has no sharp clogging transition, Thomas and Durian,
PRL 114, 178001, 2015), with the jamming probability's 95% Wilson interval;
and `tapped/SEED`, runs tapped after each jam (n_stirs > 0), whose
avalanches (disks out between two jams) are pooled: those after a tap
apart from the first, from the hole's opening, and from the unfinished
last stretch of a run that ends flowing.
"""
from __future__ import annotations

from collections import defaultdict

import matplotlib.pyplot as plt
import numpy as np

from analysis import clogging, contact, trajectory
from scripts import figio

COLOURS = {"rule": "#1f77b4", "frictionless": "#2ca02c", "coulomb": "#d62728"}
Z95 = 1.96      # the intervals: 95% Wilson


def ensembles_of(members: dict) -> tuple[dict, int, list, dict]:
    """({(model, a): [Outcome]}, the members' common n_stop, their records,
    {model: the model in words}) of the member roles."""
    limits = {int(trajectory.read_run(d)["inputs"]["n_stop"]) for d in members.values()}
    if len(limits) > 1:
        raise trajectory.DataError(f"the ensemble members end at different n_stop: {limits}")
    ensembles, names = defaultdict(list), {}
    for role, d in members.items():
        model = role.split("/")[1]
        a = trajectory.read_printed(d, "HOPPER PARAMETERS")["a"]
        names[model] = contact.model_name(contact.read_contact_model(d))
        ensembles[(model, a)].append(clogging.read_outcome(d))
    return (ensembles, (limits.pop() if limits else 0),
            [trajectory.read_run(d) for d in members.values()], names)


def draw_jams(ax_p, data: dict) -> None:
    for k, (model, p, interval) in enumerate(zip(data["models"], data["jam_probability"],
                                                 data["jam_probability_interval"])):
        lo, hi = interval[:, 0], interval[:, 1]
        shift = 0.06 * (k - 1)       # side by side, not on top of each other
        ax_p.errorbar(np.array(data["a_over_D"]) + shift, p, yerr=[p - lo, hi - p],
                      marker="o", capsize=3, color=COLOURS.get(model),
                      label=data["model_names"][model])
    ax_p.set_xlabel("hole width a / D")
    ax_p.set_ylabel(f"P(jam before {data['n_limit']} disks are out)")
    ax_p.set_ylim(-0.03, 1.03)
    ax_p.legend()
    counts = sorted({n for per_model in data["n_seeds"] for n in per_model})
    runs = (f"{counts[0]} runs per point" if len(counts) == 1
            else f"{counts[0]}-{counts[-1]} runs per point")
    ax_p.set_title(f"{runs} (95% Wilson intervals)", fontsize=9)


def draw_avalanches(ax_s, data: dict) -> None:
    sizes, first = data["avalanche_sizes"], data["first_avalanche_sizes"]
    if len(sizes) >= 2:
        mean, err = data["mean_avalanche"], data["mean_avalanche_err"]
        s, P = clogging.survival(sizes)
        ax_s.semilogy(s, P, "o", color="k", label=f"{len(sizes)} avalanches after a tap")
        grid = np.arange(0, s.max() + 1)
        ax_s.semilogy(grid, clogging.geometric_survival(grid, mean), color="0.4",
                      label=f"geometric law of their mean {mean:.1f} +- {err:.1f};\n"
                            f"Kolmogorov-Smirnov p = {data['ks_p']:.2g} (bootstrap)")
    if len(first) >= 2:
        s, P = clogging.survival(first)
        ax_s.semilogy(s, P, "s", mfc="none", color="tab:purple",
                      label=f"{len(first)} first avalanches (from the opening)")
    ax_s.legend(fontsize=8)
    ax_s.set_title(f"tapped after each jam: a = {data['stir_a_over_D']:g} D, "
                   f"mu = {data['stir_mu']:g}, {len(data['stir_runs'])} runs", fontsize=9)
    ax_s.set_xlabel("avalanche size s [disks]")
    ax_s.set_ylabel("P(size >= s)")


def draw_order(ax_o, data: dict) -> None:
    """Each run's stretches in their order: the first avalanche, those after
    each tap, and the unfinished last stretch (a lower bound, triangle)."""
    for k, run in enumerate(data["stir_runs"]):
        shift = 0.3 * (k / max(len(data["stir_runs"]) - 1, 1) - 0.5)
        done = ([run["first_avalanche"]] if run["first_avalanche"] is not None else []) \
            + run["avalanches_after_taps"]
        order = np.arange(1, len(done) + 1) + shift
        ax_o.plot(order, done, "o-", color="0.5", ms=4, lw=0.6)
        if run["unfinished_stretch"] is not None:
            ax_o.plot(len(done) + 1 + shift, run["unfinished_stretch"], "^", color="tab:red",
                      ms=6)
    ax_o.plot([], [], "o-", color="0.5", ms=4, lw=0.6, label="avalanche (ended by a jam)")
    ax_o.plot([], [], "^", color="tab:red", ms=6,
              label="unfinished: the run ended flowing (at least)")
    flowing = sum(not run["jammed_at_end"] for run in data["stir_runs"])
    if "hazard_p" in data:
        ax_o.set_title(f"{flowing} of {len(data['stir_runs'])} runs end flowing; one chance of "
                       "a jam per disk after the first jam:\nMonte Carlo p = "
                       f"{data['hazard_p']:.2g} ({data['hazard_draws']} draws)", fontsize=9)
    ax_o.set_xlabel("place in the run (1: from the opening; k: after tap k - 1)")
    ax_o.set_ylabel("disks out [disks]")
    ax_o.legend(fontsize=8)


def main(stem: str, runs: dict, facts: dict) -> None:
    members = {role: d for role, d in runs.items() if role.startswith("member/")}
    tapped = [d for role, d in runs.items() if role.startswith("tapped/")]
    ensembles, n_limit, records, names = ensembles_of(members)
    data = clogging.jam_table(ensembles, n_limit, Z95)
    data["model_names"] = names
    data["interval"] = "95% Wilson score interval of the jamming probability"
    data.update(clogging.avalanche_table([clogging.read_outcome(d) for d in tapped]))
    records += [trajectory.read_run(d) for d in tapped]
    if tapped:
        data.update({"stir_a_over_D": trajectory.read_printed(tapped[0],
                                                              "HOPPER PARAMETERS")["a"],
                     "stir_mu": trajectory.read_printed(tapped[0], "CONTACT MODEL")["mu"]})
    fig, (ax_p, ax_s, ax_o) = plt.subplots(1, 3, figsize=(17, 4.8), layout="constrained")
    draw_jams(ax_p, data)
    if tapped:
        draw_avalanches(ax_s, data)
        draw_order(ax_o, data)
    data["engines"] = figio.engines(records)
    fig.suptitle("Clogging of the hole: jamming probability and avalanches", fontsize=11)
    figio.save(fig, stem, data)


if __name__ == "__main__":
    figio.cli(main, "clogging")

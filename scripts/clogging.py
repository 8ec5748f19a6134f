"""Figure `clogging`: how often a hole jams, and the avalanches between jams.

    python -m scripts.clogging FIGURES/clogging RUN...

The runs are decks/hopper.in runs. Those without taps (n_stirs 0) form an
ensemble per hole width and friction; a run counts as jammed if its flow
stopped before n_stop disks were out. Those tapped after each jam
(n_stirs > 0) give avalanche sizes (disks out between two jams), pooled.
Each ensemble member settles its own polydisperse bed (dispersity PD,
drawn with the member's seed, settled without friction) of SIDE^2 disks
(about 12 layers, so that SEEDS runs per hole and friction stay affordable).
"""
from __future__ import annotations

from collections import defaultdict

import matplotlib.pyplot as plt
import numpy as np

from analysis import clogging, trajectory
from scripts import figio
from workflow.figures import Figure, Plan

# ensemble members end jammed or once N_STOP disks are out
MEMBER = {"n_stop": 50, "t_max": 3, "t_quiet": 0.1}
TAPPED = {"t_max": 6, "t_quiet": 0.1}
BED = {"side": 20, "dispersity": 0.15}


def primes(n: int, start: int = 100003) -> list[int]:
    """The first n primes from `start` on (LIGGGHTS wants prime seeds): one
    per ensemble member."""
    out, p = [], start
    while len(out) < n:
        if all(p % d for d in range(3, int(p ** 0.5) + 1, 2)):
            out.append(p)
        p += 2
    return out


def member(seed: int, params: dict) -> Plan:
    bed = {f"bed.{k}": v for k, v in BED.items()}
    return Plan("hopper", {**params, **bed, "bed.seed": seed, "bed.dispersity_seed": seed},
                frozenset({"bed.mu", "bed.mu_wall"}))


def plan(settings: dict) -> list[Plan]:
    seeds = primes(settings["seeds"])
    out = [member(s, {**MEMBER, "a": a, "mu": mu, "mu_wall": mu})
           for mu in settings["mus"] for a in settings["holes"] for s in seeds]
    out += [member(s, {**TAPPED, "a": settings["stir_hole"], "mu": settings["stir_mu"],
                       "mu_wall": settings["stir_mu"], "n_stirs": settings["stir_max"]})
            for s in seeds[:settings["stir_seeds"]]]
    return out


FIGURE = Figure("clogging", "studies", plan, settings={
    "holes": (2.0, 3.0, 4.0, 5.0, 6.0, 7.0), "mus": (0.0, 0.5), "seeds": 20,
    "stir_hole": 3.0, "stir_mu": 0.5, "stir_seeds": 2, "stir_max": 12},
    description="jamming probability against the hole (SEEDS members, mu 0 and 0.5) "
                "and avalanche sizes under repeated tapping")

COLOURS = {0.0: "#1f77b4", 0.5: "#d62728"}


def main(stem: str, rundirs: list[str]) -> None:
    tapped = {d: int(trajectory.read_run(d)["inputs"]["n_stirs"]) > 0 for d in rundirs}
    clog_runs = [d for d in rundirs if not tapped[d]]
    stir_runs = [d for d in rundirs if tapped[d]]
    limits = {int(trajectory.read_run(d)["inputs"]["n_stop"]) for d in clog_runs}
    if len(limits) > 1:
        raise trajectory.DataError(f"the ensemble members end at different n_stop: {limits}")
    n_limit = limits.pop() if limits else 0
    ensembles = defaultdict(list)
    records = []
    for d in clog_runs:
        a = trajectory.read_printed(d, "HOPPER PARAMETERS")["a"]
        mu = trajectory.read_printed(d, "CONTACT MODEL")["mu"]
        ensembles[(mu, a)].append(clogging.read_outcome(d))
        records.append(trajectory.read_run(d))
    mus = sorted({mu for mu, _ in ensembles})
    holes = sorted({a for _, a in ensembles})

    fig, (ax_p, ax_s) = plt.subplots(1, 2, figsize=(12, 4.8), layout="constrained")
    data = {"a_over_D": holes, "mu": mus, "n_limit": n_limit, "jam_probability": [],
            "jam_probability_interval": [], "n_seeds": [], "mean_disks_out_before_jam": []}
    for mu in mus:
        p, lo, hi, n, out = [], [], [], [], []
        for a in holes:
            runs = ensembles.get((mu, a), [])
            jam = clogging.jammed_before(runs, n_limit)
            p.append(float(jam.mean()) if len(jam) else np.nan)
            interval = clogging.wilson_interval(int(jam.sum()), len(jam))
            lo.append(interval[0])
            hi.append(interval[1])
            n.append(len(jam))
            out.append(float(np.mean([r.n_out for r, j in zip(runs, jam) if j]))
                       if jam.any() else None)
        p, lo, hi = map(np.array, (p, lo, hi))
        ax_p.errorbar(holes, p, yerr=[p - lo, hi - p], marker="o", capsize=3,
                      color=COLOURS.get(mu), label=f"mu = {mu:g}")
        data["jam_probability"].append(p)
        data["jam_probability_interval"].append(np.stack([lo, hi], axis=1))
        data["n_seeds"].append(n)
        data["mean_disks_out_before_jam"].append(out)
    ax_p.set_xlabel("hole width a / D")
    ax_p.set_ylabel(f"P(jam before {n_limit} disks are out)")
    ax_p.set_ylim(-0.03, 1.03)
    ax_p.legend()
    ax_p.set_title(f"{min(min(data['n_seeds']))} or more runs per point "
                   "(68% Wilson intervals)", fontsize=9)

    sizes, per_run = [], []
    for d in stir_runs:
        outcome = clogging.read_outcome(d)
        s = clogging.avalanche_sizes(outcome)
        sizes.extend(s.tolist())
        per_run.append({"jams": list(outcome.jams), "n_out": outcome.n_out,
                        "jammed_at_end": outcome.jammed, "avalanche_sizes": s})
        records.append(trajectory.read_run(d))
    data["avalanche_sizes"] = sizes
    data["stir_runs"] = per_run
    if stir_runs:
        stir_a = trajectory.read_printed(stir_runs[0], "HOPPER PARAMETERS")["a"]
        stir_mu = trajectory.read_printed(stir_runs[0], "CONTACT MODEL")["mu"]
        data.update({"stir_a_over_D": stir_a, "stir_mu": stir_mu})
    if len(sizes) >= 2:
        mean, err = clogging.mean_size(sizes)
        s, P = clogging.survival(sizes)
        ax_s.semilogy(s, P, "o", color="k", label=f"{len(sizes)} avalanches")
        grid = np.linspace(0, s.max(), 100)
        ax_s.semilogy(grid, np.exp(-grid / mean), color="0.4",
                      label=f"exponential, mean {mean:.1f} +- {err:.1f}")
        ax_s.legend()
        data.update({"mean_avalanche": mean, "mean_avalanche_err": err})
        ax_s.set_title(f"tapped after each jam: a = {stir_a:g} D, mu = {stir_mu:g}",
                       fontsize=9)
    ax_s.set_xlabel("avalanche size s [disks]")
    ax_s.set_ylabel("P(size >= s)")
    data["engines"] = figio.engines(records)
    fig.suptitle("Clogging of the hole: jamming probability and avalanches", fontsize=11)
    figio.save(fig, stem, data)


if __name__ == "__main__":
    figio.cli(main)

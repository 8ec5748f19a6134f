"""Figure `clogging`: how often a hole jams, and the avalanches between jams.

    python scripts/clogging.py FIGURES/clogging N_LIMIT CLOG_RUN... -- STIR_RUN...

CLOG_RUNs are decks/hopper.in runs (an ensemble per hole width and
friction); a run counts as jammed if its flow stopped before N_LIMIT disks
were out. STIR_RUNs are runs tapped after each jam: their avalanche sizes
(disks out between two jams) are pooled.
"""
from __future__ import annotations

import sys
from collections import defaultdict
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
from analysis import clogging, trajectory  # noqa: E402
from scripts import figio  # noqa: E402

COLOURS = {0.0: "#1f77b4", 0.5: "#d62728"}


def main(stem: str, n_limit: int, clog_runs: list[str], stir_runs: list[str]) -> None:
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
    args = sys.argv[3:]
    split = args.index("--") if "--" in args else len(args)
    main(sys.argv[1], int(sys.argv[2]), args[:split], args[split + 1:])

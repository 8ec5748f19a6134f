"""Clogging of a small hole: jamming probability and avalanche sizes.

A discharge run (decks/hopper.in) ends with a line
HOPPER RESULT: ended CODE t T n_out N n_in M, CODE 0 (t_max), 1 (emptied),
2 (jammed: the flow stopped), 3 (n_stop disks out); with stirring, each jam
before the last is a line HOPPER JAM: t T n_out N, and the silo is tapped.
Sizes are numbers of disks; times in tau.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from . import trajectory
from .hopper import JAMMED


@dataclass(frozen=True)
class Outcome:
    """One discharge run: jammed (the flow stopped for good), the disks out
    at its end, the time it ended, and the disks out at each jam before
    the last (stirred runs)."""

    jammed: bool
    n_out: int
    t: float
    jams: tuple[int, ...]


def read_outcome(rundir: str | Path) -> Outcome:
    """The outcome of a finished decks/hopper.in run."""
    trajectory.read_run(rundir)  # refuses an unfinished run
    result = trajectory.read_printed(rundir, "HOPPER RESULT")
    jams = tuple(int(j["n_out"]) for j in trajectory.read_printed_all(rundir, "HOPPER JAM"))
    return Outcome(int(result["ended"]) == JAMMED, int(result["n_out"]), result["t"], jams)


def jammed_before(outcomes: list[Outcome], n_limit: int) -> np.ndarray:
    """Per run: did it jam before n_limit disks were out? A run that ran
    out of time (t_max) first counts as not jammed."""
    return np.array([o.jammed and o.n_out < n_limit for o in outcomes])


def wilson_interval(k: int, n: int, z: float = 1.0) -> tuple[float, float]:
    """Wilson score interval of a binomial proportion k/n at z standard
    deviations (z = 1: about 68%); sensible at k = 0 and k = n too."""
    if n == 0:
        return (0.0, 1.0)
    p = k / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * np.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    # exact ends at k = 0 and k = n, where rounding would leave p outside
    lo = 0.0 if k == 0 else float(centre - half)
    hi = 1.0 if k == n else float(centre + half)
    return (lo, hi)


def difference_interval(k1: int, n1: int, k2: int, n2: int, z: float = 1.96
                        ) -> tuple[float, float]:
    """The interval of p2 - p1 for two binomial proportions k/n from their
    Wilson intervals at z (Newcombe's hybrid score interval, Stat. Med. 17,
    873, 1998, method 10)."""
    p1, p2 = k1 / n1, k2 / n2
    l1, u1 = wilson_interval(k1, n1, z)
    l2, u2 = wilson_interval(k2, n2, z)
    d = p2 - p1
    return (d - float(np.hypot(p2 - l2, u1 - p1)), d + float(np.hypot(u2 - p2, p1 - l1)))


def hole_jams(runs_by_hole: dict, z: float = 1.96) -> dict:
    """Per hole [D] ({a: [HopperRun]}, fig 4's discharges: each ended jammed
    or once n_stop disks were out): k jammed of n, the probability and its
    Wilson interval at z, the disks out of each run and n_stop."""
    table = {}
    for a, members in sorted(runs_by_hole.items()):
        k = sum(int(r.result["ended"]) == JAMMED for r in members)
        n = len(members)
        table[f"{a:g}"] = {"a_over_D": a, "jammed": k, "n_seeds": n,
                           "jam_probability": k / n,
                           "interval_95": wilson_interval(k, n, z),
                           "disks_out": [len(r.exits) for r in members],
                           "n_stop": int(members[0].record["inputs"]["n_stop"])}
    return table


def avalanche_sizes(outcome: Outcome) -> np.ndarray:
    """Disks out between consecutive jams of a stirred run: from the hole's
    opening to the first jam, then between one tap and the next jam. The
    last stretch counts only if it ended in a jam (a run that emptied or
    ran out of time has no complete last avalanche)."""
    marks = list(outcome.jams) + ([outcome.n_out] if outcome.jammed else [])
    return np.diff([0] + marks)


def mean_size(sizes: np.ndarray) -> tuple[float, float]:
    """Mean avalanche size and its standard error [disks]."""
    sizes = np.asarray(sizes, dtype=float)
    if len(sizes) < 2:
        raise ValueError("need at least two avalanches")
    return float(sizes.mean()), float(sizes.std(ddof=1) / np.sqrt(len(sizes)))


def survival(sizes: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(s, P(size >= s)) at each observed size, sorted: the empirical
    complementary distribution. An exponential distribution, the usual
    finding for silo avalanches, is a straight line on a log scale."""
    s = np.sort(np.asarray(sizes))
    return s, 1.0 - np.arange(len(s)) / len(s)


def jam_table(ensembles: dict, n_limit: int, z: float = 1.0) -> dict:
    """Per model and hole ({(model, a): [Outcome]}): the probability of a
    jam before n_limit disks are out, its Wilson interval at z, the members
    and the mean disks out before a jam. Rows by model (in their order),
    columns by a."""
    mus = list(dict.fromkeys(model for model, _ in ensembles))
    holes = sorted({a for _, a in ensembles})
    data = {"a_over_D": holes, "models": mus, "n_limit": n_limit, "jam_probability": [],
            "jam_probability_interval": [], "n_seeds": [], "mean_disks_out_before_jam": []}
    for mu in mus:
        p, interval, n, out = [], [], [], []
        for a in holes:
            members = ensembles.get((mu, a), [])
            jam = jammed_before(members, n_limit)
            p.append(float(jam.mean()) if len(jam) else np.nan)
            interval.append(wilson_interval(int(jam.sum()), len(jam), z))
            n.append(len(jam))
            out.append(float(np.mean([r.n_out for r, j in zip(members, jam) if j]))
                       if jam.any() else None)
        data["jam_probability"].append(np.array(p))
        data["jam_probability_interval"].append(np.array(interval))
        data["n_seeds"].append(n)
        data["mean_disks_out_before_jam"].append(out)
    return data


def avalanche_table(outcomes: list[Outcome]) -> dict:
    """The avalanches of tapped runs, pooled: every size, each run's jams,
    and the mean size with its standard error (when there are two or more)."""
    sizes, per_run = [], []
    for outcome in outcomes:
        s = avalanche_sizes(outcome)
        sizes.extend(s.tolist())
        per_run.append({"jams": list(outcome.jams), "n_out": outcome.n_out,
                        "jammed_at_end": outcome.jammed, "avalanche_sizes": s})
    out = {"avalanche_sizes": sizes, "stir_runs": per_run}
    if len(sizes) >= 2:
        out["mean_avalanche"], out["mean_avalanche_err"] = mean_size(sizes)
    return out

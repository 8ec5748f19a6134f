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

KS_DRAWS = 4999     # bootstrap samples of geometric_ks's p-value
TEST_LEVEL = 0.05   # a p-value below it rejects (avalanche_table's verdicts)


@dataclass(frozen=True)
class Outcome:
    """One discharge run: jammed (the flow stopped for good), the disks out
    at its end, the time it ended, the disks out at each jam before the
    last (stirred runs), and the disks still in the box at its end (None:
    not known)."""

    jammed: bool
    n_out: int
    t: float
    jams: tuple[int, ...]
    n_in: int | None = None


def read_outcome(rundir: str | Path) -> Outcome:
    """The outcome of a finished decks/hopper.in run."""
    trajectory.read_run(rundir)  # refuses an unfinished run
    result = trajectory.read_printed(rundir, "HOPPER RESULT")
    jams = tuple(int(j["n_out"]) for j in trajectory.read_printed_all(rundir, "HOPPER JAM"))
    return Outcome(int(result["ended"]) == JAMMED, int(result["n_out"]), result["t"], jams,
                   int(result["n_in"]))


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


@dataclass(frozen=True)
class Stretches:
    """A stirred run's flow cut at its jams [disks]: the first avalanche
    (from the hole's opening in the settled bed to the first jam; None if
    it never jammed), the complete avalanches after taps (from a tap to the
    next jam), and the unfinished stretch (after the last jam, or from the
    opening, in a run that ended flowing: a lower bound of an avalanche;
    None if the run ended jammed)."""

    first: int | None
    after_taps: tuple[int, ...]
    unfinished: int | None


def stretches(outcome: Outcome) -> Stretches:
    """The first avalanche, the ones after taps and the unfinished stretch
    of a stirred run. The first is kept apart: it starts from the settled
    bed, the others from a tapped one."""
    sizes = [int(s) for s in avalanche_sizes(outcome)]
    last_jam = outcome.jams[-1] if outcome.jams else 0
    return Stretches(first=sizes[0] if sizes else None, after_taps=tuple(sizes[1:]),
                     unfinished=None if outcome.jammed else int(outcome.n_out - last_jam))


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


def jam_chance(jams: float, disks: float) -> float:
    """The chance of a jam per disk out [-] that a geometric law of
    avalanches gives, estimated from `jams` jams among `disks` disks out:
    jams over trials, a jam or a disk out each (with disks / jams the
    sizes' mean, 1 / (1 + mean))."""
    return float(jams / (jams + disks))


def geometric_survival(s, mean: float) -> np.ndarray:
    """P(size >= s) of the geometric law on 0, 1, 2, ... disks with this
    mean [disks], the exponential law of a whole number of disks (a jam
    equally likely at every disk out): q^s with q = mean / (1 + mean), the
    law's maximum-likelihood fit to sizes of that mean."""
    q = mean / (1.0 + mean)
    return q ** np.asarray(s, dtype=float)


def _ks_geometric(sorted_sizes: np.ndarray) -> float:
    """The Kolmogorov-Smirnov distance between sorted whole sizes and the
    geometric law of their own mean: both distributions are steps at whole
    numbers, so the largest gap is at one of 0 .. the largest size."""
    n, mean = len(sorted_sizes), sorted_sizes.mean()
    k = np.arange(int(sorted_sizes[-1]) + 1)
    empirical = np.searchsorted(sorted_sizes, k, side="right") / n
    model = 1.0 - geometric_survival(k + 1, mean)
    return float(np.abs(empirical - model).max())


def geometric_ks(sizes, draws: int = KS_DRAWS, seed: int = 20260425) -> tuple[float, float]:
    """Whether avalanche sizes [disks] follow a geometric law whose mean is
    fitted to them: (the Kolmogorov-Smirnov distance, its p-value). The
    mean is fitted, so the distance's law is not Kolmogorov's: the p-value
    is a parametric bootstrap (Lilliefors' correction by simulation), the
    share of `draws` samples of the fitted law, of the same size and each
    fitted anew, at least as far from their own fit, with the observed
    sample counted among them. A fixed seed makes it a build output."""
    observed = np.sort(np.asarray(sizes, dtype=float))
    if len(observed) < 2 or np.any(observed < 0) or np.any(observed != np.round(observed)):
        raise ValueError("need two or more whole, non-negative sizes")
    distance = _ks_geometric(observed)
    rng = np.random.default_rng(seed)
    success = jam_chance(len(observed), observed.sum())
    samples = np.sort(rng.geometric(success, size=(draws, len(observed))) - 1.0, axis=1)
    # a tolerance for the round-off of equal distances
    beyond = sum(_ks_geometric(row) >= distance - 1e-12 for row in samples)
    return distance, float((1 + beyond) / (1 + draws))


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


def fill_test(outcomes: list[Outcome], sizes) -> dict:
    """Whether the fill alone could end the jams of tapped runs [disks]: a
    chance of a jam per disk out set by the disks in the box alone, nil
    below some fill and constant above it. Jams were seen down to the
    emptiest jam's fill, so that threshold is no higher; above it the
    unfinished stretches passed `passed_above_emptiest_jam` disks without a
    jam. The chance per disk is that law's own estimate, the jams ending
    the avalanches after taps (`sizes`, all above that fill) over every
    disk at risk above it, theirs and the unfinished stretches'
    (`hazard_above`); it expects `expected_jams_there` jams in those
    disks, and Poisson's chance of none is `p_no_jam_there`. Beside it, the
    disks in the box when each unfinished stretch began and the taps
    before it, and the disks in the box at every jam."""
    started, taps, at_jams, passed = [], [], [], 0
    for o in outcomes:
        n_disks = o.n_out + o.n_in
        at_jams.extend(n_disks - j for j in o.jams)
        if o.jammed:
            at_jams.append(n_disks - o.n_out)
    emptiest = min(at_jams) if at_jams else None
    for o in outcomes:
        unfinished = stretches(o).unfinished
        if unfinished is None:
            continue
        started.append(o.n_in + unfinished)     # the disks in the box at its start
        taps.append(len(o.jams))
        if emptiest is not None:
            passed += max(0, min(unfinished, o.n_in + unfinished - emptiest))
    hazard = jam_chance(len(sizes), float(np.sum(sizes)) + passed) if len(sizes) else 0.0
    expected = passed * hazard
    return {"unfinished_started_with": started, "taps_before_unfinished": taps,
            "disks_in_box_at_jams": at_jams, "emptiest_jam": emptiest,
            "passed_above_emptiest_jam": passed, "hazard_above": hazard,
            "expected_jams_there": expected,
            "p_no_jam_there": float(np.exp(-expected)),
            "fill_alone_rejected": bool(np.exp(-expected) < TEST_LEVEL)}


def _hazard_lr(jams: int, complete: float, unfinished: float) -> float:
    """2 log of the likelihood ratio [-] between a chance of a jam per disk
    out for the complete avalanches after taps (jams over their jams and
    disks) with none in the unfinished stretches, and one chance for both
    (the geometric law with the unfinished stretches censored: jams over
    every jam and disk)."""
    if jams == 0 or unfinished == 0:
        return 0.0

    def loglike(p, disks):
        return jams * np.log(p) + (disks * np.log1p(-p) if disks else 0.0)
    return float(2.0 * (loglike(jam_chance(jams, complete), complete)
                        - loglike(jam_chance(jams, complete + unfinished), complete + unfinished)))


def constant_hazard_test(outcomes: list[Outcome], draws: int = KS_DRAWS,
                         seed: int = 20260426) -> dict | None:
    """Whether the chance of a jam per disk out is one and the same over the
    runs that ended flowing, after their first jam [disks]: the likelihood
    ratio of _hazard_lr, its p-value a Monte Carlo test under that one
    chance (its censored estimate, `hazard_constant`): each run given its
    disks out after its first jam, cut at geometric avalanches until they
    run out, `draws` times, the observed counted among them. None with no
    such run or no jam after a tap."""
    budgets, jams, complete, unfinished = [], 0, 0.0, 0.0
    for o in outcomes:
        cut = stretches(o)
        if o.jammed or cut.first is None:
            continue
        budgets.append(o.n_out - cut.first)
        jams += len(cut.after_taps)
        complete += sum(cut.after_taps)
        unfinished += cut.unfinished
    if not budgets or jams == 0:
        return None
    observed = _hazard_lr(jams, complete, unfinished)
    p0 = jam_chance(jams, complete + unfinished)
    rng = np.random.default_rng(seed)
    beyond = 0
    for _ in range(draws):
        j = c = u = 0
        for budget in budgets:
            out = 0
            while True:
                size = int(rng.geometric(p0)) - 1
                if out + size >= budget:
                    u += budget - out
                    break
                j, c, out = j + 1, c + size, out + size
        beyond += _hazard_lr(j, c, u) >= observed - 1e-9
    return {"hazard_lr": observed, "hazard_p": float((1 + beyond) / (1 + draws)),
            "hazard_draws": draws, "hazard_constant": p0,
            "hazard_after_taps": jam_chance(jams, complete), "hazard_runs": len(budgets)}


def avalanche_table(outcomes: list[Outcome]) -> dict:
    """The avalanches of tapped runs [disks], pooled. The sizes the law is
    read from are the complete avalanches after taps (avalanche_sizes):
    their mean with its standard error, the geometric law of that mean and
    its Kolmogorov-Smirnov test (geometric_ks), when there are two or more.
    Apart from them: the first avalanches, from the hole's opening in the
    settled bed, with their mean and the Mann-Whitney p-value of their
    difference from the others (two-sided); and the unfinished stretches of
    the runs that ended flowing, lower bounds, with the test of one chance
    of a jam per disk over them and the avalanches after taps
    (constant_hazard_test) and of the fill alone (fill_test). Per run: its
    jams, disks out, whether it ended jammed, and its stretches."""
    from scipy.stats import mannwhitneyu
    after, first, unfinished, per_run = [], [], [], []
    for outcome in outcomes:
        cut = stretches(outcome)
        after.extend(cut.after_taps)
        first.extend([] if cut.first is None else [cut.first])
        unfinished.extend([] if cut.unfinished is None else [cut.unfinished])
        per_run.append({"jams": list(outcome.jams), "n_out": outcome.n_out,
                        "jammed_at_end": outcome.jammed, "first_avalanche": cut.first,
                        "avalanches_after_taps": list(cut.after_taps),
                        "unfinished_stretch": cut.unfinished})
    out = {"avalanche_sizes": after, "first_avalanche_sizes": first,
           "unfinished_stretches": unfinished, "stir_runs": per_run}
    if len(after) >= 2:
        mean, out["mean_avalanche_err"] = mean_size(after)
        out["mean_avalanche"] = mean
        out["ks_distance"], out["ks_p"] = geometric_ks(after)
        out["ks_draws"] = KS_DRAWS
        # the law's expected count of avalanches smaller than the smallest seen
        out["smallest_avalanche"] = int(min(after))
        out["expected_below_smallest"] = float(
            len(after) * (1.0 - geometric_survival(min(after), mean)))
        out["test_level"] = TEST_LEVEL
        out["geometric_rejected"] = out["ks_p"] < TEST_LEVEL
        hazard = constant_hazard_test(outcomes)
        if hazard is not None:
            out |= hazard
            # no jam in the unfinished stretches, so a rejection says the
            # chance of a jam per disk out falls in a run's last stretch
            out["jam_rate_falls"] = hazard["hazard_p"] < TEST_LEVEL
    if len(after) >= 2 and unfinished and all(o.n_in is not None for o in outcomes):
        out |= fill_test(outcomes, after)
    if len(first) >= 2:
        out["mean_first_avalanche"], out["mean_first_avalanche_err"] = mean_size(first)
        if len(after) >= 2:
            out["first_vs_after_p"] = float(mannwhitneyu(first, after,
                                                         alternative="two-sided").pvalue)
            out["first_differs"] = out["first_vs_after_p"] < TEST_LEVEL
    return out

"""Results as JSON: what every summary and figure writes.

`plain` turns numpy scalars and arrays, tuples and dataclasses into plain
JSON values (a non-finite float becomes null), so that a result serialises
the same way wherever it is written.
"""
from __future__ import annotations

import dataclasses
import math

import numpy as np


def plain(obj):
    """obj with numpy values, tuples and dataclasses as JSON-ready Python."""
    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        return plain(dataclasses.asdict(obj))
    if isinstance(obj, dict):
        return {str(k): plain(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [plain(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return plain(obj.tolist())
    if isinstance(obj, np.generic):
        return plain(obj.item())
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    return obj


def ensemble(rows: list[dict], keys) -> dict:
    """The rows of one setting's seeds (runs that differ only in their
    random start): for each key its mean, its standard error over the seeds
    (`KEY_sem`, nan for one seed) and the per-seed values (`KEY_seeds`);
    non-finite values are left out of the mean; `n_seeds`."""
    out = {"n_seeds": len(rows)}
    for key in keys:
        values = np.array([r[key] for r in rows], dtype=float)
        finite = values[np.isfinite(values)]
        out[key] = float(finite.mean()) if finite.size else float("nan")
        out[f"{key}_sem"] = (float(finite.std(ddof=1) / np.sqrt(finite.size))
                             if finite.size > 1 else float("nan"))
        out[f"{key}_seeds"] = values
    return out


def coverage_factor(level: float = 0.95, dof: float | None = None) -> float:
    """The factor on a standard error that gives a two-sided interval at
    `level`: Student's t on `dof` degrees of freedom, or the normal quantile
    where dof is None (an error from many samples, such as a run's blocks)."""
    from scipy import stats
    q = 0.5 + level / 2
    return float(stats.norm.ppf(q) if dof is None else stats.t.ppf(q, dof))


def coverage_level(factor: float, dof: int | None = None) -> float:
    """coverage_factor's inverse: the probability that an error lies within
    `factor` times its standard error, erf(factor / sqrt 2) for an error
    known exactly (normal), Student's t on `dof` degrees of freedom for a
    standard error that is itself the scatter of dof + 1 draws, independent
    of the one tested."""
    if not factor >= 0:
        raise ValueError(f"factor = {factor}: a bound on |error| / its standard error is at least 0")
    if dof is None:
        return math.erf(factor / math.sqrt(2.0))
    if dof < 1:
        raise ValueError(f"dof = {dof}: a scatter needs at least two draws (dof >= 1)")
    from scipy import stats
    return float(2.0 * stats.t.cdf(factor, dof) - 1.0)


def mean_interval(values, level: float = 0.95) -> dict:
    """The mean of independent values, its standard error and its
    Student-t confidence interval at `level` (non-finite values left out;
    nan with fewer than two)."""
    from scipy import stats
    v = np.asarray(values, dtype=float)
    v = v[np.isfinite(v)]
    n = v.size
    if n < 2:
        mean = float(v.mean()) if n else float("nan")
        return {"mean": mean, "sem": float("nan"), "interval": [float("nan")] * 2, "n": n,
                "level": level}
    sem = float(v.std(ddof=1) / np.sqrt(n))
    half = float(stats.t.ppf(0.5 + level / 2, n - 1) * sem)
    return {"mean": float(v.mean()), "sem": sem, "interval": [v.mean() - half, v.mean() + half],
            "n": n, "level": level}


def _resolved_mean(values, level: float) -> dict:
    """mean_interval, and whether its interval excludes 0 (`resolved`)."""
    out = mean_interval(values, level)
    lo, hi = out["interval"]
    out["resolved"] = bool(np.isfinite(lo) and (lo > 0 or hi < 0))
    return out


def relative_to(values, reference: float, level: float = 0.95) -> dict:
    """mean(values) / reference - 1 for independent values (seeds' means)
    against a reference known without error (a published number): its
    Student-t interval at `level` over the values (mean_interval, nan with
    fewer than two) and whether it is resolved (the interval excludes 0)."""
    return _resolved_mean(np.asarray(values, dtype=float) / reference - 1.0, level)


def unpaired_difference(a, b, level: float = 0.95) -> dict:
    """mean(b) - mean(a) of two independent samples (two engines' seeds):
    Welch's interval at `level` (Welch-Satterthwaite degrees of freedom),
    the difference relative to mean(a), and whether it is resolved (its
    interval excludes 0). nan with fewer than two values on a side."""
    from scipy import stats
    a, b = (np.asarray(x, dtype=float) for x in (a, b))
    a, b = a[np.isfinite(a)], b[np.isfinite(b)]
    out = {"difference": float("nan"), "sem": float("nan"), "interval": [float("nan")] * 2,
           "relative": float("nan"), "relative_interval": [float("nan")] * 2,
           "n": [int(a.size), int(b.size)], "level": level, "resolved": False}
    if a.size < 2 or b.size < 2:
        return out
    va, vb = a.var(ddof=1) / a.size, b.var(ddof=1) / b.size
    sem = float(np.sqrt(va + vb))
    diff = float(b.mean() - a.mean())
    if sem > 0:
        dof = (va + vb) ** 2 / (va ** 2 / (a.size - 1) + vb ** 2 / (b.size - 1))
        half = float(stats.t.ppf(0.5 + level / 2, dof) * sem)
    else:
        half = 0.0
    lo, hi = diff - half, diff + half
    ref = float(a.mean())
    out.update(difference=diff, sem=sem, interval=[lo, hi], resolved=bool(lo > 0 or hi < 0))
    if ref != 0:
        out.update(relative=diff / ref, relative_interval=[lo / ref, hi / ref])
    return out


def paired_difference(a, b, level: float = 0.95) -> dict:
    """b - a over pairs (the same seed under two settings): mean_interval of
    the differences, and whether it is resolved (its interval excludes 0)."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    keep = np.isfinite(a) & np.isfinite(b)
    return _resolved_mean(b[keep] - a[keep], level)

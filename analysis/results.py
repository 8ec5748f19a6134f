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


def paired_difference(a, b, level: float = 0.95) -> dict:
    """b - a over pairs (the same seed under two settings): mean_interval of
    the differences, and whether it is resolved (its interval excludes 0)."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    keep = np.isfinite(a) & np.isfinite(b)
    out = mean_interval(b[keep] - a[keep], level)
    lo, hi = out["interval"]
    out["resolved"] = bool(np.isfinite(lo) and (lo > 0 or hi < 0))
    return out

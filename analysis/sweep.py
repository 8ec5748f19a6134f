"""Speed against accuracy of the soft contact model, and where it breaks.

Pure functions on numbers and arrays, used by analysis.speed_accuracy and
analysis.stability:

- the stiff (hard-disk) limit of an observable: a weighted straight-line fit
  against the softness s (the overlap at the scene's vmax, in D), the
  intercept at s = 0 and its standard error;
- errors relative to a reference, labelled "noise" when they are below the
  statistical noise;
- the Pareto front of error against cost;
- the stability class of a short settling run.

Units: reduced (L = m = kT = 1), lengths in L unless said "in D".
"""
from __future__ import annotations

import math

import numpy as np


VERLET_LIMIT = 2.0 / math.pi  # dt = 2/w0 = (2/pi) tc (e -> 1): Verlet's bound
# An error below NOISE_BOUND times its noise (one run's scatter about the
# reference it is measured against) is not resolved. How often one draw of
# an exact setting stays within it is results.coverage_level's: at one
# noise, a rule with two such observables would refuse an exact setting
# about every other draw.
NOISE_BOUND = 2.0


# ---- the stiff limit and errors ---------------------------------------------
def stiff_limit(softness, values, sigma: float | None = None) -> dict:
    """Fit values = y0 + slope * softness (least squares, equal weights) and
    return the intercept y0 (the stiff limit, softness -> 0) with its
    standard error.

    sigma: the noise of one value (seed-to-seed standard deviation); the
    errors use the larger of sigma and the fit's own residual scatter
    (returned as `scatter`), so a straight line that does not fit inflates
    them. With one distinct softness only, y0 is the mean and slope nan.
    """
    s = np.asarray(softness, dtype=float)
    y = np.asarray(values, dtype=float)
    ok = np.isfinite(s) & np.isfinite(y)
    s, y = s[ok], y[ok]
    n = len(y)
    if n == 0:
        raise ValueError("no finite values to fit")
    if len(np.unique(s)) < 2:
        spread = sigma if sigma is not None else (np.std(y, ddof=1) if n > 1 else np.nan)
        return {"y0": float(y.mean()), "y0_err": float(spread / np.sqrt(n)),
                "slope": float("nan"), "slope_err": float("nan"), "n": n,
                "chi2_per_dof": float("nan"),
                "scatter": float(np.std(y, ddof=1)) if n > 1 else float("nan"),
                "model": "mean"}
    A = np.column_stack([np.ones_like(s), s])
    coef, *_ = np.linalg.lstsq(A, y, rcond=None)
    resid = y - A @ coef
    dof = n - 2
    scatter2 = float(resid @ resid / dof) if dof > 0 else float("nan")
    var = sigma**2 if sigma is not None and np.isfinite(sigma) else float("nan")
    chi2 = scatter2 / var if var > 0 and np.isfinite(scatter2) else float("nan")
    use = np.nanmax([var, scatter2]) if np.isfinite([var, scatter2]).any() else float("nan")
    cov = use * np.linalg.inv(A.T @ A)
    return {"y0": float(coef[0]), "y0_err": float(np.sqrt(cov[0, 0])),
            "slope": float(coef[1]), "slope_err": float(np.sqrt(cov[1, 1])),
            "n": n, "chi2_per_dof": chi2, "scatter": float(np.sqrt(scatter2)),
            "model": "y0 + slope * softness"}


def relative_error(value: float, reference: float) -> float:
    """|value / reference - 1| (nan for a missing value)."""
    if value is None or not np.isfinite(value):
        return float("nan")
    return float(abs(value / reference - 1.0))


def relative_noise(sigma: float, reference: float, reference_err: float = 0.0) -> float:
    """The noise of a relative error: one value's scatter and the
    reference's uncertainty, added in quadrature, over |reference|."""
    return float(math.hypot(sigma, reference_err) / abs(reference))


def label(error: float, noise: float) -> str:
    """'failed' (no value), 'noise' (below `noise`, the bound under which
    an error is not resolved: NOISE_BOUND times one run's noise) or
    'resolved'."""
    if error is None or not np.isfinite(error):
        return "failed"
    if noise is not None and np.isfinite(noise) and error < noise:
        return "noise"
    return "resolved"


def within(error: float, tolerance: float, noise: float = 0.0) -> bool:
    """An error within the tolerance, or not distinguishable from it (below
    `noise`, the bound under which an error is not resolved)."""
    if error is None or not np.isfinite(error):
        return False
    return error <= max(tolerance, noise if noise is not None and np.isfinite(noise) else 0.0)


def pareto_front(cost, error) -> np.ndarray:
    """Indices of the points no other point beats in both cost and error
    (cheapest first); points with a non-finite cost or error are left out."""
    c = np.asarray(cost, dtype=float)
    e = np.asarray(error, dtype=float)
    idx = np.flatnonzero(np.isfinite(c) & np.isfinite(e))
    idx = idx[np.lexsort((e[idx], c[idx]))]
    front, best = [], np.inf
    for i in idx:
        if e[i] < best:
            front.append(i)
            best = e[i]
    return np.array(front, dtype=int)


# ---- stability of a short settling run -----------------------------------------
UNSTABLE = "unstable"
INACCURATE = "stable, inaccurate"
ACCURATE = "stable, accurate"
PASS_THROUGH = 0.5   # an overlap beyond D/2: a disk has passed the other's centre line
ENERGY_GAIN = 0.01   # KE + PE above its first value by this fraction: energy made


def classify(failure: str | None, t, energy, overlap_dd, overlap_dw, D: float,
             overlap_tol: float, energy_error: float, tolerance: float,
             energy_noise: float = 0.0, restitution_error: float = 0.0,
             restitution_max: float = 0.0) -> tuple[str, list[str]]:
    """(class, reasons) of one short settling run with the guards off.

    failure: the engine's error (None when the run finished); t, energy:
    (K,) times and kinetic + potential energy per disk; overlap_dd/_dw:
    largest disk-disk and disk-wall overlap over the run [L]; energy_error:
    the relative error of the energy dissipated by the end against the
    reference (stiffest, finest) run, energy_noise the error it may have by
    chance; restitution_error: the phase-averaged restitution error of one
    collision at this dt/tc (the contact model's own accuracy) and
    restitution_max the largest e of its contact phases; tolerance: the
    accuracy asked of both.
    Unstable: the engine failed (lost atoms), the energy grew by more than
    ENERGY_GAIN of its first value, or an overlap passed PASS_THROUGH D.
    Stable but inaccurate: an overlap beyond overlap_tol D, the restitution
    off by more than the tolerance, single collisions that gain energy
    (restitution_max > 1), or the dissipated energy off by more than the
    tolerance and the noise.
    """
    unstable, inaccurate = [], []
    if failure:
        unstable.append("lost atoms" if "Lost atoms" in failure
                        else f"engine error: {failure.strip().splitlines()[-1][:120]}")
    e = np.asarray(energy, dtype=float)
    if e.size:
        if not np.all(np.isfinite(e)):
            unstable.append("energy not finite")
        else:
            gain = float(np.max(e) / e[0] - 1.0)
            if gain > ENERGY_GAIN:
                unstable.append(f"energy gain {100 * gain:.0f}% of KE+PE")
    for name, ov in (("disk-disk", overlap_dd), ("disk-wall", overlap_dw)):
        if ov is not None and np.isfinite(ov) and ov > PASS_THROUGH * D:
            unstable.append(f"{name} overlap {ov / D:.2f} D > D/2 (passing through)")
    if unstable:
        return UNSTABLE, unstable
    known = [ov for ov in (overlap_dd, overlap_dw)
             if ov is not None and np.isfinite(ov)]
    worst = max(known) if known else float("nan")
    if not known:
        inaccurate.append("no overlap record")
    elif worst > overlap_tol * D:
        inaccurate.append(f"overlap {worst / (overlap_tol * D):.2f} x tolerance")
    if not within(restitution_error, tolerance):
        inaccurate.append(f"restitution off by {100 * restitution_error:.2g}%")
    if restitution_max > 1.0:
        inaccurate.append(f"single collisions gain energy (e up to {restitution_max:.3f})")
    if not within(energy_error, tolerance, energy_noise):
        inaccurate.append(f"dissipated energy off by {100 * energy_error:.1f}%")
    return (INACCURATE, inaccurate) if inaccurate else (ACCURATE, ["within tolerance"])

"""The 2D Beverloo flow-rate law from constant-head silos (decks/silo.in).

Beverloo's law for a 2D silo (a slot of width A in the floor):

    W = C rho sqrt(g) (A - k D)^(3/2)

W the flow rate, rho the bulk density of the packing, g gravity, D the
grain diameter, C and k dimensionless constants (k D: the "empty annulus"
at the hole's edges). For a number rate rho is the bulk number density
n_b [1/L^2]; for a mass rate the mass density m n_b [M/L^2]: C and k are
the same. With the exponent b free the law is written dimensionlessly,

    W = C n_b sqrt(g) D^(3/2) (a - k)^b,   a = A / D,

which is the law above when b = 3/2.

Units: lengths in L (the project's box side; D = 0.03 L by default),
times in T = L sqrt(m/kT), rates in disks per T (or M per T), velocities
in L/T. Hole widths `a` are in D. Everything here is a pure function on
arrays except the readers at the top and `load`.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .results import coverage_factor
from .settling import read_columns
from .structure import close_packing_density
from .trajectory import DataError, TextDump, read_text_dump


# ---- readers -------------------------------------------------------------
def read_silo_log(path: str | Path) -> dict[str, np.ndarray]:
    """silo.txt of decks/silo.in: one row per check, after its feed:
    t [T], n_disks (all disks, in play and parked), n_parked (exited, not
    yet fed back), n_exit (exits at this check), n_out (exits so far),
    n_rows (rows laid so far), n_inserted (disks laid so far)."""
    names = ("t", "n_disks", "n_parked", "n_exit", "n_out", "n_rows", "n_inserted")
    data = read_columns(path, len(names))
    return {k: data[:, i] for i, k in enumerate(names)}


def read_overlap_log(path: str | Path) -> dict[str, np.ndarray]:
    """overlap.txt: t [T], largest disk-disk and disk-wall overlap [L]."""
    data = read_columns(path, 3)
    return {"t": data[:, 0], "disk_disk": data[:, 1], "disk_wall": data[:, 2]}


# ---- the flow rate ---------------------------------------------------------
def block_rates(t_exit: np.ndarray, t_start: float, t_end: float,
                n_blocks: int) -> np.ndarray:
    """Exits per unit time [1/T] in each of n_blocks equal blocks of
    [t_start, t_end)."""
    if not t_end > t_start:
        raise ValueError(f"empty window [{t_start}, {t_end})")
    if n_blocks < 2:
        raise ValueError("need at least 2 blocks for an error bar")
    edges = np.linspace(t_start, t_end, n_blocks + 1)
    counts, _ = np.histogram(t_exit, bins=edges)
    return counts / np.diff(edges)


def flow_rate(t_exit: np.ndarray, t_start: float, t_end: float,
              n_blocks: int = 10) -> tuple[float, float]:
    """Steady flow rate W [disks/T] over [t_start, t_end) and its standard
    error from time blocks: the mean of the block rates (= exits / time)
    and their standard deviation / sqrt(n_blocks). Blocks long compared
    with the flow's correlation time make the error honest for correlated
    exits (bursts), where counting statistics would not be."""
    rates = block_rates(t_exit, t_start, t_end, n_blocks)
    return float(rates.mean()), float(rates.std(ddof=1) / np.sqrt(n_blocks))


def blocking_curve(t_exit: np.ndarray, t_start: float, t_end: float,
                   n_blocks=(40, 20, 10, 8, 5, 4)) -> dict:
    """The block error of W [1/T] against the block length [T], for
    judging the error bar (flow_rate's default is 10 blocks): it rises
    with the block length while blocks are shorter than the flow's
    correlation time and levels off beyond; in the small silos it falls
    instead (a dense flow out of a hole is more regular than random
    exits: counts are anticorrelated), so 10 blocks are conservative."""
    lengths, errors = [], []
    for nb in n_blocks:
        _, e = flow_rate(t_exit, t_start, t_end, nb)
        lengths.append((t_end - t_start) / nb)
        errors.append(e)
    return {"block_length": np.array(lengths), "W_err": np.array(errors)}


def pooled_flow_rate(t_exits: list[np.ndarray], windows: list[tuple[float, float]],
                     n_blocks: int = 10) -> dict:
    """W and its error from several runs of one hole (seeds): all time
    blocks of all runs pooled (each run cut into n_blocks blocks of its
    window). Also the spread over the runs themselves: W of each run and,
    with 2 runs or more, their standard error."""
    per_run = [flow_rate(t, lo, hi, n_blocks) for t, (lo, hi) in zip(t_exits, windows)]
    blocks = np.concatenate([block_rates(t, lo, hi, n_blocks)
                             for t, (lo, hi) in zip(t_exits, windows)])
    durations = np.array([hi - lo for lo, hi in windows])
    counts = np.array([np.sum((t >= lo) & (t < hi))
                       for t, (lo, hi) in zip(t_exits, windows)])
    W = float(counts.sum() / durations.sum())
    err_blocks = float(blocks.std(ddof=1) / np.sqrt(len(blocks)))
    W_runs = np.array([w for w, _ in per_run])
    err_runs = (float(W_runs.std(ddof=1) / np.sqrt(len(W_runs)))
                if len(W_runs) > 1 else float("nan"))
    return {"W": W, "W_err": err_blocks, "W_runs": W_runs,
            "W_runs_err": np.array([e for _, e in per_run]),
            "W_err_over_runs": err_runs, "n_runs": len(W_runs),
            "n_exits": int(counts.sum()), "duration": float(durations.sum())}


def halves(t_exit: np.ndarray, t_start: float, t_end: float,
           n_blocks: int = 5) -> dict:
    """Flow rate and block error in the first and the second half of the
    window, their difference and its standard error [1/T], and that
    error's degrees of freedom (Welch-Satterthwaite, each half's error from
    its n_blocks blocks counting n_blocks - 1)."""
    mid = 0.5 * (t_start + t_end)
    w1, e1 = flow_rate(t_exit, t_start, mid, n_blocks)
    w2, e2 = flow_rate(t_exit, mid, t_end, n_blocks)
    quartic = (e1 ** 4 + e2 ** 4) / (n_blocks - 1)
    return {"W1": w1, "W1_err": e1, "W2": w2, "W2_err": e2,
            "diff": w2 - w1, "diff_err": float(np.hypot(e1, e2)),
            "diff_dof": float((e1 ** 2 + e2 ** 2) ** 2 / quartic) if quartic > 0 else None}


# ---- profiles across the outlet ---------------------------------------------
def outlet_coordinate(x: np.ndarray, centre: float, a_over_D: float,
                      D: float) -> np.ndarray:
    """xi = (x - centre) / (A/2): -1 and 1 at the hole's edges."""
    return (np.asarray(x) - centre) / (0.5 * a_over_D * D)


def velocity_profile(xi: np.ndarray, y: np.ndarray, vy: np.ndarray,
                     R: float, bins: np.ndarray, strip: float | None = None) -> dict:
    """Mean downward velocity -vy [L/T] of the disks whose centres lie
    within `strip` (default R) of the outlet's plane y = 0, in bins of
    xi; with its standard error (disks per bin taken as independent
    samples: a lower bound when frames are closer than a disk's transit
    time) and the number of samples."""
    strip = R if strip is None else strip
    sel = np.abs(y) < strip
    idx = np.digitize(xi[sel], bins) - 1
    v = -np.asarray(vy)[sel]
    nb = len(bins) - 1
    ok = (idx >= 0) & (idx < nb)
    n = np.bincount(idx[ok], minlength=nb).astype(float)
    s1 = np.bincount(idx[ok], weights=v[ok], minlength=nb)
    s2 = np.bincount(idx[ok], weights=v[ok] ** 2, minlength=nb)
    with np.errstate(invalid="ignore", divide="ignore"):
        mean = s1 / n
        var = s2 / n - mean ** 2
        sem = np.sqrt(np.maximum(var, 0.0) / np.maximum(n - 1, 1))
    return {"xi": 0.5 * (bins[1:] + bins[:-1]), "v": mean, "v_err": sem, "n": n}


def packing_profile(x: np.ndarray, y: np.ndarray, R: float, n_frames: int,
                    bins_x: np.ndarray) -> np.ndarray:
    """Packing (area) fraction on the line y = 0 in bins of x [L]: the
    fraction of each bin covered by disk chords, averaged over n_frames.
    A disk at height y cuts the line in a chord of half length
    sqrt(R^2 - y^2); for a steady flow the covered fraction of a point is
    the local area fraction there. x, y: every disk of every frame that
    could touch the line (|y| < R; others are ignored)."""
    sel = np.abs(y) < R
    xc = np.asarray(x)[sel]
    c = np.sqrt(R ** 2 - np.asarray(y)[sel] ** 2)
    lo, hi = xc - c, xc + c
    left, right = bins_x[:-1], bins_x[1:]
    # overlap of each chord [lo, hi] with each bin [left, right]
    cover = np.clip(np.minimum(hi[:, None], right[None, :]) -
                    np.maximum(lo[:, None], left[None, :]), 0.0, None)
    return cover.sum(axis=0) / (np.diff(bins_x) * n_frames)


def flux_profile(x_exit: np.ndarray, duration: float, bins_x: np.ndarray) -> np.ndarray:
    """Exits per unit time and unit length of the outlet [1/(L T)] in bins
    of x (x at the crossing of y = 0)."""
    counts, _ = np.histogram(x_exit, bins=bins_x)
    return counts / (np.diff(bins_x) * duration)


def arch_profile(xi: np.ndarray, v0: float) -> np.ndarray:
    """v0 sqrt(1 - xi^2): the self-similar exit-velocity profile of 2D
    silos (Janda et al., PRL 108, 248001, 2012), 0 outside |xi| < 1."""
    xi = np.asarray(xi)
    return v0 * np.sqrt(np.clip(1.0 - xi ** 2, 0.0, None))


def fit_centre_velocity(xi: np.ndarray, v: np.ndarray, v_err: np.ndarray,
                        xi_max: float = 0.8) -> tuple[float, float]:
    """v0 [L/T] of v(xi) = v0 sqrt(1 - xi^2) by weighted least squares
    over |xi| < xi_max, and its standard error (scaled by the reduced
    chi^2 when that exceeds 1)."""
    sel = (np.abs(xi) < xi_max) & np.isfinite(v) & np.isfinite(v_err) & (v_err > 0)
    if sel.sum() < 2:
        return float("nan"), float("nan")
    f = np.sqrt(1.0 - xi[sel] ** 2)
    w = 1.0 / v_err[sel] ** 2
    v0 = float(np.sum(w * f * v[sel]) / np.sum(w * f * f))
    err = 1.0 / np.sqrt(np.sum(w * f * f))
    chi2 = float(np.sum(w * (v[sel] - v0 * f) ** 2)) / max(sel.sum() - 1, 1)
    return v0, float(err * np.sqrt(max(chi2, 1.0)))


def power_law_fit(x: np.ndarray, y: np.ndarray, y_err: np.ndarray,
                  level: float = 0.95) -> dict:
    """y = A x^beta by weighted least squares on logs: beta, its standard
    error (scaled up by sqrt(chi2/dof) where that exceeds 1), A (e.g. the
    centre exit velocity against a: sqrt(g a) scaling is beta = 1/2);
    chi2/dof, dof, chi2_p (the chance of a chi2 at least this large if the
    points followed the law with their errors) and `consistent`: chi2_p at
    least 1 - level."""
    x, y, y_err = map(np.asarray, (x, y, y_err))
    lx, ly, le = np.log(x), np.log(y), y_err / y
    w = 1.0 / le ** 2
    A = np.column_stack([lx, np.ones_like(lx)])
    cov = np.linalg.inv(A.T @ (w[:, None] * A))
    coef = cov @ (A.T @ (w * ly))
    resid = ly - A @ coef
    dof = len(x) - 2
    chi2 = float(np.sum(w * resid ** 2)) / dof if dof > 0 else float("nan")
    scale = np.sqrt(max(chi2, 1.0)) if dof > 0 else 1.0
    from scipy.stats import chi2 as chi2_distribution
    p = float(chi2_distribution.sf(chi2 * dof, dof)) if dof > 0 else float("nan")
    return {"beta": float(coef[0]), "beta_err": float(np.sqrt(cov[0, 0]) * scale),
            "A": float(np.exp(coef[1])), "chi2_dof": chi2, "dof": dof, "chi2_p": p,
            "consistent": bool(p >= 1 - level), "level": level}


# ---- the bulk density -------------------------------------------------------
def packing_fraction_in_box(pos: np.ndarray, R: float, x0: float, x1: float,
                            y0: float, y1: float) -> float:
    """Area fraction of the box [x0,x1] x [y0,y1] covered by disks of radius
    R centred at pos (N, 2), counting each disk whose centre is inside as
    whole (error ~ R / box size)."""
    inside = ((pos[:, 0] >= x0) & (pos[:, 0] < x1) &
              (pos[:, 1] >= y0) & (pos[:, 1] < y1))
    return float(inside.sum() * np.pi * R ** 2 / ((x1 - x0) * (y1 - y0)))


# ---- the Beverloo law and its fits -------------------------------------------
def beverloo(a_over_D, C: float, k: float, exponent: float, n_b, g: float,
             D: float) -> np.ndarray:
    """W = C n_b sqrt(g) D^(3/2) (a - k)^exponent [disks/T] (0 where a <= k);
    n_b the bulk number density [1/L^2] (scalar or one per a)."""
    a = np.asarray(a_over_D, dtype=float)
    return C * np.asarray(n_b) * np.sqrt(g) * D ** 1.5 * \
        np.clip(a - k, 0.0, None) ** exponent


def fit_beverloo(a_over_D, W, W_err, n_b, g: float, D: float,
                 exponent: float | None = None) -> dict:
    """Fit W(a) to the 2D Beverloo law with scipy.optimize.curve_fit,
    weighted by W_err (sigma=W_err, absolute_sigma=True): C, k and the
    exponent free, or the exponent fixed (e.g. 1.5). Returns each
    parameter with its standard error (the exponent's error is 0 when
    fixed), scaled up by sqrt(chi^2/dof) where that exceeds 1 (the points
    scatter beyond their errors: the errors alone would understate the
    parameters'; `error_scale`), the covariance (scaled alike), chi^2 per
    degree of freedom, dof, chi2_p (the chance of a chi^2 at least this
    large if the points followed the law with their errors) and the
    residuals (W - fit) / W_err. k is bounded below min(a)."""
    from scipy.optimize import curve_fit

    a = np.asarray(a_over_D, dtype=float)
    W = np.asarray(W, dtype=float)
    W_err = np.asarray(W_err, dtype=float)
    nb = np.broadcast_to(np.asarray(n_b, dtype=float), a.shape)
    scale = nb * np.sqrt(g) * D ** 1.5
    k_hi = a.min() - 1e-3
    if exponent is None:
        def model(a_, C, k, b):
            return C * scale * np.clip(a_ - k, 1e-12, None) ** b
        p0 = [float(np.median(W / (scale * a ** 1.5))), 0.5 * min(1.0, k_hi), 1.5]
        bounds = ([0.0, -10.0, 0.3], [np.inf, k_hi, 5.0])
        if len(a) < 4:
            raise ValueError("a free exponent needs at least 4 holes")
    else:
        def model(a_, C, k):
            return C * scale * np.clip(a_ - k, 1e-12, None) ** exponent
        p0 = [float(np.median(W / (scale * a ** exponent))), 0.5 * min(1.0, k_hi)]
        bounds = ([0.0, -10.0], [np.inf, k_hi])
        if len(a) < 3:
            raise ValueError("a fixed-exponent fit needs at least 3 holes")
    popt, pcov = curve_fit(model, a, W, p0=p0, sigma=W_err, absolute_sigma=True,
                           bounds=bounds, maxfev=20000)
    from scipy.stats import chi2 as chi2_distribution
    resid = (W - model(a, *popt)) / W_err
    dof = len(a) - len(popt)
    chi2 = float(np.sum(resid ** 2) / dof) if dof > 0 else float("nan")
    error_scale = float(np.sqrt(max(chi2, 1.0))) if dof > 0 else 1.0
    pcov = pcov * error_scale ** 2
    perr = np.sqrt(np.diag(pcov))
    out = {"C": float(popt[0]), "C_err": float(perr[0]),
           "k": float(popt[1]), "k_err": float(perr[1]),
           "exponent": float(popt[2]) if exponent is None else float(exponent),
           "exponent_err": float(perr[2]) if exponent is None else 0.0,
           "exponent_free": exponent is None,
           "cov": pcov, "chi2_dof": chi2, "dof": dof, "error_scale": error_scale,
           "chi2_p": float(chi2_distribution.sf(chi2 * dof, dof)) if dof > 0
           else float("nan"), "residuals": resid}
    return out


def linearised(a_over_D, W, W_err, n_b, g: float, D: float) -> dict:
    """(W / (n_b sqrt(g) D^(3/2)))^(2/3) against a, which the Beverloo law
    with exponent 3/2 makes the straight line C^(2/3) (a - k); with its
    propagated error, and the straight-line fit (slope, intercept, k =
    -intercept/slope, C = slope^(3/2))."""
    a = np.asarray(a_over_D, dtype=float)
    scale = np.asarray(n_b) * np.sqrt(g) * D ** 1.5
    w = np.asarray(W) / scale
    y = w ** (2.0 / 3.0)
    y_err = (2.0 / 3.0) * y * np.asarray(W_err) / np.asarray(W)
    A = np.column_stack([a, np.ones_like(a)])
    wt = 1.0 / y_err ** 2
    cov = np.linalg.inv(A.T @ (wt[:, None] * A))
    slope, icpt = cov @ (A.T @ (wt * y))
    return {"y": y, "y_err": y_err, "slope": float(slope), "intercept": float(icpt),
            "slope_err": float(np.sqrt(cov[0, 0])), "k": float(-icpt / slope),
            "C": float(slope ** 1.5)}


# ---- a finished silo run ---------------------------------------------------
@dataclass(frozen=True)
class SiloRun:
    """A finished decks/silo.in run: its directory, the runner's record,
    the contact model and scene parameters as the deck printed them, the
    exits at the crossing of y = 0 (analysis.hopper.Exits), the per-check
    log (read_silo_log), the overlaps (read_overlap_log) and the outlet
    window's frames (trajectory.read_text_dump)."""

    path: Path
    record: dict
    model: dict
    scene: dict
    result: dict
    exits: object
    log: dict
    overlap: dict
    outlet: TextDump

    @property
    def a(self) -> float:
        return self.scene["a"]

    @property
    def N(self) -> int:
        return int(self.result["N_disks"])

    @property
    def centre(self) -> float:
        return 0.5 * (self.scene["hole_lo"] + self.scene["hole_hi"])

    @property
    def t_end(self) -> float:
        return float(self.log["t"][-1])


def load(rundir: str | Path) -> SiloRun:
    """Read a finished silo run and check its bookkeeping (DataError naming
    the file otherwise): N disks at every check, disks out = disks fed back + disks
    parked at every check, each exit logged once, and the deck's totals
    equal to its logs."""
    from . import contact, hopper
    from .trajectory import read_printed, read_run

    rundir = Path(rundir)
    record = read_run(rundir)
    model = contact.read_contact_model(rundir)
    scene = read_printed(rundir, "SILO PARAMETERS")
    result = read_printed(rundir, "SILO RESULT")
    exits = hopper.exits_at_crossing(hopper.read_exit_log(rundir / "exits.dump"),
                                     model["dt"], model["g"])
    log = read_silo_log(rundir / "silo.txt")
    N = int(result["N_disks"])
    if len(exits) != int(result["n_out"]) or int(log["n_out"][-1]) != len(exits):
        raise DataError(f"{rundir / 'exits.dump'}: {len(exits)} exits logged, the deck "
                        f"counted {result['n_out']}")
    if len(np.unique(exits.id)) != len(exits):
        raise DataError(f"{rundir / 'exits.dump'}: a disk was logged as leaving twice")
    bad = np.flatnonzero(log["n_disks"] != N)
    if bad.size or int(result["n_final"]) != N:
        raise DataError(f"{rundir / 'silo.txt'}: {bad.size} checks did not hold N = {N} "
                        f"disks" + (f" (first at t = {log['t'][bad[0]]})" if bad.size else ""))
    if np.any(log["n_out"] != log["n_inserted"] + log["n_parked"]):
        raise DataError(f"{rundir / 'silo.txt'}: exits != disks fed back + disks parked")
    if np.any(np.cumsum(log["n_exit"]) != log["n_out"]):
        raise DataError(f"{rundir / 'silo.txt'}: the exits per check do not add up")
    return SiloRun(rundir, record, model, scene, result, exits, log,
                   read_overlap_log(rundir / "overlap.txt"),
                   read_text_dump(rundir / "outlet.dump"))


def run_summary(run: SiloRun, t_skip: float, n_blocks: int = 10,
                n_bins: int = 20) -> dict:
    """The numbers one silo run gives, over the steady window [t_skip,
    t_end): flow rate (disks and mass per T) with its block error, the two
    halves, the outlet profiles (velocity, packing fraction on y = 0, exit
    flux; xi = (x - centre)/(A/2)), the centre velocity v0 of the
    sqrt(1 - xi^2) fit and v0 / sqrt(g A), the mean exit speed / sqrt(g A),
    and the flow rate the profiles give, n(xi) v(xi) integrated."""
    D, g, m = run.model["D"], run.model["g"], run.model["m"]
    R = 0.5 * D
    t0, t1 = t_skip, run.t_end
    if not t1 > t0:
        raise ValueError(f"{run.path}: t_skip = {t_skip} is not before the end {t1}")
    ex = run.exits
    W, W_err = flow_rate(ex.t, t0, t1, n_blocks)
    half = halves(ex.t, t0, t1, max(2, n_blocks // 2))
    A = run.a * D
    sqrt_gA = np.sqrt(g * A)
    bins = np.linspace(-1.0, 1.0, n_bins + 1)
    out = run.outlet
    t_frames = out.steps * run.model["dt"]
    steady_frames = np.flatnonzero((t_frames >= t0) & (t_frames < t1))
    rows = np.isin(out.frame, steady_frames)
    xi = outlet_coordinate(out["x"][rows], run.centre, run.a, D)
    prof = velocity_profile(xi, out["y"][rows], out["vy"][rows], R, bins)
    bins_x = run.centre + bins * 0.5 * A
    phi = packing_profile(out["x"][rows], out["y"][rows], R, len(steady_frames), bins_x)
    sel = (ex.t >= t0) & (ex.t < t1)
    flux = flux_profile(ex.x[sel], t1 - t0, bins_x)
    v0, v0_err = fit_centre_velocity(prof["xi"], prof["v"], prof["v_err"])
    dx = np.diff(bins_x)
    W_profiles = float(np.nansum(phi / (np.pi * R ** 2) * prof["v"] * dx))
    speed = ex.speed[sel]
    return {
        "a_over_D": run.a, "N": run.N, "t_skip": t0, "t_end": t1,
        "n_exits": int(sel.sum()), "W": W, "W_err": W_err,
        "W_mass": m * W, "W_mass_err": m * W_err, "halves": half,
        "xi": prof["xi"], "v_profile": prof["v"], "v_profile_err": prof["v_err"],
        "v_profile_over_sqrt_gA": prof["v"] / sqrt_gA,
        "v_profile_over_sqrt_gA_err": prof["v_err"] / sqrt_gA,
        "phi_profile": phi, "flux_profile": flux,
        "v0": v0, "v0_err": v0_err, "v0_over_sqrt_gA": v0 / sqrt_gA,
        "v0_over_sqrt_gA_err": v0_err / sqrt_gA,
        "exit_speed_mean": float(speed.mean()) if speed.size else float("nan"),
        "exit_speed_over_sqrt_gA": float(speed.mean() / sqrt_gA) if speed.size
        else float("nan"),
        "W_from_profiles": W_profiles,
        "peak_overlap_disk_disk_over_D": float(run.overlap["disk_disk"].max() / D),
        "peak_overlap_disk_wall_over_D": float(run.overlap["disk_wall"].max() / D),
    }


# ---- the runs of one hole, and the law over the holes ---------------------------
SKIP_SCALE = 3.0    # the steady window starts SKIP_SCALE sqrt(A/g) after the opening
N_BLOCKS = 10


def bulk_number_density(run: SiloRun, t0: float) -> float:
    """Number density [1/L^2] of the bed between 40% and 70% of its height,
    in the middle half of the silo's width, over the frames after t0."""
    from .trajectory import read_dump
    traj = read_dump(run.path / "traj.dump", same_disks=False)
    D, L, top = run.model["D"], run.scene["L"], run.scene["y_top"]
    R = 0.5 * D
    t = traj.steps * run.model["dt"]
    frames = np.flatnonzero(t >= t0) if np.any(t >= t0) else [traj.n_frames - 1]
    phi = [packing_fraction_in_box(traj.pos[k][traj.types[k] == 1], R,
                                   0.25 * L, 0.75 * L, 0.4 * top, 0.7 * top)
           for k in frames]
    return float(np.mean(phi) / (np.pi * R ** 2))


def startup_time(run: SiloRun, scale: float = SKIP_SCALE) -> float:
    """The flow's start-up [T]: scale sqrt(A/g), A = a D (the flow out of the
    fresh crystalline bed settled within about sqrt(A/g) in small silos,
    a = 8-16 D)."""
    return float(scale * np.sqrt(run.a * run.model["D"] / run.model["g"]))


def t_skip(run: SiloRun, scale: float = SKIP_SCALE) -> float:
    """Start of the steady window [T]: the start-up, at most t_end/2."""
    return float(min(startup_time(run, scale), 0.5 * run.t_end))


def hole_summary(runs: list[SiloRun], scale: float = SKIP_SCALE) -> dict:
    """One hole: rates pooled over its runs (seeds), profiles averaged, the
    bulk density, the peak overlaps [D]; each run's window halves and
    blocking curve, to judge that it was steady, and the seeds whose halves
    differ (unsteady_runs); the window's start and, beside it, the start-up
    3 sqrt(A/g) before the cap at half the run (t_skip)."""
    skips = [t_skip(r, scale) for r in runs]
    rows = [run_summary(r, t0, N_BLOCKS) for r, t0 in zip(runs, skips)]
    pooled = pooled_flow_rate([r.exits.t for r in runs],
                              [(t0, r.t_end) for r, t0 in zip(runs, skips)], N_BLOCKS)
    m = runs[0].model["m"]
    nb = [bulk_number_density(r, t0) for r, t0 in zip(runs, skips)]
    v = np.array([row["v_profile_over_sqrt_gA"] for row in rows])
    ve = np.array([row["v_profile_over_sqrt_gA_err"] for row in rows])
    v0 = np.array([row["v0"] for row in rows])
    v0e = np.array([row["v0_err"] for row in rows])
    summary = {
        "a_over_D": runs[0].a, "N": [r.N for r in runs], "n_runs": len(runs),
        "width_over_D": float(runs[0].scene["width"]),
        "seeds": [int(r.scene["seed"]) for r in runs],
        "W": pooled["W"], "W_err": pooled["W_err"],
        "W_err_over_runs": pooled["W_err_over_runs"], "W_runs": pooled["W_runs"],
        "W_mass": m * pooled["W"], "W_mass_err": m * pooled["W_err"],
        "n_exits": pooled["n_exits"], "steady_duration": pooled["duration"],
        "halves": [row["halves"] for row in rows],
        "blocking": [blocking_curve(r.exits.t, t0, r.t_end) for r, t0 in zip(runs, skips)],
        "n_b": float(np.mean(nb)),
        "phi_b": float(np.mean(nb) * np.pi * (0.5 * runs[0].model["D"]) ** 2),
        # 1 for the triangular crystal at contact
        "n_b_over_close_packed": float(np.mean(nb) / close_packing_density(runs[0].model["D"])),
        "xi": rows[0]["xi"],
        "v_profile_over_sqrt_gA": np.nanmean(v, axis=0),
        "v_profile_over_sqrt_gA_err": np.sqrt(np.nansum(ve ** 2, axis=0)) / len(rows),
        "phi_profile": np.mean([row["phi_profile"] for row in rows], axis=0),
        "flux_profile": np.mean([row["flux_profile"] for row in rows], axis=0),
        "v0": float(np.mean(v0)), "v0_err": float(np.sqrt(np.sum(v0e ** 2)) / len(v0)),
        "v0_over_sqrt_gA": float(np.mean([row["v0_over_sqrt_gA"] for row in rows])),
        "exit_speed_over_sqrt_gA": float(np.mean([row["exit_speed_over_sqrt_gA"]
                                                  for row in rows])),
        "W_from_profiles": float(np.mean([row["W_from_profiles"] for row in rows])),
        "peak_overlap_disk_disk_over_D": max(row["peak_overlap_disk_disk_over_D"]
                                             for row in rows),
        "peak_overlap_disk_wall_over_D": max(row["peak_overlap_disk_wall_over_D"]
                                             for row in rows),
        "t_skip": [row["t_skip"] for row in rows], "t_end": [row["t_end"] for row in rows],
        "t_skip_uncapped": [startup_time(r, scale) for r in runs],
    }
    summary["rate_error"] = rate_error(summary)
    summary["unsteady_seeds"] = unsteady_runs(summary)
    return summary


def fit_or_none(a, W, W_err, n_b, g, D, exponent):
    """fit_beverloo, or None (with the reason in `skipped`) when it cannot
    be fitted (too few holes, no convergence)."""
    try:
        return fit_beverloo(a, W, W_err, n_b, g, D, exponent=exponent)
    except (ValueError, RuntimeError):
        return None


def rate_error(hole: dict) -> float:
    """A hole's flow-rate error [disks/T]: the larger of its blocked-window
    error and its seeds' scatter (W_err, W_err_over_runs), the one the
    data support."""
    return float(max(hole["W_err"], hole.get("W_err_over_runs", 0.0)))


def unsteady_runs(hole: dict, level: float = 0.95) -> list[int]:
    """The seeds of a hole's runs whose steady window's two halves differ in
    rate beyond their `level` interval (`hole_summary`'s halves, Student's t
    on the difference's diff_dof): runs whose window may hold part of a
    transient."""
    return [seed for seed, h in zip(hole["seeds"], hole["halves"])
            if abs(h["diff"]) > coverage_factor(level, h.get("diff_dof")) * h["diff_err"]]


def law(holes: list[dict], g: float, D: float) -> dict:
    """The Beverloo law over the holes' summaries: one bulk density (the
    mean over the holes: it differs between holes by less than its
    scatter), each hole weighed by its rate_error; the fits with the
    exponent free and at 3/2, each free fit again without each hole in
    turn (`free_without`: how much one hole decides the exponent), the
    linearised form, and v0 ~ A^beta."""
    a = np.array([h["a_over_D"] for h in holes])
    W = np.array([h["W"] for h in holes])
    W_err = np.array([rate_error(h) for h in holes])
    n_b = float(np.mean([h["n_b"] for h in holes]))
    v0 = np.array([h["v0"] for h in holes])
    v0_err = np.array([h["v0_err"] for h in holes])
    without = []
    for k in range(len(a)):   # a fit that cannot be made (too few holes) is left out
        keep = np.arange(len(a)) != k
        f = fit_or_none(a[keep], W[keep], W_err[keep], n_b, g, D, None)
        if f is not None:
            without.append({"a_left_out": float(a[k]), "exponent": f["exponent"],
                            "exponent_err": f["exponent_err"], "k": f["k"],
                            "k_err": f["k_err"], "chi2_dof": f["chi2_dof"]})
    return {"a": a, "W": W, "W_err": W_err, "n_b": n_b, "v0": v0, "v0_err": v0_err,
            "free": fit_or_none(a, W, W_err, n_b, g, D, None),
            "fixed": fit_or_none(a, W, W_err, n_b, g, D, 1.5),
            "free_without": without,
            "linearised": linearised(a, W, W_err, n_b, g, D) if len(a) >= 2 else None,
            "velocity_scaling": (power_law_fit(a * D, v0, v0_err)
                                 if len(a) >= 3 and np.all(np.isfinite(v0)) else None)}


def rate_ratios(baseline: list[dict], control: list[dict], level: float = 0.95) -> list[dict]:
    """The control's flow rate over the baseline's at each hole both built
    (`hole_summary` rows, matched by a_over_D). The baseline's error is the
    larger of its blocked-window error and its seeds' scatter (W_err,
    W_err_over_runs), the control's its W_err; the ratio's error adds the
    two relative errors in quadrature, and it is resolved from 1 where its
    normal `level` interval excludes 1. W in disks per unit time; the ratio
    is dimensionless."""
    z = coverage_factor(level)
    by_a = {h["a_over_D"]: h for h in baseline}
    out = []
    for c in control:
        b = by_a.get(c["a_over_D"])
        if b is None:
            continue
        b_err = rate_error(b)
        r = c["W"] / b["W"]
        r_err = r * float(np.hypot(c["W_err"] / c["W"], b_err / b["W"]))
        out.append({"a_over_D": c["a_over_D"], "W_baseline": b["W"], "W_baseline_err": b_err,
                    "W": c["W"], "W_err": c["W_err"], "ratio": r, "ratio_err": r_err,
                    "resolved_from_1": bool(abs(r - 1.0) > z * r_err)})
    return out


def head_dependence(head, v0, v0_err, g: float, level: float = 0.95) -> dict:
    """Does the outlet velocity of a constant-head silo depend on its head?
    Runs of one silo filled to heads `head` [L], each with its outlet
    centre velocity v0 and that velocity's own error v0_err [L/T] (over the
    run's time windows). v0 against sqrt(head): the line weighted by
    1/v0_err, its slope [sqrt(L)/T] with the standard error from the
    scatter about the line (numpy's scaled covariance), the slope's
    `level` interval (Student's t on n - 2 degrees of freedom) and whether
    it excludes 0, the slope over Torricelli's sqrt(2 g) (a fluid's v =
    sqrt(2 g h)); and the heads' spread: v0's standard deviation over the
    runs, over its mean and over the largest and the smallest error bar.
    Where no slope is resolved, that spread is the scatter from run to run
    if v0 does not depend on the head, which error bars smaller than it
    understate. Slopes are nan with fewer than 3 runs, the spread with
    fewer than 2."""
    h, v, e = (np.asarray(x, dtype=float) for x in (head, v0, v0_err))
    n = h.size
    torricelli = float(np.sqrt(2.0 * g))
    out = {"torricelli_slope": torricelli, "n_runs": n, "level": level,
           "slope_v0_vs_sqrt_h": float("nan"), "slope_err": float("nan"),
           "slope_dof": n - 2, "slope_interval": [float("nan")] * 2,
           "slope_resolved": False, "slope_over_torricelli": float("nan")}
    if n >= 3:
        coef, cov = np.polyfit(np.sqrt(h), v, 1, w=1 / np.maximum(e, 1e-9), cov=True)
        slope, err = float(coef[0]), float(np.sqrt(cov[0, 0]))
        half = coverage_factor(level, n - 2) * err
        out.update(slope_v0_vs_sqrt_h=slope, slope_err=err,
                   slope_interval=[slope - half, slope + half],
                   slope_resolved=bool(abs(slope) > half),
                   slope_over_torricelli=slope / torricelli)
    sd = float(np.std(v, ddof=1)) if n >= 2 else float("nan")
    out["v0_spread"] = {"sd": sd, "over_mean": sd / float(np.mean(v)) if n else float("nan"),
                        "over_error_bars": [sd / float(e.max()), sd / float(e.min())]
                        if n >= 2 else [float("nan")] * 2}
    return out


def paired_differences(baseline: list[dict], control: list[dict], tolerance: float,
                       quantities=("v0", "W"), level: float = 0.95) -> dict:
    """Two models' silos run alike, one run a head (silo_depth points,
    matched by N): per head the control's relative difference from the
    baseline in each quantity (v0 [L/T], W [disks/T]); per quantity their
    mean and its `level` interval over the heads (Student's t, the heads
    taken as alike: their own scatter, not the runs' error bars, which
    can understate it), whether the interval excludes 0 (`resolved`) and
    whether it still does with every quantity tested at once (Bonferroni:
    1 - (1 - level) / quantities each, `jointly_resolved`); and `within`:
    every interval inside +-tolerance (the two are then the same model at
    that tolerance). Relative differences are fractions."""
    from .results import mean_interval
    by_n = {p["N"]: p for p in control}
    rows = [{"N": a["N"], **{q: by_n[a["N"]][q] / a[q] - 1.0 for q in quantities}}
            for a in baseline if a["N"] in by_n]
    joint = 1.0 - (1.0 - level) / len(quantities)
    out = {"rows": rows, "level": level, "joint_level": joint, "tolerance": tolerance,
           "resolved": [], "jointly_resolved": []}
    for q in quantities:
        values = [r[q] for r in rows]
        m, m_joint = mean_interval(values, level), mean_interval(values, joint)
        out[q] = m
        if m["interval"][0] > 0 or m["interval"][1] < 0:
            out["resolved"].append(q)
        if m_joint["interval"][0] > 0 or m_joint["interval"][1] < 0:
            out["jointly_resolved"].append(q)
    out["within"] = all(-tolerance < out[q]["interval"][0] and out[q]["interval"][1] < tolerance
                        for q in quantities)
    return out

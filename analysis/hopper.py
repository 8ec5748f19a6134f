"""Discharge through a hole in the floor (decks/hopper.in).

Exits: the deck logs every disk a few steps after it fell below the exit
plane (exits.dump); below the floor nothing touches it, so its free fall is
extrapolated back to the moment it crossed the hole's plane y = 0, which
gives the exit time, position and velocity at the crossing itself.

Units: lengths in L, times in tau = L sqrt(m/kT), velocities in L/tau;
exit speeds are downward (positive) vertical velocities at y = 0.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from pathlib import Path

import numpy as np

from .structure import pairs_within
from .trajectory import Trajectory, DataError, read_text_dump

IN_PLAY = 1  # the type of a disk in play
PARKED = 2  # the type of a disk taken out of play
# HOPPER RESULT "ended" codes (decks/common/discharge.in)
T_MAX, EMPTIED, JAMMED, N_STOP = 0, 1, 2, 3


@dataclass(frozen=True)
class Exits:
    """One row per disk that left, in order of exit time.

    id; step: the step it was logged; t, x, vx, vy: at the crossing of y = 0.
    """

    id: np.ndarray
    step: np.ndarray
    t: np.ndarray
    x: np.ndarray
    vx: np.ndarray
    vy: np.ndarray

    @property
    def speed(self) -> np.ndarray:
        """Downward exit velocity -vy [L/tau]."""
        return -self.vy

    def __len__(self) -> int:
        return len(self.id)


def read_exit_log(path: str | Path) -> np.ndarray:
    """(K, 6) rows step, id, x, y, vx, vy of an exits.dump; checks that every
    frame is whole (a killed run's log ends mid-frame)."""
    log = read_text_dump(path, "exit log", allow_empty=True)
    if len(log.frame) == 0:
        return np.empty((0, 6))
    return np.column_stack([log.steps[log.frame]] +
                           [log[c] for c in ("id", "x", "y", "vx", "vy")]).astype(float)


def exits_at_crossing(log: np.ndarray, dt: float, g: float,
                      free_fall: bool = True) -> Exits:
    """Extrapolate each logged free fall back to y = 0.

    A disk logged at (y < 0, vy < 0) crossed y = 0 a time s earlier, with
    y = vy s + g s^2 / 2, so s = (-vy - sqrt(vy^2 + 2 g y)) / g. A disk
    slower than any free fall from y = 0 (vy^2 + 2 g y < 0) was held back
    below it by the hole's edge (a frictional disk rubbing it, or a small
    disk of a polydisperse bed reaching the edge's side): its crossing is
    taken at its logged speed, s = y / vy.
    With free_fall False (a cohesive liquid's jet is still bound to the
    liquid above; a tapped silo, whose gravity changes during each tap), the
    exits are taken as logged, within exit_every steps of the crossing.
    """
    step, ids, x, y, vx, vy = log.T
    if np.any(y >= 0):
        raise DataError("an exit was logged above the hole's plane")
    if free_fall:
        if np.any(vy >= 0):
            raise DataError("an exit log row is not falling (vy >= 0)")
        disc = vy**2 + 2.0 * g * y
        held = disc < 0
        s = y / vy
        if g > 0:
            s = np.where(held, s, (-vy - np.sqrt(np.where(held, 0.0, disc))) / g)
    else:
        s = np.zeros_like(y)
    order = np.argsort(step * dt - s, kind="stable")
    return Exits(ids[order].astype(int), step[order].astype(int),
                 (step * dt - s)[order], (x - vx * s)[order], vx[order],
                 (vy + g * s)[order])


def check_conservation(traj: Trajectory, exits: Exits, exit_log: Path) -> np.ndarray:
    """Every disk is in play or parked in every frame, and the parked disks
    are exactly those logged as leaving by then, each logged once. Returns
    (F,) disks out; DataError naming the file that disagrees."""
    ids, counts = np.unique(exits.id, return_counts=True)
    if np.any(counts > 1):
        raise DataError(f"{exit_log}: disk {ids[counts > 1][0]} is logged as leaving "
                        "more than once")
    other = ~np.isin(traj.types, (IN_PLAY, PARKED))
    if other.any():
        k = int(np.argmax(other.any(axis=1)))
        raise DataError(f"{traj.path}: frame at step {traj.steps[k]} holds disks of type "
                        f"{sorted(set(traj.types[k][other[k]].tolist()))}, neither in play "
                        f"({IN_PLAY}) nor parked ({PARKED})")
    out = np.empty(traj.n_frames, dtype=int)
    for k in range(traj.n_frames):
        parked = set(traj.ids[traj.types[k] == PARKED].tolist())
        # a frame written at a logging step precedes that step's parking
        logged = set(exits.id[exits.step < traj.steps[k]].tolist())
        if parked != logged:
            unlogged, unparked = sorted(parked - logged), sorted(logged - parked)
            raise DataError(
                f"{exit_log}: at the frame of step {traj.steps[k]} of {traj.path.name}, "
                f"{len(unlogged)} parked disks were never logged as leaving "
                f"{unlogged[:3]} and {len(unparked)} logged disks are not parked "
                f"{unparked[:3]}: the exit log is cut or the run lost disks")
        out[k] = len(parked)
    return out


def running_mean(v: np.ndarray, window: int) -> np.ndarray:
    """Mean of the last `window` exits at each exit (fewer at the start)."""
    c = np.concatenate([[0.0], np.cumsum(v)])
    k = np.arange(1, len(v) + 1)
    lo = np.maximum(k - window, 0)
    return (c[k] - c[lo]) / (k - lo)


def discharge_rate(t_exit: np.ndarray, t_edges: np.ndarray) -> np.ndarray:
    """Disks out per unit time in each interval of t_edges [1/tau]."""
    counts, _ = np.histogram(t_exit, bins=t_edges)
    return counts / np.diff(t_edges)


@dataclass(frozen=True)
class Stages:
    """Times [tau] that split the discharge: the first (free-fall wedge)
    stage is [0, t1), the steady one [t1, t2), the final one [t2, end]."""

    t1: float
    t2: float
    plateau_speed: float
    plateau_rate: float


def find_stages(exits: Exits, window: int = 25, rate_bin: float = 0.05,
                rise: float = 0.9, fall: float = 0.5) -> Stages:
    """Stages from the exit speed and the rate.

    The plateau speed is the median exit speed of the middle half of the
    exits; stage 1 ends when the running mean (over `window` exits) first
    reaches `rise` times it. The plateau rate is the median rate (bins of
    `rate_bin`) from t1 to the time of the median exit; stage 3 begins at the
    first bin after that in which the rate falls below `fall` times it.
    """
    n = len(exits)
    if n < 4 * window:
        raise DataError(f"{n} disks left through the hole, too few to find the stages "
                        f"of a discharge (at least {4 * window}): the hole jammed or the "
                        "run ended early; a wider hole, a longer t_max or no friction "
                        "lets more out")
    v = exits.speed
    plateau_v = float(np.median(v[n // 4: 3 * n // 4]))
    mean = running_mean(v, window)
    t1 = float(exits.t[np.argmax(mean >= rise * plateau_v)])
    edges = np.arange(0.0, exits.t[-1] + rate_bin, rate_bin)
    rate = discharge_rate(exits.t, edges)
    centres = 0.5 * (edges[1:] + edges[:-1])
    t_mid = float(np.median(exits.t))
    steady = (centres >= t1) & (centres <= t_mid)
    plateau_r = float(np.median(rate[steady])) if steady.any() else float(rate.max())
    late = np.flatnonzero((centres > t_mid) & (rate < fall * plateau_r))
    t2 = float(edges[late[0]]) if late.size else float(exits.t[-1])
    return Stages(t1, t2, plateau_v, plateau_r)


def stage_statistics(exits: Exits, stages: Stages) -> list[dict]:
    """Mean, spread and count of the exit speed in each stage."""
    bounds = [(0.0, stages.t1), (stages.t1, stages.t2),
              (stages.t2, np.inf)]
    out = []
    for name, (lo, hi) in zip(("wedge", "steady", "final"), bounds):
        sel = (exits.t >= lo) & (exits.t < hi)
        v = exits.speed[sel]
        out.append({"stage": name, "t_start": lo, "t_end": min(hi, float(exits.t[-1])),
                    "n": int(sel.sum()),
                    "v_mean": float(v.mean()) if v.size else float("nan"),
                    "v_std": float(v.std()) if v.size else float("nan"),
                    "v_sem": float(v.std() / np.sqrt(v.size)) if v.size > 1
                    else float("nan")})
    return out


def fill_height(pos: np.ndarray, in_play: np.ndarray, D: float, width: float,
                bin_width: float = 2.0, touch: float | None = None) -> float:
    """Mean height of the bed's free surface [L]: over columns of
    bin_width*D, the top of the highest disk that has a neighbour within
    `touch` (default 1.05 D: touching; flying disks are ignored); columns
    without such a disk count as 0."""
    p = pos[in_play]
    if len(p) < 2:
        return 0.0
    pairs = pairs_within(p, touch or 1.05 * D)
    resting = np.zeros(len(p), dtype=bool)
    resting[pairs.ravel()] = True
    edges = np.arange(0.0, width + 1e-12, bin_width * D)
    col = np.clip(np.digitize(p[resting, 0], edges) - 1, 0, len(edges) - 2)
    tops = np.zeros(len(edges) - 1)
    np.maximum.at(tops, col, p[resting, 1] + 0.5 * D)
    return float(tops.mean())


def region_above_hole(pos: np.ndarray, vel: np.ndarray, in_play: np.ndarray,
                      centre: float, width: float, height: float) -> dict:
    """Number density [1/L^2], granular temperature T = m <|v - <v>|^2> / 2
    (m = 1, 2D) and count of the disks in the box |x - centre| < width/2,
    0 < y < height."""
    sel = in_play & (np.abs(pos[:, 0] - centre) < 0.5 * width) \
        & (pos[:, 1] > 0) & (pos[:, 1] < height)
    n = int(sel.sum())
    if n < 2:
        return {"n": n, "density": n / (width * height), "T": float("nan")}
    dv = vel[sel] - vel[sel].mean(axis=0)
    return {"n": n, "density": n / (width * height),
            "T": float(0.5 * (dv**2).sum(axis=1).mean())}


def depth_slope(v: np.ndarray, h: np.ndarray) -> tuple[float, float]:
    """Least-squares slope of v against sqrt(h), and its standard error."""
    x = np.sqrt(h)
    if len(v) < 3 or np.ptp(x) == 0:
        return float("nan"), float("nan")
    A = np.column_stack([x, np.ones_like(x)])
    coef, res, *_ = np.linalg.lstsq(A, v, rcond=None)
    dof = len(v) - 2
    sigma2 = float(res[0]) / dof if res.size else 0.0
    cov = sigma2 * np.linalg.inv(A.T @ A)
    return float(coef[0]), float(np.sqrt(cov[0, 0]))


def first_frame_out(out: np.ndarray, n_atoms: int, fraction: float) -> int | None:
    """The first frame with at least `fraction` of the n_atoms disks out
    (out: the disks out at each frame); None when no frame has (a jam, or
    a run cut short)."""
    reached = np.flatnonzero(np.asarray(out) >= fraction * n_atoms)
    return int(reached[0]) if reached.size else None


@dataclass(frozen=True)
class HopperRun:
    """A finished hopper run: its directory, record, model and scene
    parameters, the trajectory, the exits, the frame times [tau] and disks
    out per frame."""

    path: Path
    record: dict
    model: dict
    scene: dict
    result: dict
    traj: Trajectory
    exits: Exits
    t: np.ndarray
    out: np.ndarray

    @property
    def a(self) -> float:
        return self.scene["a"]

    @cached_property
    def fill_heights(self) -> np.ndarray:
        """(F,) mean free-surface height of every frame [L], computed once
        (the figures and steady_summary all use it)."""
        touch = self.model.get("touch")
        return np.array([fill_height(p, ty == 1, self.model["D"], self.scene["L"],
                                     touch=touch)
                         for p, ty in zip(self.traj.pos, self.traj.types)])

    def above_hole(self, height_in_D: float = 5.0) -> list[dict]:
        """region_above_hole of every frame: the hole's width, 5 D high."""
        D, L = self.model["D"], self.scene["L"]
        return [region_above_hole(p, v, ty == 1, 0.5 * L, self.a * D, height_in_D * D)
                for p, v, ty in zip(self.traj.pos, self.traj.vel, self.traj.types)]


def load(rundir: str | Path) -> HopperRun:
    """Read a finished hopper run and check that no disk was lost or logged
    twice (raises DataError otherwise)."""
    from . import contact
    from .trajectory import load_run, read_printed, read_printed_lines

    record, traj = load_run(rundir)
    try:
        model = contact.read_contact_model(rundir)
    except DataError:  # decks/fluid_hopper.in: a Lennard-Jones liquid
        model = read_printed(rundir, "FLUID MODEL")
    scene = read_printed(rundir, "HOPPER PARAMETERS")
    result = read_printed(rundir, "HOPPER RESULT")
    tapped = bool(read_printed_lines(rundir, "HOPPER JAM"))
    exits = exits_at_crossing(read_exit_log(Path(rundir) / "exits.dump"),
                              model["dt"], model["g"],
                              free_fall=bool(model.get("free_fall", 1)) and not tapped)
    out = check_conservation(traj, exits, Path(rundir) / "exits.dump")
    if int(result["n_out"]) != len(exits):
        raise DataError(f"{Path(rundir) / 'exits.dump'}: holds {len(exits)} exits, but the "
                        f"run's HOPPER RESULT counts {int(result['n_out'])} disks out")
    t = (traj.steps - traj.steps[0]) * model["dt"]
    return HopperRun(Path(rundir), record, model, scene, result, traj, exits, t, out)


def steady_summary(run: HopperRun, window: int = 25) -> dict:
    """The paper's fig 6 numbers for one run: steady-stage mean exit speed,
    its standard error, v / sqrt(g a), rate, and the slope of v against
    sqrt(fill height) in the steady stage (with Torricelli's sqrt(2 g))."""
    g, D = run.model["g"], run.model["D"]
    try:
        stages = find_stages(run.exits, window=window)
    except DataError as err:
        raise DataError(f"{run.path}: {err}") from None
    stats = stage_statistics(run.exits, stages)
    steady = stats[1]
    h = np.interp(run.exits.t, run.t, run.fill_heights)
    sel = (run.exits.t >= stages.t1) & (run.exits.t < stages.t2)
    slope, slope_err = depth_slope(run.exits.speed[sel], h[sel])
    duration = stages.t2 - stages.t1
    return {
        "a_over_D": run.a,
        "v_mean": steady["v_mean"], "v_std": steady["v_std"], "v_sem": steady["v_sem"],
        "v_over_sqrt_ga": steady["v_mean"] / np.sqrt(g * run.a * D),
        "depth_slope": slope, "depth_slope_err": slope_err,
        "torricelli_slope": float(np.sqrt(2 * g)),
        "rate": steady["n"] / duration if duration > 0 else float("nan"),
        "steady_fraction": steady["n"] / run.traj.n_atoms,
        "stages": stats, "t1": stages.t1, "t2": stages.t2,
        "n_out": len(run.exits), "N": run.traj.n_atoms,
        # the head the discharge starts from, in hole widths and box widths
        "fill_start_over_a": float(run.fill_heights[0] / (run.a * D)),
        "fill_start_over_width": float(run.fill_heights[0] / run.scene["L"]),
    }


DEPTH_BINS = 8


def depth_curve(run: HopperRun, n_bins: int = DEPTH_BINS) -> dict:
    """Steady-stage exit velocity binned by fill height (exits of one fill
    height in the order they left), normalised by the initial fill height
    h0 and Torricelli's sqrt(2 g h0), and the exponent of v ~ h^b fitted
    on log axes; t_half: the median exit time [T]."""
    summary = steady_summary(run)
    heights = run.fill_heights
    h0 = heights[0]
    v0 = np.sqrt(2 * run.model["g"] * h0)
    h = np.interp(run.exits.t, run.t, heights)
    sel = (run.exits.t >= summary["t1"]) & (run.exits.t < summary["t2"]) & (h > 0)
    # a stable sort: exits share fill heights (the height is sampled, the
    # exits are not), and an unstable sort orders such ties by its
    # implementation (numpy's AVX-512 sort differs from its other one), which
    # moved exits between bins from one machine to another
    bins = [b for b in np.array_split(np.argsort(h[sel], kind="stable"), n_bins) if len(b)]
    if len(bins) < 3:
        raise DataError(f"{run.path}: {int(sel.sum())} exits in the steady stage, too few "
                        "to bin by fill height: the hole jammed or the run was cut short")
    hb = np.array([h[sel][b].mean() for b in bins]) / h0
    vb = np.array([run.exits.speed[sel][b].mean() for b in bins]) / v0
    eb = np.array([run.exits.speed[sel][b].std() / np.sqrt(len(b)) for b in bins]) / v0
    exponent, cov = np.polyfit(np.log(hb), np.log(vb), 1, cov=True)
    t_half = float(np.median(run.exits.t))
    return {"h_over_h0": hb, "v_over_torricelli0": vb, "v_err": eb,
            "exponent": float(exponent[0]), "exponent_err": float(np.sqrt(cov[0, 0])),
            "h0": h0, "v0": v0, "t_half": t_half, "summary": summary}


def depth_bins(run: HopperRun, row: dict, n_bins: int = DEPTH_BINS) -> dict:
    """The steady stage's exits (row: steady_summary) in n_bins bins of
    fill height: sqrt(h) [sqrt(L)], mean exit speed and its standard error
    [L/T] per bin."""
    ex = run.exits
    h = np.interp(ex.t, run.t, run.fill_heights)
    sel = (ex.t >= row["t1"]) & (ex.t < row["t2"])
    bins = np.array_split(np.argsort(h[sel], kind="stable"), n_bins)   # ties: depth_curve
    return {"sqrt_h": [np.sqrt(h[sel][b]).mean() for b in bins if len(b)],
            "v": [ex.speed[sel][b].mean() for b in bins if len(b)],
            "v_err": [ex.speed[sel][b].std() / np.sqrt(len(b)) for b in bins if len(b)]}


def above_hole_series(run: HopperRun) -> dict:
    """The region above the hole (HopperRun.above_hole) frame by frame:
    the fraction of disks out, density / n_c, kT and alpha = m g D / kT."""
    from .structure import close_packing_density
    state = run.above_hole()
    nc = close_packing_density(run.model["D"])
    temp = np.array([s["T"] for s in state])
    return {"fraction_out": run.out / run.traj.n_atoms,
            "density_over_nc": np.array([s["density"] for s in state]) / nc,
            "T": temp, "alpha": run.model["g"] * run.model["D"] / temp, "a_over_D": run.a}


def ensemble_summary(rows: list[dict]) -> dict:
    """One hole's steady_summary rows over its seeds (beds): each number's
    mean and its standard error over the seeds (v_sem; the seeds' spread,
    which holds the run-to-run noise the exits' own standard error does not),
    the per-seed values, and the first seed's stages for the figure."""
    from .results import ensemble
    n = len(rows)
    out = {**rows[0], **ensemble(rows, ("v_mean", "v_over_sqrt_ga", "depth_slope", "rate",
                                        "steady_fraction", "fill_start_over_a",
                                        "fill_start_over_width"))}
    out["v_sem"] = out.pop("v_mean_sem")
    out["depth_slope_err"] = out.pop("depth_slope_sem")
    out["exit_sem"] = float(np.sqrt(np.mean([r["v_sem"] ** 2 for r in rows])) / np.sqrt(n))
    return out

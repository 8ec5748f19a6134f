"""The free surface of a draining bed (a decks/hopper.in run with friction,
fig 3): its profiles, the dip's tip angles, the residual pile's angle of
repose, and the boundary between flowing and resting disks (also of fig 5's
discharge of the paper's own disks, where the paper reads its angle).

Lengths in L, angles in degrees, times in tau; a disk flows when faster
than ACTIVE_SPEED sqrt(g D).
"""
from __future__ import annotations

import numpy as np

from . import settling, structure, surface
from .hopper import JAMMED, HopperRun

N_PROFILES = 7
# a disk flows when faster than ACTIVE_SPEED sqrt(g D). Off the flow the
# beds are not at rest: with frictionless walls they creep towards the
# hole (as the paper says of its own), so the threshold lies between that
# creep and the flow, whose median speeds each reading records
# (active_boundary_at), and the angle is read again at SPEED_FACTORS
# multiples of it to show how much the choice moves it
ACTIVE_SPEED = 0.5
SLOW_RUN = 3         # slow disks in a row, outward from the hole, that end the flow
SPEED_FACTORS = (0.6, 1.4)  # the threshold's multiples its sensitivity is read at
ACTIVE_AT = 0.3      # fraction of the disks out when the boundary is taken
MIN_DIP_D = 2.0      # a surface dips where it lies this many D below its rims


def profile_frames(out: np.ndarray, n: int = N_PROFILES, flowing: float = 0.95) -> np.ndarray:
    """The frames a drain's profiles are taken at: n - 1 evenly from the
    first frame to the one where `flowing` of the run's exits are out (the
    dip forms and descends while the bed flows; a drain that then creeps
    for seconds would otherwise leave its few frames to the residual pile)
    and the last frame, the pile. out: the disks out at each frame."""
    out = np.asarray(out)
    last = len(out) - 1
    end = int(np.argmax(out >= flowing * out[-1])) if out[-1] > 0 else last
    return np.unique(np.append(np.linspace(0, end, n - 1).astype(int), last))


def profiles_and_tips(run: HopperRun) -> tuple[list[dict], list[dict]]:
    """The free surface h(x) and its dip at the profile frames."""
    D, L = run.model["D"], run.scene["L"]
    height = 0.9 * L
    frames = profile_frames(run.out)
    profiles, tips = [], []
    for k in frames:
        play = run.traj.types[k] == 1
        x, h = surface.free_surface(run.traj.pos[k][play], D, L, height)
        dip = surface.find_dip(x, h, margin=2 * D)
        profiles.append({"t": float(run.t[k]), "out": int(run.out[k]), "x": x, "h": h})
        # shallower than MIN_DIP_D: a lattice surface's own roughness, no dip
        tips.append({"t": float(run.t[k]), "x": dip.x, "depth": dip.depth,
                     "dips": bool(dip.depth >= MIN_DIP_D * D),
                     "left": dip.left, "right": dip.right})
    return profiles, tips


def extract(run: HopperRun) -> dict:
    """A drained bed's surface profiles and tips, its angle of repose (nan
    when no pile is left to have one), the flowing/resting boundary when
    ACTIVE_AT of the disks are out, and the bed's crystalline fraction at
    the opening of the hole."""
    D, L = run.model["D"], run.scene["L"]
    N = run.traj.n_atoms
    profiles, tips = profiles_and_tips(run)
    repose = flank_mean(tips[-1]["left"], tips[-1]["right"])
    crystalline = settling.bed_summary(run.traj.pos[0], run.traj.radius[0], D, L)[
        "crystalline_fraction"]
    return {"profiles": profiles, "tips": tips, "repose_angle_deg": repose,
            "crystalline_fraction": crystalline, "active": active_boundary_at(run),
            "disks_left": int(N - run.out[-1]), "N": N}


def active_boundary_at(run: HopperRun, fraction: float = ACTIVE_AT,
                       speed: float = ACTIVE_SPEED) -> dict:
    """The boundary between the flowing disks (faster than `speed`
    sqrt(g D)) and the resting ones, in the first frame with `fraction` of
    the disks out (`frame`): its time t [T], the heights of the rows it is
    read at, its x on either side of the hole [L] and each flank's angle
    from the horizontal [deg] (analysis.surface.active_boundary, walked out
    from the hole; nan where a flank has too few rows). `resting_speed`
    and `flowing_speed` [sqrt(g D)]: the median speeds of the rows' disks
    beyond the boundary and within it, the contrast the threshold splits.
    A run that never has that many out (a jam) has no such frame: `frame`
    None and every number nan. The paper reads its fig 5's "sharp boundary
    between the active regime and the passive regime" as 60 degrees."""
    D, L = run.model["D"], run.scene["L"]
    rows = np.arange(1, 25) * structure.ROW * D
    k = run.first_frame_out(fraction)
    if k is None:
        nan = np.full(len(rows), np.nan)
        return {"frame": None, "t": float("nan"), "rows": rows, "left": nan, "right": nan,
                "angle_left": float("nan"), "angle_right": float("nan"),
                "resting_speed": float("nan"), "flowing_speed": float("nan")}
    play = run.traj.types[k] == 1
    pos, vel = run.traj.pos[k][play], run.traj.vel[k][play]
    unit = np.sqrt(run.model["g"] * D)
    left, right, a_left, a_right = surface.active_boundary(
        pos, vel, D, L, 0.5 * L, speed * unit, rows, SLOW_RUN)
    inside, outside = split_at_boundary(pos, D, 0.5 * L, rows, left, right)
    v = np.hypot(vel[:, 0], vel[:, 1]) / unit
    return {"frame": k, "t": float(run.t[k]), "rows": rows, "left": left, "right": right,
            "angle_left": a_left, "angle_right": a_right,
            "resting_speed": median(v[outside]), "flowing_speed": median(v[inside])}


def split_at_boundary(pos: np.ndarray, D: float, centre: float, rows: np.ndarray,
                      left: np.ndarray, right: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Masks of the disks within one D band of `rows` [L] that lie between
    a row's boundary on their side of `centre` and the centre (left, right
    [L], inclusive), and of those beyond it; a side without a boundary
    (nan) lies all beyond."""
    x = pos[:, 0]
    inside = np.zeros(len(pos), bool)
    outside = np.zeros(len(pos), bool)
    for y, lo, hi in zip(rows, left, right):
        band = np.abs(pos[:, 1] - y) < 0.5 * D
        # a comparison with nan is False: a side without a boundary has no inside
        within = np.where(x < centre, x >= lo, x <= hi)
        inside |= band & within
        outside |= band & ~within
    return inside, outside


def median(v: np.ndarray) -> float:
    """The median of v; nan when v is empty."""
    return float(np.median(v)) if len(v) else float("nan")


def flank_mean(left: float, right: float) -> float:
    """The mean of two flanks' angles [deg], the one where the other is nan,
    nan where both are."""
    flanks = [a for a in (left, right) if np.isfinite(a)]
    return float(np.mean(flanks)) if flanks else float("nan")


def boundary_angle(active: dict) -> float:
    """One run's flowing/resting boundary angle [deg] (active_boundary_at):
    the mean of its two flanks'."""
    return flank_mean(active["angle_left"], active["angle_right"])


def jammed(run: HopperRun) -> bool:
    """The hole jammed behind an arch while most of the bed was still in it
    (the residual piles then have no angle of repose to read)."""
    return int(run.result["ended"]) == JAMMED and run.result["n_in"] > 0.5 * run.traj.n_atoms

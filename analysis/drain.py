"""The free surface of a draining bed (a decks/hopper.in run with friction,
fig 3): its profiles, the dip's tip angles, the residual pile's angle of
repose, and the boundary between flowing and resting disks (also of fig 5's
discharge of the paper's own disks, where the paper reads its angle).

Lengths in L, angles in degrees, times in tau; a disk flows when faster
than ACTIVE_SPEED sqrt(g D).
"""
from __future__ import annotations

import numpy as np

from . import hopper, settling, structure, surface
from .hopper import JAMMED, HopperRun

N_PROFILES = 7
# a disk flows when faster than ACTIVE_SPEED sqrt(g D). Where the walls
# have no friction the whole bed drifts towards the hole (wall_drift), as
# the paper says of such beds, so the threshold is a choice, not the edge
# of a region at rest: the angle is read again at SPEED_FACTORS multiples
# of it and at other SLOW_RUNS to show how much the choice moves it. At the
# lowest of those the walk goes on through the drifting disks by the walls
ACTIVE_SPEED = 0.5
SLOW_RUN = 3         # slow disks in a row, outward from the hole, that end the flow
SPEED_FACTORS = (0.4, 0.6, 1.4, 2.0)
SLOW_RUNS = (1, 5)
WALL_BAND_D = 3.0    # the disks this many D from a side wall, whose drift wall_drift is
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
                       speed: float = ACTIVE_SPEED, slow_run: int = SLOW_RUN) -> dict:
    """The boundary between the flowing disks (faster than `speed`
    sqrt(g D)) and the slower ones, in the first frame with `fraction` of
    the disks out (`frame`): its time t [T], the heights of the rows it is
    read at, its x on either side of the hole [L] and each flank's angle
    from the horizontal [deg] (analysis.surface.active_boundary, walked out
    from the hole, ended by `slow_run` slow disks; nan where a flank has
    too few rows). `wall_drift` [sqrt(g D)]: wall_drift of the rows' disks,
    how far from rest the bed is where the flow ends, read without the
    threshold. A run that never has that many out (a jam) has no such
    frame: `frame` None and every number nan. The paper reads its fig 5's
    "sharp boundary between the active regime and the passive regime" as
    60 degrees."""
    D, L = run.model["D"], run.scene["L"]
    rows = np.arange(1, 25) * structure.ROW * D
    k = hopper.first_frame_out(run.out, run.traj.n_atoms, fraction)
    if k is None:
        nan = np.full(len(rows), np.nan)
        return {"frame": None, "t": float("nan"), "rows": rows, "left": nan, "right": nan,
                "angle_left": float("nan"), "angle_right": float("nan"),
                "wall_drift": float("nan")}
    play = run.traj.types[k] == 1
    pos, vel = run.traj.pos[k][play], run.traj.vel[k][play]
    unit = np.sqrt(run.model["g"] * D)
    left, right, a_left, a_right = surface.active_boundary(
        pos, vel, D, L, 0.5 * L, speed * unit, rows, slow_run)
    in_rows = surface.nearest_rows(pos[:, 1], rows, D) >= 0
    return {"frame": k, "t": float(run.t[k]), "rows": rows, "left": left, "right": right,
            "angle_left": a_left, "angle_right": a_right,
            "wall_drift": wall_drift(pos[in_rows], vel[in_rows], D, L) / unit}


def wall_drift(pos: np.ndarray, vel: np.ndarray, D: float, width: float) -> float:
    """The median velocity towards the hole's centre (x = width/2 on the
    floor) of the disks within WALL_BAND_D diameters of a side wall [L/T]:
    how fast the bed drifts towards the hole far from it (a rattle in
    place adds nothing on average); nan when no disk is there."""
    by_wall = np.minimum(pos[:, 0], width - pos[:, 0]) < WALL_BAND_D * D
    towards = np.array([0.5 * width, 0.0]) - pos[by_wall]
    towards /= np.linalg.norm(towards, axis=1)[:, None]
    drift = np.sum(vel[by_wall] * towards, axis=1)
    return float(np.median(drift)) if len(drift) else float("nan")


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

"""The free surface of a draining bed (a decks/hopper.in run with friction,
fig 3): its profiles, the dip's tip angles, the residual pile's angle of
repose, and the boundary between flowing and resting disks.

Lengths in L, angles in degrees, times in tau; a disk flows when faster
than ACTIVE_SPEED sqrt(g D).
"""
from __future__ import annotations

import numpy as np

from . import settling, structure, surface
from .hopper import JAMMED, HopperRun

N_PROFILES = 7
ACTIVE_SPEED = 0.2   # a disk flows when faster than this many sqrt(g D)
ACTIVE_AT = 0.3      # fraction of the disks out when the boundary is taken


def profiles_and_tips(run: HopperRun) -> tuple[list[dict], list[dict]]:
    """The free surface h(x) and its dip at N_PROFILES frames."""
    D, L = run.model["D"], run.scene["L"]
    height = 0.9 * L
    last = run.traj.n_frames - 1
    frames = np.unique(np.linspace(0, last, N_PROFILES).astype(int))
    profiles, tips = [], []
    for k in frames:
        play = run.traj.types[k] == 1
        x, h = surface.free_surface(run.traj.pos[k][play], D, L, height)
        dip = surface.find_dip(x, h, margin=2 * D)
        profiles.append({"t": float(run.t[k]), "out": int(run.out[k]), "x": x, "h": h})
        tips.append({"t": float(run.t[k]), "x": dip.x, "depth": dip.depth,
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
    final = tips[-1]
    flanks = [a for a in (final["left"], final["right"]) if np.isfinite(a)]
    repose = float(np.mean(flanks)) if flanks else float("nan")
    k = int(np.argmax(run.out >= ACTIVE_AT * N))
    play = run.traj.types[k] == 1
    rows = np.arange(1, 25) * structure.ROW * D
    speed = ACTIVE_SPEED * np.sqrt(run.model["g"] * D)
    left, right, a_left, a_right = surface.active_boundary(
        run.traj.pos[k][play], run.traj.vel[k][play], D, L, 0.5 * L, speed, rows)
    crystalline = settling.bed_summary(run.traj.pos[0], run.traj.radius[0], D, L)[
        "crystalline_fraction"]
    return {"profiles": profiles, "tips": tips, "repose_angle_deg": repose,
            "crystalline_fraction": crystalline,
            "active": {"t": float(run.t[k]), "rows": rows, "left": left, "right": right,
                       "angle_left": a_left, "angle_right": a_right},
            "disks_left": int(N - run.out[-1]), "N": N}


def jammed(run: HopperRun) -> bool:
    """The hole jammed behind an arch while most of the bed was still in it
    (the residual piles then have no angle of repose to read)."""
    return int(run.result["ended"]) == JAMMED and run.result["n_in"] > 0.5 * run.traj.n_atoms

"""Observables of a vibrated bed (decks/vibrate.in).

The deck writes vibrate.txt (t, floor height y_w, kinetic energy per disk,
centre-of-mass height) every frame beside its trajectory. Lengths in L,
times in tau, energies in kT.
"""
from __future__ import annotations

import numpy as np

from . import surface


def bed_height(pos: np.ndarray, D: float, width: float, floor_y: float,
               height: float) -> float:
    """Mean free-surface height above the floor [L]: the height the bed
    occupies (analysis.surface's half-close-packing surface, averaged over
    the columns away from the side walls)."""
    x, h = surface.free_surface(pos - [0.0, floor_y], D, width, height)
    inner = (x > 2 * D) & (x < width - 2 * D)
    return float(h[inner].mean())


def expansion(t: np.ndarray, heights: np.ndarray, t_from: float) -> float:
    """Mean of h(t)/h(0) - 1 over t >= t_from: the bed's volume expansion."""
    return float(np.mean(heights[t >= t_from]) / heights[0] - 1.0)


def floor_height(t: np.ndarray, A: float, omega: float) -> np.ndarray:
    """y_w(t) = A (1 - cos omega t) [L], decks/common/floor_motion.in."""
    return A * (1.0 - np.cos(omega * t))


def summary(traj, model: dict, scene: dict, t_from: float) -> dict:
    """Expansion of the bed and of its centre of mass above the floor,
    averaged over t >= t_from, from a vibrate.in trajectory."""
    D, L = model["D"], scene["L"]
    t = (traj.steps - traj.steps[0]) * model["dt"]
    y_w = floor_height(t, scene["A"], scene["omega"])
    h = np.array([bed_height(p, D, L, yw, L) for p, yw in zip(traj.pos, y_w)])
    com = traj.pos[:, :, 1].mean(axis=1) - y_w
    late = t >= t_from
    return {"t": t, "floor_y": y_w, "bed_height": h, "com_height": com,
            "expansion": expansion(t, h, t_from),
            "com_expansion": float(com[late].mean() / com[0] - 1.0),
            "Gamma": scene["Gamma"]}

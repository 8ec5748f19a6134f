"""Packing and order of a bed of disks under gravity.

Lengths are in the units of the positions (box sides L); densities are
given in units of the close-packing density n_c = 2 / (sqrt(3) D^2), the
number density of a perfect triangular lattice of disks of diameter D.

A layer is a horizontal band of height h = sqrt(3)/2 D, the row spacing of
the triangular lattice, counted from the floor at y = 0: a lattice resting
on the floor puts one row in each band.

Order: |psi6| alone does not tell a crystal from a dense liquid, whose
disks also sit among about six neighbours. A disk is crystalline when at
least MIN_SOLID_BONDS of its bonds join disks whose psi6 point the same way
(coherence Re(psi6_j conj psi6_k) / |psi6_j||psi6_k| above COHERENCE, and
|psi6| at least MIN_PSI6 at both ends), the
bond-order criterion of ten Wolde, Ruiz-Montero and Frenkel in 2D form. A
layer is ordered when at least half of its disks are crystalline.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

ROW = np.sqrt(3.0) / 2.0  # row spacing of the triangular lattice, in D
COHERENCE = 0.9           # psi6 alignment of a solid bond
MIN_PSI6 = 0.5            # |psi6| both ends of a solid bond need: without
                          # six-fold order a disk has no direction to align
MIN_SOLID_BONDS = 4       # solid bonds of a crystalline disk (of 6)
ORDERED_FRACTION = 0.5    # crystalline disks in an ordered layer
# elastic hard disks in equilibrium: liquid below area fraction 0.700,
# liquid-hexatic coexistence to 0.716, solid above 0.720 (Bernard and
# Krauth, PRL 107, 155704, 2011)
HARD_DISK_PHASES = {"liquid_below": 0.700, "solid_above": 0.720,
                    "source": "Bernard and Krauth, PRL 107, 155704, 2011"}


def close_packing_density(D: float) -> float:
    """n_c = 2 / (sqrt(3) D^2) [1/L^2]."""
    return 2.0 / (np.sqrt(3.0) * D**2)


def neighbour_pairs(pos: np.ndarray, D: float, cutoff: float = 1.2) -> np.ndarray:
    """(P, 2) index pairs of disks closer than cutoff*D (centre to centre).

    1.2 D takes the six touching neighbours of a triangular lattice and
    leaves out the next shell at sqrt(3) D.
    """
    return pairs_within(pos, cutoff * D)


def pairs_within(pos: np.ndarray, distance: float) -> np.ndarray:
    """(P, 2) index pairs of disks whose centres are closer than
    `distance` [L] (a k-d tree's query)."""
    # imported here: scipy.spatial takes 0.4 s to import, which every process
    # importing analysis would pay (a run's summary, a figure), pairing or not
    from scipy.spatial import cKDTree
    return cKDTree(pos).query_pairs(distance, output_type="ndarray")


def hexatic_order(pos: np.ndarray, D: float, cutoff: float = 1.2) -> np.ndarray:
    """Complex psi6 of every disk: the mean of exp(6 i theta) over its
    neighbours (theta: bond angle). |psi6| = 1 in a perfect triangular
    lattice; 0 for a disk without neighbours.
    """
    pairs = neighbour_pairs(pos, D, cutoff)
    psi = np.zeros(len(pos), dtype=complex)
    count = np.zeros(len(pos))
    if len(pairs):
        d = pos[pairs[:, 1]] - pos[pairs[:, 0]]
        bond = np.exp(6j * np.arctan2(d[:, 1], d[:, 0]))  # same both ways
        np.add.at(psi, pairs[:, 0], bond)
        np.add.at(psi, pairs[:, 1], bond)
        np.add.at(count, pairs.ravel(), 1.0)
    return np.divide(psi, count, out=np.zeros_like(psi), where=count > 0)


def crystalline(pos: np.ndarray, D: float, psi6: np.ndarray,
                cutoff: float = 1.2) -> np.ndarray:
    """(N,) bool: disks with at least MIN_SOLID_BONDS coherent bonds."""
    pairs = neighbour_pairs(pos, D, cutoff)
    solid = np.zeros(len(pos))
    if len(pairs):
        a, b = psi6[pairs[:, 0]], psi6[pairs[:, 1]]
        norm = np.abs(a) * np.abs(b)
        coherent = ((np.real(a * np.conj(b)) > COHERENCE * norm)
                    & (np.abs(a) >= MIN_PSI6) & (np.abs(b) >= MIN_PSI6))
        np.add.at(solid, pairs[coherent].ravel(), 1.0)
    return solid >= MIN_SOLID_BONDS


@dataclass(frozen=True)
class Layers:
    """Per-layer statistics, bottom first (nan for an empty band).

    y: band centres [L]; count: disks per band; density: number density / n_c;
    packing: area fraction; order: mean |psi6|; crystalline: fraction of
    crystalline disks.
    """

    y: np.ndarray
    count: np.ndarray
    density: np.ndarray
    packing: np.ndarray
    order: np.ndarray
    crystalline: np.ndarray


def layers(pos: np.ndarray, D: float, width: float, psi6: np.ndarray) -> Layers:
    """Bands of height sqrt(3)/2 D from the floor; width: box width [L]."""
    h = ROW * D
    band = np.floor(pos[:, 1] / h).astype(int)
    if np.any(band < 0):
        raise ValueError("disks below the floor y = 0")
    n = band.max() + 1
    count = np.bincount(band, minlength=n).astype(float)

    def mean(values):
        total = np.bincount(band, weights=values, minlength=n)
        return np.divide(total, count, out=np.full(n, np.nan), where=count > 0)

    density = count / (width * h) / close_packing_density(D)
    packing = count * np.pi * D**2 / 4.0 / (width * h)
    return Layers((np.arange(n) + 0.5) * h, count, density, packing,
                  mean(np.abs(psi6)),
                  mean(crystalline(pos, D, psi6).astype(float)))


def ordered_layers(lay: Layers, fraction: float = ORDERED_FRACTION) -> int:
    """Number of layers in which at least `fraction` of the disks are
    crystalline, wherever they lie (ordered_from_floor: how many follow
    each other from the floor up)."""
    return int(np.sum(np.nan_to_num(lay.crystalline) >= fraction))


def ordered_from_floor(lay: Layers, fraction: float = ORDERED_FRACTION) -> int:
    """Number of layers from the floor up, each with at least `fraction` of
    its disks crystalline, before the first that has fewer: the depth the
    order reaches without a break (the paper's "clear ordering through about
    27 layers")."""
    ordered = np.nan_to_num(lay.crystalline) >= fraction
    return int(np.argmin(ordered)) if not ordered.all() else int(ordered.size)


def density_profile(y: np.ndarray, D: float, width: float, top: float,
                    smoothing: float = 1.0, n_points: int = 400):
    """Coarse-grained number density n(y) / n_c, Gaussian kernel of width
    smoothing*D mirrored at the floor y = 0 (so no disk is smeared below
    it), on a grid from 0 to top [L]. Returns (grid, density)."""
    grid = np.linspace(0.0, top, n_points)
    s = smoothing * D
    kernel = (np.exp(-0.5 * ((grid[:, None] - y[None, :]) / s) ** 2)
              + np.exp(-0.5 * ((grid[:, None] + y[None, :]) / s) ** 2))
    n = kernel.sum(axis=1) / (np.sqrt(2 * np.pi) * s * width)
    return grid, n / close_packing_density(D)


def top_height(pos: np.ndarray, radius: np.ndarray, D: float) -> float:
    """Height of the highest disk top among disks touching another disk or
    resting near the bed [L]: isolated disks flying above are ignored."""
    pairs = neighbour_pairs(pos, D, 1.05)
    touching = np.zeros(len(pos), dtype=bool)
    touching[pairs.ravel()] = True
    if not touching.any():
        raise ValueError("no two disks touch: there is no bed")
    return float(np.max(pos[touching, 1] + radius[touching]))

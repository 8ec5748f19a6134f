"""The free surface of a draining bed, its dip and angles, and the boundary
between the flowing and the resting parts.

The surface h(x) is read off a coarse-grained density field: the disks are
smeared with a Gaussian of width `smoothing` D (mirrored at the floor), and
h(x) is the highest point of each column where the density still reaches
`level` n_c. An isolated disk flying above the bed peaks at
sqrt(3)/(4 pi) ~ 0.14 n_c for a 1 D kernel, well below the default level
0.5, so it is ignored; the kernel also bridges the gaps of a lattice.
Lengths in L, angles in degrees from the horizontal.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from .structure import close_packing_density


# the kernel is cut at KERNEL_REACH widths, where it has fallen to
# exp(-KERNEL_REACH^2 / 2) ~ 1e-14 of its peak: a disk smears onto the
# (2 KERNEL_REACH / cell + 1)^2 cells around it instead of the whole grid
KERNEL_REACH = 8.0


@lru_cache(maxsize=None)
def _smear_compiled():
    """_smear compiled (numba), on first use: a process that imports this
    module without smearing (a speed-accuracy summary imports it through
    analysis.vibration) does not load the compiler."""
    from numba import njit
    return njit(cache=True)(_smear)


def _smear(px, py, x0, dx, nx, y0, dy, ny, s, reach):
    """sum over disks of exp(-r^2 / 2 s^2) on the grid x0 + i dx, y0 + j dy,
    each disk mirrored at y = 0, cut at `reach` [L]."""
    n = np.zeros((nx, ny))
    for k in range(len(px)):
        i_lo = max(0, int(np.ceil((px[k] - reach - x0) / dx)))
        i_hi = min(nx - 1, int(np.floor((px[k] + reach - x0) / dx)))
        # the mirror image at -y reaches no higher than |y| + reach
        j_lo = max(0, int(np.ceil((py[k] - reach - y0) / dy)))
        j_hi = min(ny - 1, int(np.floor((abs(py[k]) + reach - y0) / dy)))
        if i_hi < i_lo or j_hi < j_lo:
            continue
        gx = np.empty(i_hi - i_lo + 1)
        for i in range(i_lo, i_hi + 1):
            gx[i - i_lo] = np.exp(-0.5 * ((x0 + i * dx - px[k]) / s) ** 2)
        gy = np.empty(j_hi - j_lo + 1)
        for j in range(j_lo, j_hi + 1):
            y = y0 + j * dy
            gy[j - j_lo] = (np.exp(-0.5 * ((y - py[k]) / s) ** 2)
                            + np.exp(-0.5 * ((y + py[k]) / s) ** 2))
        for i in range(i_hi - i_lo + 1):
            for j in range(j_hi - j_lo + 1):
                n[i_lo + i, j_lo + j] += gx[i] * gy[j]
    return n


def density_field(pos: np.ndarray, D: float, width: float, height: float,
                  smoothing: float = 1.0, cell: float = 0.25):
    """(x, y, n / n_c) on a grid of cells of `cell` D over [0, width] x
    [0, height]; n_c = 2 / (sqrt(3) D^2). Each disk is a Gaussian of width
    `smoothing` D, mirrored at y = 0 (the floor), cut at KERNEL_REACH
    widths."""
    if len(pos) == 0:
        raise ValueError("no disks: there is no bed")
    s, step = smoothing * D, cell * D
    x = np.arange(0.5 * step, width, step)
    y = np.arange(0.5 * step, height, step)
    pos = np.ascontiguousarray(pos, dtype=float)
    n = _smear_compiled()(pos[:, 0], pos[:, 1], 0.5 * step, step, len(x),
                          0.5 * step, step, len(y), s, KERNEL_REACH * s)
    return x, y, n / (2 * np.pi * s**2) / close_packing_density(D)


def surface_of(y: np.ndarray, n: np.ndarray, level: float = 0.5) -> np.ndarray:
    """h of every column of a density field (y: the rows' heights [L], n:
    (columns, rows) in n_c): the highest row where n reaches `level` [L];
    0 where no row of the column does."""
    dense = n >= level
    top = np.where(dense.any(axis=1), len(y) - 1 - np.argmax(dense[:, ::-1], axis=1), -1)
    return np.where(top >= 0, y[np.clip(top, 0, None)], 0.0)


def free_surface(pos: np.ndarray, D: float, width: float, height: float,
                 level: float = 0.5, smoothing: float = 1.0, cell: float = 0.25):
    """(x, h): the free surface of every column [L]; 0 where a column is
    empty."""
    # rows more than 6 kernel widths above the highest disk hold at most
    # N exp(-18) / (2 pi s^2 n_c) ~ 2e-9 N n_c, far below any level: the
    # field is computed below them only (the same grid's lower rows)
    y_top = pos[:, 1].max() + 6.0 * smoothing * D if len(pos) else height
    x, y, n = density_field(pos, D, width, min(height, y_top), smoothing, cell)
    return x, surface_of(y, n, level)


@dataclass(frozen=True)
class Dip:
    """x: position of the surface's lowest point; depth: how far it lies
    below the rims (the highest surface on either side) [L]; left and right:
    flank angles [deg], nan where a flank is too short to fit."""

    x: float
    depth: float
    left: float
    right: float


def flank_angle(x: np.ndarray, h: np.ndarray) -> float:
    """Angle of the least-squares line through a flank [deg]."""
    if len(x) < 3 or np.ptp(x) == 0:
        return float("nan")
    return float(np.degrees(np.arctan(abs(np.polyfit(x, h, 1)[0]))))


def find_dip(x: np.ndarray, h: np.ndarray, lo: float = 0.2, hi: float = 0.8,
             margin: float = 0.0) -> Dip:
    """The dip of a surface and the angle of each flank.

    Each flank is fitted where the surface climbs from lo to hi of the way
    from the dip to its rim, so the rounded bottom and the shoulders are
    left out. margin [L]: columns this close to a side wall are ignored.
    """
    keep = (x >= x.min() + margin) & (x <= x.max() - margin)
    x, h = x[keep], h[keep]
    k = int(np.argmin(h))
    left_rim, right_rim = h[: k + 1].max(), h[k:].max()
    depth = min(left_rim, right_rim) - h[k]
    # the bottom may be flat over a few columns: take its middle
    a = b = k
    while a > 0 and h[a - 1] <= h[k] + 0.05 * depth:
        a -= 1
    while b < len(h) - 1 and h[b + 1] <= h[k] + 0.05 * depth:
        b += 1

    def flank(xs, hs, rim):
        rise = (hs - h[k]) / max(rim - h[k], 1e-300)
        sel = (rise >= lo) & (rise <= hi)
        return flank_angle(xs[sel], hs[sel])

    return Dip(float(0.5 * (x[a] + x[b])), float(depth),
               flank(x[: k + 1], h[: k + 1], left_rim),
               flank(x[k:], h[k:], right_rim))


def theil_sen_angle(x: np.ndarray, y: np.ndarray, outward: float) -> float:
    """Angle [deg] of a boundary read as an x [L] at each of the heights y
    [L], from the horizontal on its `outward` side (-1: it bounds a region
    to its right, as the left flank of a flow does; +1: to its left): the
    Theil-Sen line of x against y (the median of the slopes between pairs
    of points). x is what each height measures, so it is fitted against y,
    not y against x: a least-squares line of y against x flattens a steep
    boundary whose x scatters, and a row whose edge jumps (to a wall, or
    along the surface's flowing layer) would tilt it. 90 for a vertical
    boundary, above 90 for one that leans inward, over the region it
    bounds; nan with fewer than 3 points."""
    if len(x) < 3 or np.ptp(y) == 0:
        return float("nan")
    from scipy.stats import theilslopes
    dx_dy = theilslopes(x, y)[0]
    return float(np.degrees(np.arctan2(1.0, outward * dx_dy)))


def nearest_rows(y, rows: np.ndarray, D: float) -> np.ndarray:
    """Index of the row of `rows` [L] nearest each height y [L], -1 where
    none lies within D/2 (or y or the rows are nan, or there are no rows):
    each disk belongs to one row at most, where bands of one D around rows
    0.87 D apart would overlap."""
    y, rows = np.atleast_1d(np.asarray(y, float)), np.asarray(rows, float)
    if not rows.size:
        return np.full(len(y), -1)
    gap = np.abs(y[:, None] - rows[None, :])
    gap[np.isnan(gap)] = np.inf
    idx = np.argmin(gap, axis=1)
    return np.where(gap[np.arange(len(idx)), idx] < 0.5 * D, idx, -1)


def active_boundary(pos: np.ndarray, vel: np.ndarray, D: float, width: float,
                    centre: float, speed: float, rows: np.ndarray, slow_run: int = 3):
    """Where the flowing region around `centre` meets the slower disks, on
    each side.

    Each disk belongs to its nearest of the heights `rows` [L] (within
    D/2); each row's disks are walked outward from `centre`
    on each side (a disk at the centre is on the right); the flowing
    region ends at the last disk faster than `speed` [L/T] before the
    first `slow_run` slower ones in a row. A lone slow disk inside the
    flow, or a lone fast one among the slower disks (a rattler by a
    wall), does not move the boundary. Returns (left x, right x) per row
    [L] (nan where the disks nearest the centre are already slow, or there
    are none) and each side's angle [deg] (theil_sen_angle of its points off
    the walls).
    """
    fast = np.hypot(vel[:, 0], vel[:, 1]) > speed
    row_of = nearest_rows(pos[:, 1], rows, D)
    right_side = pos[:, 0] >= centre
    left = np.full(len(rows), np.nan)
    right = np.full(len(rows), np.nan)
    for i in range(len(rows)):
        band = row_of == i
        for edge, sign, side in ((left, -1.0, band & ~right_side), (right, 1.0, band & right_side)):
            order = np.argsort(sign * (pos[side, 0] - centre))
            xs, moving = pos[side, 0][order], fast[side][order]
            # the length of the run of slow disks each disk ends, outward
            slow = np.zeros(len(xs), int)
            for j in range(len(xs)):
                slow[j] = 0 if moving[j] else (slow[j - 1] + 1 if j else 1)
            stop = np.flatnonzero(slow >= slow_run)
            inside = np.flatnonzero(moving[: stop[0]] if stop.size else moving)
            if inside.size:
                edge[i] = xs[inside[-1]]
    angles = []
    for side, outward in ((left, -1.0), (right, 1.0)):
        ok = np.isfinite(side) & (side > D) & (side < width - D)  # off the walls
        angles.append(theil_sen_angle(side[ok], rows[ok], outward))
    return left, right, angles[0], angles[1]


def find_peak(x: np.ndarray, h: np.ndarray, lo: float = 0.2, hi: float = 0.8,
              margin: float = 0.0) -> Dip:
    """A heap: its top, its height above the lower of its two feet, and the
    angle of each side [deg] (find_dip of the upside-down surface)."""
    dip = find_dip(x, -h, lo, hi, margin)
    return Dip(dip.x, dip.depth, dip.left, dip.right)

"""Arches that block a hole: found in the contact network of a configuration.

An arch is a chain of mutually touching disks that spans the hole from the
floor on one side to the floor on the other, above the hole; of all such
chains it is the lowest (the one whose disks' heights add up least), the
chain the bed above rests on. Lengths in L; the floor is y = 0 and the hole
spans hole_lo < x < hole_hi.
"""
from __future__ import annotations

import heapq
from dataclasses import dataclass

import numpy as np

from . import structure

TOUCH = 0.02  # disks closer than (1 + TOUCH) D, or within TOUCH D of the
              # floor, touch: a resting contact overlaps by ~1e-3 D


@dataclass(frozen=True)
class Arch:
    """members: indices of the arch's disks, from its left foot to its right;
    span_over_D: horizontal distance between the feet' centres / D;
    height_over_D: top of the arch above the floor / D."""

    members: np.ndarray
    span_over_D: float
    height_over_D: float

    @property
    def size(self) -> int:
        return len(self.members)


def supports(pos: np.ndarray, radius: np.ndarray, D: float, hole_lo: float,
             hole_hi: float) -> tuple[np.ndarray, np.ndarray]:
    """Boolean masks of the disks that rest on the floor (or on the hole's
    corner) left of the hole and right of it."""
    on_floor = (pos[:, 1] - radius < TOUCH * D) & (pos[:, 1] > 0)
    left_corner = np.hypot(pos[:, 0] - hole_lo, pos[:, 1]) < radius + TOUCH * D
    right_corner = np.hypot(pos[:, 0] - hole_hi, pos[:, 1]) < radius + TOUCH * D
    left = (on_floor & (pos[:, 0] <= hole_lo)) | left_corner
    right = (on_floor & (pos[:, 0] >= hole_hi)) | right_corner
    return left, right


def find_arch(pos: np.ndarray, radius: np.ndarray, D: float, hole_lo: float,
              hole_hi: float, reach: float = 2.0) -> Arch | None:
    """The lowest chain of touching disks from the left support to the right
    one that passes over the hole, or None.

    pos (N, 2), radius (N,): disks in play only. Chains stay within `reach`
    D of the hole in x, so a path along the floor around it is not an arch.
    """
    near = (pos[:, 0] > hole_lo - reach * D) & (pos[:, 0] < hole_hi + reach * D) \
        & (pos[:, 1] > 0)
    idx = np.flatnonzero(near)
    if len(idx) < 2:
        return None
    p, r = pos[idx], radius[idx]
    left, right = supports(p, r, D, hole_lo, hole_hi)
    if not left.any() or not right.any():
        return None
    pairs = structure.pairs_within(p, (1 + TOUCH) * D)
    touching = np.hypot(*(p[pairs[:, 0]] - p[pairs[:, 1]]).T) \
        < r[pairs[:, 0]] + r[pairs[:, 1]] + TOUCH * D
    neighbours = [[] for _ in range(len(p))]
    for a, b in pairs[touching]:
        neighbours[a].append(b)
        neighbours[b].append(a)
    # Dijkstra from every left support, a disk costing its height
    cost = np.full(len(p), np.inf)
    prev = np.full(len(p), -1)
    heap = []
    for k in np.flatnonzero(left):
        cost[k] = p[k, 1]
        heapq.heappush(heap, (cost[k], k))
    while heap:
        c, k = heapq.heappop(heap)
        if c > cost[k]:
            continue
        if right[k]:
            chain = [k]
            while prev[chain[-1]] >= 0:
                chain.append(prev[chain[-1]])
            chain = np.array(chain[::-1])
            # from a left support to a right one, the chain crosses the
            # hole; its feet may sit on the corners, centres at hole_lo and
            # hole_hi (a packing's row beside the gap), so no test of its
            # x range against the hole's edges
            xs = p[chain, 0]
            return Arch(idx[chain], float((xs[-1] - xs[0]) / D),
                        float((p[chain, 1] + r[chain]).max() / D))
        for n in neighbours[k]:
            if c + p[n, 1] < cost[n]:
                cost[n] = c + p[n, 1]
                prev[n] = k
                heapq.heappush(heap, (cost[n], n))
    return None

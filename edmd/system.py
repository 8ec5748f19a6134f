"""The state of an event-driven run: disks, box geometry, calendar, counters.

A `System` holds the arrays the kernel (edmd.kernel) works on and offers
what the scenes need: run to a time, the disks' state at a time, counters,
parking (taking a disk out of play), changing velocities (which makes every
prediction anew).

Units: lengths [L], times [T], masses [M] (the scenes use L = m = kT = 1).

Geometry (`Box`): side walls at x = 0 and x = width, the floor y = 0 (none,
fixed, the paper's stationary vibrated floor, or the moving floor
A (1 - cos omega t)), optionally with a centred hole [hole_lo, hole_hi]
whose edges are fixed points (corners), a lid at y = lid, an exit plane
y = exit_y below the hole below which a disk leaves play (logged in the
exit buffer, then inactive). Or a periodic box width x height without
walls and gravity.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from . import kernel as K


class EngineError(Exception):
    """A failure of the run (collapse, a full cell, a numerical error); the
    message says what and where."""


FLOOR_MODES = {"none": K.FLOOR_NONE, "fixed": K.FLOOR_FIXED,
               "stationary": K.FLOOR_KICK, "moving": K.FLOOR_MOVING}


@dataclass
class Box:
    """Where the walls are [L]. periodic: width x height, no walls."""

    width: float
    lid: float | None = None
    floor: str = "fixed"
    sides: bool = True
    hole: tuple | None = None
    exit_y: float | None = None
    A: float = 0.0
    omega: float = 0.0
    v_floor_min: float = 0.0
    periodic: bool = False
    height: float | None = None
    y_lo: float | None = None       # the cell grid's extent in y
    y_hi: float | None = None
    # the side walls stand this far outside x = 0 and x = width [L]: a row
    # of width/D disks between walls exactly width apart has no free length
    # (its collision rate diverges), which soft disks never meet (they
    # overlap); the scenes set it from wall_clearance (decks/edmd/contact.in)
    side_clearance: float = 0.0


@dataclass
class Physics:
    """Restitutions (normal e, tangential e_t between disks, e_t_wall at
    walls), gravity g [L/T^2] along -y, the TC model's t_c [T] and the
    collapse detector (collapse_n consecutive collisions of one disk less
    than collapse_dt [T] apart)."""

    e: float
    e_t: float
    e_t_wall: float
    g: float
    t_c: float = 0.0
    collapse_dt: float = 1e-12
    collapse_n: int = 1000


# what overlap.txt says when no two disks (or no disk and wall) are near:
# the soft decks' value (LAMMPS's reduce min of an empty list is 1e20)
NO_OVERLAP = -1e20
# recheck horizon [T]: a disk with nothing in view is looked at again after
# this time (an algorithmic constant, not a physical input)
HORIZON = 1.0
STATUS = {K.ST_OK: "ok", K.ST_COLLAPSE: "collapse", K.ST_BUDGET: "budget",
          K.ST_OVERFLOW: "cell overflow", K.ST_XBFULL: "exit buffer full",
          K.ST_EXITS: "exits", K.ST_NAN: "nan"}
WALL_NAMES = {K.EV_LEFT: "the left wall", K.EV_RIGHT: "the right wall",
              K.EV_FLOOR: "the floor", K.EV_UNDER: "the floor (from below)",
              K.EV_LID: "the lid", K.EV_CORNER_LO: "the hole's left corner",
              K.EV_CORNER_HI: "the hole's right corner"}


class System:
    """N disks: pos (N, 2) [L], vel (N, 2) [L/T], radius (N,) [L], mass
    (N,) [M], at time t0 [T], in `box`, with `physics`. active (N,) bool:
    disks in play (inactive ones touch nothing)."""

    def __init__(self, pos, vel, radius, mass, box: Box, physics: Physics,
                 t0: float = 0.0, active=None, tlast=None):
        n = len(radius)
        self.n = n
        self.box = box
        self.physics = physics
        S = np.zeros((n, K.NS))
        S[:, K.X], S[:, K.Y] = np.asarray(pos, float).T
        S[:, K.VX], S[:, K.VY] = np.asarray(vel, float).T
        S[:, K.T0] = t0
        S[:, K.RAD] = radius
        S[:, K.MASS] = mass
        S[:, K.TLAST] = -np.inf if tlast is None else tlast
        self.S = S
        self.I = np.zeros((n, K.NI), dtype=np.int64)
        self.I[:, K.ACTIVE] = 1 if active is None else np.asarray(active, dtype=np.int64)
        self.EVT = np.full(n, np.inf)
        self.EVK = np.full(n, K.EV_NONE, dtype=np.int64)
        self.EVC = np.zeros(n, dtype=np.int64)
        self.NT = np.full(n, np.inf)
        self.NK = np.full(n, K.EV_NONE, dtype=np.int64)
        self.NC = np.zeros(n, dtype=np.int64)
        self.heap = np.arange(n, dtype=np.int64)
        self.hpos = np.arange(n, dtype=np.int64)
        self.C = np.zeros(K.NC, dtype=np.int64)
        self.F = np.zeros(K.NF)
        self.F[K.F_TIME] = t0
        self.XB = np.zeros((max(16, n), 6))
        self._params()
        self._grid()
        self.rebuild(t0)

    # -- set up
    def _params(self):
        b, ph = self.box, self.physics
        P = np.zeros(K.NP_)
        IP = np.zeros(K.NIP, dtype=np.int64)
        P[K.P_LX] = b.width
        P[K.P_SC] = b.side_clearance
        P[K.P_LY] = (b.height if b.periodic else (b.lid if b.lid is not None else np.inf))
        P[K.P_G] = ph.g
        P[K.P_E], P[K.P_ET], P[K.P_ETW] = ph.e, ph.e_t, ph.e_t_wall
        P[K.P_TC] = ph.t_c
        P[K.P_CDT] = ph.collapse_dt
        P[K.P_HORIZON] = HORIZON
        IP[K.IP_CN] = ph.collapse_n
        IP[K.IP_PERIODIC] = int(b.periodic)
        if b.periodic:
            if ph.g != 0.0:
                raise EngineError("a periodic box has no gravity (g must be 0)")
            IP[K.IP_FLOOR] = K.FLOOR_NONE
        else:
            IP[K.IP_FLOOR] = FLOOR_MODES[b.floor]
            IP[K.IP_SIDES] = int(b.sides)
            IP[K.IP_LID] = int(b.lid is not None)
        if b.hole is not None:
            IP[K.IP_HOLE] = 1
            P[K.P_HLO], P[K.P_HHI] = b.hole
        if b.exit_y is not None:
            IP[K.IP_EXIT] = 1
            P[K.P_EXIT] = b.exit_y
        P[K.P_A], P[K.P_OM], P[K.P_VFMIN] = b.A, b.omega, b.v_floor_min
        self.P, self.IP = P, IP

    def _grid(self):
        b = self.box
        r = self.S[:, K.RAD]
        sigma = 2.0 * float(r.max())
        sigma_min = 2.0 * float(r.min())
        if b.periodic:
            x0, x1, y0, y1 = 0.0, b.width, 0.0, b.height
        else:
            ys = self.S[:, K.Y]
            x0, x1 = 0.0, b.width
            if not b.sides:
                xs = self.S[:, K.X]
                x0, x1 = float(xs.min()) - sigma, float(xs.max()) + sigma
            y0 = b.y_lo if b.y_lo is not None else min(0.0, float(ys.min()) - sigma)
            y1 = b.y_hi if b.y_hi is not None else (
                b.lid if b.lid is not None else float(ys.max()) + sigma)
        nx = max(1, int(math.floor((x1 - x0) / sigma)))
        ny = max(1, int(math.floor((y1 - y0) / sigma)))
        if b.periodic and (nx < 3 or ny < 3):
            raise EngineError(f"periodic box {b.width} x {b.height} is narrower than three "
                              f"disk diameters ({sigma})")
        cw, ch = (x1 - x0) / nx, (y1 - y0) / ny
        cap = int((cw / sigma_min + 1.0) * (ch / sigma_min + 1.0)) + 2
        self.P[K.P_GX0], self.P[K.P_GY0] = x0, y0
        self.P[K.P_CW], self.P[K.P_CH] = cw, ch
        self.IP[K.IP_NX], self.IP[K.IP_NY] = nx, ny
        self.cell_n = np.zeros(nx * ny, dtype=np.int64)
        self.cell_m = np.zeros((nx * ny, cap), dtype=np.int64)

    def rebuild(self, t: float | None = None):
        """Cells and every prediction anew at time t (default: now)."""
        t = self.time if t is None else t
        if not K.build_cells(self.S, self.I, self.cell_n, self.cell_m, self.P, self.IP, t):
            self._grow_cells()
            return self.rebuild(t)
        K.predict_all(self.S, self.I, self.EVT, self.EVK, self.EVC, self.heap, self.hpos,
                      self.cell_n, self.cell_m, self.P, self.IP, t)

    def _grow_cells(self):
        nc, cap = self.cell_m.shape
        self.cell_m = np.zeros((nc, 2 * cap), dtype=np.int64)

    # -- running
    @property
    def time(self) -> float:
        return float(self.F[K.F_TIME])

    def run(self, t_end: float, max_events: int = 1 << 62, stop_exits: int = 1 << 62) -> str:
        """Process events up to t_end; returns "ok" (t_end reached), "budget"
        (max_events done), "exits" (stop_exits exits counted). Raises
        EngineError on a collapse or a numerical failure. Exits are kept
        in `exit_log` until taken with take_exits()."""
        done_before = int(self.C[K.C_EVENTS])
        while True:
            budget = max_events - (int(self.C[K.C_EVENTS]) - done_before)
            st = K.advance(self.S, self.I, self.EVT, self.EVK, self.EVC, self.heap, self.hpos,
                           self.cell_n, self.cell_m, self.P, self.IP, self.C, self.F, self.XB,
                           float(t_end), int(max(budget, 0)), int(stop_exits))
            if st == K.ST_XBFULL:
                self.XB = np.concatenate([self.XB, np.zeros_like(self.XB)])
                continue
            if st == K.ST_OVERFLOW:
                t = self.time
                self._grow_cells()
                K.sync_all(self.S, self.I, t, self.physics.g)
                self.rebuild(t)
                continue
            if st == K.ST_COLLAPSE:
                raise EngineError(self.collapse_message())
            if st == K.ST_NAN:
                raise EngineError(f"a non-finite event time at t = {self.time!r}: numerical "
                                  "failure of the prediction")
            return STATUS[st]

    def collapse_message(self) -> str:
        i, j = int(self.C[K.C_COL_I]), int(self.C[K.C_COL_J])
        t, dt = float(self.F[K.F_COL_T]), float(self.F[K.F_COL_DT])
        who = f"disk {j + 1}" if j >= 0 else WALL_NAMES.get(j, f"wall {j}")
        ph = self.physics
        return (f"inelastic collapse at t = {t:.12g}: disk {i + 1} (with {who}) had "
                f"{ph.collapse_n} consecutive collisions less than collapse_dt = "
                f"{ph.collapse_dt:g} apart (the last {dt:.3g} after the one before); "
                f"the inelastic hard-disk model cannot go on: set the TC model's t_c "
                f"> 0 (now t_c = {ph.t_c:g}), e.g. -var t_c 1e-5")

    def take_exits(self) -> np.ndarray:
        """(K, 6) rows t, index, x, y, vx, vy of the disks that crossed the
        exit plane since the last call (at the crossing), in time order."""
        n = int(self.C[K.C_XB])
        rows = self.XB[:n].copy()
        self.C[K.C_XB] = 0
        return rows

    # -- observables
    def state(self, t: float | None = None) -> np.ndarray:
        """(N, 4) x, y, vx, vy of every disk at time t (default now)."""
        t = self.time if t is None else t
        out = np.empty((self.n, 4))
        K.state_at(self.S, self.I, float(t), self.physics.g, out)
        return out

    @property
    def active(self) -> np.ndarray:
        return self.I[:, K.ACTIVE] != 0

    @property
    def radius(self) -> np.ndarray:
        return self.S[:, K.RAD]

    @property
    def mass(self) -> np.ndarray:
        return self.S[:, K.MASS]

    def kinetic_energy(self, t: float | None = None, which=None) -> float:
        """Total kinetic energy [M L^2/T^2] of the disks `which` (default:
        the active ones) at time t."""
        st = self.state(t)
        sel = self.active if which is None else which
        return float(0.5 * np.sum(self.mass[sel] * (st[sel, 2] ** 2 + st[sel, 3] ** 2)))

    def counters(self) -> dict:
        C, F = self.C, self.F
        return {"events": int(C[K.C_EVENTS]), "disk_disk": int(C[K.C_DD]),
                "disk_wall": int(C[K.C_DW]), "tc_elastic_disk_disk": int(C[K.C_TC_DD]),
                "tc_elastic_disk_wall": int(C[K.C_TC_DW]), "cell_crossings": int(C[K.C_CELL]),
                "stale": int(C[K.C_INVALID]), "exits": int(C[K.C_EXITS]),
                "corner": int(C[K.C_CORNER]), "floor": int(C[K.C_FLOOR]),
                "rechecks": int(C[K.C_RECHECK]), "floor_clamps": int(C[K.C_CLAMP]),
                "grazing": int(C[K.C_GRAZE]), "virial": float(F[K.F_VIRIAL]),
                "dissipated": float(F[K.F_DISS])}

    def max_pair_overlap(self, t: float | None = None) -> float:
        """Largest sigma_ij - d_ij of neighbouring disks in play at t [L]
        (NO_OVERLAP if no two are in neighbouring cells)."""
        t = self.time if t is None else t
        worst = float(K.max_pair_overlap(self.S, self.I, self.cell_n, self.cell_m,
                                         self.P, self.IP, float(t)))
        return worst if np.isfinite(worst) else NO_OVERLAP

    def max_wall_overlap(self, t: float | None = None, floor_y: float = 0.0) -> float:
        """Largest overlap of a disk in play with a wall, the floor (its
        segments and the hole's corners) or the lid at t [L]; NO_OVERLAP if
        none is near one."""
        b = self.box
        if b.periodic:
            return NO_OVERLAP
        st = self.state(t)[self.active]
        r = self.radius[self.active]
        if not len(r):
            return NO_OVERLAP
        x, y = st[:, 0], st[:, 1]
        worst = [-np.inf]
        if b.sides:
            c = b.side_clearance
            worst += [np.max(r - x - c), np.max(x + r - b.width - c)]
        if b.lid is not None:
            worst.append(np.max(y + r - b.lid))
        if b.floor != "none":
            yy = y - floor_y
            if b.hole is None:
                worst.append(np.max(np.where(yy > -r, r - yy, -np.inf)))
            else:
                lo, hi = b.hole
                dx = np.where(x < lo, 0.0, np.where(x > hi, 0.0, np.minimum(x - lo, hi - x)))
                dist = np.hypot(dx, yy)
                worst.append(np.max(np.where(np.abs(yy) < r, r - dist, -np.inf)))
        worst = float(max(worst))
        return worst if np.isfinite(worst) else NO_OVERLAP

    # -- changing the state
    def set_velocities(self, vel, t: float | None = None):
        """Give every disk the velocity vel (N, 2) at time t (default now);
        every event is predicted anew."""
        t = self.time if t is None else t
        K.sync_all(self.S, self.I, float(t), self.physics.g)
        act = self.active
        self.S[act, K.VX] = vel[act, 0]
        self.S[act, K.VY] = vel[act, 1]
        self.rebuild(t)

    def park(self, idx):
        """Take disks out of play (they stay where they are, at rest, and
        touch nothing)."""
        idx = np.atleast_1d(idx)
        if not len(idx):
            return
        t = self.time
        K.sync_all(self.S, self.I, t, self.physics.g)
        self.I[idx, K.ACTIVE] = 0
        self.I[idx, K.CNT] += 1
        self.S[idx, K.VX] = 0.0
        self.S[idx, K.VY] = 0.0
        self.rebuild(t)

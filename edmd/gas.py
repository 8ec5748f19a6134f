"""Granular gas (decks/gas.in on edmd): N = side^2 hard disks of diameter
D in a periodic square box of area A = L^2 at area fraction eta
(L = D sqrt(N pi / (4 eta))), no gravity, started on the deck's square
lattice (cell-centred) with Maxwellian velocities at kT (numpy's
generator, not the soft engines' stream: the same distribution, other
numbers), total momentum removed and scaled to E_kin = (N - 1) kT
as the deck does. Elastic and smooth (e = e_t = 1) until
t_equil, then the run's e and e_t (and the TC model's t_c) until t_run.

Outputs (as the deck's): gas.txt, one row per sample interval: t, T
(E_kin / N at t), T_avg (the mean of T at the interval's two ends: exact
for e = 1, where T only changes at an inelastic collision), P [M/T^2] from
the collision virial, P A = N T_avg + W / (2 dt) (2D; W the sum of
sigma |dp| over the interval's collisions, dt its length), Z = P A /
(N T_avg), contacts (0: a hard contact lasts no time), collisions (disk-
disk, cumulative); traj.dump (periodic bounds, positions wrapped into the
box), overlap.txt (true overlaps, zero to round-off; no walls),
events.txt; screen lines CONTACT MODEL, GAS PARAMETERS, GAS RESULT. A
collapse (t_c = 0, low e) stops the run with "ERROR: inelastic collapse".
Units m = kT = 1.
"""
from __future__ import annotations

import math

import numpy as np

from . import io
from . import kernel as K
from .run import Clock, Events, GuardError, Thermo, contact_model, fmt, say, steps_per_frame
from .settle import physics, run_to
from .system import Box, System

ETA_MAX = 0.785     # the deck's bound: the square lattice holds at most pi/4


class PeriodicDump(io.Dump):
    """traj.dump of a periodic box: bounds `pp pp pp`, positions wrapped."""

    def frame(self, step, ids, types, pos, vel, radius):
        (x0, x1), (y0, y1) = self.box
        wrapped = np.column_stack([x0 + np.mod(pos[:, 0] - x0, x1 - x0),
                                   y0 + np.mod(pos[:, 1] - y0, y1 - y0)])
        rows = [(str(i), str(t), io.FLOAT % x, io.FLOAT % y, "0", io.FLOAT % vx,
                 io.FLOAT % vy, "0", io.FLOAT % r)
                for i, t, (x, y), (vx, vy), r in zip(ids, types, wrapped, vel, radius)]
        text = io.frame_text(step, self.box, self.COLUMNS, rows)
        self.fh.write(text.replace("ITEM: BOX BOUNDS ff ff pp", "ITEM: BOX BOUNDS pp pp pp"))
        self.fh.flush()


def check(v: dict):
    """The deck's guards on the raw inputs."""
    if v["side"] < 2:
        raise GuardError(f"lattice side = {v['side']} must be a whole number >= 2")
    if not 0.0 < v["eta"] < ETA_MAX:
        raise GuardError(f"area fraction eta = {fmt(v['eta'])} must lie in (0, {ETA_MAX}): "
                         "the square lattice holds at most pi/4")
    if v["kT"] <= 0.0:
        raise GuardError(f"initial temperature kT = {fmt(v['kT'])} must be > 0")
    if v["g"] != 0.0:
        raise GuardError(f"g = {fmt(v['g'])}: the periodic gas has no gravity (g must be 0)")
    if v["dispersity"] != 0.0:
        raise GuardError(f"dispersity = {fmt(v['dispersity'])}: the gas is monodisperse")
    if v["t_equil"] < 0.0 or v["t_run"] <= v["t_equil"]:
        raise GuardError(f"t_equil = {fmt(v['t_equil'])} must be >= 0 and below "
                         f"t_run = {fmt(v['t_run'])}")


def run(v: dict) -> int:
    check(v)
    side, eta, D, m, tick = v["side"], v["eta"], v["D"], v["m"], v["tick"]
    n = side * side
    L = D * math.sqrt(n * math.pi / (4.0 * eta))
    area = L * L
    spacing = L / side
    k = np.arange(n)
    pos = np.column_stack([(k % side + 0.5) * spacing, (k // side + 0.5) * spacing])
    vel = np.random.default_rng(v["seed"]).normal(0.0, math.sqrt(v["kT"] / m), (n, 2))
    vel -= vel.mean(axis=0)
    # as the deck scales them: E_kin = (N - 1) kT (2N - 2 degrees of freedom)
    vel *= math.sqrt((n - 1) * v["kT"] / (0.5 * m * np.sum(vel * vel)))
    box = Box(width=L, height=L, periodic=True, floor="none", sides=False)
    # the warm-up is elastic and smooth; the run's restitutions come at t_equil
    system = System(pos, vel, np.full(n, D / 2.0), np.full(n, m), box,
                    physics({**v, "e": 1.0, "e_t": 1.0, "e_t_wall": 1.0}))
    say(contact_model(v))
    say(f"GAS PARAMETERS: side {side} N {n} eta {fmt(eta)} D {fmt(D)} L {fmt(L)} area "
        f"{fmt(area)} kT {fmt(v['kT'])} seed {v['seed']} e {fmt(v['e'])} e_t {fmt(v['e_t'])} "
        f"t_equil {fmt(v['t_equil'])} t_run {fmt(v['t_run'])} dt {fmt(tick)}")
    sps = steps_per_frame(v["samples_per_t"], tick)
    spf = steps_per_frame(v["frames_per_t"], tick)
    n_equil = sps * int(math.ceil(v["t_equil"] / (sps * tick) - 1e-9))
    n_total = sps * int(math.ceil(v["t_run"] / (sps * tick) - 1e-9))
    ids = k + 1
    types = np.ones(n, dtype=int)
    radius = system.radius
    dump = PeriodicDump("traj.dump", ((0.0, L), (0.0, L)))
    table = io.Table("gas.txt", ("t", "T", "T_avg", "P", "Z", "contacts", "collisions"))
    overlap = io.Table("overlap.txt", ("t", "overlap_disk_disk", "overlap_disk_wall"))
    events = Events("events.txt")
    thermo = Thermo(("Atoms", "v_t", "v_T_now", "c_gas_press"))
    clock = Clock(system, 0)
    last = {"t": 0.0, "ke": system.kinetic_energy(0.0), "virial": 0.0, "P": 0.0}
    window = []                 # (T_avg, P) of the measured rows

    def sample(step):
        t = step * tick
        ke = system.kinetic_energy(t)
        c = system.counters()
        dt = t - last["t"]
        ke_avg = 0.5 * (ke + last["ke"])
        P = (ke_avg + (c["virial"] - last["virial"]) / (2.0 * dt)) / area
        table.row(t, ke / n, ke_avg / n, P, P * area / ke_avg, 0, c["disk_disk"])
        if step > n_equil:
            window.append((ke_avg / n, P))
        last.update(t=t, ke=ke, virial=c["virial"], P=P)

    def frame(step):
        t = step * tick
        st = system.state(t)
        dump.frame(step, ids, types, st[:, :2], st[:, 2:], radius)
        overlap.row(t, system.max_pair_overlap(t), system.max_wall_overlap(t))
        events.row(t, system)
        thermo.row(step, n, t, system.kinetic_energy(t) / n, last["P"])

    def measure():
        # the kernel's restitutions, now (the prediction does not depend on them)
        system.P[K.P_E], system.P[K.P_ET] = v["e"], v["e_t"]

    frame(0)
    if n_equil == 0:
        measure()
    step = 0
    while step < n_total:
        nxt = min((step // sps + 1) * sps, (step // spf + 1) * spf, n_total)
        run_to(system, nxt * tick, v)
        if nxt == n_equil:
            measure()
        if nxt % sps == 0:
            sample(nxt)
        if nxt % spf == 0:
            frame(nxt)
        step = nxt
    T_w, P_w = np.mean(window, axis=0)
    t = n_total * tick
    say(f"GAS RESULT: t {fmt(t)} T {fmt(system.kinetic_energy(t) / n)} T_window {fmt(T_w)} "
        f"P_window {fmt(P_w)} Z_window {fmt(P_w * area / (n * T_w))} collisions_per_disk "
        f"{fmt(2.0 * system.counters()['disk_disk'] / n)}")
    for f in (dump, table, overlap, events):
        f.close()
    clock.finish(n_total, n)
    return 0

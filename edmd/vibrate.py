"""Vibrated bed (decks/vibrate.in on edmd): a settled edmd bed in a box L
wide and H tall (lid at y = H); from t = 0 the floor vibrates with
amplitude A = A_D*D and angular frequency omega:

  floor = stationary  the paper's model: the floor stays at y = 0; a disk
                      hitting it at time t leaves with
                      v_y' = -e v_y + (1 + e) v_w(t), v_w = A omega sin(omega t)
                      (and v_x' = e_t_wall v_x), but never slower than
                      min(e |v_y|, v_floor_min): where v_w < 0 the rule
                      could send the disk back into the floor or stop it
                      dead, which a hard disk under gravity cannot survive;
  floor = moving      the floor moves as y_w = A (1 - cos omega t) and the
                      disk bounces off it in its frame (the parabola against
                      the cosine by conservative advancement, edmd.kernel).

With a > 0 (stationary floor only) the floor has a centred hole of a*D
(corners at its edges) and a disk that falls through leaves play at the
hopper's exit plane (edmd.hopper.hole_geometry's exit_y), as a hopper's
exits do, written at rest under the floor (vibrate.txt's n_below_floor
counts the disks below y = -D/2): it is no longer the bed's, and the
collision rates are per disk in play (the soft decks keep such disks on a
catch floor and count the bed's alone). kT_start > 0 gives the bed
Maxwellian velocities at t = 0.

Outputs: traj.dump, vibrate.txt (t, floor_y, floor_vy, ke_per_disk, y_cm,
contacts_per_disk, n_below_floor; contacts_per_disk is, for edmd, the
disk-disk collisions per disk in play per unit time over the preceding
frame interval, 2 dN_dd / (N dt)), overlap.txt, events.txt; screen lines
CONTACT MODEL, VIBRATE PARAMETERS, VIBRATE FLOOR, and with contacts_window
VIBRATE COLLISIONS (the window's disk-disk collisions, n_disks the disks in
play at its start).
"""
from __future__ import annotations

import math

import numpy as np

from . import io
from .hopper import hole_geometry, parked
from .run import (Clock, Events, GuardError, Thermo, contact_model, fmt, read_bed, say,
                  steps_per_frame)
from .settle import physics, run_to
from .system import Box, System


def run(v: dict) -> int:
    D, m, g, L, H = v["D"], v["m"], v["g"], v["L"], v["H"]
    if H < L:
        raise GuardError(f"H = {fmt(H)}: the box height is below the bed box L = {fmt(L)}")
    floor = v["floor"]
    if floor not in ("moving", "stationary"):
        raise GuardError(f"floor = {floor}: must be moving or stationary")
    hole = v["a"] > 0.0
    if hole and floor != "stationary":
        raise GuardError(f"a = {fmt(v['a'])}: only the stationary floor has a hole "
                         f"(floor = {floor})")
    geo = hole_geometry(v["a"], D, L) if hole else None
    if v["kT_start"] < 0.0:
        raise GuardError(f"kT_start = {fmt(v['kT_start'])} must be >= 0")
    bed = read_bed(v["bed"], D, m, v["dispersity"])
    n = len(bed["ids"])
    ids = bed["ids"]
    radius = bed["diameter"] / 2.0
    mass = bed["mass"]
    A = v["A_D"] * D
    omega = v["omega"]
    period = 2.0 * math.pi / omega
    Gamma = A * omega * omega / g if g > 0 else math.inf
    vel = bed["vel"].copy()
    if v["kT_start"] > 0.0:
        rng = np.random.default_rng(v["kT_start_seed"])
        vel = rng.normal(0.0, 1.0, (n, 2)) * np.sqrt(v["kT_start"] / mass)[:, None]
    exit_y = geo["exit_y"] if hole else None
    box = Box(width=L, lid=H, floor=floor, hole=(geo["hole_lo"], geo["hole_hi"]) if hole else None,
              exit_y=exit_y, A=A, omega=omega, v_floor_min=v["v_floor_min"],
              y_lo=exit_y - 2.0 * D if hole else 0.0, y_hi=H,
              side_clearance=v["wall_clearance"] * D)
    system = System(bed["pos"], vel, radius, mass, box, physics(v))
    tick = v["tick"]
    say(contact_model(v))
    say(f"VIBRATE PARAMETERS: A {fmt(A)} A_D {fmt(v['A_D'])} omega {fmt(omega)} Gamma "
        f"{fmt(Gamma)} period {fmt(period)} L {fmt(L)} H {fmt(H)} t_run {fmt(v['t_run'])} "
        f"kT_start {fmt(v['kT_start'])}")
    say(f"VIBRATE FLOOR: {floor}")
    box_below = (0.3 * L + 2.0 * D) if hole else 0.0
    dump_box = ((-2.0 * D, L + 2.0 * D), (-2.0 * D - box_below, H + 2.0 * D))
    spf = steps_per_frame(v["frames_per_t"], tick)
    nsteps = int(round(v["t_run"] / tick))
    # where each disk that left through the hole crossed the exit plane
    parked_x = np.zeros(n)
    dump = io.Dump("traj.dump", dump_box)
    record_t = io.Table("vibrate.txt", ("t", "floor_y", "floor_vy", "ke_per_disk", "y_cm",
                                        "contacts_per_disk", "n_below_floor"))
    overlap = io.Table("overlap.txt", ("t", "overlap_disk_disk", "overlap_disk_wall"))
    events = Events("events.txt")
    thermo = Thermo(("v_t", "v_floor_position", "v_ke_disk", "v_ycm"))
    clock = Clock(system, 0)
    last = {"t": 0.0, "dd": 0}

    def floor_at(t):
        y = A * (1.0 - math.cos(omega * t)) if floor == "moving" else 0.0
        return y, A * omega * math.sin(omega * t)

    def record(step):
        t = step * tick
        for row in system.take_exits():
            parked_x[int(row[1])] = row[2]
        st = system.state(t)
        act = system.active
        st[:, :2] = parked(st[:, :2], act, parked_x, L, D)
        st[~act, 2:] = 0.0          # written at rest
        y_w, v_w = floor_at(t)
        ke = system.kinetic_energy(t) / n
        ycm = float(np.sum(mass * st[:, 1]) / mass.sum())
        dd = system.counters()["disk_disk"]
        n_in = int(act.sum())
        rate = 2.0 * (dd - last["dd"]) / (n_in * (t - last["t"])) if t > last["t"] else 0.0
        last["t"], last["dd"] = t, dd
        below = int(np.sum(st[:, 1] < -0.5 * D))
        dump.frame(step, ids, np.where(act, 1, 2), st[:, :2], st[:, 2:], radius)
        record_t.row(t, y_w, v_w, ke, ycm, rate, below)
        overlap.row(t, system.max_pair_overlap(t), system.max_wall_overlap(t, floor_y=y_w))
        events.row(t, system)
        thermo.row(step, t, y_w, ke, ycm)

    # the collision count of the last contacts_window (the paper's count
    # over its last 0.02): the disk-disk collisions between its start and
    # the end, exact; the soft decks dump the contacts instead
    window = int(round(v["contacts_window"] / tick))
    if window > nsteps:
        raise GuardError(f"contacts_window = {fmt(v['contacts_window'])} is longer than the "
                         f"run (t_run = {fmt(v['t_run'])})")
    window_start = nsteps - window if window > 0 else None
    window_count = {}
    record(0)
    step = 0
    while step < nsteps:
        nxt = min(step + spf, nsteps)
        if window_start is not None and step < window_start <= nxt:
            run_to(system, window_start * tick, v)
            window_count["start"] = system.counters()["disk_disk"]
            window_count["n_in"] = int(system.active.sum())
        run_to(system, nxt * tick, v)
        if nxt % spf == 0:
            record(nxt)
        step = nxt
    if nsteps % spf:
        y_w, _ = floor_at(nsteps * tick)
        thermo.row(nsteps, nsteps * tick, y_w, system.kinetic_energy(nsteps * tick) / n,
                   float(np.sum(mass * system.state(nsteps * tick)[:, 1]) / mass.sum()))
    for f in (dump, record_t, overlap, events):
        f.close()
    if window_start is not None:
        if window_start == 0:
            window_count["start"], window_count["n_in"] = 0, n
        say(f"VIBRATE COLLISIONS: window {fmt(window * tick)} disk_disk "
            f"{system.counters()['disk_disk'] - window_count['start']} "
            f"n_disks {window_count['n_in']}")
    clock.finish(nsteps, n)
    return 0

"""Settling (decks/settle.in on edmd): side*side hard disks on a square
lattice in the closed L x L box, Maxwellian velocities at kT, fall under
gravity and settle; the run ends when the kinetic energy per disk is below
ke_rest*m*g*D after t_min (at rest) or at t_max, and writes bed.data.

Outputs (as the deck's): traj.dump, energy.txt (t, ke_per_disk, y_cm),
overlap.txt (t, largest disk-disk and disk-wall overlap [L], from the
positions: zero to round-off), bed.data, events.txt; screen lines CONTACT
MODEL, SETTLE PARAMETERS, SETTLE RESULT. Units L = m = kT = 1.
"""
from __future__ import annotations

import math

import numpy as np

from . import io
from .run import (CheckpointClock, Clock, Events, GuardError, Thermo, contact_model, fmt,
                  read_checkpoint, remove_checkpoints, restore, say, steps_per_frame, write_bed,
                  write_checkpoint)
from .system import Box, EngineError, Physics, System


def diameters(ids, D: float, dispersity: float, seed: float) -> np.ndarray:
    """decks/common/disks.in's draw: D, or with dispersity w > 0 uniform in
    D (1 - w) ... D (1 + w) from a hash of the atom id."""
    ids = np.asarray(ids, dtype=float)
    if dispersity <= 0.0:
        return np.full(len(ids), D)
    h = 43758.5453 * np.sin(12.9898 * ids + 78.233 * seed)
    return D * (1.0 + dispersity * (2.0 * (h - np.floor(h)) - 1.0))


def physics(v: dict) -> Physics:
    return Physics(e=v["e"], e_t=v["e_t"], e_t_wall=v["e_t_wall"], g=v["g"], t_c=v["t_c"],
                   collapse_dt=v["collapse_dt"], collapse_n=v["collapse_n"])


def check_budget(system, v):
    if v["max_events"] > 0 and system.counters()["events"] >= v["max_events"]:
        raise EngineError(f"event limit: max_events = {v['max_events']} events done by "
                          f"t = {system.time:.9g}; raise max_events (0: no limit)")


def run_to(system, t, v, **kw):
    """system.run(t) within the event limit."""
    budget = (v["max_events"] - system.counters()["events"]) if v["max_events"] > 0 else 1 << 62
    status = system.run(t, max_events=max(budget, 0), **kw)
    if status == "budget":
        check_budget(system, v)
    return status


def run(v: dict) -> int:
    side, L, D, m, g = v["side"], v["L"], v["D"], v["m"], v["g"]
    if side < 1:
        raise GuardError(f"lattice side = {side} must be a whole number >= 1")
    spacing = L / side
    if D >= spacing:
        raise GuardError(f"D = {fmt(D)} does not fit the square lattice of side {side} in "
                         f"L = {fmt(L)} (spacing {fmt(spacing)})")
    n = side * side
    ids = np.arange(1, n + 1)
    diam = diameters(ids, D, v["dispersity"], v["dispersity_seed"])
    if diam.max() >= spacing:
        raise GuardError(f"dispersity = {fmt(v['dispersity'])}: the largest disk "
                         f"({fmt(diam.max())}) does not fit the lattice spacing {fmt(spacing)}")
    mass = m * (diam / D) ** 2
    k = np.arange(n)
    pos = np.column_stack([(k % side + 0.5) * spacing, (k // side + 0.5) * spacing])
    rng = np.random.default_rng(v["seed"])
    vel = rng.normal(0.0, 1.0, (n, 2)) * np.sqrt(v["kT"] / mass)[:, None]
    box = Box(width=L, lid=L, floor="fixed", y_lo=0.0, y_hi=L,
              side_clearance=v["wall_clearance"] * D)
    system = System(pos, vel, diam / 2.0, mass, box, physics(v))
    tick = v["tick"]
    say(contact_model(v))
    say(f"SETTLE PARAMETERS: side {side} N {n} L {fmt(L)} kT {fmt(v['kT'])} seed {v['seed']} "
        f"ke_rest {fmt(v['ke_rest'])} t_min {fmt(v['t_min'])} t_max {fmt(v['t_max'])}")
    spf = steps_per_frame(v["frames_per_t"], tick)
    frames_max = int(math.ceil(v["t_max"] * v["frames_per_t"] - 1e-9))
    ke_limit = v["ke_rest"] * m * g * D
    dump_box = ((-2.0 * D, L + 2.0 * D), (-2.0 * D, L + 2.0 * D))
    types = np.ones(n, dtype=int)

    resume = v["resume"] == "1"
    frame0 = 0
    if resume:
        ck = read_checkpoint()
        restore(system, ck)
        frame0 = int(ck["extra"]["frame"])
    dump = io.Dump("traj.dump", dump_box, append=resume)
    energy = io.Table("energy.txt", ("t", "ke_per_disk", "y_cm"), append=resume)
    overlap = io.Table("overlap.txt", ("t", "overlap_disk_disk", "overlap_disk_wall"),
                       append=resume)
    events = Events("events.txt", append=resume)
    thermo = Thermo(("Atoms", "v_t", "v_ke_disk", "v_ycm"))
    clock = Clock(system, frame0 * spf)
    checkpoints = CheckpointClock(v["checkpoint_every_t"], frame0 * spf * tick)

    def record(frame):
        step = frame * spf
        t = step * tick
        st = system.state(t)
        ke = system.kinetic_energy(t) / n
        ycm = float(np.sum(mass * st[:, 1]) / mass.sum())
        if not resume or frame > frame0:
            dump.frame(step, ids, types, st[:, :2], st[:, 2:], diam / 2.0)
            energy.row(t, ke, ycm)
            overlap.row(t, system.max_pair_overlap(t), system.max_wall_overlap(t))
            events.row(t, system)
        thermo.row(step, n, t, ke, ycm)
        return t, ke

    t, ke = record(frame0)
    settled = False
    frame = frame0
    while frame < frames_max:
        frame += 1
        run_to(system, frame * spf * tick, v)
        t, ke = record(frame)
        if t >= v["t_min"] and ke < ke_limit:
            settled = True
            break
        if checkpoints.due(t) and frame < frames_max:
            write_checkpoint(system, frame * spf, t, ["traj.dump"],
                             ["energy.txt", "overlap.txt", "events.txt"], {"frame": frame})
    say(f"SETTLE RESULT: settled {int(settled)} t {fmt(t)} ke_per_disk {fmt(ke)} "
        f"ke_limit {fmt(ke_limit)}")
    for f in (dump, energy, overlap, events):
        f.close()
    write_bed("bed.data", frame * spf, dump_box, system, t, ids, types, D, m)
    remove_checkpoints()
    clock.finish(frame * spf, n)
    return 0

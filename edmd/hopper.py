"""Discharge (decks/hopper.in on edmd): a settled edmd bed in the closed
L x L box; at t = 0 a centred hole of width a*D opens in the floor. The
floor is a zero-thickness line y = 0 with the hole's edges as corners
(fixed points a disk can hit). A disk whose centre crosses the exit plane
exit_y = -(0.25 D + 0.5 D) (decks/common/hole_geometry.in's) has left: it
is logged in exits.dump at the last whole tick before the crossing (its
state taken back along its free fall to that tick, so that
analysis.hopper's extrapolation to y = 0 is exact), then parked: type 2,
at y_park = -0.3 L + D, at rest, touching nothing. Every frame of
traj.dump holds all N disks.

Ends at t_max, when no disk is left (ended 1), when n_stop disks are out
(ended 3; exactly at the n_stop-th exit), or when the flow has stopped
(ended 2: no exit for t_quiet and kinetic energy per disk in play below
ke_rest*m*g*D, checked every frame). Outputs: traj.dump, exits.dump,
overlap.txt (every frame: t, the largest disk-disk and disk-wall overlap
[L], the floor's segments and corners included; zero to round-off),
events.txt; screen lines CONTACT MODEL, HOPPER PARAMETERS, HOPPER RESULT.
"""
from __future__ import annotations

import math

import numpy as np

from . import io
from .run import (CheckpointClock, Clock, Events, GuardError, Thermo, contact_model, fmt,
                  read_bed, read_checkpoint, remove_checkpoints, restore, say,
                  steps_per_frame, write_checkpoint)
from .settle import physics, run_to
from .system import Box, System


def hole_geometry(a: float, D: float, L: float) -> dict:
    """decks/common/hole_geometry.in: the hole's edges, the (soft decks')
    floor thickness and the exit plane."""
    if a <= 1.0:
        raise GuardError(f"hole width a = {fmt(a)} (in D) must be > 1: a hole no wider than "
                         "one disk lets no disk through")
    width = a * D
    if width >= L:
        raise GuardError(f"hole width a*D = {fmt(width)} is not narrower than the box "
                         f"(L = {fmt(L)})")
    thick = 0.25 * D
    return {"hole_lo": 0.5 * (L - width), "hole_hi": 0.5 * (L + width),
            "floor_thick": thick, "exit_y": -(thick + 0.5 * D)}


def parked(pos: np.ndarray, active: np.ndarray, parked_x: np.ndarray, L: float,
           D: float) -> np.ndarray:
    """The disks' positions (N, 2) [L] with those out of play (not
    `active`) at their parking place: the x where each crossed the exit
    plane (parked_x), y_park = -0.3 L + D, as low as the soft decks' (the
    hopper's box bottom, the vibrated bed's catch floor)."""
    out = np.array(pos, dtype=float)
    out[~active, 0] = parked_x[~active]
    out[~active, 1] = -0.3 * L + D
    return out


def exit_rows(rows: np.ndarray, tick: float, g: float):
    """The exit log rows (step, index, x, y, vx, vy) of exits crossing the
    exit plane at times t: logged at the last tick strictly before t, the
    state taken back along the free fall to it."""
    out = []
    for t, idx, x, y, vx, vy in rows:
        step = int(math.floor(t / tick))
        if step * tick >= t:
            step -= 1
        s = t - step * tick
        out.append((step, int(idx), x - vx * s, y - vy * s - 0.5 * g * s * s, vx, vy + g * s))
    return out


def run(v: dict) -> int:
    D, m, g, L, a = v["D"], v["m"], v["g"], v["L"], v["a"]
    geo = hole_geometry(a, D, L)
    bed = read_bed(v["bed"], D, m, v["dispersity"])
    n = len(bed["ids"])
    ids = bed["ids"]
    tick = v["tick"]
    vel = bed["vel"].copy()
    if v["jitter"] > 0.0:
        rng = np.random.default_rng(v["jitter_seed"])
        vel += rng.normal(0.0, v["jitter"] * math.sqrt(g * D), (n, 2))
    box = Box(width=L, lid=L, floor="fixed", hole=(geo["hole_lo"], geo["hole_hi"]),
              exit_y=geo["exit_y"], y_lo=geo["exit_y"] - 2.0 * D, y_hi=L,
              side_clearance=v["wall_clearance"] * D)
    radius = bed["diameter"] / 2.0
    system = System(bed["pos"], vel, radius, bed["mass"], box, physics(v))
    say(contact_model(v))
    say(f"HOPPER PARAMETERS: a {fmt(a)} L {fmt(L)} hole_lo {fmt(geo['hole_lo'])} hole_hi "
        f"{fmt(geo['hole_hi'])} exit_y {fmt(geo['exit_y'])} t_max {fmt(v['t_max'])} "
        f"t_quiet {fmt(v['t_quiet'])}")
    dump_box = ((-2.0 * D, L + 2.0 * D), (-0.3 * L, L + 2.0 * D))
    spf = steps_per_frame(v["frames_per_t"], tick)
    frames_max = int(math.ceil(v["t_max"] / (spf * tick) - 1e-9))
    ke_limit = v["ke_rest"] * m * g * D
    n_stop = min(v["n_stop"], n)
    parked_x = np.zeros(n)
    t_last_exit = 0.0

    resume = v["resume"] == "1"
    frame0 = 0
    if resume:
        ck = read_checkpoint()
        restore(system, ck)
        frame0 = int(ck["extra"]["frame"])
        parked_x = ck["extra"]["parked_x"].copy()
        t_last_exit = float(ck["extra"]["t_last_exit"])
    dump = io.Dump("traj.dump", dump_box, append=resume)
    exits = io.ExitDump("exits.dump", dump_box, append=resume)
    overlap = io.Table("overlap.txt", ("t", "overlap_disk_disk", "overlap_disk_wall"),
                       append=resume)
    events = Events("events.txt", append=resume)
    thermo = Thermo(("v_t", "v_n_in", "v_n_out", "v_ke_now"))
    clock = Clock(system, frame0 * spf)
    checkpoints = CheckpointClock(v["checkpoint_every_t"], frame0 * spf * tick)

    def counts():
        n_in = int(system.active.sum())
        return n_in, n - n_in

    def ke_in(t):
        n_in, _ = counts()
        return system.kinetic_energy(t) / (n_in + 1e-300)

    def log_exits():
        nonlocal t_last_exit
        rows = system.take_exits()
        if not len(rows):
            return
        t_last_exit = float(rows[-1, 0])
        logged = exit_rows(rows, tick, g)
        for step in sorted({r[0] for r in logged}):
            these = [r for r in logged if r[0] == step]
            exits.frame(step, [(ids[r[1]], r[2], r[3], r[4], r[5]) for r in these])
            for r in these:
                parked_x[r[1]] = r[2]

    def record(frame, write=True):
        step = frame * spf
        t = step * tick
        st = system.state(t)
        act = system.active
        pos = parked(st[:, :2], act, parked_x, L, D)
        types = np.where(act, 1, 2)
        if write:
            dump.frame(step, ids, types, pos, st[:, 2:], radius)
            overlap.row(t, system.max_pair_overlap(t), system.max_wall_overlap(t))
            events.row(t, system)
        n_in, n_out = counts()
        thermo.row(step, t, n_in, n_out, ke_in(t))

    record(frame0, write=not resume)
    ended, frame = 0, frame0
    t_end = frame0 * spf * tick
    while frame < frames_max:
        target = (frame + 1) * spf * tick
        status = run_to(system, target, v, stop_exits=n_stop)
        log_exits()
        n_in, n_out = counts()
        if status == "exits":
            t_end = system.time
            ended = 1 if n_in == 0 else 3
            break
        frame += 1
        t_end = target
        record(frame)
        if t_end - t_last_exit > v["t_quiet"] and ke_in(t_end) < ke_limit:
            ended = 2
            break
        if checkpoints.due(t_end) and frame < frames_max:
            write_checkpoint(system, frame * spf, t_end, ["traj.dump", "exits.dump"],
                             ["overlap.txt", "events.txt"], {"frame": frame, "parked_x": parked_x,
                                              "t_last_exit": t_last_exit})
    end_step = int(math.ceil(t_end / tick - 1e-9))
    n_in, n_out = counts()
    if ended in (1, 3):
        thermo.row(end_step, end_step * tick, n_in, n_out, ke_in(t_end))
    say(f"HOPPER RESULT: ended {ended} t {fmt(end_step * tick)} n_out {n_out} n_in {n_in}")
    for f in (dump, exits, overlap, events):
        f.close()
    remove_checkpoints()
    clock.finish(end_step, n)
    return 0

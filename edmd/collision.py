"""Single collisions (decks/collision.in on edmd): K = copies independent
copies of one collision side by side, two disks (kind = pair; copy i's
mover has id i, its resting partner id K + i) or a disk and the floor y = 0
(kind = wall), without gravity (the deck applies none; g is not used).
The copies are placed as the deck places them, with its dt replaced by
edmd's tick: copy i starts (5 + (i-1)/K) ticks of travel from contact.

Outputs: traj.dump with every disk every tick for 20 ticks (the contact
falls within the first 6), so that velocities before and after are its
first and last frames; and collisions.txt, one row per copy measured at
the contact itself: copy (1-based), t (the contact time [T]), vn_before,
vn_after, vt_before, vt_after (normal and tangential relative velocity
along the contact normal [L/T]), e = -vn_after/vn_before,
tangential_ratio = vt_after/vt_before (nan head-on), energy_loss (kinetic
energy lost [M L^2/T^2]) and its ratio to the rule's. A hard contact
lasts no time and the disks never overlap: analysis.collision.measure's
contact time and peak overlap (read from overlapping frames) have nothing
to read; its e and tangential_ratio are those of collisions.txt.
Screen lines: COLLISION: kind ... v ... impact_angle ... copies ... dt TICK,
and COLLISION RESULT: erot 0 (hard disks here do not spin).
"""
from __future__ import annotations

import math

import numpy as np

from . import io
from . import kernel as K
from .run import Clock, Events, GuardError, Thermo, contact_model, fmt, say
from .settle import diameters, physics, run_to
from .system import Box, System

N_TICKS = 20


def run(v: dict) -> int:
    kind, speed, angle, copies = v["kind"], v["v"], v["impact_angle"], v["copies"]
    D, m, tick = v["D"], v["m"], v["tick"]
    if kind not in ("pair", "wall"):
        raise GuardError(f"kind = {kind}: must be pair or wall")
    if not (0.0 <= angle < 90.0):
        raise GuardError(f"impact_angle = {fmt(angle)}: must lie in [0, 90) degrees")
    theta = math.radians(angle)
    spacing = 4.0 * D
    if kind == "pair":
        movers = []
        for i in range(1, copies + 1):
            gap = (5.0 + (i - 1) / copies) * speed * tick / math.cos(theta)
            movers.append(((i - 1) * spacing - D * math.cos(theta) - gap, D * math.sin(theta)))
        partners = [((j - 1) * spacing, 0.0) for j in range(1, copies + 1)]
        pos = np.array(movers + partners)
        vel = np.zeros((2 * copies, 2))
        vel[:copies, 0] = speed / math.cos(theta)
        box = Box(width=0.0, floor="none", sides=False)
    else:
        pos = np.array([((i - 1) * spacing, 0.5 * D + (5.0 + (i - 1) / copies) * speed * tick)
                        for i in range(1, copies + 1)])
        vel = np.tile([speed * math.tan(theta), -speed], (copies, 1))
        box = Box(width=0.0, floor="fixed", sides=False, y_lo=-2.0 * D, y_hi=2.0 * D)
    n = len(pos)
    ids = np.arange(1, n + 1)
    diam = diameters(ids, D, v["dispersity"], v["dispersity_seed"])
    mass = m * (diam / D) ** 2
    ph = physics({**v, "g": 0.0})
    # the grid spans the copies along x
    box.width = 0.0
    system = System(pos, vel, diam / 2.0, mass, box, ph)
    say(contact_model({**v, "g": 0.0}))
    say(f"COLLISION: kind {kind} v {fmt(speed)} impact_angle {fmt(angle)} copies {copies} "
        f"dt {fmt(tick)}")
    x0, x1 = pos[:, 0].min() - 0.2, pos[:, 0].max() + 0.2
    dump_box = ((x0, x1), (-0.2, 0.2))
    dump = io.Dump("traj.dump", dump_box)
    events = Events("events.txt")
    thermo = Thermo(("v_t", "v_ke"))
    clock = Clock(system, 0)
    before = system.state(0.0)
    for step in range(N_TICKS + 1):
        t = step * tick
        if step:
            run_to(system, t, v)
        st = system.state(t)
        dump.frame(step, ids, np.ones(n, dtype=int), st[:, :2], st[:, 2:], diam / 2.0)
        events.row(t, system)
        thermo.row(step, t, system.kinetic_energy(t))
    t_end = N_TICKS * tick
    after = system.state(t_end)
    t_hit = system.S[:, K.TLAST]
    table = io.Table("collisions.txt", ("copy", "t", "vn_before", "vn_after", "vt_before",
                                        "vt_after", "e", "tangential_ratio", "energy_loss",
                                        "energy_loss_over_rule"))
    for i in range(copies):
        tc = t_hit[i]
        if not np.isfinite(tc):
            raise GuardError(f"copy {i + 1} never collided within {N_TICKS} ticks")
        if kind == "pair":
            j = copies + i
            p_i = before[i, :2] + before[i, 2:] * tc
            p_j = before[j, :2] + before[j, 2:] * tc
            nvec = (p_i - p_j) / np.linalg.norm(p_i - p_j)
            rb = before[i, 2:] - before[j, 2:]
            ra = after[i, 2:] - after[j, 2:]
            mu = mass[i] * mass[j] / (mass[i] + mass[j])
            loss = 0.5 * (mass[i] * (before[i, 2:] ** 2).sum() + mass[j] * (before[j, 2:] ** 2).sum()
                          - mass[i] * (after[i, 2:] ** 2).sum() - mass[j] * (after[j, 2:] ** 2).sum())
            et = v["e_t"]
        else:
            nvec = np.array([0.0, 1.0])
            rb, ra = before[i, 2:], after[i, 2:]
            mu = mass[i]
            loss = 0.5 * mass[i] * ((rb ** 2).sum() - (ra ** 2).sum())
            et = v["e_t_wall"]
        tvec = np.array([-nvec[1], nvec[0]])
        vn0, vn1 = rb @ nvec, ra @ nvec
        vt0, vt1 = rb @ tvec, ra @ tvec
        rule = 0.5 * mu * ((1.0 - v["e"] ** 2) * vn0 ** 2 + (1.0 - et ** 2) * vt0 ** 2)
        table.row(i + 1, tc, vn0, vn1, vt0, vt1, -vn1 / vn0,
                  vt1 / vt0 if abs(vt0) > 1e-12 * abs(vn0) else float("nan"), loss,
                  loss / rule if rule > 0 else float("nan"))
    for f in (dump, events, table):
        f.close()
    # decks/collision.in's closing line: the disks' rotational energy
    say("COLLISION RESULT: erot 0")
    clock.finish(N_TICKS, n)
    return 0

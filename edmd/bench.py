"""Events per second of the kernel, on one core, for 900 disks.

    python -m edmd.bench [--bed PATH] [--events N] [--t_c T] [--json OUT]

Cases (each run after a warm-up that compiles and fills the calendar):
  dense_bed     the paper's settled bed at rest under gravity (900 disks,
                D 0.03, e = e_t = 0.95, g 40, the TC model's t_c), read
                from --bed (an edmd bed.data) or settled here first;
  settling      the paper's settling run from its square lattice, its
                first events (a gas turning into a bed);
  dense_fluid   elastic hard disks, periodic box, packing fraction 0.65;
  dilute_gas    elastic hard disks, periodic box, packing fraction 0.05.
Prints one line per case: events, seconds, events/s and the share of
collisions, stale events and cell crossings. Units L = m = kT = 1.
"""
from __future__ import annotations

import argparse
import json
import time

import numpy as np

from .system import Box, Physics, System


def periodic_gas(n_side: int, eta: float, seed: int = 1) -> System:
    """n_side^2 elastic disks on a square lattice in a unit periodic box at
    packing fraction eta (< pi/4, so that the lattice holds them), Maxwellian velocities (kT = 1), zero momentum."""
    n = n_side * n_side
    D = np.sqrt(4.0 * eta / (np.pi * n))
    g = (np.arange(n_side) + 0.5) / n_side
    X, Y = np.meshgrid(g, g)
    pos = np.column_stack([X.ravel(), Y.ravel()])
    rng = np.random.default_rng(seed)
    vel = rng.normal(size=(n, 2))
    vel -= vel.mean(axis=0)
    return System(pos, vel, np.full(n, D / 2), np.ones(n),
                  Box(width=1.0, height=1.0, periodic=True, floor="none", sides=False),
                  Physics(e=1.0, e_t=1.0, e_t_wall=1.0, g=0.0))


def settled_bed(path: str | None, t_c: float) -> System:
    """The paper's bed at rest (from an edmd bed.data, else settled now)."""
    from . import io
    phys = Physics(e=0.95, e_t=0.95, e_t_wall=0.95, g=40.0, t_c=t_c)
    box = Box(width=1.0, lid=1.0, floor="fixed", y_lo=0.0, y_hi=1.0)
    if path:
        bed = io.read_data(path)
        r = bed["diameter"] / 2
        return System(bed["pos"], bed["vel"], r, (r / 0.015) ** 2, box, phys)
    s = settling_start(t_c)
    while True:
        s.run(s.time + 0.05)
        if s.time > 0.2 and s.kinetic_energy() / s.n < 1.2e-4:
            return s


def settling_start(t_c: float) -> System:
    side, D = 30, 0.03
    n = side * side
    k = np.arange(n)
    sp = 1.0 / side
    pos = np.column_stack([(k % side + 0.5) * sp, (k // side + 0.5) * sp])
    vel = np.random.default_rng(15485863).normal(size=(n, 2))
    return System(pos, vel, np.full(n, D / 2), np.ones(n),
                  Box(width=1.0, lid=1.0, floor="fixed", y_lo=0.0, y_hi=1.0),
                  Physics(e=0.95, e_t=0.95, e_t_wall=0.95, g=40.0, t_c=t_c))


def measure(system: System, events: int, warmup: int = 20000) -> dict:
    system.run(np.inf, max_events=warmup)
    c0 = system.counters()
    t0 = time.perf_counter()
    system.run(np.inf, max_events=events)
    wall = time.perf_counter() - t0
    c1 = system.counters()
    d = {k: c1[k] - c0[k] for k in ("events", "disk_disk", "disk_wall", "stale",
                                    "cell_crossings")}
    d["seconds"] = wall
    d["events_per_second"] = d["events"] / wall
    d["simulated_time"] = system.time
    return d


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--bed", help="an edmd bed.data of the paper's bed (else settled here)")
    p.add_argument("--events", type=int, default=2_000_000)
    p.add_argument("--t_c", type=float, default=1e-4)
    p.add_argument("--cases", default="dense_bed,settling,dense_fluid,dilute_gas")
    p.add_argument("--json", help="write the results here")
    a = p.parse_args(argv)
    makers = {"dense_bed": lambda: settled_bed(a.bed, a.t_c),
              "settling": lambda: settling_start(a.t_c),
              "dense_fluid": lambda: periodic_gas(30, 0.65),
              "dilute_gas": lambda: periodic_gas(30, 0.05)}
    out = {}
    for name in a.cases.split(","):
        r = measure(makers[name](), a.events)
        out[name] = r
        e = r["events"]
        print(f"{name:12s} events {e} seconds {r['seconds']:.3f} events_per_second "
              f"{r['events_per_second']:.4g} disk_disk {r['disk_disk'] / e:.3f} disk_wall "
              f"{r['disk_wall'] / e:.3f} stale {r['stale'] / e:.3f} cell_crossings "
              f"{r['cell_crossings'] / e:.3f}", flush=True)
    if a.json:
        with open(a.json, "w") as fh:
            json.dump(out, fh, indent=2)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

"""Measurements of the engine itself (the numbers of its report).

    python -m edmd.measure eos                 Z(eta) against Luding 2001
    python -m edmd.measure haff                Haff's law, t0 fitted / Enskog
    python -m edmd.measure collapse [--t_c T]  homogeneous cooling: which
                                               (e, eta) collapse within 1000
                                               collisions per disk
    python -m edmd.measure rest BED --t_c T    a settled bed (bed.data of
                                               the paper's bed) left at rest:
                                               events per unit time

Systems: 900 disks; periodic boxes of side 1 without gravity (eos, haff,
collapse), the paper's closed box under g = 40 (rest). Units L = m = kT = 1.
Each prints one line per case.
"""
from __future__ import annotations

import argparse
import time

import numpy as np

from . import kernel as K
from .bench import periodic_gas
from .system import Box, EngineError, Physics, System


def luding_g(eta: float) -> float:
    """Pair correlation at contact of 2D hard disks, Luding, PRE 63, 042201
    (2001): Henderson's (1 - 7 eta/16)/(1 - eta)^2 with a fourth-order term."""
    return (1 - 7 * eta / 16) / (1 - eta) ** 2 - eta ** 3 / (128 * (1 - eta) ** 4)


def eos(args):
    for eta in (0.2, 0.35, 0.5, 0.6, 0.65, 0.68, 0.7):
        s = periodic_gas(30, eta, seed=3)
        n = s.n
        s.run(np.inf, max_events=200 * n)
        z = []
        for _ in range(20):
            c0, t0 = s.counters(), s.time
            s.run(np.inf, max_events=100 * n)
            c1, t1 = s.counters(), s.time
            z.append(1 + (c1["virial"] - c0["virial"]) / (2 * (t1 - t0) * s.kinetic_energy()))
        z = np.array(z)
        ref = 1 + 2 * eta * luding_g(eta)
        hend = (1 + eta ** 2 / 8) / (1 - eta) ** 2
        print(f"eta {eta:.2f} Z {z.mean():.4f} +- {z.std(ddof=1) / np.sqrt(20) / z.mean():.2%} "
              f"Luding {ref:.4f} ({z.mean() / ref - 1:+.2%}) Henderson {hend:.4f} "
              f"({z.mean() / hend - 1:+.2%})", flush=True)


def cooling(eta, e, e_t, seed, n_side=30):
    s = periodic_gas(n_side, eta, seed=seed)
    n = s.n
    s.run(np.inf, max_events=100 * n)
    t_start = s.time
    s.P[K.P_E], s.P[K.P_ET] = e, e_t
    T0 = s.kinetic_energy() / n
    omega0 = 2 * 2 * s.radius[0] * n * luding_g(eta) * np.sqrt(np.pi * T0)
    return s, t_start, T0, 4 / (((1 - e * e) + (1 - e_t * e_t) / 2) * omega0)


def haff(args):
    for e, e_t in ((0.9, 1.0), (0.95, 1.0), (0.9, 0.9), (0.95, 0.95)):
        for eta in (0.1, 0.25):
            ratios = []
            for seed in range(1, 7):
                s, t_start, T0, t0 = cooling(eta, e, e_t, seed)
                ts = np.linspace(0.1, 2.0, 20)
                y = []
                for k in ts:
                    s.run(t_start + k * t0)
                    y.append(np.sqrt(T0 / (s.kinetic_energy() / s.n)) - 1)
                ratios.append(float(ts @ np.array(y) / (ts @ ts)))
            r = np.array(ratios)
            print(f"e {e} e_t {e_t} eta {eta}: t0_Enskog / t0_fit = {r.mean():.4f} +- "
                  f"{r.std(ddof=1) / np.sqrt(len(r)):.4f}", flush=True)


def collapse(args):
    print(f"t_c {args.t_c}: cooling from kT = 1, e_t = 1, until 1000 collisions per disk "
          "or 3e7 events")
    for eta in (0.05, 0.1, 0.2, 0.4, 0.6):
        row = []
        for e in (0.3, 0.5, 0.7, 0.8, 0.9, 0.95):
            s = periodic_gas(30, eta, seed=1)
            n = s.n
            s.run(np.inf, max_events=50 * n)
            s.P[K.P_E], s.P[K.P_ET], s.P[K.P_TC] = e, 1.0, args.t_c
            c0 = s.counters()
            result = "ok"
            try:
                while (2 * (s.counters()["disk_disk"] - c0["disk_disk"]) < 1000 * n
                       and s.counters()["events"] - c0["events"] < 3e7):
                    s.run(np.inf, max_events=500_000)
            except EngineError:
                result = "COLLAPSE"
            per = 2 * (s.counters()["disk_disk"] - c0["disk_disk"]) / n
            row.append(f"e {e}: {result} at {per:.0f}")
        print(f"eta {eta}: " + ", ".join(row), flush=True)


def rest(args):
    from . import io
    b = io.read_data(args.bed)
    r = b["diameter"] / 2
    s = System(b["pos"], b["vel"], r, (r / r.mean()) ** 2,
               Box(width=1.0, lid=1.0, floor="fixed", y_lo=0.0, y_hi=1.0),
               Physics(e=0.95, e_t=0.95, e_t_wall=0.95, g=40.0, t_c=args.t_c))
    for k in range(1, 7):
        c0, w = s.counters()["events"], time.perf_counter()
        status = s.run(0.05 * k, max_events=60_000_000)
        c1 = s.counters()["events"]
        print(f"t_c {args.t_c} t {s.time:.2f} events per unit time {(c1 - c0) / 0.05:.3g} "
              f"ke per disk {s.kinetic_energy() / s.n:.2e} wall {time.perf_counter() - w:.1f} s",
              flush=True)
        if status == "budget":
            print("(event budget of this interval reached)")
            break


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    sub = p.add_subparsers(dest="what", required=True)
    sub.add_parser("eos")
    sub.add_parser("haff")
    c = sub.add_parser("collapse")
    c.add_argument("--t_c", type=float, default=0.0)
    r = sub.add_parser("rest")
    r.add_argument("bed")
    r.add_argument("--t_c", type=float, default=3e-5)
    a = p.parse_args(argv)
    {"eos": eos, "haff": haff, "collapse": collapse, "rest": rest}[a.what](a)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

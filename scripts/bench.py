"""Benchmark `bench`: engines, pair styles and ranks on one scene, beside
LAMMPS's own granular chute benchmark.

    python scripts/bench.py FIGURES/bench BENCHDIR [--chute-steps N] [NAME=VALUE ...]

Runs, one after another so that no two share the cores:
  - the settling run decks/settle.in (900 disks, paper parameters, or the
    deck variables NAME=VALUE given) on LAMMPS gran/hooke (the decks'
    frictionless default), LAMMPS pair granular with the same frictionless
    Hooke contact (-v lammps_pair granular) and LIGGGHTS hooke/stiffness,
    each on 1 and 2 ranks, in BENCHDIR/settle/<configuration>_np<ranks>;
  - the constant-head silo decks/silo.in at the size of `make beverloo`
    (20 000 disks, 80 D wide, a = 10 D, SILO_VARIABLES) on LAMMPS (comm_style
    tiled with rcb balancing) and LIGGGHTS (a static split along y), on 1
    and 2 ranks, in BENCHDIR/silo/<engine>_np<ranks>: the speed-up from 1
    to 2 ranks of one large silo (issue 9);
  - decks/chute.in (32,000 spheres, the system of LAMMPS's bench/in.chute,
    LAMMPS only) on 1 and 2 ranks, in BENCHDIR/chute/lammps_np<ranks>,
    timing N steps (the deck's default unless --chute-steps is given).
Prints a table of wall time, loop time, steps and atom-steps per second
(from the engines' own "Loop time" lines, so start-up is left out; for the
chute only its timed run, not the settle-in before it) and saves the
numbers and a bar chart as FIGURES/bench.png and .json.
"""
from __future__ import annotations

import argparse
import os
import re
import sys
from pathlib import Path

import matplotlib.pyplot as plt

from analysis import trajectory
from scripts import figio
from scripts import run as runner

LOOP = re.compile(r"Loop time of ([\d.eE+-]+) on (\d+) procs for (\d+) steps "
                  r"with (\d+) atoms")
RANKS = (1, 2)
# one `make beverloo` silo (its BEV_* defaults), run for a short while: the
# pile starts draining at t = 0, so every step is a production step
SILO_VARIABLES = {"N": 20000, "width": 80, "a": 10, "t_run": 0.05,
                  "steps_per_contact": 10, "vmax_factor": 1.5}


class Config:
    """One benchmarked configuration: a deck on an engine with variables."""

    def __init__(self, name, label, scene, deck, engine, pair_style,
                 variables=None, timed="all"):
        self.name = name              # directory name and table label
        self.label = label            # the figure's legend
        self.scene = scene            # settle | chute
        self.deck = runner.DECKS / deck
        self.engine = engine
        self.pair_style = pair_style  # what the contacts run on, for the record
        self.variables = dict(variables or {})
        # "all": the scene's whole run is the measurement (the settling run
        # is many short run commands); "last": only the last run command
        self.timed = timed


def configurations(settle_vars: dict, chute_vars: dict,
                   silo_vars: dict = SILO_VARIABLES) -> list[Config]:
    return [
        Config("lammps-gran-hooke", "LAMMPS gran/hooke", "settle",
               "settle.in", "lammps", "gran/hooke", settle_vars),
        Config("lammps-granular", "LAMMPS granular (frictionless hooke)",
               "settle", "settle.in", "lammps", "granular hooke",
               {**settle_vars, "lammps_pair": "granular"}),
        Config("liggghts", "LIGGGHTS hooke/stiffness", "settle", "settle.in",
               "liggghts", "gran hooke/stiffness", settle_vars),
        Config("lammps", "LAMMPS silo (tiled, rcb)", "silo", "silo.in",
               "lammps", "gran/hooke", silo_vars),
        Config("liggghts", "LIGGGHTS silo (static split)", "silo", "silo.in",
               "liggghts", "gran hooke/stiffness", silo_vars),
        Config("lammps", "LAMMPS gran/hooke/history (chute)", "chute",
               "chute.in", "lammps", "gran/hooke/history", chute_vars,
               timed="last"),
    ]


def loop_lines(rundir: Path) -> list[tuple[float, int, int]]:
    """(loop seconds, steps, atoms) of each run command of a run."""
    out = []
    for line in (rundir / "screen.log").read_text(errors="replace").splitlines():
        if m := LOOP.search(line):
            out.append((float(m.group(1)), int(m.group(3)), int(m.group(4))))
    if not out:
        raise trajectory.DataError(f"{rundir}: no Loop time line")
    return out


def measure(config: Config, d: Path) -> dict:
    record = trajectory.read_run(d)
    loops = loop_lines(d)
    if config.timed == "last":
        loops = loops[-1:]
    seconds = sum(s for s, _, _ in loops)
    steps = sum(n for _, n, _ in loops)
    atom_steps = sum(n * a for _, n, a in loops)
    return {"configuration": f"{config.scene}/{config.name}",
            "label": config.label,
            "scene": config.scene, "engine": record["engine"],
            "engine_version": record["engine_version"],
            "pair_style": config.pair_style, "np": record["np"],
            "atoms": round(atom_steps / steps), "steps": steps,
            "loop_seconds": seconds, "wall_seconds": record["wall_seconds"],
            "atom_steps_per_second": atom_steps / seconds,
            "rundir": str(d)}


def main(argv=None) -> None:
    args = parse_args(argv)
    chute_vars = {} if args.chute_steps is None else {"steps": args.chute_steps}
    rows = []
    for config in configurations(args.variables, chute_vars):
        for np_ranks in RANKS:
            d = Path(args.benchdir) / config.scene / f"{config.name}_np{np_ranks}"
            print(f"bench: {config.scene} {config.name} on {np_ranks} "
                  "rank(s) ...", flush=True)
            try:
                runner.run(config.deck, d, config.engine, np_ranks,
                           config.variables, echo=None)
            except runner.RunError as err:
                sys.exit(f"bench: {err}")
            rows.append(measure(config, d))
    report(args.stem, rows, args.variables, chute_vars)


def report(stem: str, rows: list[dict], variables: dict, chute_vars: dict) -> None:
    print(f"{'configuration':26s} {'ranks':>5s} {'wall s':>8s} {'loop s':>8s} "
          f"{'steps':>9s} {'atom-steps/s':>13s}")
    for scene in dict.fromkeys(r["scene"] for r in rows):
        ranked = sorted((r for r in rows if r["scene"] == scene),
                        key=lambda r: -r["atom_steps_per_second"])
        for r in ranked:
            print(f"{r['configuration']:26s} {r['np']:5d} "
                  f"{r['wall_seconds']:8.1f} {r['loop_seconds']:8.1f} "
                  f"{r['steps']:9d} {r['atom_steps_per_second']:13.3g}")
        print(f"{scene}: fastest {ranked[0]['configuration']} on "
              f"{ranked[0]['np']} rank(s)")
    for config, gain in speed_ups(rows).items():
        print(f"{config}: 2 ranks / 1 rank = {gain:.2f}")
    plot(stem, rows, variables, chute_vars)


def speed_ups(rows: list[dict]) -> dict:
    """Atom-steps/s on 2 ranks over 1, per configuration."""
    rate = {(r["configuration"], r["np"]): r["atom_steps_per_second"] for r in rows}
    return {c: rate[(c, 2)] / rate[(c, 1)] for c, n in rate if n == 1 and (c, 2) in rate}


def plot(stem: str, rows: list[dict], variables: dict, chute_vars: dict) -> None:
    """Bars in run order, the settling configurations then the chute after a
    gap; one colour per configuration, 2 ranks hatched."""
    fig, ax = plt.subplots(figsize=(8, 4), layout="constrained")
    configs = list(dict.fromkeys(r["configuration"] for r in rows))
    x, pos, scene = [], 0.0, rows[0]["scene"]
    for r in rows:
        if r["scene"] != scene:
            pos += 0.8  # the gap between the scenes
            scene = r["scene"]
        x.append(pos)
        pos += 1.0
    legend = {}
    for xi, r in zip(x, rows):
        rate = r["atom_steps_per_second"]
        bars = ax.bar(xi, rate, width=0.9,
                      color=f"C{configs.index(r['configuration'])}",
                      hatch="//" if r["np"] > 1 else None, edgecolor="k",
                      lw=0.5)
        legend.setdefault(r["label"], bars)
        ax.text(xi, rate, f"{rate:.2g}", ha="center", va="bottom", fontsize=7)
    ax.set_xticks(x, [f"{r['np']} rank{'s' if r['np'] > 1 else ''}"
                      for r in rows], fontsize=8)
    ax.legend(legend.values(), legend.keys(), fontsize=7, loc="upper left",
              title=f"machine: {os.cpu_count()} cores", title_fontsize=7)
    ax.set_ylabel("atom-steps per second")
    ax.margins(y=0.35)
    for scene in dict.fromkeys(r["scene"] for r in rows):
        xs = [xi for xi, r in zip(x, rows) if r["scene"] == scene]
        atoms = next(r["atoms"] for r in rows if r["scene"] == scene)
        label = {"settle": f"settling run, {atoms} disks (2D)",
                 "silo": f"silo, {atoms} disks (2D)",
                 "chute": f"LAMMPS chute benchmark, {atoms} spheres (3D)"}.get(
                     scene, scene)
        ax.text(sum(xs) / len(xs), 1.01, label, ha="center", va="bottom",
                fontsize=9, transform=ax.get_xaxis_transform())
    figio.save(fig, stem, {"cores": os.cpu_count(),
                           "settle_variables": variables,
                           "chute_variables": chute_vars,
                           "silo_variables": SILO_VARIABLES,
                           "speed_up_1_to_2_ranks": speed_ups(rows),
                           "engines": figio.engines(rows), "runs": rows})


def parse_args(argv=None):
    parser = argparse.ArgumentParser(
        description=__doc__.split("\n\n")[0],
        formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("stem", help="FIGURES/bench: writes .png and .json")
    parser.add_argument("benchdir", help="where the run directories go")
    parser.add_argument("--chute-steps", type=int, default=None,
                        help="steps of the chute's timed run "
                             "(default: decks/chute.in's)")
    parser.add_argument("variables", nargs="*", metavar="NAME=VALUE",
                        help="variables of decks/settle.in, e.g. t_max=0.05")
    # intermixed: NAME=VALUE may come after --chute-steps
    args = parser.parse_intermixed_args(argv)
    bad = [v for v in args.variables if "=" not in v]
    if bad:
        parser.error(f"not NAME=VALUE: {' '.join(bad)}")
    if args.chute_steps is not None and args.chute_steps < 1:
        parser.error(f"--chute-steps {args.chute_steps} must be >= 1")
    args.variables = dict(v.split("=", 1) for v in args.variables)
    return args


if __name__ == "__main__":
    main()

"""Benchmark `bench`: the scenes per atom-step, on both engines and 1 and 2
ranks, against LAMMPS's own benchmarks as published and this machine.

    make bench   (python -m workflow.build bench, one run at a time, rerun)

Roles (workflow/plans/bench.py): `LABEL/NP/REPEAT`, every configuration on
its ranks (1, and 2 for some), REPEATS times: the settling run (LAMMPS gran/hooke, LAMMPS pair granular with the
same frictionless contact, LIGGGHTS hooke/stiffness), the constant-head
silo at the size of `make beverloo`, LAMMPS's bench/in.chute from a flowing
state, bench/in.lj (the machine's calibration), and the event-driven
engine (edmd) on 900 disks, in events per second.
The figure: atom-steps per second from the engines' own "Loop time" lines
(start-up left out; for the chute and lj only their timed run, for the silo
its flowing part: timed_from), each scene as a
ratio to the chute of the same bench, the chute and lj as ratios to their
published logs (PUBLISHED), with the neighbours per atom beside the
published ones, and the speed-up from 1 to 2 ranks with the timing
breakdown (Pair / Neigh / Comm / Output / Modify) of every run.
"""
from __future__ import annotations

import os
import re
from pathlib import Path

import matplotlib.pyplot as plt

from analysis import cost, trajectory
from scripts import figio

# LAMMPS's published 1-rank logs of the two benchmarks (lammps/lammps
# bench/log.15Jul25.chute.fixed.g++.1 and log.15Jul25.lj.fixed.g++.1)
PUBLISHED = {
    "chute": {"log": "bench/log.15Jul25.chute.fixed.g++.1", "atom_steps_per_second": 20.593e6,
              "neighbours_per_atom": 3.5979062, "neighbour_builds_per_100_steps": 2},
    "bench_lj": {"log": "bench/log.15Jul25.lj.fixed.g++.1", "atom_steps_per_second": 3.752e6,
                 "neighbours_per_atom": 37.588531, "neighbour_builds_per_100_steps": 5},
}
SECTIONS = ("Pair", "Neigh", "Comm", "Output", "Modify", "Other")
# a row of LAMMPS's timing table: section, min, avg, max (Other: avg alone)
LAMMPS_ROW = re.compile(r"^(Pair|Neigh|Comm|Output|Modify|Other)\s*\|\s*([\d.eE+-]+)?"
                        r"\s*\|\s*([\d.eE+-]+)(?:\s*\|\s*([\d.eE+-]+))?", re.M)


def _tables(rundir: Path, first: int) -> list[str]:
    """The output of each run command from the `first` on (0: every one),
    each from its Loop time line to the next: its timing table."""
    text = (Path(rundir) / "screen.log").read_text(errors="replace")
    return text.split("Loop time of")[1:][first:]


def _rank_block(table: str) -> str:
    """LAMMPS's "MPI task timing breakdown" block of a run command's
    output (not the thread tables an OpenMP style adds below it)."""
    block = re.search(r"^MPI task timing breakdown:\n(.*?)(?:\n\s*\n|\Z)", table,
                      flags=re.M | re.S)
    return block.group(1) if block else ""


def breakdown(rundir: Path, first: int = 0) -> dict | None:
    """Seconds per section of the engine's timing tables, summed over the
    run commands from the `first` on (the timed ones: the chute and lj
    time their last, the silo its flowing part). Each table follows its
    run's Loop time line. LAMMPS prints a table
    (`Pair | min | avg | max ...`, Other with its avg only); LIGGGHTS 3.8
    prints `Pair  time (%) = s (pct)` lines and has no Modify line (its
    fixes are in Other). None when the runs printed no table (the silo's
    re-feed loop runs with `pre no post no`): no breakdown, rather than
    one of zeros."""
    out = {k: 0.0 for k in SECTIONS}
    found = False
    for table in _tables(rundir, first):
        for m in LAMMPS_ROW.finditer(_rank_block(table)):
            out[m.group(1)] += float(m.group(3))        # the avg column
            found = True
        for m in re.finditer(r"^(Pair|Neigh|Comm|Outpt|Other)\s+time \(%\) = ([\d.eE+-]+)",
                             table, flags=re.M):
            out["Output" if m.group(1) == "Outpt" else m.group(1)] += float(m.group(2))
            found = True
    return out if found else None


def slowest_rank(rundir: Path, first: int = 0) -> dict | None:
    """Per section of LAMMPS's timing tables (their "MPI task timing
    breakdown" blocks), the slowest rank's seconds over the mean rank's,
    summed over the run commands from the `first` on: the max column
    over the avg column. Every step waits for the slowest rank, so Pair at
    1.4 means the ranks idle on average for 0.4 of the mean Pair time (on
    2 ranks the faster one for 0.8 of it), timed in their Comm. None on
    one rank and for LIGGGHTS, whose tables have no columns per rank."""
    tables = _tables(rundir, first)
    if any(re.match(r" \S+ on 1 procs for", t) for t in tables):
        return None
    mean, slowest = {}, {}
    for table in tables:
        for m in LAMMPS_ROW.finditer(_rank_block(table)):
            if m.group(4) is None:          # Other: no column per rank
                continue
            mean[m.group(1)] = mean.get(m.group(1), 0.0) + float(m.group(3))
            slowest[m.group(1)] = slowest.get(m.group(1), 0.0) + float(m.group(4))
    return {k: slowest[k] / mean[k] for k in mean if mean[k] > 0} or None


def neighbours(rundir: Path) -> dict:
    """Neighbours per atom and list builds of the last run command."""
    text = (Path(rundir) / "screen.log").read_text(errors="replace")
    per_atom = re.findall(r"Ave neighs/atom = ([\d.eE+-]+)", text)
    builds = re.findall(r"Neighbor list builds = (\d+)", text)
    return {"neighbours_per_atom": float(per_atom[-1]) if per_atom else None,
            "neighbour_builds": int(builds[-1]) if builds else None}


def timed_from(scene: str, t_run: str | None, resumed: bool, steps: list[int],
               timed_from_t: dict) -> int:
    """The first run command a configuration is timed from, given its run
    commands' steps in order: the chute's and lj's timed run alone (their
    last); a scene in `timed_from_t` (scene: T) from the run command that
    starts at T of its t_run (workflow/plans/bench.py: the silo once its
    bed has come down from its lattice); every other from the first. A run
    resumed from a checkpoint is refused for the latter: its screen.log
    starts at the checkpoint, so its steps are not those of its t_run."""
    if scene in ("chute", "bench_lj"):
        return -1
    if scene in timed_from_t:
        if resumed:
            raise cost.DataError(f"a {scene} resumed from a checkpoint: its output holds "
                                 "only its last part; rerun the benchmark (make bench "
                                 "reruns every run)")
        return cost.first_run_from(steps, timed_from_t[scene] / float(t_run))
    return 0


def measure(rundir: Path, label: str, timed_from_t: dict) -> dict:
    record = trajectory.read_run(rundir)
    params = trajectory.read_json(Path(rundir) / "params.json")
    loops = cost.loop_lines(rundir)
    try:
        first = timed_from(params["scene"], params["values"].get("t_run"),
                           "resumed_from" in record, [n for _, n, _ in loops], timed_from_t)
    except cost.DataError as err:
        raise cost.DataError(f"{rundir}: {err}") from None
    loops = loops[first:]
    seconds = sum(s for s, _, _ in loops)
    steps = sum(n for _, n, _ in loops)
    if not steps:
        raise cost.DataError(f"{rundir}: no step past its untimed start")
    atom_steps = sum(n * a for _, n, a in loops)
    return {"configuration": f"{params['scene']}/{label}",
            "label": label,
            "scene": params["scene"], "engine": record["engine"],
            "engine_version": record["engine_version"], "np": record["np"],
            "atoms": round(atom_steps / steps), "steps": steps,
            "loop_seconds": seconds, "wall_seconds": record["wall_seconds"],
            "atom_steps_per_second": atom_steps / seconds,
            "timing_breakdown_seconds": breakdown(rundir, first), **neighbours(rundir),
            "slowest_rank_over_mean": slowest_rank(rundir, first),
            "run": params["name"]}


def speed_units(rows: list[dict]) -> dict:
    """The machine's calibration: its lj rate (the median of its repeats)
    over the published one (both on 1 rank, measured in this bench), and
    the published chute's rate scaled by it: what LAMMPS's granular
    benchmark would do on this machine."""
    lj = next(r["atom_steps_per_second"] for r in rows
              if r["scene"] == "bench_lj" and r["np"] == 1)
    ratio = lj / PUBLISHED["bench_lj"]["atom_steps_per_second"]
    return {"lj_over_published": ratio,
            "chute_lj_scaled": PUBLISHED["chute"]["atom_steps_per_second"] * ratio}


def measure_events(rundir: Path, label: str) -> dict:
    """An event-driven run: events per second of its loop, and the share of
    each kind of event."""
    record = trajectory.read_run(rundir)
    params = trajectory.read_json(Path(rundir) / "params.json")
    c = cost.event_counts(rundir)
    return {"configuration": f"{params['scene']}/{label}", "label": label,
            "scene": params["scene"], "engine": record["engine"],
            "engine_version": record["engine_version"], "np": record["np"],
            "atoms": cost.loop_lines(rundir)[-1][2], "events": int(c["events"]),
            "loop_seconds": c["seconds"], "events_per_second": c["events_per_second"],
            "share": {k: c[k] / c["events"] for k in ("collisions_disk_disk",
                                                     "collisions_disk_wall", "stale_events",
                                                     "cell_crossings")},
            "tc_elastic_share_of_disk_disk": (c["tc_elastic_disk_disk"]
                                              / max(c["collisions_disk_disk"], 1)),
            "run": params["name"]}


def median_runs(rows: list[dict], rate: str) -> list[dict]:
    """One row per configuration and rank count: its median repeat by
    `rate` (of an even count, the slower of the middle two), with every
    repeat's rate in repeat order (`rate`_repeats), their least and
    greatest (`rate`_range), their count (repeats), and their runs and
    repeat numbers in the same order (repeat_runs, repeat_numbers)."""
    groups: dict[tuple, list[dict]] = {}
    for r in rows:
        groups.setdefault((r["configuration"], r["np"]), []).append(r)
    out = []
    for group in groups.values():
        ranked = sorted(group, key=lambda r: r[rate])
        rates = [r[rate] for r in group]
        out.append({**ranked[(len(ranked) - 1) // 2], "repeats": len(group),
                    f"{rate}_repeats": rates, f"{rate}_range": [min(rates), max(rates)],
                    "repeat_runs": [r["run"] for r in group],
                    "repeat_numbers": [r.get("repeat") for r in group]})
    return out


def goal_verdict(ratios: list[float], goal: float = 1.0) -> str:
    """'met' when every repeat reaches the goal, 'not met' when none does,
    'unresolved' when the repeats fall on both sides of it, 'one run' when
    there is only one (a single run's rate moves by up to 40% on a shared
    machine: it decides nothing)."""
    if len(ratios) < 2:
        return "one run"
    if min(ratios) < goal <= max(ratios):
        return "unresolved"
    return "met" if min(ratios) >= goal else "not met"


def main(stem: str, runs: dict, facts: dict) -> None:
    kinds = {role: trajectory.read_json(Path(d) / "params.json")["engine"]
             for role, d in runs.items()}
    # roles: LABEL/NP/REPEAT (workflow/plans/bench.py)
    events = median_runs([{**measure_events(d, role.rsplit("/", 2)[0]),
                           "repeat": int(role.rsplit("/", 1)[1])}
                          for role, d in runs.items() if kinds[role] == "edmd"],
                         "events_per_second")
    rows = median_runs([{**measure(d, role.rsplit("/", 2)[0], facts["timed_from_t"]),
                         "repeat": int(role.rsplit("/", 1)[1])}
                        for role, d in runs.items()
                        if kinds[role] != "edmd"], "atom_steps_per_second")
    chute = {r["np"]: r["atom_steps_per_second"] for r in rows if r["scene"] == "chute"}
    units = speed_units(rows)
    for r in rows:
        r["over_chute_same_ranks"] = r["atom_steps_per_second"] / chute[r["np"]] \
            if r["np"] in chute else None
        # the goal: every scene on one rank at least the chute's per-atom-step
        # speed, the published chute scaled by this machine's lj (both
        # medians of their repeats); judged on every repeat
        if r["np"] == 1:
            ratios = [x / units["chute_lj_scaled"] for x in r["atom_steps_per_second_repeats"]]
            r["over_chute_lj_scaled"] = r["atom_steps_per_second"] / units["chute_lj_scaled"]
            r["over_chute_lj_scaled_range"] = [min(ratios), max(ratios)]
            if r["scene"] != "bench_lj":       # the calibration has no goal
                r["goal"] = goal_verdict(ratios)
        else:
            r["over_chute_lj_scaled"] = None
        pub = PUBLISHED.get(r["scene"])
        if pub and r["np"] == 1:
            r["over_published_1_rank"] = r["atom_steps_per_second"] / pub["atom_steps_per_second"]
    for r in events:
        # what the published logs' machine would do: this machine's rate
        # over its lj ratio
        r["events_per_second_lj_scaled"] = r["events_per_second"] / units["lj_over_published"]
    report(stem, rows, events, {**facts, "speed_units": units})


def report(stem: str, rows: list[dict], events: list[dict], facts: dict) -> None:
    print(f"medians of {repeats_shown(rows)} per configuration")
    print(f"{'configuration':52s} {'ranks':>5s} {'loop s':>8s} {'steps':>9s} "
          f"{'atom-steps/s':>13s} {'/ chute':>8s} {'/ chute*lj':>10s} {'range':>11s} "
          f"{'goal':>10s} {'neigh/atom':>10s}")
    for scene in dict.fromkeys(r["scene"] for r in rows):
        ranked = sorted((r for r in rows if r["scene"] == scene),
                        key=lambda r: -r["atom_steps_per_second"])
        for r in ranked:
            span = r.get("over_chute_lj_scaled_range")
            print(f"{r['configuration']:52s} {r['np']:5d} {r['loop_seconds']:8.1f} "
                  f"{r['steps']:9d} {r['atom_steps_per_second']:13.3g} "
                  f"{r['over_chute_same_ranks'] or float('nan'):8.2f} "
                  f"{r['over_chute_lj_scaled'] or float('nan'):10.2f} "
                  f"{f'{span[0]:.2f}-{span[1]:.2f}' if span else '':>11s} "
                  f"{r.get('goal', ''):>10s} "
                  f"{r['neighbours_per_atom'] or float('nan'):10.2f}")
        print(f"{scene}: fastest {ranked[0]['configuration']} on "
              f"{ranked[0]['np']} rank(s)")
    spans = speed_up_ranges(rows)
    for config, gain in speed_ups(rows).items():
        print(f"{config}: 2 ranks / 1 rank = {gain:.2f} "
              f"({spans[config][0]:.2f}-{spans[config][1]:.2f})")
    for r in rows:
        if "over_published_1_rank" in r:
            pub = PUBLISHED[r["scene"]]
            print(f"{r['scene']}: {r['atom_steps_per_second']:.3g} atom-steps/s on 1 rank, "
                  f"{r['over_published_1_rank']:.2f} of the published "
                  f"{pub['atom_steps_per_second']:.4g} ({pub['log']}); neighbours per atom "
                  f"{r['neighbours_per_atom']:.3g} (published {pub['neighbours_per_atom']:.3g})")
    for r in events:
        print(f"{r['configuration']}: {r['events_per_second']:.3g} events/s on 1 core "
              f"({r['events']} events in {r['loop_seconds']:.2f} s; "
              f"{r['events_per_second_lj_scaled']:.3g} scaled by lj; goal "
              f"{facts['edmd_goal_events_per_second']:.0e} dense)")
    plot(stem, rows, events, facts)


def speed_ups_by_repeat(rows: list[dict]) -> dict:
    """Per configuration, each repeat's 2-rank rate over the same repeat's
    1-rank rate, in repeat order (matched by repeat_numbers). The repeats take turns, and a repeat's
    two runs share their priority (workflow/scheduling.py: every run of
    repeat k before any of k + 1, and rank_pair_offset), so that they run
    one after the other unless a run of a higher priority became ready
    between them: a slow spell of the machine (one halved every rate of a
    round of this machine's bench) falls on both rather than on one."""
    rate = {(r["configuration"], r["np"]):
            dict(zip(r["repeat_numbers"], r["atom_steps_per_second_repeats"])) for r in rows}
    return {c: [rate[(c, 2)][k] / rate[(c, 1)][k] for k in sorted(rate[(c, 1)])
                if k in rate[(c, 2)]]
            for c, n in rate if n == 1 and (c, 2) in rate}


def speed_ups(rows: list[dict]) -> dict:
    """Atom-steps/s on 2 ranks over 1 per configuration: the median of its
    repeats' ratios (speed_ups_by_repeat; of an even count, the lower of
    the middle two)."""
    return {c: sorted(ratios)[(len(ratios) - 1) // 2]
            for c, ratios in speed_ups_by_repeat(rows).items()}


def speed_up_ranges(rows: list[dict]) -> dict:
    """The least and the greatest of a configuration's repeats' ratios."""
    return {c: [min(ratios), max(ratios)] for c, ratios in speed_ups_by_repeat(rows).items()}


def plot(stem: str, rows: list[dict], events: list[dict], facts: dict) -> None:
    """Left: one horizontal bar per configuration and rank count, grouped by
    scene in run order (2 ranks hatched), atom-steps/s with the published
    chute scaled by this machine's lj as the goal line. Right: the
    event-driven engine's events per second against its goal."""
    fig, (ax, ev) = plt.subplots(1, 2, figsize=(11, 0.9 + 0.27 * len(rows)),
                                 layout="constrained", width_ratios=(3, 1))
    scenes = list(dict.fromkeys(r["scene"] for r in rows))
    y, pos, scene = [], 0.0, rows[0]["scene"]
    for r in rows:
        if r["scene"] != scene:
            pos += 0.6  # the gap between the scenes
            scene = r["scene"]
        y.append(pos)
        pos += 1.0
    for yi, r in zip(y, rows):
        rate = r["atom_steps_per_second"]
        lo, hi = r["atom_steps_per_second_range"]
        ax.barh(yi, rate, height=0.8, color=f"C{scenes.index(r['scene'])}",
                hatch="//" if r["np"] > 1 else None, edgecolor="k", lw=0.5,
                xerr=[[rate - lo], [hi - rate]], error_kw={"lw": 0.8, "capsize": 2})
        ax.text(hi, yi, f" {rate:.2g}", ha="left", va="center", fontsize=7)
    bodies = {"chute": "spheres", "bench_lj": "atoms"}      # the rest: disks
    ax.set_yticks(y, [f"{r['label']}, {r['np']} rank{'s' if r['np'] > 1 else ''} "
                      f"({r['atoms']} {bodies.get(r['scene'], 'disks')})" for r in rows],
                  fontsize=7)
    ax.invert_yaxis()
    goal = facts["speed_units"]["chute_lj_scaled"]
    ax.axvline(goal, color="k", ls="--", lw=0.8,
               label="published chute x this machine's lj (the goal, 1 rank)")
    ax.set_xlabel(f"atom-steps per second (machine: {os.cpu_count()} cores)")
    ax.set_title(f"each bar the median of {repeats_shown(rows)}, its line their range",
                 fontsize=8)
    ax.margins(x=0.15)
    ax.legend(fontsize=7, loc="lower right")
    for i, r in enumerate(events):
        lo, hi = r["events_per_second_range"]
        ev.bar(i, r["events_per_second"], width=0.8, color=f"C{i}", edgecolor="k", lw=0.5,
               yerr=[[r["events_per_second"] - lo], [hi - r["events_per_second"]]],
               error_kw={"lw": 0.8, "capsize": 2})
        ev.text(i, r["events_per_second"], f"{r['events_per_second']:.2g}", ha="center",
                va="bottom", fontsize=7)
    ev.axhline(facts["edmd_goal_events_per_second"], color="k", ls="--", lw=0.8,
               label="goal (dense)")
    ev.set_xticks(range(len(events)), [r["label"].removeprefix("edmd ") for r in events],
                  rotation=30, ha="right", fontsize=7)
    ev.set_ylabel("events per second (edmd, 1 core)")
    ev.margins(y=0.25)
    ev.legend(fontsize=7, loc="upper left")
    by_repeat = speed_ups_by_repeat(rows)
    figio.save(fig, stem, {"cores": os.cpu_count(), **facts, "published": PUBLISHED,
                           "speed_up_1_to_2_ranks": speed_ups(rows),
                           "speed_up_1_to_2_ranks_range": speed_up_ranges(rows),
                           "speed_up_1_to_2_ranks_by_repeat": by_repeat,
                           "speed_up_1_to_2_ranks_goal": {
                               c: goal_verdict(r, facts["two_rank_goal"])
                               for c, r in by_repeat.items()
                               if c.split("/")[0] in facts["two_rank_goal_scenes"]},
                           "engines": figio.engines(rows + events), "runs": rows,
                           "event_driven": events})


def repeats_shown(rows: list[dict]) -> str:
    """'3 runs' (or '1 to 3 runs' where configurations differ)."""
    counts = sorted({r["repeats"] for r in rows})
    return f"{counts[0]} run{'s' if counts[-1] > 1 else ''}" if len(counts) == 1 \
        else f"{counts[0]} to {counts[-1]} runs"


if __name__ == "__main__":
    figio.cli(main, "bench")

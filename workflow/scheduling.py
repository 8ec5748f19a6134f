"""The order in which Snakemake starts the jobs that are ready: the longest
chain first.

Snakemake starts, of the jobs whose inputs exist, those of the highest
priority that fit the cores. Left without priorities it starts them in an
order that knows nothing of their length, and a long job started late runs
alone at the end while the other cores wait. Longest-first list scheduling
keeps that tail to about the length of the shortest jobs. A job's priority
is the seconds from its start to the end of the longest chain of runs
that wait for it: its own seconds, plus, for a bed, the longest chain of
the runs that start from it.

The seconds are those the last `make bench-tiers` measured for each job
(FIGURES/bench_tiers.json, `job_seconds_by_run` of each tier): a record of
this project's own runs, not of this machine, so only their order matters.
A run it does not hold (another variant, a new scene) gets the median of
its scene's recorded runs, a figure the seconds its script took there, and
anything else 0; runs that tie are then ordered by a tie-break below
0.01 s that keeps a configuration's 1- and 2-rank runs together
(rank_pair_offset). The chains are those of the recorded builds, not of the build at
hand: a bed is ranked by the longest discharge ever recorded from it, and
a chain ends at its last run (the figure scripts after it, seconds each,
are left out).
"""
from __future__ import annotations

import json
import statistics
import zlib
from functools import lru_cache
from pathlib import Path

from workflow import schema
from workflow.imports import REPO

RECORD = REPO / "figures" / "bench_tiers.json"


@lru_cache(maxsize=None)
def recorded(path: Path = RECORD) -> tuple[dict[str, float], dict[str, float]]:
    """The job seconds of every run ("SCENE/NAME") and figure script
    (figure name) the record holds, from the tiers whose build completed
    (a failed one timed only part of its runs); empty where it holds none
    or cannot be read (an order is a hint: a missing record is no error)."""
    runs, figs = {}, {}
    try:
        for tier in json.loads(path.read_text())["tiers"]:
            if tier.get("exit_status", 0) != 0:
                continue
            prof = tier.get("profile") or {}
            runs.update({str(k): float(v) for k, v in (prof.get("job_seconds_by_run") or {}).items()})
            figs.update({str(k): float(v) for k, v in (prof.get("figure_seconds") or {}).items()})
    except (OSError, ValueError, KeyError, TypeError, AttributeError):
        return {}, {}
    return runs, figs


def chain_seconds(runs: dict[str, float]) -> dict[str, float]:
    """Seconds from each recorded run's start to the end of the longest
    chain of recorded runs that start from it (its own seconds for a run
    nothing starts from). Names the schema no longer parses are left out
    of the chains (their own seconds are kept)."""
    below: dict[str, list[str]] = {}
    for key in runs:
        scene, _, name = key.partition("/")
        try:
            # names and values alone: the guards were walked when the run was made
            up = schema.parse(scene, name, guarded=False).upstream(guarded=False)
        except (schema.ParameterError, KeyError, ValueError):
            continue
        if up is not None:
            below.setdefault(f"{up.scene}/{up.name}", []).append(key)
    out: dict[str, float] = {}

    def chain(key: str) -> float:
        if key not in out:
            after = [chain(k) for k in below.get(key, [])]
            out[key] = runs.get(key, 0.0) + max(after, default=0.0)
        return out[key]

    for key in set(runs) | set(below):
        chain(key)
    return out


@lru_cache(maxsize=None)
def _chains(path: Path = RECORD) -> tuple[dict[str, float], dict[str, float]]:
    runs, _ = recorded(path)
    chains = chain_seconds(runs)
    by_scene: dict[str, list[float]] = {}
    for key in runs:
        by_scene.setdefault(key.partition("/")[0], []).append(chains[key])
    return chains, {s: statistics.median(v) for s, v in by_scene.items()}


# a later repeat of a timed run (make bench) waits for every earlier one,
# whatever its chain: the repeats take turns, so that a slow spell of the
# machine falls on several configurations, not on one configuration's
# every repeat (no chain is near this many seconds)
REPEAT_STEP = 1.0e6


def run_priority(scene: str, name: str, path: Path = RECORD) -> float:
    """The priority of the run SCENE/NAME: the seconds of its longest chain
    (recorded), else the median chain of its scene's recorded runs (a new
    bed waits for discharges like the recorded beds), else 0; REPEAT_STEP
    less for each earlier repeat of it; plus its rank_pair_offset."""
    chains, medians = _chains(path)
    seconds = round(chains.get(f"{scene}/{name}", medians.get(scene, 0.0)), 2)
    return round(seconds - REPEAT_STEP * (repeat_of(name) - 1)
                 + rank_pair_offset(scene, name), 5)


def rank_pair_offset(scene: str, name: str) -> float:
    """A tie-break below 0.01 s, the same for runs that differ in their
    ranks (np) or their repeat alone and, as a rule, another for any other: make bench's
    1- and 2-rank runs of a configuration, alike in their recorded seconds
    (none recorded: the scene's median), then run one after the other,
    where other configurations of that median went between them, so that
    their ratio (scripts/bench.py speed_ups_by_repeat) is of one spell of
    the machine. 0 for a name the schema does not parse."""
    try:
        fields = schema.parse_name(name)
    except schema.ParameterError:
        return 0.0
    fields.pop("np", None)
    fields.pop("repeat", None)      # the repeats are kept apart by REPEAT_STEP
    key = repr((scene, sorted(fields.items())))
    return (zlib.crc32(key.encode()) % 1000) * 1e-5


def repeat_of(name: str) -> int:
    """Which repeat of a timed run the run NAME is (1: none given)."""
    try:
        return int(schema.parse_name(name).get("repeat", 1))
    except (schema.ParameterError, ValueError):
        return 1


def figure_priority(figure: str, path: Path = RECORD) -> float:
    """The priority of a figure's script: its recorded seconds, else 0."""
    return round(recorded(path)[1].get(figure, 0.0), 2)

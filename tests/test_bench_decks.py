"""The decks behind `make bench` (scripts/bench.py, workflow/plans/bench.py), checked for behaviour,
never for speed.

- decks/lammps/contact.in with lammps_pair = granular runs the frictionless
  contact on pair granular (and wall/gran granular): the same physics as
  the default gran/hooke, so the benchmark compares styles, not models.
- decks/chute.in, the system of LAMMPS's bench/in.chute: 32,000 spheres
  that all stay in the box, pulled down the chute (+x) by the tilted
  gravity; the benchmark times only its last run command.
- The repeats of a configuration are the same run in directories of their
  own, taking turns; the bench reports each configuration's median repeat
  and judges the goal on all of them.
"""
import math
import re

import numpy as np
import pytest

from analysis import collision, contact, cost, trajectory
from analysis.trajectory import DataError
from workflow import figures, schema
from scripts import bench

COPIES = 16


def restitutions(rundir, kind):
    record, traj = trajectory.load_run(rundir)
    model = contact.read_contact_model(rundir)
    hits = collision.measure(traj, kind, COPIES, model["dt"])
    return model, np.array([h.e for h in hits])


@pytest.mark.parametrize("kind", ["pair", "wall"])
def test_granular_gives_the_same_restitution(run_scene, kind):
    """Every one of the 16 contact phases gives the same e (to 0.1%) on
    pair granular as on gran/hooke, and the runs did use the two styles."""
    runs = {style: run_scene("collision", "lammps", kind=kind, v=5.0, vmax=15.0, copies=COPIES,
                            lammps_pair=style)
            for style in ("auto", "granular")}
    model, e_hooke = restitutions(runs["auto"], kind)
    _, e_granular = restitutions(runs["granular"], kind)
    assert np.all(np.abs(e_granular / e_hooke - 1) < 1e-3), (e_hooke, e_granular)
    assert abs(e_granular.mean() / model["e"] - 1) < 1e-3
    if kind == "pair":  # the neighbour list names the pair style it serves
        assert "pair gran/hooke," in (runs["auto"] / "screen.log").read_text()
        assert "pair granular," in (runs["granular"] / "screen.log").read_text()


def test_unknown_lammps_pair_is_refused(run_scene):
    with pytest.raises(schema.ParameterError, match="lammps_pair must be one of auto, granular"):
        run_scene("collision", "lammps", lammps_pair="hertz")


def test_chute_keeps_every_sphere(run_scene):
    """The deck's own start (a few steps): all 32,000 spheres, the flowing
    ones accelerated down the chute at g sin(26 deg) before their first
    contacts with the rough bottom (its layer frozen); then the chute from
    that state keeps them all, and the benchmark times its last run alone."""
    settle, steps = 5, 10
    start = run_scene("chute_start", "lammps", steps=steps, settle_steps=settle, v0=0.1)
    result = trajectory.read_printed(start, "CHUTE RESULT")
    assert result["atoms"] == 32000
    assert result["flowing"] == 32000 - 40 * 20
    t = (settle + steps) * 1e-4
    assert result["vx_flow"] == pytest.approx(math.sin(math.radians(26)) * t, rel=0.01)
    rundir = run_scene("chute", "lammps", steps=steps, settle_steps=settle,
                       bed={"steps": steps, "settle_steps": settle, "v0": 0.1})
    again = trajectory.read_printed(rundir, "CHUTE RESULT")
    assert again["atoms"] == 32000 and again["flowing"] == result["flowing"]
    assert [a for _, _, a in cost.loop_lines(rundir)] == [32000, 32000]
    row = bench.measure(rundir, "chute", {})
    assert (row["steps"], row["atoms"], row["np"]) == (steps, 32000, 1)
    assert row["neighbours_per_atom"] > 0
    # the timing table's sections (Other has no min or max column) add up
    # to the timed run's loop seconds, to the table's rounding
    assert sum(row["timing_breakdown_seconds"].values()) == pytest.approx(
        row["loop_seconds"], rel=0.02, abs=2e-3)


def test_chute_refuses_liggghts(run_scene, raw_engine):
    with pytest.raises(schema.ParameterError, match="runs on lammps only"):
        run_scene("chute", "liggghts", steps=1)
    status, out = raw_engine("chute.in", "liggghts", steps=1)
    assert status != 0 and "decks/chute.in is LAMMPS only" in out


@pytest.mark.parametrize("scene, engine, inputs, outputs", [
    ("hopper", "lammps", {"t_max": 0.02}, ("exits.dump", "traj.dump")),
    ("hopper", "liggghts", {"t_max": 0.02}, ("exits.dump", "traj.dump")),
    # LAMMPS runs a vibrated bed in parts of band_every steps (its walls' band)
    ("vibrate", "lammps", {"A_D": 0.1, "omega": 3000, "kT_start": 1.4, "t_run": 0.01},
     ("vibrate.txt", "traj.dump")),
], ids=["hopper-lammps", "hopper-liggghts", "vibrate-lammps"])
def test_short_runs_print_their_timing_only_when_asked(shared_scene, scene, engine, inputs,
                                                        outputs):
    """loop_timing 1 ends every short run (the hopper's exit loop, the parts
    of a vibrated bed's run) with the engine's timing table, which the
    benchmark sums; 0 prints none. The run is the same either way: the same
    disks leave at the same steps, the same frames are written."""
    runs = {flag: shared_scene(scene, engine, loop_timing=flag, **inputs) for flag in (0, 1)}
    logs = {flag: (r / "screen.log").read_text(errors="replace") for flag, r in runs.items()}
    chunks = {flag: len(re.findall(r"Loop time of \S+ on \d+ procs for [1-9]\d* steps", text))
              for flag, text in logs.items()}
    assert chunks[0] == chunks[1] > 5
    assert bench.breakdown(runs[0]) is None
    profile = bench.breakdown(runs[1])
    table_rows = len(re.findall(r"^Pair\s*[|t]", logs[1], flags=re.M))
    assert table_rows == chunks[1] and profile["Pair"] > 0
    for name in outputs:
        assert (runs[0] / name).read_bytes() == (runs[1] / name).read_bytes()


@pytest.mark.parametrize("angle", [30.0, 60.0])
def test_the_classic_history_pair_holds_coulomb_friction(run_scene, angle):
    """lammps_pair history (gran/hooke/history between disks) gives every
    oblique frictional collision the restitution of the default pair
    granular (linear_history) to 1e-6, and its tangential outcome to within
    the peak overlap over D: the two styles take the relative velocity at
    slightly different points of the overlap (measured: 0.19% at 30 degrees,
    where the disks stick, with overlaps of 0.23% of D; 3e-5 at 60, where
    they slide), a difference of the soft contact's own size."""
    hits, overlap = {}, 0.0
    for style in ("auto", "history"):
        rundir = run_scene("collision", "lammps", kind="pair", v=5.0, vmax=15.0, copies=COPIES,
                           impact_angle=angle, mu=0.5, lammps_pair=style)
        record, traj = trajectory.load_run(rundir)
        model = contact.read_contact_model(rundir)
        hits[style] = collision.measure(traj, "pair", COPIES, model["dt"])
        overlap = max([overlap] + [h.peak_overlap / model["D"] for h in hits[style]])
        # the neighbour list names the pair style the run used
        assert f"pair {'gran/hooke/history' if style == 'history' else 'granular'}, perpetual" \
            in (rundir / "screen.log").read_text()
    for name, tol in (("e", 1e-6), ("tangential_ratio", overlap)):
        a = np.array([getattr(h, name) for h in hits["auto"]])
        b = np.array([getattr(h, name) for h in hits["history"]])
        assert np.all(np.isfinite(a)) and np.all(np.abs(b / a - 1) < tol), (name, a, b)


@pytest.mark.parametrize("inputs", [{}, {"mu": 0.5, "mu_wall": 0.5, "mu_roll": 0.1}])
def test_the_history_pair_refuses_a_model_it_does_not_hold(inputs):
    """Without friction, or with rolling resistance, lammps_pair history is
    refused before any engine starts, naming the input."""
    with pytest.raises(schema.ParameterError, match="lammps_pair history"):
        schema.Run.make("hopper", {**inputs, "lammps_pair": "history"})


def test_repeats_are_the_same_run_in_directories_of_their_own():
    """REPEATS=2: every configuration twice; a repeat has a directory of
    its own, the same engine inputs and the same bed, and repeat reaches no
    engine (the order they run in: tests/test_scheduling.py)."""
    fig = figures.figure("bench")
    pairs = figures.manifest(fig, {"repeats": "2"})
    roles = [role for role, _ in pairs]
    half = len(roles) // 2
    assert [r.rsplit("/", 1)[1] for r in roles] == ["1"] * half + ["2"] * half
    first, second = dict(pairs[:half]), dict(pairs[half:])
    for role, run in first.items():
        again = second[role[:-1] + "2"]
        assert again.path("runs") != run.path("runs")
        assert again.variables() == run.variables() and "repeat" not in again.variables()
        assert again.engine == run.engine and again.np == run.np
        up, up_again = run.upstream(), again.upstream()
        assert (up is None and up_again is None) or up.path("runs") == up_again.path("runs")


def test_median_repeat_and_the_goals_verdict():
    rows = [{"configuration": "c", "np": 1, "run": name, "rate": rate}
            for name, rate in (("a", 3.0), ("b", 1.0), ("c", 2.0), ("d", 4.0))]
    (row,) = bench.median_runs(rows, "rate")
    assert row["run"] == "c" and row["repeats"] == 4           # the lower middle of 4
    assert row["rate_range"] == [1.0, 4.0] and row["rate_repeats"] == [3.0, 1.0, 2.0, 4.0]
    assert bench.goal_verdict([1.0, 1.2, 1.1]) == "met"
    assert bench.goal_verdict([0.5, 0.99]) == "not met"
    assert bench.goal_verdict([0.9, 1.1]) == "unresolved"
    assert bench.goal_verdict([1.5]) == "one run"               # it decides nothing


def _table(pair_min, pair_avg, pair_max):
    return (f"Loop time of 1.0 on 2 procs for 100 steps with 10 atoms\n\n"
            "MPI task timing breakdown:\n"
            "Section |  min time  |  avg time  |  max time  |%varavg| %total\n"
            "---------------------------------------------------------------\n"
            f"Pair    | {pair_min} | {pair_avg} | {pair_max} |  1.0 | 50.00\n"
            "Comm    | 0.1 | 0.3 | 0.5 |  1.0 | 30.00\n"
            "Other   |            | 0.1        |            |       | 10.00\n\n"
            # a table of another kind, which is not the ranks'
            "Thread timing breakdown (MPI rank 0):\n"
            "Section |  min time  |  avg time  |  max time  |%varavg| %total\n"
            "Pair    | 9.0 | 9.0 | 99.0 |  1.0 | 50.00\n\n")


def test_slowest_rank_over_the_mean(tmp_path):
    """Summed over the run commands: Pair's max column (1.5 + 2.5) over its
    avg column (1 + 2), 4/3; Comm's 1.0 over 0.6; none on one rank."""
    (tmp_path / "screen.log").write_text(_table(0.5, 1.0, 1.5) + _table(1.5, 2.0, 2.5))
    spread = bench.slowest_rank(tmp_path)
    assert spread["Pair"] == pytest.approx(4.0 / 3.0) and spread["Comm"] == pytest.approx(5 / 3)
    assert bench.slowest_rank(tmp_path, first=-1)["Pair"] == pytest.approx(2.5 / 2.0)
    assert bench.breakdown(tmp_path, first=1)["Pair"] == pytest.approx(2.0)
    (tmp_path / "screen.log").write_text(_table(1.0, 1.0, 1.0).replace("2 procs", "1 procs"))
    assert bench.slowest_rank(tmp_path) is None


def test_the_silo_is_timed_from_its_flowing_part(tmp_path):
    """A scene of timed_from_t is timed from the run command that starts
    at that time of its t_run: four run commands of 100 steps over
    t_run = 0.4, timed from 0.2, leave the last two (their rate and their
    tables); a scene not listed keeps every run command."""
    loops = [(4.0, 100), (4.0, 100), (1.0, 100), (1.0, 100)]
    (tmp_path / "screen.log").write_text("".join(
        _table(s / 2, s / 2, s / 2).replace("Loop time of 1.0", f"Loop time of {s}")
        .replace("100 steps", f"{n} steps").replace("2 procs", "1 procs") for s, n in loops))
    steps = [n for _, n in loops]
    assert bench.timed_from("silo", "0.4", False, steps, {"silo": 0.2}) == 2
    assert bench.timed_from("hopper", "0.4", False, steps, {"silo": 0.2}) == 0
    assert bench.timed_from("chute", None, False, steps, {}) == -1
    assert bench.breakdown(tmp_path, first=2)["Pair"] == pytest.approx(1.0)
    # a resumed run's output starts at its checkpoint: its steps are not
    # those of its t_run, and it is refused rather than timed from elsewhere
    with pytest.raises(DataError, match="resumed from a checkpoint"):
        bench.timed_from("silo", "0.4", True, steps, {"silo": 0.2})


def test_speed_ups_pair_each_repeat_with_its_own_one_rank_run():
    """A slow round halves both runs of its repeat: its ratio stays, where
    the slowest 2-rank run over the fastest 1-rank one would not."""
    rows = [{"configuration": "silo", "np": 1, "atom_steps_per_second_repeats": [2.0, 1.0, 2.2],
             "repeat_numbers": [1, 2, 3]},
            {"configuration": "silo", "np": 2, "atom_steps_per_second_repeats": [3.6, 1.8, 4.4],
             "repeat_numbers": [1, 2, 3]},
            {"configuration": "hopper", "np": 1, "atom_steps_per_second_repeats": [1.0],
             "repeat_numbers": [1]}]
    assert bench.speed_ups_by_repeat(rows) == {"silo": pytest.approx([1.8, 1.8, 2.0])}
    assert bench.speed_ups(rows) == {"silo": pytest.approx(1.8)}
    assert bench.speed_up_ranges(rows) == {"silo": pytest.approx([1.8, 2.0])}
    # keyed by repeat where the rows name them: the same pairs in another order
    rows[1] = {**rows[1], "atom_steps_per_second_repeats": [4.4, 3.6, 1.8],
               "repeat_numbers": [3, 1, 2]}
    assert bench.speed_ups_by_repeat(rows) == {"silo": pytest.approx([1.8, 1.8, 2.0])}

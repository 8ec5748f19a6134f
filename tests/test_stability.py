"""The contact model's guards against where the method really breaks
(scripts/stability_map.py maps it): every point the map's classifier calls
unstable is refused by the guards before its first step; a point just inside
the guards settles cleanly; the soft-spring switch lets a sweep past the
two too-soft-spring guards, and only those.

The unstable points are chosen from theory, not from a measured map: a time
step past the Verlet limit of one contact (dt/tc > 2/pi), and a spring so
soft that the static weight of the column alone would push the bottom disks
more than D/2 into each other. Each is first run with the guards off, for as
long as the map's runs (the bed falls and takes its load), and classified
as the map does; then with the guards on.
"""
import math

import numpy as np
import pytest

from analysis import contact, settling, sweep, trajectory
from conftest import ENGINES, runner

T_MAP = 0.3    # the map's settling runs
T_INSIDE = 0.2
SIDE, D, G, L, KT = 30, 0.03, 40.0, 1.0, 1.0
VMAX = math.sqrt(2 * G * L) + 3 * math.sqrt(KT)   # decks/settle.in's vmax_scene
LOAD_LAYERS = math.ceil(SIDE * SIDE * D / L)       # decks/settle.in's layers_scene
TOL = sweep.DEFAULT_OVERLAP_TOL
KN_GUARD = sweep.derived_kn(VMAX, TOL, D, load_layers=LOAD_LAYERS, g=G)
# the column's weight alone overlaps the bottom contact by D: twice D/2
KN_CRUSHED = LOAD_LAYERS * G / D
PAST_VERLET = 1.5   # steps per contact: dt/tc = 0.67 > 2/pi

UNSTABLE = {
    "dt past Verlet": {"kn": KN_GUARD, "steps_per_contact": PAST_VERLET},
    "spring crushed by the load": {"kn": KN_CRUSHED,
                                   "steps_per_contact": sweep.DEFAULT_STEPS_PER_CONTACT},
    "both": {"kn": KN_CRUSHED, "steps_per_contact": PAST_VERLET},
}
GUARDS_OFF = {"allow_unstable_dt": 1, "allow_soft_spring": 1}


def classify(rundir, failure):
    """The stability map's verdict on a run (energy accuracy not asked)."""
    t = energy = np.array([])
    dd = dw = None
    if (rundir / "energy.txt").exists():
        try:
            en = settling.read_columns(rundir / "energy.txt", 3)
            t, energy = en[:, 0], en[:, 1] + G * en[:, 2]
        except trajectory.TrajectoryError:
            pass
    if (rundir / "overlap.txt").exists():
        try:
            ov = settling.read_columns(rundir / "overlap.txt", 3)
            dd, dw = float(np.nanmax(ov[:, 1])), float(np.nanmax(ov[:, 2]))
        except trajectory.TrajectoryError:
            pass
    return sweep.classify(failure, t, energy, dd, dw, D, TOL, 0.0, 1.0)


def test_chosen_points_are_outside_the_guards():
    """Theory check of the choice: the Verlet limit is beyond the time-step
    guard, and the crushed spring is far below both spring guards."""
    assert 1 / PAST_VERLET > sweep.VERLET_LIMIT > sweep.MAX_DT_OVER_TC
    assert sweep.load_overlap_over_tol(KN_CRUSHED, LOAD_LAYERS, G, TOL, D) > sweep.PASS_THROUGH / TOL
    assert sweep.impact_overlap_over_tol(KN_CRUSHED, VMAX, TOL, D) > 1


@pytest.mark.parametrize("point", list(UNSTABLE), ids=list(UNSTABLE))
def test_guards_refuse_what_is_unstable(run_deck, tmp_path, point):
    knobs = UNSTABLE[point]
    # guards off: the map's run, classified as the map does
    failure = None
    try:
        run_deck("settle.in", "lammps", name="off", t_max=T_MAP, overlap_every=1,
                 **knobs, **GUARDS_OFF)
    except runner.RunError as err:
        failure = str(err)
    cls, why = classify(tmp_path / "off", failure)
    assert cls == sweep.UNSTABLE, why
    # guards on, on both engines: refused before the first step
    for engine in ENGINES:
        name = f"on-{engine}"
        with pytest.raises(runner.RunError) as err:
            run_deck("settle.in", engine, name=name, t_max=T_MAP, **knobs)
        assert "GUARD FAILED" in str(err.value)
        assert not (tmp_path / name / "traj.dump").exists()
        assert not (tmp_path / name / "done.json").exists()
        assert "Loop time" not in (tmp_path / name / "screen.log").read_text()


@pytest.mark.parametrize("engine", ENGINES)
def test_just_inside_the_guards_settles_cleanly(run_deck, engine):
    """dt/tc at the guard's limit and the spring derived for the tolerance
    (impact overlap at vmax = overlap_tol D): a short settle keeps every disk
    and every overlap within the tolerance, and never gains energy."""
    spc = 1 / sweep.MAX_DT_OVER_TC
    rundir = run_deck("settle.in", engine, t_max=T_INSIDE, steps_per_contact=spc,
                      overlap_every=2)
    model = contact.read_contact_model(rundir)
    assert model["max_dt_over_tc"] == pytest.approx(model["dt_over_tc"])
    at_tol = sweep.impact_overlap_over_tol(model["kn"], model["vmax"], model["overlap_tol"], D)
    assert at_tol == pytest.approx(1.0, rel=1e-6)
    _, traj = trajectory.load_run(rundir)   # every frame holds every disk
    assert traj.n_atoms == SIDE * SIDE
    assert trajectory.read_printed(rundir, "SETTLE RESULT")["t"] >= T_INSIDE
    overlap = settling.read_columns(rundir / "overlap.txt", 3)
    assert np.nanmax(overlap[:, 1:]) <= model["overlap_tol"] * model["D"]
    cls, why = classify(rundir, None)
    assert cls != sweep.UNSTABLE, why
    assert "overlap" not in " ".join(why), why


SOFT = {  # (variables, what the guard's message says)
    "impact": ({"kn": 1.0e5}, "too soft for vmax"),
    "load": ({"kn": 2.0e6, "vmax": 0.1, "v": 0.1, "g": 40, "load_layers": 30},
             "too soft for the load"),
}


@pytest.mark.parametrize("guard", list(SOFT), ids=list(SOFT))
@pytest.mark.parametrize("engine", ENGINES)
def test_soft_spring_switch(run_deck, tmp_path, engine, guard):
    variables, message = SOFT[guard]
    with pytest.raises(runner.RunError) as err:   # default: off
        run_deck("collision.in", engine, name="off", **variables)
    assert "GUARD FAILED" in str(err.value) and message in str(err.value)
    assert not (tmp_path / "off" / "traj.dump").exists()
    rundir = run_deck("collision.in", engine, name="on", allow_soft_spring=1, **variables)
    assert (rundir / "done.json").exists()
    assert contact.read_contact_model(rundir)["kn"] == pytest.approx(variables["kn"])


@pytest.mark.parametrize("engine", ENGINES)
def test_soft_spring_switch_leaves_the_time_step_guard(run_deck, engine):
    with pytest.raises(runner.RunError, match="time step too large"):
        run_deck("collision.in", engine, name="dt", kn=1.0e5, allow_soft_spring=1,
                 steps_per_contact=5)

"""The contact model's guards against where the method really breaks
(the stability_map figure maps it): every point the map's classifier calls
unstable is refused by the guards before any engine starts; a point just inside
the guards settles cleanly; the soft-spring switch lets a sweep past the
two too-soft-spring guards, and only those.

The unstable points are chosen from theory, not from a measured map: a time
step past the Verlet limit of one contact (dt/tc > 2/pi), and a spring so
soft that the static weight of the column alone would push the bottom disks
more than D/2 into each other. Each is first run with the guards off, for as
long as the map's runs (the bed falls and takes its load), and classified
as the map does; then with the guards on.
"""
import numpy as np
import pytest

from analysis import contact, settling, stability, sweep, trajectory
from conftest import ENGINES, make_run
from workflow import decks, schema
from workflow import run as runner

T_MAP = 0.3    # the map's settling runs
T_INSIDE = 0.2
MAX_DT_OVER_TC = decks.constant(schema.scene("settle").deck_path, "max_dt_over_tc")
DEFAULT_SPC = float(schema.specs("collision")["steps_per_contact"].default)
PAST_VERLET = 1.5      # steps per contact: dt/tc = 0.67 > 2/pi
# a spring 2e-5 times the derived one: the column's weight alone pushes the
# bottom disks more than D/2 into each other (checked below from what the
# deck derives, not assumed)
CRUSHED = 2.0e-5

UNSTABLE = {
    "dt past Verlet": {"steps_per_contact": PAST_VERLET},
    "spring crushed by the load": {"kn_scale": CRUSHED},
    "both": {"kn_scale": CRUSHED, "steps_per_contact": PAST_VERLET},
}
GUARDS_OFF = {"allow_unstable_dt": 1, "allow_soft_spring": 1}


def classify(rundir, failure):
    """The stability map's verdict on a run (energy accuracy not asked)."""
    t = energy = np.array([])
    dd = dw = None
    model = trajectory.read_printed(rundir, "CONTACT MODEL")
    if (rundir / "energy.txt").exists():
        try:
            en = settling.read_columns(rundir / "energy.txt", 3)
            t, energy = en[:, 0], en[:, 1] + model["g"] * en[:, 2]
        except trajectory.DataError:
            pass
    if (rundir / "overlap.txt").exists():
        try:
            ov = settling.read_columns(rundir / "overlap.txt", 3)
            dd, dw = float(np.nanmax(ov[:, 1])), float(np.nanmax(ov[:, 2]))
        except trajectory.DataError:
            pass
    return sweep.classify(failure, t, energy, dd, dw, model["D"], model["overlap_tol"],
                          0.0, 1.0)


@pytest.mark.parametrize("point", list(UNSTABLE), ids=list(UNSTABLE))
def test_guards_refuse_what_is_unstable(run_scene, tmp_path, point):
    knobs = UNSTABLE[point]
    # guards off: the map's run, classified as the map does
    rundir = run_scene("settle", "lammps", t_max=T_MAP, overlap_every=1,
                       record_failure=1, **knobs, **GUARDS_OFF)
    failure = trajectory.read_json(rundir / "done.json").get("failed")
    spring = trajectory.read_printed(rundir, "CONTACT SPRING")
    # the point lies where theory says it breaks: past the Verlet limit of
    # one contact, or a static overlap beyond D/2 (what the deck derived)
    assert (spring["dt_over_tc"] > sweep.VERLET_LIMIT
            or spring["load_over_tol"] * spring["overlap_tol"] > sweep.PASS_THROUGH)
    cls, why = classify(rundir, failure)
    assert cls == sweep.UNSTABLE, why
    # guards on, on both engines: refused before any engine starts, by the
    # schema (a build) and by the runner (a sweep recording its failures)
    for engine in ENGINES:
        with pytest.raises(schema.ParameterError, match="settle.in refuses these inputs"):
            make_run("settle", engine, t_max=T_MAP, **knobs)
        on = run_scene("settle", engine, t_max=T_MAP, record_failure=1, **knobs)
        record = trajectory.read_json(on / "done.json")
        assert record["refused"] and "refused its input" in record["failed"]
        assert not (on / "traj.dump").exists() and not (on / "screen.log").exists()


@pytest.mark.parametrize("engine", ENGINES)
def test_just_inside_the_guards_settles_cleanly(run_scene, engine):
    """dt/tc at the guard's limit and the spring derived for the tolerance
    (impact overlap at vmax = overlap_tol D): a short settle keeps every disk
    and every overlap within the tolerance, and never gains energy."""
    spc = 1 / MAX_DT_OVER_TC
    rundir = run_scene("settle", engine, t_max=T_INSIDE, steps_per_contact=spc,
                       overlap_every=2)
    model = contact.read_contact_model(rundir)
    assert model["max_dt_over_tc"] == pytest.approx(model["dt_over_tc"])
    side = trajectory.read_printed(rundir, "SETTLE PARAMETERS")["side"]
    _, traj = trajectory.load_run(rundir)   # every frame holds every disk
    assert traj.n_atoms == side * side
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
def test_soft_spring_switch(run_scene, tmp_path, engine, guard):
    variables, message = SOFT[guard]
    with pytest.raises(schema.ParameterError) as err:   # default: off
        run_scene("collision", engine, **variables)
    assert "refuses these inputs" in str(err.value) and message in str(err.value)
    assert not any((tmp_path / "runs" / "collision").glob("*/traj.dump"))
    # a spring allowed too soft still meets the overlap monitor: the run
    # fails on the breach unless it is recorded (a second, explicit switch)
    if guard == "impact":
        with pytest.raises(runner.RunError, match="overlap breach"):
            run_scene("collision", engine, allow_soft_spring=1, **variables)
        variables = {**variables, "allow_overlap_breach": 1}
    rundir = run_scene("collision", engine, allow_soft_spring=1, **variables)
    peak = trajectory.read_json(rundir / "done.json")["peak_overlap"]
    assert peak["breach"] == (guard == "impact") and peak["breach_allowed"] == (guard == "impact")
    assert contact.read_contact_model(rundir)["kn"] == pytest.approx(variables["kn"])


@pytest.mark.parametrize("engine", ENGINES)
def test_soft_spring_switch_leaves_the_time_step_guard(run_scene, engine):
    with pytest.raises(schema.ParameterError, match="time step too large"):
        run_scene("collision", engine, kn=1.0e5, allow_soft_spring=1,
                 steps_per_contact=5)


def test_the_stability_maps_noise_is_one_run_against_the_reference_mean():
    """Three reference runs dissipating 1.0, 1.1 and 0.9 (sigma 0.1 of the
    mean): one run scatters about their mean by sigma sqrt(1 + 1/3); the
    bound is NOISE_BOUND times that. Other settings are not references."""
    pts = [{"kn_scale": 1.0, "steps_per_contact": 20, "dissipated": d} for d in (1.0, 1.1, 0.9)]
    pts.append({"kn_scale": 0.1, "steps_per_contact": 20, "dissipated": 5.0})
    refs, mean, sigma, bound = stability.reference_noise(pts, (1.0, 20))
    assert len(refs) == 3 and mean == pytest.approx(1.0)
    assert sigma == pytest.approx(0.1)
    assert bound == pytest.approx(sweep.NOISE_BOUND * 0.1 * np.sqrt(4 / 3))
    with pytest.raises(ValueError, match="reference"):
        stability.reference_noise(pts, (3.0, 20))

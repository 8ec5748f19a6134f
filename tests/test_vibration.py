"""The vibrated floor (groundwork of the vibration scene): both engines move
it as y_w = A (1 - cos omega t) and impart its velocity to a contact."""
import numpy as np
import pytest

from analysis import trajectory
from conftest import ENGINES


@pytest.mark.parametrize("engine", ENGINES)
def test_rising_floor_imparts_its_velocity(run_deck, engine):
    """A disk at rest, struck by the floor at its top speed A omega, leaves
    at (1 + e) A omega, within the 0.5% of a single soft collision
    (tests/test_contact.py)."""
    rundir = run_deck("floor_kick.in", engine, A_D=0.5, omega=200.0)
    _, traj = trajectory.load_run(rundir)
    kick = trajectory.read_printed(rundir, "FLOOR KICK")
    model = trajectory.read_printed(rundir, "CONTACT MODEL")
    assert kick["v_top"] == pytest.approx(0.5 * 0.03 * 200.0)
    v = traj.vel[-1, 0]
    assert v[0] == pytest.approx(0.0, abs=1e-9)
    assert v[1] == pytest.approx((1 + model["e"]) * kick["v_top"], rel=5e-3)


@pytest.fixture(scope="module")
def vibrated(shared_run, settled_bed):
    """vibrated(engine, A_D, omega) -> (summary, trajectory), run once."""
    from analysis import vibration
    cache = {}

    def _run(engine, A_D, omega=50.0, t_run=0.6):
        key = (engine, A_D, omega, t_run)
        if key not in cache:
            bed = settled_bed(engine)
            rundir = shared_run("vibrate.in", engine, requires=[bed],
                                bed=bed / "bed.data", A_D=A_D, omega=omega,
                                t_run=t_run)
            _, traj = trajectory.load_run(rundir)
            model = trajectory.read_printed(rundir, "CONTACT MODEL")
            scene = trajectory.read_printed(rundir, "VIBRATE PARAMETERS")
            cache[key] = (vibration.summary(traj, model, scene, 0.5 * t_run), traj, scene)
        return cache[key]
    return _run


def test_below_gamma_one_the_bed_rides_the_floor(vibrated):
    """Gamma = A omega^2 / g = 0.5 (omega = 50, the paper's): no expansion
    beyond 1%, and the centre of mass keeps its height above the floor."""
    s, traj, scene = vibrated("lammps", 0.27)
    assert s["Gamma"] == pytest.approx(0.506, rel=0.01)
    assert abs(s["expansion"]) < 0.01
    assert abs(s["com_expansion"]) < 0.005


def test_above_gamma_one_the_bed_expands(vibrated):
    """Gamma = 3: the bed fluidizes and expands (measured 15%; the paper
    reports about 15% for its runs); no disk leaves the box."""
    s, traj, scene = vibrated("lammps", 1.6)
    assert s["Gamma"] == pytest.approx(3.0, rel=0.01)
    assert s["expansion"] > 0.05
    assert s["com_expansion"] > 0.05
    x, y = traj.pos[:, :, 0], traj.pos[:, :, 1]
    assert x.min() > 0 and x.max() < scene["L"]
    assert y.max() < scene["L"] and np.all(y.min(axis=1) > s["floor_y"])


def test_engines_agree_on_the_expansion(vibrated):
    """Gamma = 3 on both engines: expansions within 3 points (measured 1)."""
    lmp = vibrated("lammps", 1.6)[0]["expansion"]
    lig = vibrated("liggghts", 1.6)[0]["expansion"]
    assert abs(lmp - lig) < 0.03, (lmp, lig)

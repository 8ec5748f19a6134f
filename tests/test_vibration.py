"""The vibrated floor (groundwork of the vibration scene): both engines move
it as y_w = A (1 - cos omega t) and impart its velocity to a contact."""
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

"""Rolling resistance (mu_roll, decks/common/contact_model.in), opt-in, on
both engines: LAMMPS pair granular `rolling sds` with k_roll = kt and no
rolling damping, LIGGGHTS `rolling_friction epsd2`, which is that model
(a rolling spring kt R*^2 capped at mu_roll R* Fn)."""
import numpy as np
import pytest

from analysis import hopper, settling, surface, trajectory
from conftest import ENGINES, SETTLED_D

MU, MU_ROLL, G, V0 = 0.5, 0.05, 40.0, 1.0


@pytest.mark.parametrize("engine", ENGINES)
def test_a_rolling_disk_slows_as_the_model_says(run_scene, engine):
    """Rolling without slipping on the floor, the disk feels the rolling
    torque mu_roll R m g and slows at mu_roll g / (1 + I/(m R^2)) = 2/3
    mu_roll g (I = m R^2/2), within 2%, and keeps rolling (omega R = -v)."""
    rundir = run_scene("slide", engine, kind="roll", v0=V0, mu_wall=MU, mu_roll=MU_ROLL, g=G)
    t, vx, w, y = settling.read_columns(rundir / "slide.txt", 4).T
    steady = t > 0.01
    decel = -np.polyfit(t[steady], vx[steady], 1)[0]
    assert decel == pytest.approx(2.0 / 3.0 * MU_ROLL * G, rel=0.02)
    R = 0.5 * float(trajectory.read_printed(rundir, "CONTACT MODEL")["D"])
    assert np.allclose(w[steady] * R, -vx[steady], rtol=1e-3)


@pytest.mark.parametrize("engine", ENGINES)
def test_without_rolling_resistance_the_disk_keeps_rolling(run_scene, engine):
    rundir = run_scene("slide", engine, kind="roll", v0=V0, mu_wall=MU, g=G)
    t, vx, w, y = settling.read_columns(rundir / "slide.txt", 4).T
    assert vx[-1] == pytest.approx(V0, rel=1e-3)


def pile_angle(rundir) -> tuple[float, int]:
    """(mean flank angle of the residual piles [deg], disks left) of a
    drained run's last frame."""
    run = hopper.load(rundir)
    D, L = run.model["D"], run.scene["L"]
    play = run.traj.types[-1] == 1
    x, h = surface.free_surface(run.traj.pos[-1][play], D, L, 0.9 * L)
    dip = surface.find_dip(x, h, margin=2 * D)
    flanks = [a for a in (dip.left, dip.right) if np.isfinite(a)]
    return (float(np.mean(flanks)) if flanks else 0.0), int(play.sum())


@pytest.mark.parametrize("engine", ENGINES)
def test_a_resting_pile_keeps_a_slope_that_grows_with_mu_roll(shared_scene, engine):
    """A disordered bed (400 polydisperse disks) drained through a 10 D hole
    with sliding friction: without rolling resistance the piles roll away
    (measured: 12-14 of 400 disks left, slopes of 0.5-3 degrees); with it
    they stop and keep a slope, steeper for the larger mu_roll (measured:
    17-18 degrees at mu_roll 0.05, 29-30 at 0.2, on both engines)."""
    angles = {mu_roll: pile_angle(pile(shared_scene, engine, mu_roll))
              for mu_roll in PILE_MU_ROLL}
    assert angles[0.0][0] < 10.0, angles
    assert angles[0.05][0] > angles[0.0][0] + 5.0, angles
    assert angles[0.2][0] > angles[0.05][0] + 5.0, angles
    assert angles[0.2][1] > 3 * angles[0.0][1], angles


def test_engines_agree_on_the_pile(shared_scene):
    """The two engines' piles at mu_roll = 0.2 (measured: 29.6 and 29.0
    degrees) within 5 degrees."""
    a, b = (pile_angle(pile(shared_scene, e, 0.2))[0] for e in ENGINES)
    assert abs(a - b) < 5.0, (a, b)


PILE_MU_ROLL = (0.0, 0.05, 0.2)


def pile(shared_scene, engine, mu_roll):
    return shared_scene("hopper", engine, bed={"side": 20}, dispersity=0.15,
                        D=SETTLED_D, a=10, mu=MU, mu_wall=MU, mu_roll=mu_roll, t_max=4,
                        t_quiet=0.1)

"""Rolling resistance (mu_roll, decks/common/contact_model.in), opt-in, on
both engines: LAMMPS pair granular `rolling sds` with k_roll = kt and no
rolling damping, LIGGGHTS `rolling_friction epsd2`, which is that model
(a rolling spring kt R*^2 capped at mu_roll R* Fn)."""
import numpy as np
import pytest

from analysis import hopper, settling, surface, trajectory
from analysis.results import unpaired_difference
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


# A single drain's pile scatters by several degrees from one draw to the
# next (the repose study's five beds at mu_roll 0.2: 25-37 degrees), more
# than the differences looked for here: each pile is drained from the one
# settled bed five times, its velocities jittered before the hole opens,
# and the tests compare means over the draws against the standard error of
# their difference.
PILE_MU_ROLL = (0.0, 0.05, 0.2)
PILE_JITTER, PILE_SEEDS = 0.5, (100003, 100019, 100043, 100057, 100069)


@pytest.mark.parametrize("engine", ENGINES)
def test_a_resting_pile_keeps_a_slope_that_grows_with_mu_roll(shared_scene, engine):
    """A disordered bed (400 polydisperse disks) drained through a 10 D hole
    with sliding friction: without rolling resistance the piles roll away
    (flank angle below 10 degrees on the mean); with it they stop and keep a
    slope, steeper for the larger mu_roll by more than twice the standard
    error of the difference, and hold more disks. Measured, means of the
    five draws +- their standard errors at mu_roll 0, 0.05, 0.2: LAMMPS
    1.6 +- 1.2, 18.8 +- 1.8, 28.0 +- 2.1 degrees, LIGGGHTS 1.2 +- 1.2,
    16.1 +- 1.9, 29.3 +- 0.7 (twice the standard error of the smallest
    step: 5.5 degrees); 10-16, 51-67, 91-105 disks left."""
    angle, left = {}, {}
    for mu_roll in PILE_MU_ROLL:
        draws = piles(shared_scene, engine, mu_roll)
        angle[mu_roll], left[mu_roll] = draws[:, 0], draws[:, 1]
    assert angle[0.0].mean() < 10.0, angle
    assert steeper(angle[0.05], angle[0.0]), angle
    assert steeper(angle[0.2], angle[0.05]), angle
    assert left[0.2].mean() > 3 * left[0.0].mean(), left


def test_engines_agree_on_the_pile(shared_scene):
    """The two engines' piles at mu_roll = 0.2 agree: their means over the
    draws differ by less than the 99% two-sided Student-t bound of the
    difference (Welch's degrees of freedom; measured: 28.0 +- 2.1 and
    29.3 +- 0.7 degrees, a bound of about 9)."""
    a, b = (piles(shared_scene, e, 0.2)[:, 0] for e in ENGINES)
    diff = unpaired_difference(a, b, level=0.99)
    assert diff["n"] == [len(PILE_SEEDS)] * 2 and not diff["resolved"], (a, b, diff)


def steeper(a: np.ndarray, b: np.ndarray) -> bool:
    """The mean of the draws a above that of b by more than twice the
    standard error of the difference."""
    diff = unpaired_difference(b, a)
    return bool(diff["difference"] > 2 * diff["sem"])


def piles(shared_scene, engine, mu_roll) -> np.ndarray:
    """(flank angle [deg], disks left) of each jittered drain."""
    return np.array([pile_angle(pile(shared_scene, engine, mu_roll, seed))
                     for seed in PILE_SEEDS], dtype=float)


def pile(shared_scene, engine, mu_roll, jitter_seed):
    return shared_scene("hopper", engine, bed={"side": 20}, dispersity=0.15,
                        D=SETTLED_D, a=10, mu=MU, mu_wall=MU, mu_roll=mu_roll, t_max=4,
                        t_quiet=0.1, jitter=PILE_JITTER, jitter_seed=jitter_seed)

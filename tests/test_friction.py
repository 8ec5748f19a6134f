"""The opt-in friction model: Coulomb sliding, rolling, a disk's inertia.

A disk thrown along the floor without spin decelerates at mu*g while the
friction torque spins it up; it rolls once v = omega R, at
v0 (m R^2/I) / (1 + m R^2/I) = 2/3 v0 for a disk (I = m R^2 / 2).
"""
import numpy as np
import pytest

from analysis import settling, trajectory
from conftest import ENGINES

MU, G, V0 = 0.5, 40.0, 1.0


def slide(run_scene, engine, kind):
    rundir = run_scene("slide", engine, kind=kind, v0=V0, mu_wall=MU, g=G)
    t, vx, w, y = settling.read_columns(rundir / "slide.txt", 4).T
    R = 0.5 * float(trajectory.read_printed(rundir, "CONTACT MODEL")["D"])
    return t, vx, w * R


@pytest.mark.parametrize("engine", ENGINES)
def test_sliding_disk_decelerates_at_mu_g_then_rolls(run_scene, engine):
    t, v, spin = slide(run_scene, engine, "slide")
    t_roll = V0 / (MU * G * 3)  # v0 - mu g t = 2 mu g t
    sliding = (t > 0.1 * t_roll) & (t < 0.9 * t_roll)
    slope = np.polyfit(t[sliding], v[sliding], 1)[0]
    assert slope == pytest.approx(-MU * G, rel=0.02)
    rolling = t > 1.5 * t_roll
    assert np.allclose(v[rolling], 2 / 3 * V0, rtol=0.02)
    assert np.allclose(-spin[rolling], v[rolling], rtol=0.03)


@pytest.mark.parametrize("engine", ENGINES)
def test_rolling_disk_keeps_rolling(run_scene, engine):
    t, v, spin = slide(run_scene, engine, "roll")
    assert np.allclose(v, V0, rtol=1e-3)
    assert np.allclose(-spin, V0, rtol=1e-3)


@pytest.mark.parametrize("engine", ENGINES)
def test_frictionless_floor_lets_it_slide(run_scene, engine):
    """e_t = e_t_wall = 1: nothing acts along the floor."""
    rundir = run_scene("slide", engine, kind="slide", v0=V0, mu_wall=0.0, e_t=1, e_t_wall=1,
                       g=G)
    t, v, w, y = settling.read_columns(rundir / "slide.txt", 4).T
    assert np.allclose(v, V0, rtol=1e-6) and np.allclose(w, 0.0, atol=1e-9)


@pytest.mark.parametrize("engine", ENGINES)
def test_the_papers_rule_damps_an_enduring_contact(run_scene, engine):
    """The soft form of the paper's rule is a tangential dashpot: over one
    collision of duration tc it leaves e_t of the tangential velocity, and
    in a contact that lasts (a disk resting on the floor while it slides)
    it keeps acting, v = v0 exp(-t ln(1/e_t_wall) / tc_dw), with no spin. A
    hard disk sliding on a floor makes no collision and keeps its speed:
    this viscous drag of lasting contacts is the soft model's own (docs/
    contact.md)."""
    rundir = run_scene("slide", engine, kind="slide", v0=V0, mu_wall=0.0, g=G)
    t, v, w, y = settling.read_columns(rundir / "slide.txt", 4).T
    model = trajectory.read_printed(rundir, "CONTACT MODEL")
    rate = np.log(1.0 / model["e_t_wall"]) / model["tc_dw"]
    late = (v > 0.01 * V0) & (t > t[0])
    fitted = -np.polyfit(t[late], np.log(v[late]), 1)[0]
    assert fitted == pytest.approx(rate, rel=0.02)
    assert np.allclose(w, 0.0, atol=1e-9)

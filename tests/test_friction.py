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
    rundir = run_scene("slide", engine, kind="slide", v0=V0, mu_wall=0.0, g=G)
    t, v, w, y = settling.read_columns(rundir / "slide.txt", 4).T
    assert np.allclose(v, V0, rtol=1e-6) and np.allclose(w, 0.0, atol=1e-9)

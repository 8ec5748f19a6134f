"""The contact model against the theory of one spring-dashpot collision.

decks/collision.in runs K copies of a collision whose contacts begin at K
different phases of a time step. A soft collision's restitution depends on
that phase by up to ~0.07*dt/tc (the contact begins and ends between two
steps); the average over phases, which a bed of many collisions feels, is
what the model promises: e exactly, for every impact speed.
"""
import numpy as np
import pytest

from analysis import collision, contact, trajectory
from conftest import ENGINES

SPEEDS = (1.0, 5.0, 15.0)
COPIES = 16


def collisions(rundir, kind):
    record, traj = trajectory.load_run(rundir)
    model = contact.read_contact_model(rundir)
    return model, collision.measure(traj, kind, COPIES, model["dt"])


def m_eff(model, kind):
    return model["m"] / 2 if kind == "pair" else model["m"]


@pytest.mark.parametrize("kind", ["pair", "wall"])
@pytest.mark.parametrize("engine", ENGINES)
def test_head_on(run_scene, engine, kind):
    """e within 0.1% at every speed and the same at every speed; tc within
    1% of theory; peak overlap within 5% of v sqrt(m_eff/kn)."""
    mean_e = []
    for v in SPEEDS:
        rundir = run_scene("collision", engine, kind=kind, v=v, vmax=max(SPEEDS), copies=COPIES)
        model, hits = collisions(rundir, kind)
        e = np.array([h.e for h in hits])
        assert np.allclose([h.speed for h in hits], v, rtol=1e-6)
        assert abs(e.mean() / model["e"] - 1) < 1e-3, e
        # single collisions: bounded by the phase error at dt = tc/20
        assert np.all(np.abs(e / model["e"] - 1) < 5e-3), e
        tc = contact.contact_time(model["kn"], m_eff(model, kind), model["e"])
        for h in hits:
            assert h.contact_time == pytest.approx(tc, rel=0.01)
            scale = contact.undamped_overlap(v, model["kn"], m_eff(model, kind))
            assert h.peak_overlap == pytest.approx(scale, rel=0.05)
        mean_e.append(e.mean())
    # a linear spring has no speed scale: e does not depend on v
    assert np.ptp(mean_e) / model["e"] < 1e-3, mean_e


@pytest.mark.parametrize("kind", ["pair", "wall"])
@pytest.mark.parametrize("engine", ENGINES)
def test_oblique_keeps_tangential_velocity(run_scene, engine, kind):
    """Frictionless: the tangential relative velocity survives a 30 degree
    impact (to 0.1%; the pair's normal turns slightly during the contact),
    and the normal one is still reduced by e."""
    rundir = run_scene("collision", engine, kind=kind, v=5.0,
                      impact_angle=30.0, copies=COPIES)
    model, hits = collisions(rundir, kind)
    for h in hits:
        assert h.tangential_ratio == pytest.approx(1.0, abs=1e-3)
    assert np.mean([h.e for h in hits]) == pytest.approx(model["e"], rel=2e-3)


@pytest.mark.parametrize("engine", ENGINES)
def test_dt_sweep(run_scene, engine):
    """e drifts and finally gains energy as dt/tc grows; the guard's limit
    (max_dt_over_tc, at which the deck still runs) is in the accurate region:
    phase-averaged e within 0.1%, every collision within 1%, e < 1."""
    steps = [40, 20, 10, 5, 3, 2, 1.5]
    mean_err, worst = [], []
    for spc in steps:
        rundir = run_scene("collision", engine, kind="pair", steps_per_contact=spc,
                          allow_unstable_dt=1, copies=COPIES)
        model, hits = collisions(rundir, "pair")
        err = np.array([h.e for h in hits]) / model["e"] - 1
        mean_err.append(abs(err.mean()))
        worst.append(np.abs(err).max())
    mean_err, worst = np.array(mean_err), np.array(worst)
    # the worst single collision gets monotonically worse as dt grows
    assert np.all(np.diff(worst[1:]) > 0), worst
    # beyond dt/tc = 0.5 the integrator creates energy: e > 1
    emax = model["e"] * (1 + worst[-1])
    assert emax > 1.0
    # the guard's limit
    limit = 1 / model["max_dt_over_tc"]
    at_limit = steps.index(limit)
    assert mean_err[at_limit] < 1e-3 and worst[at_limit] < 1e-2
    assert model["e"] * (1 + worst[at_limit]) < 1.0

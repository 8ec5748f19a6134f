"""The contact model against the theory of one spring-dashpot collision,
and against the paper's collision rule.

decks/collision.in runs K copies of a collision whose contacts begin at K
different phases of a time step. A soft collision's restitution depends on
that phase by up to ~0.07*dt/tc (the contact begins and ends between two
steps); the average over phases, which a bed of many collisions feels, is
what the model promises: e exactly, for every impact speed.

The paper's rule, v' = e (v - 2 n (n.v)) on disks that do not spin: the
normal relative velocity reversed and scaled by e, the tangential one
scaled by e_t = e (decks/common/contact_model.in: a tangential dashpot of
rate -ln(e_t)/tc on disks integrated without rotation; e_t = 1 keeps the
tangential velocity, the frictionless disks).
"""
import numpy as np
import pytest

from analysis import collision, contact, trajectory
from conftest import ENGINES
from workflow import schema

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


ANGLES = (0.0, 30.0, 60.0, 80.0)
RULE_TOLERANCE = 5e-3


@pytest.mark.parametrize("kind", ["pair", "wall"])
@pytest.mark.parametrize("engine", ENGINES)
def test_the_papers_rule_on_oblique_collisions(run_scene, engine, kind):
    """The paper's rule (e_t = e, the default) at impact angles 0-80 degrees
    and relative speeds 1-15 (the spring derived for vmax = 15, the largest
    relative speed a scene expects: its contract): the normal and the
    tangential relative velocity each leave scaled by e (phase mean within
    0.5%, the worst phase within 2%), no disk spins, and the energy lost is
    the rule's, (1 - e^2) of the normal and of the tangential kinetic energy
    of the relative motion (the phase mean within 3%: the loss carries the
    ratios' error times 2 e^2 / (1 - e^2) ~ 18). The error grows with the
    angle: the pair's normal turns by about v_t tc / D during the contact."""
    for angle in ANGLES:
        for speed in SPEEDS:
            v = float(f"{speed * np.cos(np.radians(angle)):.12g}")   # its normal part
            rundir = run_scene("collision", engine, kind=kind, v=v, vmax=max(SPEEDS),
                               impact_angle=angle, copies=COPIES)
            model, hits = collisions(rundir, kind)
            assert model["tangential"] == 1 and model["spin"] == 0
            assert model["e_t"] == model["e"] and model["e_t_wall"] == model["e"]
            e = np.array([h.e for h in hits])
            assert abs(e.mean() / model["e"] - 1) < RULE_TOLERANCE, (angle, v, e)
            # one phase of a grazing collision scatters more (80 degrees: 1.5%),
            # the dashpot's step error and the normal's turn
            assert np.all(np.abs(e / model["e"] - 1) < 4 * RULE_TOLERANCE), (angle, v, e)
            if angle:
                t = np.array([h.tangential_ratio for h in hits])
                assert abs(t.mean() / model["e_t"] - 1) < RULE_TOLERANCE, (angle, v, t)
                assert np.all(np.abs(t / model["e_t"] - 1) < 4 * RULE_TOLERANCE), (angle, v, t)
            lost = np.array([h.energy_lost for h in hits])
            rule = collision.rule_energy_lost(v, np.tan(np.radians(angle)) * v, model["e"],
                                              model["e_t"])
            assert lost.mean() / rule == pytest.approx(1.0, abs=0.03), (angle, v, lost / rule)
            assert trajectory.read_printed(rundir, "COLLISION RESULT")["erot"] == 0.0


@pytest.mark.parametrize("engine", ENGINES)
def test_the_rules_tangential_part_is_an_input(run_scene, engine):
    """e_t = 0.8 with e = 0.95: each part scaled by its own restitution; at a
    wall, e_t_wall."""
    pair = run_scene("collision", engine, kind="pair", v=5.0, impact_angle=45.0,
                     copies=COPIES, e_t=0.8)
    wall = run_scene("collision", engine, kind="wall", v=5.0, impact_angle=45.0,
                     copies=COPIES, e_t=0.8, e_t_wall=0.6)
    for rundir, kind, target in ((pair, "pair", 0.8), (wall, "wall", 0.6)):
        model, hits = collisions(rundir, kind)
        t = np.mean([h.tangential_ratio for h in hits])
        assert t == pytest.approx(target, rel=RULE_TOLERANCE)
        assert np.mean([h.e for h in hits]) == pytest.approx(model["e"], rel=RULE_TOLERANCE)


@pytest.mark.parametrize("engine", ENGINES)
def test_coulomb_friction_is_named_for_what_it_is(run_scene, engine):
    """With mu > 0 the tangential force is a spring with a slider on disks
    that spin: the model says so (tangential 2, spin 1), the disks spin, and
    asking for e_t besides is refused before anything runs."""
    rundir = run_scene("collision", engine, kind="pair", v=5.0, impact_angle=45.0,
                       copies=COPIES, mu=0.5, mu_wall=0.5)
    model, _ = collisions(rundir, "pair")
    assert model["tangential"] == 2 and model["spin"] == 1
    assert trajectory.read_printed(rundir, "COLLISION RESULT")["erot"] > 0.0
    with pytest.raises(schema.ParameterError, match="e_t = 0.9 with mu = 0.5"):
        schema.Run.make("collision", {"engine": engine, "mu": 0.5, "e_t": 0.9})
    for bad in ("0", "-0.5", "1.01"):
        with pytest.raises(schema.ParameterError, match=r"e_t must be a number in \(0, 1\]"):
            schema.Run.make("collision", {"engine": engine, "e_t": bad})


@pytest.mark.parametrize("kind", ["pair", "wall"])
@pytest.mark.parametrize("engine", ENGINES)
def test_oblique_keeps_tangential_velocity(run_scene, engine, kind):
    """Frictionless (e_t = 1): the tangential relative velocity survives a
    30 degree impact (to 0.1%; the pair's normal turns slightly during the
    contact), and the normal one is still reduced by e."""
    rundir = run_scene("collision", engine, kind=kind, v=5.0, e_t=1,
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

"""edmd: single collisions and free flight, exact to machine precision.

Each test sets up one event (two disks, a disk and a wall, a corner, the
vibrated floor) with edmd.system.System, lets the kernel find and process
it, and compares with the rule written out by hand:
  v_n' = -e v_n, v_t' = e_t v_t (relative velocity, n along the centres at
  contact), momentum conserved with the two masses, energy loss
  mu/2 ((1 - e^2) v_n^2 + (1 - e_t^2) v_t^2).
Tolerances are a few ulp of the numbers involved (1e-12 relative).
"""
import math

import numpy as np
import pytest

from edmd.system import Box, EngineError, Physics, System

# the event-driven engine runs in every test here (make test-fast leaves them out)
pytestmark = pytest.mark.engine

REL = 1e-12


def free_box(**kw):
    return Box(width=0.0, floor="none", sides=False, **kw)


def one_event(system: System, t_max: float = 10.0):
    """Run to the first collision (counted as disk-disk or disk-wall)."""
    before = system.counters()
    while True:
        system.run(t_max, max_events=1)
        c = system.counters()
        if c["disk_disk"] + c["disk_wall"] > before["disk_disk"] + before["disk_wall"]:
            return
        assert system.time < t_max, "no collision"


@pytest.mark.parametrize("angle", [0.0, 20.0, 45.0, 60.0, 80.0])
@pytest.mark.parametrize("e,e_t", [(0.95, 0.95), (0.7, 1.0), (0.5, 0.2), (1.0, 1.0)])
def test_pair_collision_is_the_rule(angle, e, e_t):
    """Disk 1 (mass 1) meets disk 2 (mass 2.25, at rest) with impact angle
    theta between its velocity and the line of centres."""
    D1, D2 = 0.03, 0.045
    sig = 0.5 * (D1 + D2)
    th = math.radians(angle)
    # contact at x = 0.1: centres sig apart along (cos th, sin th)
    n = np.array([-math.cos(th), math.sin(th)])      # from disk 2 to disk 1 at contact
    p2 = np.array([0.3, 0.2])
    u = np.array([3.0, 0.0])
    p1 = p2 + sig * n - u * 0.01                      # 0.01 T before contact
    m1, m2 = 1.0, (D2 / D1) ** 2
    s = System(np.array([p1, p2]), np.array([u, [0.0, 0.0]]), np.array([D1, D2]) / 2,
               np.array([m1, m2]), free_box(), Physics(e=e, e_t=e_t, e_t_wall=1.0, g=0.0))
    E0 = s.kinetic_energy()
    one_event(s)
    assert s.time == pytest.approx(0.01, rel=REL)
    st = s.state()
    v1, v2 = st[0, 2:], st[1, 2:]
    d = st[0, :2] - st[1, :2]
    assert np.hypot(*d) == pytest.approx(sig, rel=REL)        # at contact
    rel_b, rel_a = u, v1 - v2
    t = np.array([-n[1], n[0]])
    vn, vt = rel_b @ n, rel_b @ t
    assert rel_a @ n == pytest.approx(-e * vn, rel=REL, abs=REL * 3)
    assert rel_a @ t == pytest.approx(e_t * vt, rel=REL, abs=REL * 3)
    np.testing.assert_allclose(m1 * v1 + m2 * v2, m1 * u, rtol=REL, atol=REL)
    mu = m1 * m2 / (m1 + m2)
    loss = 0.5 * mu * ((1 - e * e) * vn * vn + (1 - e_t * e_t) * vt * vt)
    assert E0 - s.kinetic_energy() == pytest.approx(loss, rel=1e-10, abs=1e-13)


@pytest.mark.parametrize("wall", ["left", "right", "floor", "lid"])
@pytest.mark.parametrize("angle", [0.0, 30.0, 80.0])
def test_wall_collision_is_the_rule(wall, angle):
    e, e_tw, R = 0.8, 0.6, 0.02
    th = math.radians(angle)
    normal = {"left": (1, 0), "right": (-1, 0), "floor": (0, 1), "lid": (0, -1)}[wall]
    nvec = np.array(normal, float)
    tvec = np.array([-nvec[1], nvec[0]])
    v = -2.0 * math.cos(th) * nvec + 2.0 * math.sin(th) * tvec
    contact = {"left": (R, 0.5), "right": (1 - R, 0.5), "floor": (0.5, R), "lid": (0.5, 1 - R)}
    p = np.array(contact[wall]) - v * 0.02
    s = System(p[None], v[None], np.array([R]), np.array([1.0]),
               Box(width=1.0, lid=1.0, floor="fixed"), Physics(e=e, e_t=1.0, e_t_wall=e_tw,
                                                              g=0.0))
    one_event(s)
    assert s.time == pytest.approx(0.02, rel=REL)
    vv = s.state()[0, 2:]
    assert vv @ nvec == pytest.approx(-e * (v @ nvec), rel=REL)
    assert vv @ tvec == pytest.approx(e_tw * (v @ tvec), rel=REL, abs=1e-15)


def test_free_flight_is_a_parabola():
    """A disk thrown up under gravity in an empty closed box (no collision
    within the time): its state at any time is the parabola, and the
    kernel's cell crossings (many) change nothing."""
    g, x0, y0, vx, vy = 40.0, 0.05, 0.1, 0.7, 5.0
    s = System(np.array([[x0, y0]]), np.array([[vx, vy]]), np.array([0.001]), np.array([1.0]),
               Box(width=1.0, lid=1.0, floor="fixed"), Physics(e=0.9, e_t=0.9, e_t_wall=0.9, g=g))
    for t in np.linspace(0.01, 0.25, 25):
        s.run(t)
        st = s.state(t)
        assert st[0, 0] == pytest.approx(x0 + vx * t, rel=1e-14)
        assert st[0, 1] == pytest.approx(y0 + vy * t - 0.5 * g * t * t, rel=1e-13)
        assert st[0, 3] == pytest.approx(vy - g * t, rel=1e-13, abs=1e-13)
    assert s.counters()["cell_crossings"] > 50
    assert s.counters()["disk_disk"] + s.counters()["disk_wall"] == 0


def test_elastic_bounce_returns_to_its_height():
    """e = 1 on the floor: 200 bounces later the disk still rises to the
    height it was dropped from (energy exact to round-off)."""
    g, R, h = 40.0, 0.01, 0.5
    s = System(np.array([[0.5, h]]), np.zeros((1, 2)), np.array([R]), np.array([1.0]),
               Box(width=1.0, lid=2.0, floor="fixed"), Physics(e=1.0, e_t=1.0, e_t_wall=1.0, g=g))
    period = 2 * math.sqrt(2 * (h - R) / g)
    s.run(200 * period)      # back at the top, 200 bounces on
    st = s.state()
    assert s.counters()["floor"] == 200
    assert st[0, 1] == pytest.approx(h, rel=1e-10)
    assert abs(st[0, 3]) < 1e-8


@pytest.mark.parametrize("g", [0.0, 40.0])
def test_corner_collision_is_a_fixed_point(g):
    """A disk aimed past the edge of the hole hits the corner point: at
    contact its centre is R from the corner, and its velocity reflects about
    the line through the corner (normal part -e, tangential e_t_wall)."""
    R, e, etw = 0.015, 0.9, 0.7
    lo, hi = 0.4, 0.6
    v0 = np.array([-0.3, -3.0])
    s = System(np.array([[lo + 0.008, 0.05]]), v0[None], np.array([R]), np.array([1.0]),
               Box(width=1.0, lid=1.0, floor="fixed", hole=(lo, hi)),
               Physics(e=e, e_t=1.0, e_t_wall=etw, g=g))
    one_event(s)
    assert s.counters()["corner"] == 1
    v_in = v0 + np.array([0.0, -g * s.time])
    st = s.state()
    d = st[0, :2] - np.array([lo, 0.0])
    assert np.hypot(*d) == pytest.approx(R, rel=1e-12)
    n = d / np.hypot(*d)
    t = np.array([-n[1], n[0]])
    v = st[0, 2:]
    assert v @ n == pytest.approx(-e * (v_in @ n), rel=1e-10)
    assert v @ t == pytest.approx(etw * (v_in @ t), rel=1e-10, abs=1e-12)


def test_hole_lets_a_disk_through_and_the_floor_holds_the_rest():
    """Over the hole a disk falls through; beside it, it bounces."""
    R = 0.01
    s = System(np.array([[0.5, 0.1], [0.2, 0.1]]), np.zeros((2, 2)), np.array([R, R]),
               np.ones(2), Box(width=1.0, lid=1.0, floor="fixed", hole=(0.45, 0.55),
                                exit_y=-0.05, y_lo=-0.1),
               Physics(e=0.9, e_t=0.9, e_t_wall=0.9, g=40.0))
    s.run(0.2)
    rows = s.take_exits()
    assert len(rows) == 1 and int(rows[0, 1]) == 0
    assert rows[0, 0] == pytest.approx(math.sqrt(2 * 0.15 / 40.0), rel=1e-12)
    assert s.counters()["floor"] >= 1 and s.active.tolist() == [False, True]


@pytest.mark.parametrize("phase", [0.3, 1.2, 2.0, 4.0])
def test_stationary_vibrated_floor_gives_the_floor_momentum(phase):
    """The paper's floor: v_y' = -e v_y + (1 + e) A omega sin(omega t),
    never less than min(e |v_y|, v_floor_min)."""
    e, A, om, R, vmin = 0.9, 0.02, 50.0, 0.01, 1e-3
    t_hit = phase / om
    vy = -1.5
    y0 = R - vy * t_hit
    s = System(np.array([[0.5, y0]]), np.array([[0.3, vy]]), np.array([R]), np.array([1.0]),
               Box(width=1.0, lid=1.0, floor="stationary", A=A, omega=om, v_floor_min=vmin),
               Physics(e=e, e_t=1.0, e_t_wall=0.5, g=0.0))
    one_event(s)
    assert s.time == pytest.approx(t_hit, rel=REL)
    kicked = -e * vy + (1 + e) * A * om * math.sin(om * t_hit)
    want = max(kicked, min(-e * vy, vmin))
    v = s.state()[0, 2:]
    assert v[1] == pytest.approx(want, rel=REL)
    assert v[0] == pytest.approx(0.5 * 0.3, rel=REL)
    assert (s.counters()["floor_clamps"] == 1) == (kicked < want)


def test_moving_floor_contacts_lie_on_the_floor():
    """y_w = A (1 - cos omega t): over many bounces of one disk each floor
    contact finds the disk's bottom on the floor (to 1e-12) and sends it
    off faster than the floor moves (relative velocity reversed by e)."""
    e, A, om, R, g = 0.9, 0.03, 40.0, 0.01, 40.0
    s = System(np.array([[0.5, 0.2]]), np.zeros((1, 2)), np.array([R]), np.array([1.0]),
               Box(width=1.0, lid=2.0, floor="moving", A=A, omega=om),
               Physics(e=e, e_t=1.0, e_t_wall=1.0, g=g))
    seen = 0
    while seen < 40:
        before = s.counters()["floor"]
        s.run(20.0, max_events=1)
        if s.counters()["floor"] > before:
            t = s.time
            st = s.state()
            y_w = A * (1 - math.cos(om * t))
            v_w = A * om * math.sin(om * t)
            assert st[0, 1] - R - y_w == pytest.approx(0.0, abs=1e-12)
            assert st[0, 3] > v_w
            seen += 1
        assert s.state()[0, 1] - R >= A * (1 - math.cos(om * s.time)) - 1e-12
    assert s.time < 20.0


def test_collision_scene_rule_holds_for_every_copy(tmp_path):
    """decks/collision.in through the kernel (edmd.collision): e and the
    tangential ratio of every copy equal the inputs."""
    from analysis.settling import read_columns
    from conftest import edmd_cli
    for kind, angle in (("pair", 35.0), ("wall", 70.0)):
        out = edmd_cli("collision", tmp_path, kind=kind, impact_angle=angle, e=0.8,
                       e_t=0.6, e_t_wall=0.4, copies=5)
        assert out.returncode == 0, out.stdout + out.stderr
        rows = read_columns(tmp_path / "collisions.txt", 10)
        np.testing.assert_allclose(rows[:, 6], 0.8, rtol=1e-12)
        np.testing.assert_allclose(rows[:, 7], 0.6 if kind == "pair" else 0.4, rtol=1e-12)
        np.testing.assert_allclose(rows[:, 9], 1.0, rtol=1e-10)


@pytest.mark.parametrize("clearance", [0.0, 1e-3])
def test_a_full_row_between_the_walls_needs_their_clearance(clearance):
    """Ten disks of D = 0.1 side by side just above the floor of a box 1
    wide (L/D whole, as at the paper's D = 0.02 and 0.025) with small
    sideways velocities: with the walls exactly L apart the row has no free
    length and its collisions come without end (edmd stops: the collapse
    detector), or 0.05 tau takes more than 2e5 events; with wall_clearance
    1e-3 D (decks/edmd/contact.in) it takes a few thousand and the row's
    sideways motion cools."""
    D, n = 0.1, 10
    pos = np.array([[D / 2 + k * D, 0.51 * D] for k in range(n)])
    rng = np.random.default_rng(7)
    vel = np.column_stack([rng.normal(0.0, 0.05, n), np.zeros(n)])
    box = Box(width=1.0, lid=1.0, floor="fixed", y_lo=0.0, y_hi=1.0,
              side_clearance=clearance * D)
    s = System(pos, vel, np.full(n, D / 2), np.ones(n), box,
               Physics(e=0.95, e_t=0.95, e_t_wall=0.95, g=40.0, t_c=3e-5))
    if clearance == 0.0:
        try:
            assert s.run(0.05, max_events=200_000) == "budget"
        except EngineError as err:
            assert "inelastic collapse" in str(err)
        return
    assert s.run(0.05, max_events=200_000) == "ok"
    assert s.counters()["events"] < 20_000
    assert np.sum(s.state(s.time)[:, 2] ** 2) < 0.5 * np.sum(vel[:, 0] ** 2)

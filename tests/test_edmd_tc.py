"""edmd: inelastic collapse is detected, and the TC model prevents it.

The detector (decks/edmd/contact.in: collapse_dt, collapse_n) stops a run
when one disk has collapse_n consecutive collisions less than collapse_dt
apart. The TC model (t_c > 0) makes a collision elastic when either disk
collided less than t_c before (walls count).

Cases:
  a disk dropped on the floor with e = 0.9 collides infinitely often
  before t_inf = t_fall (1 + 2 e / (1 - e)); without TC the run stops at
  t_inf (to 1e-9) naming the disk and the floor; with TC it bounces on
  for ever at a speed below g t_c;
  homogeneous cooling at e = 0.3, packing fraction 0.2 (400 disks)
  collapses after ~28 collisions per disk without TC (measured; the
  collapse region is in the report of edmd) and runs 200 collisions per
  disk with t_c = 1e-5;
  the command line prints one ERROR line naming the collapse and t_c.
"""
import math

import numpy as np
import pytest

from conftest import edmd_cli
from edmd import kernel as K
from edmd.bench import periodic_gas
from edmd.system import Box, EngineError, Physics, System

# the event-driven engine runs in every test here (make test-fast leaves them out)
pytestmark = pytest.mark.engine



def dropped(t_c, e=0.9, h=0.3, R=0.01, g=40.0):
    return System(np.array([[0.5, h]]), np.zeros((1, 2)), np.array([R]), np.array([1.0]),
                  Box(width=1.0, lid=1.0, floor="fixed"),
                  Physics(e=e, e_t=e, e_t_wall=e, g=g, t_c=t_c))


def test_detector_fires_for_a_disk_bouncing_to_rest():
    e, h, R, g = 0.9, 0.3, 0.01, 40.0
    s = dropped(0.0, e, h, R, g)
    t_fall = math.sqrt(2 * (h - R) / g)
    t_inf = t_fall * (1 + 2 * e / (1 - e))
    with pytest.raises(EngineError) as err:
        s.run(10.0)
    msg = str(err.value)
    assert "inelastic collapse" in msg and "disk 1" in msg and "the floor" in msg
    assert "t_c" in msg
    assert s.time == pytest.approx(t_inf, abs=1e-9)


def test_tc_keeps_a_bouncing_disk_going():
    g, t_c = 40.0, 1e-4
    s = dropped(t_c)
    s.run(5.0)
    c = s.counters()
    assert c["tc_elastic_disk_wall"] > 0
    st = s.state()
    # its speed at the floor is below g t_c: once the flights are shorter
    # than t_c, the bounces are elastic
    speed = math.sqrt(st[0, 3] ** 2 + 2 * g * (st[0, 1] - 0.01))
    assert speed < g * t_c


def cooling_gas(t_c):
    s = periodic_gas(20, 0.2, seed=1)
    s.run(np.inf, max_events=50 * s.n)
    s.P[K.P_E], s.P[K.P_ET], s.P[K.P_TC] = 0.3, 1.0, t_c
    return s


def collisions_per_disk(s, c0):
    return 2 * (s.counters()["disk_disk"] - c0) / s.n


def test_cooling_gas_collapses_without_tc():
    s = cooling_gas(0.0)
    c0 = s.counters()["disk_disk"]
    with pytest.raises(EngineError, match="inelastic collapse"):
        while collisions_per_disk(s, c0) < 200:
            s.run(np.inf, max_events=100_000)
    assert collisions_per_disk(s, c0) < 100


def test_tc_prevents_the_collapse():
    s = cooling_gas(1e-5)
    c0 = s.counters()["disk_disk"]
    while collisions_per_disk(s, c0) < 200:
        s.run(np.inf, max_events=100_000)
    assert s.counters()["tc_elastic_disk_disk"] > 0
    assert s.max_pair_overlap() < 1e-12


def test_command_line_names_the_collapse(tmp_path):
    out = edmd_cli("settle", tmp_path, side=6, D=0.09, t_c=0, e=0.5, t_max=5)
    assert out.returncode == 1
    lines = [ln for ln in out.stdout.splitlines() if "ERROR" in ln]
    assert len(lines) == 1 and lines[0].startswith("ERROR: inelastic collapse at t = ")
    assert "set the TC model's t_c" in lines[0]
    assert "Traceback" not in out.stdout + out.stderr

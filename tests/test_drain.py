"""analysis.drain: which frames a drain's profiles are taken at, and the
flowing/resting boundary read on a bed of known geometry at the frame with
the given fraction of the disks out."""
from types import SimpleNamespace

import numpy as np
import pytest

from analysis import drain, structure

D, L = 0.025, 1.0


def test_profiles_span_the_flow_and_end_on_the_pile():
    # 800 disks out over 50 frames, then 20 more creeping out over 200:
    # 95% of the 820 (779) are out at frame 48, 800 * 48 / 49 = 783.7
    out = np.concatenate([np.linspace(0, 800, 50), np.linspace(800, 820, 200)])
    assert list(drain.profile_frames(out, n=7)) == [0, 9, 19, 28, 38, 48, 249]


def test_profiles_of_a_drain_with_no_exit_span_the_run():
    frames = drain.profile_frames(np.zeros(30), n=7)
    assert frames[0] == 0 and frames[-1] == 29 and len(frames) == 6


def test_a_boundary_angle_takes_the_flanks_it_has():
    assert drain.flank_mean(40.0, 60.0) == 50.0
    assert drain.flank_mean(40.0, float("nan")) == 40.0
    assert np.isnan(drain.flank_mean(float("nan"), float("nan")))


def lattice(height):
    """Triangular-lattice disk centres of a bed `height` high, L wide."""
    pts = [((0.5 + 0.5 * (j % 2) + i) * D, (0.5 + j * structure.ROW) * D)
           for j in range(int(height / (structure.ROW * D)))
           for i in range(int(L / D) - 1)]
    return np.array(pts)


def test_the_boundary_is_read_when_the_fraction_is_out(angle=60.0):
    """Two frames: the bed at rest, then a V of 60 degrees (the lattice's,
    the paper's) above the hole flowing; the boundary is read on the frame
    where 30% are out, as analysis.surface reads a known wedge."""
    pos = lattice(0.5)
    n = len(pos)
    inside = pos[:, 1] > np.tan(np.radians(angle)) * (np.abs(pos[:, 0] - 0.5 * L) - 0.1)
    vel = np.stack([np.zeros((n, 2)), np.where(inside[:, None], [0.0, -1.0], [0.0, 0.0])])
    # the disks by the walls drift towards the hole at 0.1 L/T, slower than
    # any threshold the reading takes
    by_wall = np.minimum(pos[:, 0], L - pos[:, 0]) < drain.WALL_BAND_D * D
    towards = np.array([0.5 * L, 0.0]) - pos[by_wall]
    vel[1, by_wall] = 0.1 * towards / np.linalg.norm(towards, axis=1)[:, None]
    traj = SimpleNamespace(pos=np.stack([pos, pos]), vel=vel, types=np.ones((2, n), int),
                           n_atoms=n)
    run = SimpleNamespace(model={"D": D, "g": 40.0}, scene={"L": L}, traj=traj,
                          t=np.array([0.0, 0.4]), out=np.array([0, int(0.35 * n)]))
    active = drain.active_boundary_at(run)
    assert active["t"] == 0.4
    assert active["angle_left"] == pytest.approx(angle, abs=3.0)
    assert active["angle_right"] == pytest.approx(angle, abs=3.0)
    assert drain.boundary_angle(active) == pytest.approx(angle, abs=3.0)
    assert active["wall_drift"] == pytest.approx(0.1 / np.sqrt(40.0 * D))
    # at rest, when none are out yet, nothing flows and there is no boundary
    still = drain.active_boundary_at(run, fraction=0.0)
    assert still["t"] == 0.0 and np.isnan(drain.boundary_angle(still))
    # a run that never has that many out (a jam) has no frame to read it on
    jammed = drain.active_boundary_at(run, fraction=0.5)
    assert jammed["frame"] is None and np.isnan(jammed["t"])
    assert np.isnan(drain.boundary_angle(jammed))


def test_wall_drift_is_the_drift_towards_the_hole_by_the_walls():
    """The median velocity component towards the hole's centre of the disks
    within WALL_BAND_D of a side wall: a disk moving along the wall, or one
    away from the walls, adds nothing; no disk by a wall gives nan."""
    near = drain.WALL_BAND_D * D / 2
    pos = np.array([[near, 0.0], [L - near, 0.0], [near, 0.1], [0.5 * L, 0.2]])
    vel = np.array([[0.3, 0.0], [-0.3, 0.0], [0.3, 0.0], [0.0, -5.0]])
    # the third disk's drift: 0.3 times the cosine of its bearing to the hole
    third = 0.3 * (0.5 * L - near) / np.hypot(0.5 * L - near, 0.1)
    assert drain.wall_drift(pos, vel, D, L) == pytest.approx(0.3)
    assert drain.wall_drift(pos[2:], vel[2:], D, L) == pytest.approx(third)
    assert np.isnan(drain.wall_drift(pos[3:], vel[3:], D, L))

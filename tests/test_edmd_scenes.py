"""edmd: every scene end to end through its command line, on small systems,
read back with the project's analysis functions.

A run is started as the runner starts it (python -m edmd DECK -var ...
in the run directory, screen output to screen.log, done.json after exit 0).
Checked: the settled bed comes to rest (kinetic energy per disk below
ke_rest m g D) with true overlaps zero to round-off (overlap.txt, below
1e-12 D); the hopper conserves its disks (analysis.hopper.load: every disk
in play or parked in every frame, each exit logged once) and stops at
exactly n_stop exits; the vibrated bed's record (analysis.vibration.
read_record) has the floor's motion, the collision rate and, with a hole,
the disks that fell onto the catch floor; the collision scene's
velocities before and after are its first and last frames.
"""
import json
import math
from pathlib import Path

import numpy as np
import pytest

from analysis import hopper, trajectory, vibration
from analysis.settling import read_columns
from analysis.trajectory import DataError
from conftest import edmd_cli

# the event-driven engine runs in every test here (make test-fast leaves them out)
pytestmark = pytest.mark.engine

REPO = Path(__file__).resolve().parent.parent
DECKS = REPO / "decks"
# D = 0.09: the box is not a whole number of D wide (with D = 0.1 a row of
# ten disks jams between the side walls and its TC-elastic collisions come
# ever faster)
BED = dict(side=8, D=0.09, t_c=1e-4, ke_rest=1e-3, t_max=3)


def run_cli(scene, rundir: Path, **variables):
    """(exit status, screen text) of python -m edmd decks/SCENE.in in rundir."""
    rundir.mkdir(parents=True, exist_ok=True)
    out = edmd_cli(scene, rundir, **variables)
    (rundir / "screen.log").write_text(out.stdout)
    if out.returncode == 0:
        (rundir / "done.json").write_text(json.dumps({"variables": {k: str(v) for k, v in variables.items()}}))
    return out.returncode, out.stdout + out.stderr


@pytest.fixture(scope="module")
def bed(tmp_path_factory):
    d = tmp_path_factory.mktemp("settle")
    status, text = run_cli("settle", d, **BED)
    assert status == 0, text
    return d


def test_settled_bed_is_at_rest(bed):
    result = trajectory.read_printed(bed, "SETTLE RESULT")
    assert result["settled"] == 1
    assert result["ke_per_disk"] < 1e-3 * 1.0 * 40.0 * 0.09
    record, traj = trajectory.load_run(bed)
    assert traj.n_atoms == 64 and np.all(np.diff(traj.steps) > 0)
    assert np.all(traj.ids == np.arange(1, 65))
    energy = read_columns(bed / "energy.txt", 3)
    assert energy[-1, 1] == pytest.approx(result["ke_per_disk"])
    overlap = read_columns(bed / "overlap.txt", 3)
    assert overlap[:, 1].max() < 1e-12 * 0.09
    assert overlap[:, 2].max() < 1e-12 * 0.09
    events = read_columns(bed / "events.txt", 10)
    assert np.all(np.diff(events[:, 1]) >= 0) and events[-1, 1] > 0
    first = (bed / "bed.data").read_text().split("\n", 1)[0]
    assert "EDMD" in first and first.startswith("LAMMPS data file")
    model = trajectory.read_printed(bed, "CONTACT MODEL")
    assert model["hard"] == 1 and model["t_c"] == 1e-4 and "kn" not in model
    screen = (bed / "screen.log").read_text().splitlines()
    assert screen[0].startswith("EDMD (hm-edmd ")
    assert screen[-1].startswith("EDMD EVENTS: events ")
    assert trajectory.final_step(bed) == traj.steps[-1]


def test_hopper_conserves_disks(bed, tmp_path):
    status, text = run_cli("hopper", tmp_path, bed=bed / "bed.data", D=0.09, a=3.5,
                           t_max=1.5, t_c=1e-4)
    assert status == 0, text
    run = hopper.load(tmp_path)          # checks conservation and the exit count
    assert len(run.exits) > 10
    assert np.all(run.exits.speed > 0)
    # a disk falls freely below the floor: its speed at y = 0 is at least
    # what a fall from rest through one radius gives
    assert run.exits.speed.min() > math.sqrt(2 * 40.0 * 0.045) * 0.5
    assert run.out[0] == 0 and run.out[-1] == len(run.exits)


def test_hopper_stops_at_n_stop(bed, tmp_path):
    status, text = run_cli("hopper", tmp_path, bed=bed / "bed.data", D=0.09, a=4,
                           n_stop=5, t_c=1e-4)
    assert status == 0, text
    result = trajectory.read_printed(tmp_path, "HOPPER RESULT")
    assert result["ended"] == 3 and result["n_out"] == 5
    run = hopper.load(tmp_path)
    assert len(run.exits) == 5


@pytest.mark.parametrize("floor", ["stationary", "moving"])
def test_vibrated_bed_from_rest(bed, tmp_path, floor):
    status, text = run_cli("vibrate", tmp_path, bed=bed / "bed.data", D=0.09, floor=floor,
                           A_D=0.5, omega=40, t_run=0.4, t_c=1e-4)
    assert status == 0, text
    rec = vibration.read_record(tmp_path / "vibrate.txt")
    A, om = 0.045, 40.0
    np.testing.assert_allclose(rec["floor_vy"], A * om * np.sin(om * rec["t"]), atol=1e-12)
    if floor == "moving":
        np.testing.assert_allclose(rec["floor_y"], A * (1 - np.cos(om * rec["t"])), atol=1e-12)
    else:
        assert np.all(rec["floor_y"] == 0)
    # the floor starts the bed at rest (Gamma = A omega^2 / g = 2)
    assert rec["ke"][0] < 1e-2 and rec["ke"].max() > 100 * rec["ke"][0]
    assert rec["contacts"][0] == 0 and rec["contacts"][1:].max() > 0
    overlap = read_columns(tmp_path / "overlap.txt", 3)
    assert overlap[:, 1:].max() < 1e-10
    params = trajectory.read_printed(tmp_path, "VIBRATE PARAMETERS")
    assert params["Gamma"] == pytest.approx(A * om ** 2 / 40.0)
    assert trajectory.read_printed_text(tmp_path, "VIBRATE FLOOR") == floor
    trajectory.load_run(tmp_path)


def test_the_window_counts_the_collisions_of_its_span(bed, tmp_path):
    """The collisions of the last contacts_window (VIBRATE COLLISIONS) are
    the disk-disk collisions events.txt counts between the frames at its
    start and at the end (frames every 0.02 here, the window two of them),
    and analysis.vibration.window_collision_rate makes them a rate."""
    status, text = run_cli("vibrate", tmp_path, bed=bed / "bed.data", D=0.09,
                           floor="stationary", A_D=0.5, omega=40, t_run=0.2, t_c=1e-4,
                           kT_start=1.0, frames_per_t=50, contacts_window=0.04)
    assert status == 0, text
    events = read_columns(tmp_path / "events.txt", 10)
    k0, k1 = (int(np.argmin(abs(events[:, 0] - t))) for t in (0.16, 0.2))
    counted = trajectory.read_printed(tmp_path, "VIBRATE COLLISIONS")
    assert counted["disk_disk"] == events[k1, 1] - events[k0, 1] > 0
    assert vibration.window_collision_rate(tmp_path) == (
        pytest.approx(2 * counted["disk_disk"] / (64 * 0.04), rel=1e-12), 64)


def test_vibrated_bed_with_a_hole_loses_disks_out_of_play(bed, tmp_path):
    """A disk fallen through the hole leaves play at the exit plane: it is
    written at rest under the floor, stays there, and the collision rates
    are per disk still in play (the window's count over its number)."""
    status, text = run_cli("vibrate", tmp_path, bed=bed / "bed.data", D=0.09,
                           floor="stationary", a=3, A_D=0.5, omega=40, t_run=0.6, t_c=1e-4,
                           kT_start=1.0, contacts_window=0.1)
    assert status == 0, text
    rec = vibration.read_record(tmp_path / "vibrate.txt")
    out = int(rec["n_below"][-1])
    assert out > 0 and np.all(np.diff(rec["n_below"]) >= 0)     # none comes back
    _, traj = trajectory.load_run(tmp_path)
    y, v = traj.pos[-1][:, 1], traj.vel[-1]
    gone = y < -0.5 * 0.09
    assert gone.sum() == out and np.all(v[gone] == 0.0)
    assert np.all(y[gone] == pytest.approx(-0.3 + 0.09))
    counted = trajectory.read_printed(tmp_path, "VIBRATE COLLISIONS")
    assert out >= 64 - counted["n_disks"] > 0
    assert vibration.window_collision_rate(tmp_path) == (
        pytest.approx(2 * counted["disk_disk"] / (counted["n_disks"] * 0.1), rel=1e-12),
        counted["n_disks"])


def test_collision_scene_frames(tmp_path):
    status, text = run_cli("collision", tmp_path, kind="pair", impact_angle=40, e=0.9,
                           copies=4)
    assert status == 0, text
    _, traj = trajectory.load_run(tmp_path)
    assert traj.n_frames == 21 and np.all(np.diff(traj.steps) == 1)
    from analysis import collision
    # a hard contact lasts no time: measure() finds no overlap to time
    with pytest.raises(DataError, match="never touched"):
        collision.measure(traj, "pair", 4, 1e-6)
    theta = math.radians(40)
    n = np.array([-math.cos(theta), math.sin(theta)])
    for i in range(4):
        rb = traj.vel[0, i] - traj.vel[0, 4 + i]
        ra = traj.vel[-1, i] - traj.vel[-1, 4 + i]
        # (the dump holds 12 significant digits)
        assert ra @ n == pytest.approx(-0.9 * (rb @ n), rel=1e-9)

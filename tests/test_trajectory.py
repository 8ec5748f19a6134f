"""analysis.trajectory: dumps are read whole, or refused with the file named."""
import json

import numpy as np
import pytest

from analysis import trajectory


@pytest.fixture(scope="module")
def collision_run(tmp_path_factory):
    from conftest import REPO, runner
    rundir = tmp_path_factory.mktemp("traj") / "wall"
    runner.run(REPO / "decks" / "collision.in", rundir, "lammps", 1,
               {"kind": "wall", "copies": "3"}, echo=None)
    return rundir


def test_reads_positions_in_box_coordinates(collision_run):
    record, traj = trajectory.load_run(collision_run)
    assert traj.n_atoms == 3 and traj.n_frames > 10
    assert np.array_equal(traj.ids, [1, 2, 3])
    # the deck puts copy i at x = 4 D i, at rest on nothing but the floor
    assert np.allclose(traj.pos[0, :, 0], [0.0, 0.12, 0.24], atol=1e-6)
    assert np.all(traj.pos[0, :, 1] > 0.015)  # above the floor at y = 0
    assert np.allclose(traj.vel[0, :, 1], -5.0)  # no unit conversion
    assert np.allclose(traj.radius, 0.015)
    assert record["engine"] == "lammps"


def test_truncated_dump_is_refused(collision_run, tmp_path):
    lines = (collision_run / "traj.dump").read_text().splitlines(True)
    cut = tmp_path / "traj.dump"
    cut.write_text("".join(lines[:-2]))  # a killed run's last frame
    with pytest.raises(trajectory.DataError, match=f"{cut}: truncated"):
        trajectory.read_dump(cut)


def test_missing_or_empty_dump_is_refused(tmp_path):
    with pytest.raises(trajectory.DataError, match="missing trajectory"):
        trajectory.read_dump(tmp_path / "traj.dump")
    (tmp_path / "traj.dump").write_text("")
    with pytest.raises(trajectory.DataError, match="empty trajectory"):
        trajectory.read_dump(tmp_path / "traj.dump")


def test_unfinished_run_is_refused(collision_run, tmp_path):
    for name in ("traj.dump", "screen.log"):
        (tmp_path / name).write_bytes((collision_run / name).read_bytes())
    with pytest.raises(trajectory.DataError, match="has not finished"):
        trajectory.load_run(tmp_path)
    (tmp_path / "done.json").write_text(json.dumps({"engine": "lammps"}))
    assert trajectory.load_run(tmp_path)[1].n_atoms == 3


def test_printed_parameters(collision_run):
    model = trajectory.read_printed(collision_run, "CONTACT MODEL")
    assert model["e"] == 0.95 and model["dt"] > 0
    with pytest.raises(trajectory.DataError, match="no NO SUCH line"):
        trajectory.read_printed(collision_run, "NO SUCH")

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


def write_dump(path, frames, columns="id type x y z vx vy vz radius"):
    """A dump of `frames` (lists of atom rows, each a list of the numbers'
    texts) in the layout of decks/*/dump.in."""
    out = []
    for step, rows in enumerate(frames):
        out += ["ITEM: TIMESTEP", str(10 * step), "ITEM: NUMBER OF ATOMS", str(len(rows)),
                "ITEM: BOX BOUNDS ff ff pp", "0 1", "0 1", "-0.5 0.5", f"ITEM: ATOMS {columns}"]
        out += [" ".join(row) for row in rows]
    path.write_text("\n".join(out) + "\n")


# numbers the fast path reads (%.12g) and those it leaves to float():
# more than 15 digits, powers of ten beyond 1e22 either way, signs, zeros
NUMBERS = ["0.0645898242823", "-2.16556052181", "7.26366129298e-13", "-6.00280867463e-15",
           "1e+20", "-1e-300", "0.1000000000000000055511151231257827", "123456789012345678901",
           "+3", "-0", "5e-324", "2.5E-05", "0", "4.9406564584124654e-324",
           "0.1000000000000000055511151231257827021181583404541015625"]


def test_every_number_is_read_as_strtod_reads_it(tmp_path):
    rows = [[str(i + 1), "1", NUMBERS[i], NUMBERS[-1 - i], "0", NUMBERS[(i + 3) % len(NUMBERS)],
             NUMBERS[(i + 5) % len(NUMBERS)], "0", "0.015"] for i in range(len(NUMBERS))]
    write_dump(tmp_path / "traj.dump", [rows, rows[::1]])
    traj = trajectory.read_dump(tmp_path / "traj.dump")
    want = np.array([[float(r[2]), float(r[3]), float(r[5]), float(r[6])] for r in rows])
    got = np.concatenate([traj.pos[1], traj.vel[1]], axis=1)
    assert np.array_equal(got, want) and np.array_equal(np.signbit(got), np.signbit(want))
    assert np.array_equal(traj.steps, [0, 10]) and np.array_equal(traj.ids, np.arange(1, len(NUMBERS) + 1))


@pytest.mark.parametrize("text,message", [
    ("0.5x", "line 12: not 9 numbers"), ("nan", "line 12: not 9 numbers"),
    ("1e", "line 12: not 9 numbers"), ("-", "line 12: not 9 numbers")])
def test_a_malformed_number_is_refused_with_its_line(tmp_path, text, message):
    rows = [[str(i + 1), "1", "0.1", "0.2", "0", "0", "0", "0", "0.015"] for i in range(3)]
    bad = [row[:] for row in rows]
    bad[2][3] = text
    write_dump(tmp_path / "traj.dump", [bad])
    with pytest.raises(trajectory.DataError, match=message):
        trajectory.read_dump(tmp_path / "traj.dump")


def test_a_dump_whose_frames_differ_in_order_or_columns_is_refused(tmp_path):
    rows = [[str(i + 1), "1", "0.1", "0.2", "0", "0", "0", "0", "0.015"] for i in range(3)]
    write_dump(tmp_path / "traj.dump", [rows, rows[::-1]])
    with pytest.raises(trajectory.DataError, match="different disks"):
        trajectory.read_dump(tmp_path / "traj.dump")
    # a scene that creates disks (the silo's feed): the same count, new ids
    born = [[str(i + 2)] + row[1:] for i, row in enumerate(rows)]
    write_dump(tmp_path / "traj.dump", [rows, born])
    traj = trajectory.read_dump(tmp_path / "traj.dump", same_disks=False)
    assert np.array_equal(traj.frame_ids, [[1, 2, 3], [2, 3, 4]])
    assert np.array_equal(traj.ids, [1, 2, 3])
    write_dump(tmp_path / "traj.dump", [[row[:8] for row in rows]],
               columns="id type x y z vx vy vz")
    with pytest.raises(trajectory.DataError, match="with id, type, x, y, vx, vy, radius"):
        trajectory.read_dump(tmp_path / "traj.dump")


def test_reading_a_run_loads_no_compiler(collision_run):
    """A run's summary or a figure imports analysis and reads dumps in a
    process of its own, hundreds of them per tier: reading a dump and
    importing the modules the summaries use load neither numba (a second
    per process, to start its compiler) nor scipy.spatial (0.4 s), which
    only the analyses that smear or pair disks load, when they do."""
    import subprocess
    import sys

    from conftest import REPO
    code = ("import sys\n"
            "from analysis import speed_accuracy, stability, trajectory, hopper, arches\n"
            f"trajectory.load_run({str(collision_run)!r})\n"
            "print(sorted(m for m in ('numba', 'scipy.spatial') if m in sys.modules))\n")
    out = subprocess.run([sys.executable, "-c", code], cwd=REPO, capture_output=True,
                         text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "[]"
    # and the pairing does load it, on use
    from analysis import structure
    pairs = structure.pairs_within(np.array([[0.0, 0.0], [0.5, 0.0], [2.0, 0.0]]), 1.0)
    assert pairs.tolist() == [[0, 1]]


def test_a_dump_of_no_disks_reads_as_none(tmp_path):
    """Frames that hold no atom (a box emptied of disks) read as frames of
    no disk, not as malformed lines."""
    write_dump(tmp_path / "traj.dump", [[], []])
    traj = trajectory.read_dump(tmp_path / "traj.dump")
    assert traj.n_frames == 2 and traj.n_atoms == 0 and traj.pos.shape == (2, 0, 2)

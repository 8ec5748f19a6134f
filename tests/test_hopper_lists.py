"""decks/hopper.in on LAMMPS lists the disks in play alone
(lammps/neigh_include.in, with the parked disks' type exclusions removed)
and discharges as the lists of every disk do.

The two do not give the same bytes: the lists' group comes first in the
atom order, so the forces are summed in another order. Measured on the
paper's 900-disk bed, a = 10 (hopper.in's defaults), largest position
difference between the two: 0 at t = 0.02, 1e-12 L at 0.04, 1.3e-9 L at
0.06, 2e-3 L at 0.08 (the flow's chaos grows the round-off a thousandfold
every 0.02 tau), n_out 254 and 261 at t = 0.3. A disk in play missing from
the lists would feel no disk at all: its path would part from the other's
by far more than round-off within the first collisions."""
import numpy as np

from analysis import trajectory
from workflow import schema

# before the chaos has grown the sums' round-off past this [L]
EARLY_T, EARLY_AGREE = 0.04, 1e-9
FRAMES_PER_T = 100


def discharge(raw_engine, tmp_path, bed, neigh_include, t_max):
    rundir = tmp_path / f"{neigh_include}_{t_max}"
    status, text = raw_engine("hopper.in", "lammps", cwd=rundir, bed=bed / "bed.data",
                              neigh_include=neigh_include, t_max=t_max,
                              frames_per_t=FRAMES_PER_T)
    assert status == 0, text[-2000:]
    (rundir / "screen.log").write_text(text)
    return rundir, text


def test_the_lists_of_the_disks_in_play_move_them_as_the_lists_of_every_disk(
        raw_engine, settled_bed, tmp_path):
    bed = settled_bed("lammps", D=schema.specs("hopper")["D"].default)
    pos = {}
    for neigh_include in (0, 1):
        rundir, _ = discharge(raw_engine, tmp_path, bed, neigh_include, EARLY_T)
        pos[neigh_include] = trajectory.read_dump(rundir / "traj.dump").pos
    assert pos[0].shape == pos[1].shape and pos[0].shape[0] == round(EARLY_T * FRAMES_PER_T) + 1
    # the hole is open and the wedge above it falling: the disks have moved
    assert np.abs(pos[1][-1] - pos[1][0]).max() > 1e-3
    assert np.abs(pos[1] - pos[0]).max() < EARLY_AGREE


def test_the_lists_are_taken_again_at_each_parking(raw_engine, settled_bed, tmp_path):
    bed = settled_bed("lammps", D=schema.specs("hopper")["D"].default)
    rundir, text = discharge(raw_engine, tmp_path, bed, 1, 0.3)
    result = trajectory.read_printed_all(rundir, "HOPPER RESULT")
    assert len(result) == 1
    n_out, n_in = int(result[0]["n_out"]), int(result[0]["n_in"])
    listed = [int(line.split()[0]) for line in text.splitlines()
              if line.endswith("atoms in group neigh_active")]
    assert 50 < n_out < 900                  # disks have left, parked below the floor
    assert len(listed) > 100 and listed[0] == 900 and listed[-1] == n_in
    # the group only shrinks as disks are parked, never below those in play
    assert all(b <= a for a, b in zip(listed, listed[1:]))

"""decks/fluid_hopper.in, the Lennard-Jones liquid of fig 1a draining
through its floor: each exit is logged once, and the neighbour lists of the
atoms in play alone (lammps/neigh_include.in, which keeps the parked atoms
out of the lists' build) drain the liquid as the lists of every atom do.

The two do not give the same bytes (the lists' group comes first in the
atom order, so the forces are summed in another order and the drain's
round-off grows apart from the first exits on): they are two samples of one
drain. Measured on this small pool (792 atoms, 30 x 40 sigma, a = 10,
t = 40 tau after 10 tau at T): n_out over six velocity seeds was
509 497 495 501 495 505 with every atom listed and 510 485 498 493 494 492
with the atoms in play alone, a spread of 5-6 atoms either way. An atom in
play left out of the lists would fall through the liquid; its drain would
lose most of its 792 atoms."""
import numpy as np

from analysis import hopper, trajectory

POOL = {"L": 30, "H": 40, "t_eq": 10, "t_max": 40}
SEEDS = (15485863, 32452843, 49979687)
# three seeds' means differ by about 6/sqrt(3) * sqrt(2) = 5 atoms from
# noise alone: the bound is three times that
N_OUT_MEANS_AGREE = 15


def drain(raw_engine, tmp_path, neigh_include, seed):
    rundir = tmp_path / f"{neigh_include}_{seed}"
    status, text = raw_engine("fluid_hopper.in", "lammps", cwd=rundir,
                              neigh_include=neigh_include, seed=seed, **POOL)
    assert status == 0, text[-2000:]
    (rundir / "screen.log").write_text(text)
    result = trajectory.read_printed_all(rundir, "HOPPER RESULT")
    assert len(result) == 1
    n_out, n_in = int(result[0]["n_out"]), int(result[0]["n_in"])
    exits = hopper.read_exit_log(rundir / "exits.dump")
    listed = [int(line.split()[0]) for line in text.splitlines()
              if line.endswith("atoms in group neigh_active")]
    return n_out, n_in, exits, listed


def test_the_liquid_drains_the_same_with_the_parked_atoms_left_out_of_the_lists(
        raw_engine, tmp_path):
    n_out = {}
    for neigh_include in (0, 1):
        counts = []
        for seed in SEEDS:
            out, left, exits, listed = drain(raw_engine, tmp_path, neigh_include, seed)
            # every exit logged once, and parked
            assert len(exits) == out and len(np.unique(exits[:, 1])) == out
            # the lists' group: the atoms in play, taken again at each parking
            if neigh_include:
                assert len(listed) > 10 and listed[-1] == left
            else:
                assert listed == []
            assert np.median(exits[:, 5]) < 0                # falling when logged (a
            # thermal atom may be rising)
            counts.append(out)
        n_out[neigh_include] = np.mean(counts)
    assert 300 < n_out[0] < 700                              # a drain, not an empty box
    assert abs(n_out[1] - n_out[0]) <= N_OUT_MEANS_AGREE

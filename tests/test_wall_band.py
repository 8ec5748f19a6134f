"""decks/lammps/wall_band.in: the LAMMPS walls of the hopper and the silo
are offered only the disks near them (the band taken at every exit check).
The band must change nothing: the same runs with the walls offered every
disk in play (wall_group inplay, the silo's overlap monitor over all disks)
write the same bytes; and a run whose disks outrun the band's speed bound
is refused, not run on with missed contacts."""
import subprocess

import pytest

from conftest import REPO, SETTLED_D
from workflow import run as runner

OUTPUTS = ("exits.dump", "traj.dump", "overlap.txt", "outlet.dump", "silo.txt")
EVERY_DISK = {"wall_group": "inplay", "overlap_wall_group": "all"}


def engine(deck, where, **variables):
    """(exit status, output) of LAMMPS on decks/`deck` run in `where`."""
    where.mkdir(parents=True)
    cmd, env = runner.engine_command("lammps", 1, REPO / "decks" / deck,
                                     {k: str(v) for k, v in variables.items()})
    done = subprocess.run(cmd, cwd=where, env=env, capture_output=True, text=True,
                          timeout=300)
    return done.returncode, done.stdout + done.stderr


def same_bytes_with_and_without_band(tmp_path, deck, **variables):
    out = {}
    for name, extra in (("band", {}), ("every_disk", EVERY_DISK)):
        status, text = engine(deck, tmp_path / name, **variables, **extra)
        assert status == 0, text[-2000:]
        out[name] = text
    # the band held fewer disks than the scene: it was in use
    held = [int(line.split()[0]) for line in out["band"].splitlines()
            if line.endswith("atoms in group near_walls")]
    assert held and max(held) < 0.5 * variables.get("N", 900)
    compared = 0
    for name in OUTPUTS:
        if (tmp_path / "band" / name).exists():
            assert (tmp_path / "band" / name).read_bytes() == \
                (tmp_path / "every_disk" / name).read_bytes(), name
            compared += 1
    assert compared >= 3


@pytest.mark.parametrize("friction", [{}, {"mu": 0.5, "mu_wall": 0.5}],
                         ids=["papers_rule", "coulomb"])
def test_the_band_changes_no_hopper_output(settled_bed, tmp_path, friction):
    """Frictionless (the paper's rule) and with Coulomb friction, whose wall
    contacts keep a history the band must not cut."""
    bed = settled_bed("lammps") / "bed.data"
    same_bytes_with_and_without_band(tmp_path, "hopper.in", bed=bed, D=SETTLED_D, t_max=0.2, **friction)


def test_the_band_changes_no_silo_output(tmp_path):
    """The silo feeds new disks at its top between checks: the band is taken
    after the feed; its overlap monitor reduces over the band."""
    same_bytes_with_and_without_band(tmp_path, "silo.in", N=1000, width=25, a=10,
                                     t_run=0.05, overlap_every=4)


def test_disks_faster_than_the_speed_bound_are_refused(settled_bed, tmp_path):
    """With vmax far below the speeds of the discharge the band's margin
    (2 vmax exit_every dt) is outrun: the check after the run refuses."""
    bed = settled_bed("lammps") / "bed.data"
    status, text = engine("hopper.in", tmp_path / "r", bed=bed, D=SETTLED_D, t_max=0.3, vmax=0.5)
    assert status == 2
    assert "came within reach of a wall from outside the wall band" in text

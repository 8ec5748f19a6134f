"""decks/lammps/wall_band.in: the LAMMPS walls of the hopper, the silo, the
settling bed and the vibrated beds are offered only the disks near them (the band taken at
every exit check, or every band_every steps: lammps/wall_band_run.in).
The band must change nothing: the same runs with the walls offered every
disk in play (wall_group inplay, the overlap monitor over all disks) write
the same trajectories and exits, byte for byte, and the same overlaps to
round-off (the monitor's max rounds to the precision of its smaller terms,
which the band changes: 1e-16 L); and a run whose disks outrun the band's
speed bound is refused, not run on with missed contacts."""
import re

import numpy as np
import pytest

from analysis import trajectory
from conftest import SETTLED_D
from workflow import decks

OUTPUTS = ("exits.dump", "traj.dump", "outlet.dump", "silo.txt", "vibrate.txt", "contacts.dump",
           "energy.txt", "bed.data")
# the overlap monitor's round-off [L]: a few units in the last place of the
# box's lengths
OVERLAP_ROUND_OFF = 1e-15
EVERY_DISK = {"wall_group": "inplay", "overlap_wall_group": "all"}
# the deck's own default (an internal input: not in the schema)
BAND_EVERY = {"settle": int(decks.scan(decks.DECKS / "settle.in")[0]["band_every"].default)}


def same_bytes_with_and_without_band(raw_engine, tmp_path, deck, n_disks, **variables):
    out = {}
    for name, extra in (("band", {}), ("every_disk", EVERY_DISK)):
        status, text = raw_engine(deck, "lammps", cwd=tmp_path / name, **variables, **extra)
        assert status == 0, text[-2000:]
        # the engine's output where the runner keeps it, for the readers of
        # printed lines (analysis.trajectory.read_printed)
        (tmp_path / name / "screen.log").write_text(text)
        out[name] = text
    # the band held fewer disks than the scene: it was in use
    held = [int(line.split()[0]) for line in out["band"].splitlines()
            if line.endswith("atoms in group near_walls")]
    assert held and max(held) < 0.5 * n_disks
    # parked disks (in group inplay too, far below the floor) are never in it
    # (with half the disks parked, the band would outgrow the disks in play)
    if trajectory.read_printed_lines(tmp_path / "band", "HOPPER RESULT"):
        assert held[-1] <= trajectory.read_printed(tmp_path / "band", "HOPPER RESULT")["n_in"]
    compared = 0
    for name in OUTPUTS:
        if (tmp_path / "band" / name).exists():
            assert (tmp_path / "band" / name).read_bytes() == \
                (tmp_path / "every_disk" / name).read_bytes(), name
            compared += 1
    assert compared >= 2
    band, every = (np.loadtxt(tmp_path / n / "overlap.txt") for n in ("band", "every_disk"))
    assert band.shape == every.shape and len(band) > 10
    assert np.array_equal(band[:, :2], every[:, :2])          # the time, disk-disk
    assert np.abs(band[:, 2] - every[:, 2]).max() <= OVERLAP_ROUND_OFF
    assert every[:, 2].max() > 1e3 * OVERLAP_ROUND_OFF       # disks did touch the walls
    return tmp_path / "band"


@pytest.mark.parametrize("friction", [{}, {"mu": 0.5, "mu_wall": 0.5}],
                         ids=["papers_rule", "coulomb"])
def test_the_band_changes_no_hopper_output(raw_engine, settled_bed, tmp_path, friction):
    """Frictionless (the paper's rule) and with Coulomb friction, whose wall
    contacts keep a history the band must not cut."""
    bed = settled_bed("lammps") / "bed.data"
    # by t = 0.5 about half the disks are parked (which the band must not hold)
    same_bytes_with_and_without_band(raw_engine, tmp_path, "hopper.in", 900, bed=bed,
                                     D=SETTLED_D, t_max=0.5, **friction)


def test_the_band_changes_no_silo_output(raw_engine, tmp_path):
    """The silo feeds new disks at its top between checks: the band is taken
    after the feed; its overlap monitor reduces over the band."""
    band = same_bytes_with_and_without_band(raw_engine, tmp_path, "silo.in", 1000, N=1000,
                                            width=25, a=10, t_run=0.15, overlap_every=4)
    rows_fed = np.loadtxt(band / "silo.txt")[:, 5]
    assert rows_fed[-1] >= 1                                  # the feed ran


def test_the_band_changes_no_jammed_and_tapped_hopper(raw_engine, settled_bed, tmp_path):
    """A 2 D hole with friction jams; the tap that restarts it runs its own
    chunks (discharge.in's stir loop), each followed by the band's check
    and update."""
    bed = settled_bed("lammps", side=20) / "bed.data"
    band = same_bytes_with_and_without_band(raw_engine, tmp_path, "hopper.in", 400, bed=bed,
                                            D=SETTLED_D, a=2, mu=0.5, mu_wall=0.5, n_stirs=1,
                                            t_max=0.8, t_quiet=0.1)
    assert trajectory.read_printed_lines(band, "HOPPER JAM")


def vibrated_band(raw_engine, settled_bed, tmp_path, **inputs):
    bed = settled_bed("lammps") / "bed.data"
    band = same_bytes_with_and_without_band(raw_engine, tmp_path, "vibrate.in", 900, bed=bed,
                                            D=SETTLED_D, H=1.5, overlap_every=20, **inputs)
    return band, trajectory.read_printed(band, "WALL BAND")


def test_the_band_changes_no_vibrated_bed_output(raw_engine, settled_bed, tmp_path):
    """The vibrated beds have no exit checks: their runs go in parts of
    band_every steps, the band checked and taken again between two, through
    the contact window's dump too (fig 7's hot bed at omega = 3000)."""
    band, _ = vibrated_band(raw_engine, settled_bed, tmp_path, A_D=0.2, omega=3000,
                            kT_start=1.4, t_run=0.03, contacts_window=0.01)
    assert (band / "contacts.dump").stat().st_size > 0


def test_the_band_reaches_the_catch_floor_under_the_hole(raw_engine, settled_bed, tmp_path):
    """The disks that fall through the stationary floor's hole land on the
    catch floor 0.3 L below (band_below), out of the floor's own reach."""
    band, printed = vibrated_band(raw_engine, settled_bed, tmp_path, floor="stationary", a=5,
                                  omega=50, kT_start=1.4, t_run=0.25)
    assert printed["below"] == pytest.approx(0.3)
    y = trajectory.read_dump(band / "traj.dump").pos[-1][:, 1]
    landed = (y < -0.3 + SETTLED_D).sum()
    assert landed >= 1                                        # resting on the catch floor


def test_the_band_rises_with_the_moving_floor(raw_engine, settled_bed, tmp_path):
    """The moving floor rises 2 A, far beyond the band's reach from y = 0:
    the band reaches from its highest (band_floor_top)."""
    band, printed = vibrated_band(raw_engine, settled_bed, tmp_path, floor="moving", A_D=3,
                                  omega=30, t_run=0.1)
    floor_y = np.loadtxt(band / "vibrate.txt")[:, 1]
    assert printed["floor_top"] == pytest.approx(6 * SETTLED_D)
    assert floor_y.max() > 2 * printed["reach"]


@pytest.mark.parametrize("frames_per_t", [50, 1000],
                         ids=["default_frames", "frames_shorter_than_a_part"])
def test_the_band_changes_no_settling_output(raw_engine, tmp_path, frames_per_t):
    """The settling bed's frames run in parts of band_every steps and their
    rest, the band taken again after each; a frame shorter than band_every
    (1000 frames per T: about 110 steps) is all rest. The lattice falls from
    the lid onto the floor, through the bands of all four walls."""
    band = same_bytes_with_and_without_band(raw_engine, tmp_path, "settle.in", 900, D=SETTLED_D,
                                            t_max=0.3, overlap_every=200,
                                            frames_per_t=frames_per_t)
    log = (band / "screen.log").read_text()
    assert trajectory.read_printed_lines(band, "SETTLE RESULT")
    # no part of the run went on a band older than band_every steps
    steps = sum(int(n) for n in re.findall(r"Loop time of \S+ on \d+ procs for (\d+) steps", log))
    updates = log.count("atoms in group near_walls")
    assert steps > 10 * BAND_EVERY["settle"] and updates >= steps // BAND_EVERY["settle"]


def test_disks_faster_than_the_speed_bound_are_refused(raw_engine, settled_bed):
    """With vmax far below the speeds of the discharge the band's margin
    (2 vmax exit_every dt) is outrun: the check after the run refuses."""
    bed = settled_bed("lammps") / "bed.data"
    status, text = raw_engine("hopper.in", "lammps", bed=bed, D=SETTLED_D, t_max=0.3, vmax=0.5)
    assert status == 2
    assert "came within reach of a wall from outside the wall band" in text

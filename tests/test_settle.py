"""The settling scene at the paper's parameters (900 disks, e = 0.95, g = 40,
D = 0.03 L, kT = 1), on both engines and on 1 and 2 ranks.

Tolerances: the engines and rank counts use different random streams once
the disks collide (floating-point order differs), so two settled beds are
two samples of one process; they agree when the number of ordered layers
is within 3 (of about 28), the top heights within 0.02 L, and the
coarse-grained density profiles (2 D kernel, below 0.6 L) within 0.03 n_c
on average. Single layers are not compared: a grain boundary moves a few
disks from one band to the next. (Measured: 0.007 between the engines,
0.014 between 1 and 2 ranks; the elastic bed differs by 0.18.)
"""
import numpy as np
import pytest

from analysis import contact, settling, structure, trajectory
from conftest import run_notebook
from workflow import schema



def summarize(rundir):
    record, traj = trajectory.load_run(rundir)
    model = contact.read_contact_model(rundir)
    scene = trajectory.read_printed(rundir, "SETTLE PARAMETERS")
    return {
        "dir": rundir, "model": model,
        "result": trajectory.read_printed(rundir, "SETTLE RESULT"),
        "energy": settling.read_columns(rundir / "energy.txt", 3),
        "overlap": settling.read_columns(rundir / "overlap.txt", 3),
        "bed": settling.bed_summary(traj.pos[-1], traj.radius[-1],
                                    model["D"], scene["L"]),
        "n_frames": traj.n_frames, "n_atoms": traj.n_atoms,
    }


@pytest.fixture(scope="module")
def beds(settled_bed):
    out = {"lammps": summarize(settled_bed("lammps"))}
    out["lammps-np2"] = summarize(settled_bed("lammps", np=2))
    out["liggghts"] = summarize(settled_bed("liggghts"))
    # the elastic contrast runs exactly as long as the inelastic bed took
    out["elastic"] = summarize(settled_bed("lammps", e=1.0,
                                           t_max=out["lammps"]["result"]["t"]))
    return out


@pytest.mark.parametrize("which", ["lammps", "liggghts", "lammps-np2"])
def test_bed_matches_the_paper(beds, which):
    bed = beds[which]
    assert bed["n_atoms"] == 900
    assert bed["result"]["settled"] == 1
    b = bed["bed"]
    assert abs(b["bottom_density_over_nc"] - 1.0) < 0.05  # paper: a few %
    assert b["ordered_layers"] >= 20                       # paper: about 27
    assert 0.6 < b["top_height_over_L"] < 0.9              # paper: 0.85


@pytest.mark.parametrize("which", ["lammps", "liggghts"])
def test_energy_decays_to_rest(beds, which):
    ke = beds[which]["energy"][:, 1]
    limit = beds[which]["result"]["ke_limit"]
    assert ke[-1] < limit
    # after the fall has peaked, it decays on average: each quarter of the
    # remaining run holds less energy than the one before
    rest = ke[np.argmax(ke):]
    quarters = [q.mean() for q in np.array_split(rest, 4)]
    assert np.all(np.diff(quarters) < 0), quarters


@pytest.mark.parametrize("which", ["lammps", "liggghts", "elastic"])
def test_peak_overlap_within_tolerance(beds, which):
    D = beds[which]["model"]["D"]
    overlap = beds[which]["overlap"]
    tolerance = beds[which]["model"]["overlap_tol"] * D   # the deck's own
    assert overlap[:, 1].max() < tolerance  # disk-disk
    assert overlap[:, 2].max() < tolerance  # disk-wall


def test_elastic_disks_stay_a_hot_gas(beds):
    """e = 1 for as long as e = 0.95 needs to settle: the energy stays above
    the initial kT, the bed stays expanded, and it holds far fewer ordered
    layers. (Not none: at g = 40 the column's weight compresses the bottom of
    the hot gas beyond the hard-disk freezing density; see README.)"""
    gas, bed = beds["elastic"], beds["lammps"]
    assert gas["result"]["settled"] == 0
    assert gas["energy"][:, 1].min() > 0.5   # in kT; rest is ~1e-4
    assert gas["energy"][-1, 1] > 1.0        # heated by the fall
    assert gas["bed"]["top_height_over_L"] > bed["bed"]["top_height_over_L"] + 0.1
    assert gas["bed"]["ordered_layers"] < 0.5 * bed["bed"]["ordered_layers"]
    assert gas["bed"]["crystalline_fraction"] < 0.5 * bed["bed"]["crystalline_fraction"]


def profile(bed):
    _, traj = trajectory.load_run(bed["dir"])
    return structure.density_profile(traj.pos[-1][:, 1], bed["model"]["D"],
                                     1.0, 0.6, smoothing=2.0)[1]


@pytest.mark.parametrize("other", ["liggghts", "lammps-np2"])
def test_statistics_agree(beds, other):
    a, b = beds["lammps"]["bed"], beds[other]["bed"]
    assert abs(a["ordered_layers"] - b["ordered_layers"]) <= 3
    assert np.mean(np.abs(profile(beds["lammps"]) - profile(beds[other]))) < 0.03
    assert abs(a["top_height_over_L"] - b["top_height_over_L"]) < 0.02


def test_notebook_runs(settled_bed):
    """notebooks/settle.py on a small bed (144 disks in a 0.4 L box)."""
    small = {"side": 12, "L": 0.4}
    settled = summarize(settled_bed("lammps", **small))
    elastic = summarize(settled_bed("lammps", e=1.0, t_max=settled["result"]["t"],
                                    **small))
    out = run_notebook("settle.py", SETTLED_RUN=str(settled["dir"]),
                       ELASTIC_RUN=str(elastic["dir"]))
    assert "ordered layers: elastic" in out


def test_polydisperse_disks_do_not_crystallize(settled_bed):
    """Diameters spread uniformly over D (1 -+ 0.15) (decks/common/disks.in,
    LAMMPS) frustrate the triangular packing: on the small bed (121 disks,
    cells wide enough for the largest disk)
    the crystalline fraction is less than half the monodisperse bed's
    (measured on 900 disks at the contact model's stiffer default: 26%
    against 88%, with 1 ordered layer
    against 28), and the diameters span the stated range."""
    small = {"side": 11, "L": 0.4}
    mono = summarize(settled_bed("lammps", **small))
    poly_dir = settled_bed("lammps", dispersity=0.15, dispersity_seed=7, **small)
    poly = summarize(poly_dir)
    _, traj = trajectory.load_run(poly_dir)
    d = 2 * traj.radius[-1] / poly["model"]["D"]
    assert d.min() >= 0.85 - 1e-9 and d.max() <= 1.15 + 1e-9
    assert d.max() - d.min() > 0.25  # the draw fills the range
    assert poly["result"]["settled"] == 1
    assert (poly["bed"]["crystalline_fraction"]
            < 0.5 * mono["bed"]["crystalline_fraction"])


@pytest.mark.parametrize("engine", ("lammps", "liggghts"))
def test_a_disk_has_the_mass_of_its_area(settled_bed, shared_scene, engine):
    """Masses from areas (decks/common/disk_masses.in): a disk of diameter d
    has the mass m (d/D)^2, on both engines, as drawn (settle) and as read
    from the bed (a hopper): the engine's total mass equals m sum (d/D)^2 of
    the diameters it dumps, which with equal masses it would not (a 15%
    dispersity adds w^2/3 = 0.75% on average); and the contact model is
    derived for the lightest and the heaviest disk."""
    small = {"side": 10, "dispersity": 0.15, "dispersity_seed": 7}
    bed = settled_bed(engine, D=0.025, **small)
    run = shared_scene("hopper", engine, dispersity=0.15, t_max=0.01,
                       bed={"side": 10, "dispersity_seed": 7})
    for rundir in (bed, run):
        _, traj = trajectory.load_run(rundir)
        masses = trajectory.read_printed(rundir, "DISK MASSES")
        d = 2 * traj.radius[0] / masses["D"]
        assert masses["total"] == pytest.approx(masses["m"] * np.sum(d ** 2), rel=1e-12)
        assert abs(masses["total"] / (masses["m"] * len(d)) - 1) > 1e-3
        spread = trajectory.read_printed(rundir, "CONTACT SPREAD")
        assert spread["m_light"] == pytest.approx(0.85 ** 2)
        assert spread["m_heavy"] == pytest.approx(1.15 ** 2)
        assert spread["e_light_pair"] > 0.95 > spread["e_heavy_wall"]


def test_polydisperse_overlap_monitor_bounds_the_overlap(settled_bed):
    """LAMMPS has no radii per pair in a reduction, so with dispersity > 0 the
    monitor reads the largest normal contact force over kn
    (decks/lammps/overlap_pairs.in), which bounds the overlap from above by
    the dashpot's share, where D minus a distance would read two small
    disks near each other as 0.15 D deep. Both paths in one run of disks of
    one diameter (overlap_force_check 1, at the settling deck's own
    setting), sampled at the same steps: the force path's peak is within
    10% above the exact one (D minus the least centre distance; 0.8%
    measured) and not below it by more than 0.1% (a sample may catch the
    deepest pair receding, its dashpot then pulling); the check's extra
    column leaves the trajectory as it was; and the polydisperse bed's own
    peak stays within tolerance."""
    plain = settled_bed("lammps", side=10)
    checked = settled_bed("lammps", side=10, overlap_force_check=1)
    table = settling.read_columns(checked / "overlap.txt", 4)
    np.testing.assert_array_equal(table[:, :3], settling.read_columns(plain / "overlap.txt", 3))
    exact, force = table[:, 1].max(), table[:, 3].max()
    assert exact > 0
    assert 0.999 <= force / exact < 1.1
    poly = trajectory.read_json(settled_bed("lammps", dispersity=0.15, dispersity_seed=7,
                                            side=10) / "done.json")["peak_overlap"]
    assert not poly["breach"] and poly["disk_disk_over_D"] < poly["overlap_tol"]


@pytest.mark.parametrize("inputs,message", [
    ({"overlap_force_check": 1, "engine": "liggghts"}, "overlap_force_check = 1 is LAMMPS only"),
    ({"overlap_force_check": 1, "dispersity": 0.15, "side": 10}, "needs disks of one diameter"),
])
def test_the_force_path_check_is_refused_where_it_has_nothing_to_check(inputs, message):
    with pytest.raises(schema.ParameterError, match=message):
        schema.Run.make("settle", inputs)

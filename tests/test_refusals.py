"""Bad input and races (issue 15): every refusal clear and early, nothing
silently accepted, no mixed outputs. One test per point of the issue; the
docs' table of refusals (docs/refusals.md) lists the messages."""
import json
import shutil
import subprocess
import sys

import numpy as np
import pytest

from analysis import hopper, trajectory
from conftest import ENGINES, REPO
from workflow import schema

RUN_PY = [sys.executable, "-m", "workflow.run"]
SMALL = {"side": 10}   # 100 disks, settled to rest
# a bed the hopper deck takes as it is: settled at the hopper's own D
HOPPER_BED = {**SMALL, "D": schema.specs("hopper")["D"].default}


def cli(*args, cwd=REPO):
    return subprocess.run(RUN_PY + [str(a) for a in args], cwd=cwd, capture_output=True,
                          text=True, timeout=300)


def one_line(result):
    """A refusal: non-zero exit, one line on stderr, no traceback."""
    lines = result.stderr.strip().splitlines()
    assert result.returncode != 0
    assert len(lines) == 1 and "Traceback" not in result.stderr, result.stderr
    return lines[0]


# ---- 1: two runners, one run directory --------------------------------------------
@pytest.mark.engine
def test_two_runners_never_share_a_directory(tmp_path):
    """Started at the same moment in one directory: one runs, the other is
    refused and told who holds it; the outputs are one run's alone."""
    for attempt in range(4):
        rundir = tmp_path / f"race{attempt}"
        procs = [subprocess.Popen(RUN_PY + ["decks/settle.in", str(rundir), "--quiet",
                                            "-v", "side", "10", "-v", "t_max", "0.3",
                                            "-v", "e", e], cwd=REPO, text=True,
                                  stdout=subprocess.PIPE, stderr=subprocess.PIPE)
                 for e in ("0.5", "0.9")]
        results = [(p.wait(timeout=120), p.stderr.read()) for p in procs]
        codes = sorted(code for code, _ in results)
        assert codes[0] == 0, results
        if codes[1] != 0:   # the second came while the first held the lock
            refused = next(err for code, err in results if code != 0)
            assert "is in use by runner pid" in refused
        record = json.loads((rundir / "done.json").read_text())
        e = record["variables"]["e"]
        energy = np.loadtxt(rundir / "energy.txt", ndmin=2)
        # one run's rows: the time column never goes back (a second series
        # would start again from 0), the frames' steps rise strictly
        assert np.all(np.diff(energy[:, 0]) >= 0)
        traj = trajectory.read_dump(rundir / "traj.dump")
        assert np.all(np.diff(traj.steps) > 0)
        screen = (rundir / "screen.log").read_text()
        assert screen.count("CONTACT MODEL:") == 1 and f"CONTACT MODEL: e {e} " in screen


# ---- 2: undeclared and reserved variables ------------------------------------------
@pytest.mark.parametrize("engine", ENGINES)
@pytest.mark.parametrize("name", ["restitution", "ee"])
def test_undeclared_variables_are_refused(tmp_path, engine, name):
    line = one_line(cli("decks/settle.in", tmp_path / "r", "--engine", engine,
                        "-v", name, "0.5"))
    assert f"-v {name}: not an input of settle.in" in line
    assert not (tmp_path / "r" / "done.json").exists()


@pytest.mark.parametrize("name", ["engine", "decks"])
def test_reserved_variables_are_refused(tmp_path, name):
    line = one_line(cli("decks/settle.in", tmp_path / "r", "-v", name, "liggghts"))
    assert f"-v {name}: reserved" in line


def test_derived_variables_are_refused(tmp_path):
    line = one_line(cli("decks/settle.in", tmp_path / "r", "-v", "dt", "0.001"))
    assert "the deck derives it from its inputs" in line


# ---- 3: raw inputs first ------------------------------------------------------------
@pytest.mark.parametrize("variable,value,message", [
    ("g", "-40", "g = -40 is out of range: g must be a number in [0, inf)"),
    ("side", "0", "side = 0 is out of range"),
    ("seed", "abc", "seed = 'abc' is not valid"),
    ("seed", "0", "seed = '0' is not valid"),
    ("seed", "-5", "seed = '-5' is not valid"),
    ("e", "ten", "e = 'ten' is not valid: e must be a number in (0, 1]"),
])
def test_raw_inputs_are_checked_by_the_runner(tmp_path, variable, value, message):
    line = one_line(cli("decks/settle.in", tmp_path / "r", "-v", variable, value))
    assert message in line
    assert not (tmp_path / "r" / "screen.log").exists()   # no engine started


@pytest.mark.parametrize("engine", ENGINES)
@pytest.mark.parametrize("variables,message", [
    ({"g": -40}, "gravity g = -40 must be >= 0"),
    ({"side": 0}, "lattice side = 0 must be a whole number >= 1"),
    ({"seed": 0}, "seed = 0 must be a whole number >= 1"),
    ({"L": 0}, "box side L = 0 must be > 0"),
])
def test_decks_check_raw_inputs_before_deriving(raw_engine, engine, variables, message):
    """Started by hand, the settling deck refuses a raw input with its own
    guard, before any derived quantity (vmax needs sqrt(g), the lattice
    1/side) can fail on it."""
    status, out = raw_engine("settle.in", engine, **variables)
    assert status != 0 and "GUARD FAILED: " + message in out, out[-400:]
    assert "Sqrt of negative" not in out and "Divide by 0" not in out


# ---- 4: the bed must fit the scene --------------------------------------------------
def test_bed_of_another_diameter_is_refused(settled_bed, tmp_path):
    bed = settled_bed("lammps", **SMALL)
    line = one_line(cli("decks/hopper.in", tmp_path / "h", "-v", "bed", bed / "bed.data",
                        "-v", "D", "0.02"))
    assert "its disks are 0.03 across on average, but this run has D = 0.02" in line


def test_bed_of_another_engine_is_refused(settled_bed, tmp_path):
    bed = settled_bed("lammps", **HOPPER_BED)
    line = one_line(cli("decks/hopper.in", tmp_path / "h", "--engine", "liggghts",
                        "-v", "bed", bed / "bed.data"))
    assert "written by lammps, but this run is on liggghts" in line


def test_bed_without_velocities_is_refused(settled_bed, tmp_path):
    bed = settled_bed("lammps", **HOPPER_BED)
    text = (bed / "bed.data").read_text()
    (tmp_path / "bed.data").write_text(text.split("\nVelocities")[0] + "\n")
    shutil.copy(bed / "screen.log", tmp_path / "screen.log")
    line = one_line(cli("decks/hopper.in", tmp_path / "h", "-v", "bed",
                        tmp_path / "bed.data"))
    assert "has no Velocities section" in line


@pytest.mark.engine
def test_bed_that_did_not_come_to_rest_needs_asking(settled_bed, tmp_path):
    """A settling cut short (settled 0) is refused, unless asked for."""
    hot = settled_bed("lammps", **HOPPER_BED, t_min=0.05, t_max=0.05)
    assert "settled 0" in (hot / "screen.log").read_text()
    line = one_line(cli("decks/hopper.in", tmp_path / "h", "-v", "bed", hot / "bed.data",
                        "-v", "t_max", "0.02"))
    assert "its settling run did not come to rest" in line
    ok = cli("decks/hopper.in", tmp_path / "h", "-v", "bed", hot / "bed.data",
             "-v", "t_max", "0.02", "-v", "allow_unsettled_bed", "1", "--quiet")
    assert ok.returncode == 0, ok.stderr


@pytest.mark.engine
@pytest.mark.parametrize("engine", ENGINES)
def test_deck_checks_the_bed_diameter_itself(settled_bed, raw_engine, engine):
    bed = settled_bed(engine, **SMALL)
    status, out = raw_engine("hopper.in", engine, bed=bed / "bed.data", D=0.02, t_max=0.01)
    assert status != 0 and "GUARD FAILED: the bed disks are" in out, out[-400:]


# ---- 5: a hole no wider than a disk -------------------------------------------------
@pytest.mark.parametrize("a", ["0.5", "0.9", "1.0"])
def test_hole_no_wider_than_a_disk_is_refused(tmp_path, a):
    line = one_line(cli("decks/hopper.in", tmp_path / "h", "-v", "a", a))
    assert "a hole no wider than one disk lets no disk through" in line
    with pytest.raises(schema.ParameterError, match="no wider than one disk"):
        schema.Run.make("hopper", {"a": a})


@pytest.mark.parametrize("engine", ENGINES)
def test_deck_refuses_a_hole_no_wider_than_a_disk(raw_engine, engine):
    status, out = raw_engine("floor_probe.in", engine, a=1.0)
    assert status != 0 and "GUARD FAILED: hole width a = 1" in out


# ---- 6: paths -------------------------------------------------------------------
def test_relative_bed_path_is_read_from_the_callers_directory(settled_bed, tmp_path):
    bed = settled_bed("lammps", **HOPPER_BED)
    shutil.copytree(bed, tmp_path / "mybed")
    ok = cli(REPO / "decks" / "hopper.in", "runs-here/h", "-v", "bed", "mybed/bed.data",
             "-v", "t_max", "0.02", "--quiet", cwd=tmp_path)
    assert ok.returncode == 0, ok.stderr
    record = json.loads((tmp_path / "runs-here/h/done.json").read_text())
    assert record["variables"]["bed"] == str(tmp_path / "mybed" / "bed.data")
    missing = one_line(cli(REPO / "decks" / "hopper.in", "h2", "-v", "bed", "nowhere.data",
                           cwd=tmp_path))
    assert f"no such file (read as {tmp_path / 'nowhere.data'})" in missing


def test_bad_run_directories_get_one_line(tmp_path):
    afile = tmp_path / "afile"
    afile.write_text("x")
    assert "is a file, not a directory" in one_line(cli("decks/collision.in", afile))
    assert "is a file, not a directory" in one_line(cli("decks/collision.in", afile / "r"))
    # a place no one can write, not even root
    assert "cannot create it" in one_line(cli("decks/collision.in", "/proc/hm-test/r"))


def test_a_directory_of_other_files_is_not_cleared(tmp_path):
    (tmp_path / "notes.txt").write_text("mine")
    line = one_line(cli("decks/collision.in", tmp_path))
    assert "holds files that are not a run's" in line
    assert (tmp_path / "notes.txt").read_text() == "mine"


# ---- 7: loaders -------------------------------------------------------------------
@pytest.fixture(scope="module")
def small_discharge(shared_scene):
    return shared_scene("hopper", "lammps", bed=SMALL, a=6, t_max=0.2)


def damaged_copy(src, dst):
    shutil.copytree(src, dst)
    return dst


def cut_at_frame(path, keep_frames):
    frames = path.read_text().split("ITEM: TIMESTEP\n")[1:]
    path.write_text("".join("ITEM: TIMESTEP\n" + f for f in frames[:keep_frames]))


def test_trajectory_cut_at_a_frame_boundary_is_refused(small_discharge, tmp_path):
    d = damaged_copy(small_discharge, tmp_path / "run")
    frames = (d / "traj.dump").read_text().count("ITEM: TIMESTEP")
    cut_at_frame(d / "traj.dump", frames - 3)
    with pytest.raises(trajectory.DataError, match="traj.dump ends at step .* the run went on"):
        trajectory.load_run(d)


def test_half_written_done_json_names_the_file(small_discharge, tmp_path):
    d = damaged_copy(small_discharge, tmp_path / "run")
    text = (d / "done.json").read_text()
    (d / "done.json").write_text(text[:len(text) // 2])
    with pytest.raises(trajectory.DataError, match="done.json: not whole JSON"):
        trajectory.read_run(d)


def test_exit_log_cut_at_a_frame_boundary_names_the_file(small_discharge, tmp_path):
    d = damaged_copy(small_discharge, tmp_path / "run")
    frames = (d / "exits.dump").read_text().count("ITEM: TIMESTEP")
    cut_at_frame(d / "exits.dump", frames // 2)
    with pytest.raises(trajectory.DataError, match="exits.dump"):
        hopper.load(d)


# ---- 10: a rerun never mixes with, nor silently wipes, another run -------------
@pytest.mark.engine
def test_a_rerun_neither_wipes_another_run_nor_leaves_old_outputs(tmp_path):
    """A rerun that a guard refuses is refused before anything: the finished
    run stays whole. Other inputs in the same directory are another run:
    refused unless --replace. A replacing run that fails leaves none of the
    old outputs and no done.json."""
    rundir = tmp_path / "r"
    ok = cli("decks/settle.in", rundir, "-v", "side", "10", "-v", "t_max", "0.2", "--quiet")
    assert ok.returncode == 0 and (rundir / "bed.data").exists()
    refused = cli("decks/settle.in", rundir, "-v", "side", "10", "-v", "t_max", "0.2",
                  "-v", "steps_per_contact", "5", "--quiet")
    assert "refused its input: steps_per_contact = 5 gives dt/tc = 0.2" in one_line(refused)
    assert (rundir / "bed.data").exists() and (rundir / "done.json").exists()
    other = cli("decks/settle.in", rundir, "-v", "side", "10", "-v", "t_max", "0.3", "--quiet")
    assert "holds a finished run of decks/settle.in" in one_line(other)
    assert (rundir / "bed.data").exists() and (rundir / "done.json").exists()
    failed = cli("decks/settle.in", rundir, "-v", "side", "10", "-v", "t_max", "0.2",
                 "-v", "steps_per_contact", "1.2", "-v", "allow_unstable_dt", "1",
                 "--replace", "--quiet")
    assert failed.returncode != 0 and "lammps failed" in failed.stderr
    assert not (rundir / "bed.data").exists() and not (rundir / "done.json").exists()


# ---- 9: dispersity on both engines -----------------------------------------------
@pytest.mark.engine
def test_both_engines_draw_the_same_diameters(settled_bed):
    """decks/common/disks.in's polydisperse draw, the same on LIGGGHTS and
    LAMMPS to the last digit (it was once said to be LAMMPS only)."""
    radii = {}
    for engine in ENGINES:
        bed = settled_bed(engine, dispersity=0.15, dispersity_seed=7, **SMALL)
        radii[engine] = trajectory.read_dump(bed / "traj.dump").radius[0]
    assert len(np.unique(radii["lammps"])) == 100
    assert np.array_equal(radii["lammps"], radii["liggghts"])

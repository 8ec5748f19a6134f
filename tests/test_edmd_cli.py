"""edmd: the command line's contract: refusals, screen lines, checkpoints.

Bad input is refused before any long work with one line
`GUARD FAILED: <input> = <value>: <why>` and exit status 1: the soft
contact model's inputs (edmd/inputs.py SOFT_ONLY) whatever their value,
friction, tapping and contact dumps unless 0 (ZERO_ONLY), unknown names,
values outside the decks' annotated ranges, a lattice D does not fit, a
bed another engine wrote, a hole in the moving floor. A settle run killed
after a checkpoint and resumed as the runner resumes it (workflow/
checkpoint.prepare cuts the outputs back, then -var resume 1) finishes with
whole outputs: every frame once, times increasing.
"""
import json
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from analysis import cost, trajectory
from analysis.settling import read_columns
from conftest import edmd_cli as cli
from edmd import inputs
from workflow import checkpoint, decks, schema
from workflow import run as runner

# the event-driven engine runs in every test here (make test-fast leaves them out)
pytestmark = pytest.mark.engine

REPO = Path(__file__).resolve().parent.parent
DECKS = REPO / "decks"


def refused(out, name):
    lines = out.stdout.splitlines()
    guard = [ln for ln in lines if "GUARD FAILED" in ln]
    assert out.returncode == 1, out.stdout + out.stderr
    assert len(guard) == 1 and guard[0].startswith(f"GUARD FAILED: {name} = "), out.stdout
    assert "Traceback" not in out.stdout + out.stderr
    return guard[0]


@pytest.mark.parametrize("name,value", [("overlap_tol", "0.01"), ("steps_per_contact", "10"),
                                        ("kn", "0"), ("vmax", "15"), ("load_layers", "3"),
                                        ("lammps_pair", "auto"), ("exit_every", "100")])
def test_soft_inputs_are_refused_by_name(tmp_path, name, value):
    scene = "hopper" if name == "exit_every" else "settle"
    line = refused(cli(scene, tmp_path, **{name: value}), name)
    assert "edmd" in line


@pytest.mark.parametrize("name", ["mu", "mu_wall", "mu_roll"])
def test_friction_only_at_zero(tmp_path, name):
    line = refused(cli("settle", tmp_path, **{name: 0.3}), name)
    assert "frictionless" in line or "spin" in line


def test_tapping_and_contact_dumps_are_refused(tmp_path):
    refused(cli("hopper", tmp_path, n_stirs=1), "n_stirs")
    refused(cli("vibrate", tmp_path, contacts_every=10), "contacts_every")


@pytest.mark.parametrize("variables,name", [
    ({"e": 1.5}, "e"), ({"t_c": -1}, "t_c"), ({"e_t": 1.2}, "e_t"), ({"e_t": 0}, "e_t"),
    ({"side": 2.5}, "side"), ({"foo": 1}, "foo"), ({"D": 0.2, "side": 10}, "D"),
    ({"collapse_n": 1}, "collapse_n")])
def test_bad_values_are_refused_by_the_runner(tmp_path, variables, name):
    """The decks' annotated ranges (the schema, before edmd starts) and
    edmd's own scene checks (a lattice D does not fit), through the runner."""
    with pytest.raises(runner.RunError) as err:
        runner.run(DECKS / "settle.in", tmp_path / "run", engine="edmd",
                       variables={k: str(v) for k, v in variables.items()})
    assert name in str(err.value) and "Traceback" not in str(err.value)


def test_the_kernel_checks_its_own_conditions(tmp_path):
    """A restitution outside (0, 1] that reaches edmd anyway, a second
    engine's name, an input left out: refused by name."""
    refused(cli("settle", tmp_path, "-var", "e", "1.5"), "e")
    refused(cli("settle", tmp_path, "-var", "engine", "lammps"), "engine")
    deck = str(DECKS / "settle.in")
    out = subprocess.run([sys.executable, "-m", "edmd", deck, "-var", "e", "0.9"],
                         cwd=tmp_path, capture_output=True, text=True, timeout=300)
    assert out.returncode == 1 and "not given" in out.stdout
    assert "Traceback" not in out.stdout + out.stderr


def test_soft_inputs_are_refused_before_a_run_is_made():
    """schema.Run.make refuses them by name for ENGINE=edmd (the make path)."""
    for name, value in (("overlap_tol", "0.02"), ("mu", "0.3"), ("np", "2")):
        with pytest.raises(schema.ParameterError) as err:
            schema.Run.make("settle", {"engine": "edmd", name: value})
        assert name in str(err.value) and "edmd" in str(err.value)


def test_a_bed_of_another_engine_is_refused(tmp_path):
    bed = tmp_path / "bed.data"
    bed.write_text("LAMMPS data file via write_data, version 22 Jul 2025, timestep = 0\n\n"
                   "1 atoms\n\nAtoms # sphere\n\n1 1 0.025 1 0.5 0.5 0 0 0 0\n\n"
                   "Velocities\n\n1 0 0 0 0 0 0\n")
    line = refused(cli("hopper", tmp_path, bed=bed), "bed")
    assert "not written by edmd" in line


def test_the_moving_floor_has_no_hole(tmp_path):
    refused(cli("vibrate", tmp_path, a=4, floor="moving"), "a")


def test_inputs_module_declares_every_scene():
    """Every input edmd uses is an annotated input of its deck on edmd, none
    of them one it refuses; edmd's own come from decks/edmd/contact.in."""
    for scene in inputs.SCENES:
        declared = decks.inputs(DECKS / f"{scene}.in", "edmd")
        for name in inputs.used(scene):
            assert name in declared and declared[name].annotation, \
                f"{scene}: {name} is not an annotated input of its deck on edmd"
        soft = set(inputs.SOFT_ONLY) | set(inputs.ZERO_ONLY)
        assert not soft & set(inputs.used(scene))
    own = decks.inputs(DECKS / "edmd" / "contact.in", "edmd")
    assert set(inputs.OWN) <= set(own)


def start_engine(cmd, cwd, env) -> subprocess.Popen:
    """The engine at a lower priority than this test, its output discarded:
    on a loaded machine the poll below still sees its checkpoints before it
    finishes (a finished run has removed them), and no full pipe stalls it."""
    return subprocess.Popen(["nice", "-n", "10"] + cmd, cwd=cwd, env=env,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)


def kill_after_checkpoint(proc, rundir, t_min: float) -> None:
    """SIGKILL the engine once its checkpoint has reached t >= t_min. The
    engine is stopped (SIGSTOP) while its checkpoint is read and runs a few
    milliseconds between reads: a small hopper's whole run past t_min took
    40 ms, so a poll that left it running missed it on a loaded machine
    (the engine had finished and removed its checkpoint)."""
    deadline = time.time() + 120
    while time.time() < deadline:
        assert proc.poll() is None, \
            f"the engine ended (status {proc.returncode}) before a checkpoint at t >= {t_min}"
        proc.send_signal(signal.SIGSTOP)
        try:
            ck = checkpoint.read(rundir) if (rundir / "checkpoint.in").exists() else None
        except checkpoint.CheckpointError:
            # stopped between its next checkpoint.in and its removal of the
            # data file the one before named: read again
            ck = None
        if ck and ck["t"] >= t_min:
            break
        proc.send_signal(signal.SIGCONT)
        time.sleep(0.005)
    proc.send_signal(signal.SIGKILL)
    proc.wait()


def test_killed_settle_resumes(tmp_path):
    variables = dict(side=8, D=0.09, t_c=1e-4, ke_rest=1e-3, t_max=1.2, t_min=0.8,
                     checkpoint_every_t=0.1)
    signature = {"deck": str(DECKS / "settle.in"), "engine": "edmd",
                 "variables": {k: str(v) for k, v in variables.items()}}
    checkpoint.prepare(tmp_path, signature)          # writes attempt.json
    cmd, env = runner.engine_command("edmd", 1, DECKS / "settle.in",
                                     {k: str(v) for k, v in variables.items()})
    proc = start_engine(cmd, tmp_path, env)
    kill_after_checkpoint(proc, tmp_path, 0.39)
    assert not (tmp_path / "done.json").exists()
    ck = checkpoint.prepare(tmp_path, signature)      # the runner's resume
    assert ck is not None and ck["step"] > 0
    out = subprocess.run(cmd + ["-var", "resume", "1"], cwd=tmp_path, env=env,
                         capture_output=True,
                         text=True, timeout=300)
    assert out.returncode == 0, out.stdout + out.stderr
    (tmp_path / "screen.log").write_text(out.stdout)
    (tmp_path / "done.json").write_text(json.dumps({"variables": variables}))
    checkpoint.finish(tmp_path, ck)
    _, traj = trajectory.load_run(tmp_path)
    assert np.all(np.diff(traj.steps) == traj.steps[1] - traj.steps[0])
    assert traj.steps[0] == 0 and traj.steps[-1] > ck["step"]
    for name, cols in (("energy.txt", 3), ("overlap.txt", 3), ("events.txt", 10)):
        t = read_columns(tmp_path / name, cols)[:, 0]
        assert np.all(np.diff(t) > 0), name
        assert len(t) == traj.n_frames, name
    events = read_columns(tmp_path / "events.txt", 10)
    assert np.all(np.diff(events[:, 1]) >= 0)       # the counters went on
    assert "SETTLE RESULT: settled" in out.stdout
    assert not list(tmp_path.glob("checkpoint_*.data"))


def test_killed_hopper_resumes(tmp_path):
    """The hopper's checkpoint carries the parked disks and the exit log."""
    bed_dir = tmp_path / "bed"
    bed_dir.mkdir()
    out = cli("settle", bed_dir, side=8, D=0.09, t_c=1e-4, ke_rest=1e-3, t_max=3)
    assert out.returncode == 0, out.stdout
    run = tmp_path / "hopper"
    run.mkdir()
    variables = dict(bed=str(bed_dir / "bed.data"), D=0.09, a=3.5, t_max=1.2, t_c=1e-4,
                     checkpoint_every_t=0.1)
    signature = {"deck": str(DECKS / "hopper.in"), "engine": "edmd",
                 "variables": {k: str(v) for k, v in variables.items()}}
    checkpoint.prepare(run, signature)
    cmd, env = runner.engine_command("edmd", 1, DECKS / "hopper.in",
                                     {k: str(v) for k, v in variables.items()})
    proc = start_engine(cmd, run, env)
    kill_after_checkpoint(proc, run, 0.29)
    ck = checkpoint.prepare(run, signature)
    assert ck is not None
    out = subprocess.run(cmd + ["-var", "resume", "1"], cwd=run, env=env,
                         capture_output=True,
                         text=True, timeout=300)
    assert out.returncode == 0, out.stdout + out.stderr
    (run / "screen.log").write_text(out.stdout)
    (run / "done.json").write_text(json.dumps({"variables": signature["variables"]}))
    checkpoint.finish(run, ck)
    from analysis import hopper
    h = hopper.load(run)                 # conservation across the resume
    assert (h.exits.t < ck["t"]).any() and (h.exits.t > ck["t"]).any()
    assert np.all(np.diff(h.traj.steps) > 0)


@pytest.mark.parametrize("scene,variables", [
    ("settle", dict(side=6, D=0.09, t_max=0.2, t_min=0.1)), ("collision", {})])
def test_a_run_through_the_runner_finishes(tmp_path, scene, variables):
    """The runner starts edmd with every input (its own defaults from
    decks/edmd/contact.in among them) and records the run like any other."""
    runner.run(DECKS / f"{scene}.in", tmp_path / "run", engine="edmd",
                   variables={k: str(v) for k, v in variables.items()})
    done = json.loads((tmp_path / "run" / "done.json").read_text())
    assert done["engine"] == "edmd" and done["engine_version"].startswith("EDMD")
    screen = (tmp_path / "run" / "screen.log").read_text()
    t_c = decks.inputs(DECKS / "edmd" / "contact.in", "edmd")["t_c"].default
    assert f" t_c {float(t_c):g} " in screen
    # the closing line make bench reads: every event is of one kind, and the
    # rate is the count over the loop's seconds
    c = cost.event_counts(tmp_path / "run")
    assert c["events"] > 0 and c["events"] == c["events_total"] == (
        c["collisions_disk_disk"] + c["collisions_disk_wall"] + c["cell_crossings"]
        + c["stale_events"])
    assert c["events_per_second"] == pytest.approx(c["events"] / c["seconds"], rel=1e-4)


def test_the_exit_loops_timing_tables_only_at_zero(tmp_path):
    line = refused(cli("hopper", tmp_path, loop_timing=1), "loop_timing")
    assert "edmd prints none" in line

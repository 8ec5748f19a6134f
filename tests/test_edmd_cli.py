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

from analysis import trajectory
from analysis.settling import read_columns
from edmd import inputs
from workflow import checkpoint

REPO = Path(__file__).resolve().parent.parent
DECKS = REPO / "decks"


def cli(scene, cwd, *args, **variables):
    cmd = [sys.executable, "-m", "edmd", str(DECKS / f"{scene}.in"), *args]
    for k, v in variables.items():
        cmd += ["-var", k, str(v)]
    return subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, timeout=300)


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
    refused(cli("vibrate", tmp_path, contacts_window=0.1), "contacts_window")


@pytest.mark.parametrize("variables,name", [
    ({"e": 1.5}, "e"), ({"t_c": -1}, "t_c"), ({"e_t": 1.2}, "e_t"), ({"e_t": 0}, "e_t"), ({"side": 2.5}, "side"),
    ({"foo": 1}, "foo"), ({"D": 0.2, "side": 10}, "D"), ({"engine": "lammps"}, "engine"),
    ({"collapse_n": 1}, "collapse_n")])
def test_bad_values_are_refused(tmp_path, variables, name):
    refused(cli("settle", tmp_path, **variables), name)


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
    for scene in inputs.SCENES:
        specs = inputs.deck_declarations(DECKS / f"{scene}.in")
        for name in inputs.used(scene):
            assert name in specs, f"{scene}: {name} is not an input of its deck on edmd"
        soft = set(inputs.SOFT_ONLY) | set(inputs.ZERO_ONLY)
        assert not soft & set(inputs.used(scene))
    # edmd's own defaults come from decks/edmd/contact.in, annotated
    own = inputs.own_declarations()
    assert set(inputs.OWN) <= set(own)
    assert all(own[k][1] for k in inputs.OWN)


def test_killed_settle_resumes(tmp_path):
    variables = dict(side=8, D=0.09, t_c=1e-4, ke_rest=1e-3, t_max=1.2, t_min=0.8,
                     checkpoint_every_t=0.1)
    signature = {"deck": str(DECKS / "settle.in"), "engine": "edmd",
                 "variables": {k: str(v) for k, v in variables.items()}}
    checkpoint.prepare(tmp_path, signature)          # writes attempt.json
    cmd = [sys.executable, "-m", "edmd", str(DECKS / "settle.in")]
    for k, v in variables.items():
        cmd += ["-var", k, str(v)]
    proc = subprocess.Popen(cmd, cwd=tmp_path, stdout=subprocess.PIPE, text=True)
    deadline = time.time() + 120
    while time.time() < deadline:
        ck = checkpoint.read(tmp_path) if (tmp_path / "checkpoint.in").exists() else None
        if ck and ck["t"] >= 0.39:
            break
        time.sleep(0.02)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    assert not (tmp_path / "done.json").exists()
    ck = checkpoint.prepare(tmp_path, signature)      # the runner's resume
    assert ck is not None and ck["step"] > 0
    out = subprocess.run(cmd + ["-var", "resume", "1"], cwd=tmp_path, capture_output=True,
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

"""The runner: engines, MPI ranks, failures, and what counts as finished."""
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from analysis import trajectory
from conftest import ENGINES, REPO, runner

RUN_PY = [sys.executable, "-m", "workflow.run"]


@pytest.mark.parametrize("engine", ENGINES)
def test_two_ranks_make_one_two_rank_job(run_scene, engine):
    """NP=2 is one job on a 2-rank grid, not two serial copies (each of
    which would report a 1 by 1 by 1 grid)."""
    rundir = run_scene("collision", engine, np=2)
    record = trajectory.read_run(rundir)
    grid = record["processor_grid"]
    assert grid[0] * grid[1] * grid[2] == 2
    screen = (rundir / "screen.log").read_text()
    assert screen.count("MPI processor grid") == 1
    assert record["engine"] == engine
    assert record["engine_version"].startswith(engine.upper())


def test_lammps_ranks_run_one_thread_each(run_scene, monkeypatch):
    """Snakemake exports OMP_NUM_THREADS = a job's threads (its ranks): a
    2-rank LAMMPS job must still run 1 OpenMP thread a rank, not 2 x 2 on
    2 cores."""
    monkeypatch.setenv("OMP_NUM_THREADS", "2")
    rundir = run_scene("collision", "lammps", np=2)
    assert "2 MPI tasks x 1 OpenMP threads" in (rundir / "screen.log").read_text()


def test_a_single_liggghts_rank_skips_openmpis_probe_of_its_network_layers(monkeypatch):
    """A 1-rank LIGGGHTS run gets OpenMPI's ob1 point-to-point layer (it
    sends no message; the probe of the others took 0.2 s of each start);
    ranks that talk keep OpenMPI's own choice, and a user's setting wins."""
    from workflow import run as wr
    monkeypatch.delenv("OMPI_MCA_pml", raising=False)
    deck = REPO / "decks" / "collision.in"
    assert wr.engine_command("liggghts", 1, deck, {})[1]["OMPI_MCA_pml"] == "ob1"
    assert "OMPI_MCA_pml" not in wr.engine_command("liggghts", 2, deck, {})[1]
    monkeypatch.setenv("OMPI_MCA_pml", "ucx")
    assert wr.engine_command("liggghts", 1, deck, {})[1]["OMPI_MCA_pml"] == "ucx"


@pytest.mark.skipif(len(os.sched_getaffinity(0)) < 2, reason="one core: nothing to share")
def test_liggghts_runs_side_by_side_do_not_share_a_core():
    """OpenMPI binds a run's rank 0 to core 0 unless told not to: two
    1-rank LIGGGHTS runs side by side would then share that core. A
    process started by the runner's launcher may run on every core."""
    from workflow import run as wr
    if not Path(wr.OPENMPI_MPIRUN).exists():
        pytest.skip("no OpenMPI (make liggghts)")
    out = subprocess.run(wr.openmpi_launcher(1) + ["cat", "/proc/self/status"],
                         capture_output=True, text=True, timeout=60).stdout
    allowed = next(line.split()[1] for line in out.splitlines()
                   if line.startswith("Cpus_allowed_list"))
    cores = set()
    for part in allowed.split(","):
        lo, _, hi = part.partition("-")
        cores |= set(range(int(lo), int(hi or lo) + 1))
    assert cores == os.sched_getaffinity(0), allowed


@pytest.mark.engine
@pytest.mark.parametrize("np_ranks", [1, 2])
@pytest.mark.parametrize("engine", ENGINES)
def test_failing_deck_shows_engine_error(tmp_path, engine, np_ranks):
    """A deck that fails mid-way: exit status non-zero, the engine's own
    ERROR line on stderr (LIGGGHTS under MPI included), no done.json."""
    deck = tmp_path / "broken.in"
    deck.write_text(f"include {REPO}/decks/{engine}/setup.in\n"
                    "region box block 0 1 0 1 -0.5 0.5\n"
                    "create_box 2 box\n"
                    "no_such_command 1 2 3\n")
    result = subprocess.run(
        RUN_PY + [str(deck), str(tmp_path / "r"), "--engine", engine,
                  "--np", str(np_ranks), "--quiet"],
        capture_output=True, text=True, timeout=120)
    assert result.returncode != 0
    assert "ERROR: Unknown command: no_such_command" in result.stderr
    assert HINT not in result.stderr
    assert not (tmp_path / "r" / "done.json").exists()


def failing_run(tmp_path, engine, lines: str) -> str:
    """stderr of the runner on a deck that prints a contact model (dt =
    1e-13, vmax 1e9) and then runs `lines`, which fail."""
    deck = tmp_path / "failing.in"
    deck.write_text(f"include {REPO}/decks/{engine}/setup.in\n"
                    "region box block 0 1 0 1 -0.5 0.5\n"
                    "create_box 2 box\n"
                    "variable dt equal 1.0e-13\n"
                    'print "CONTACT MODEL: e 0.95 vmax 1e9 D 0.03 dt ${dt}"\n' + lines)
    result = subprocess.run(
        RUN_PY + [str(deck), str(tmp_path / "r"), "--engine", engine, "--quiet"],
        capture_output=True, text=True, timeout=120)
    assert result.returncode != 0
    return result.stderr


HINT = "outgrew the engine's 32-bit integers"


@pytest.mark.engine
@pytest.mark.parametrize("engine", ENGINES)
def test_a_step_count_too_large_for_the_engine_is_explained(tmp_path, engine):
    """A run length derived from a time step too short for the engine's
    32-bit count (LAMMPS prints the value, LIGGGHTS does not): the failure
    prints the contact model's dt and the inputs it comes from."""
    err = failing_run(tmp_path, engine, "variable steps equal 1.0/${dt}\nrun ${steps}\n")
    assert "Invalid run command N value" in err
    assert HINT in err and "dt = 1e-13" in err and "vmax 1e+09" in err


@pytest.mark.engine
def test_a_dump_interval_too_large_is_explained(tmp_path):
    """LAMMPS's refusal of a dump interval beyond 32 bits gets the hint."""
    err = failing_run(tmp_path, "lammps",
                      "variable every equal 1.0/${dt}\n"
                      "dump d all atom ${every} d.dump\n")
    assert "out of range" in err and HINT in err


@pytest.mark.engine
@pytest.mark.parametrize("lines", ["variable n equal 2.5\nrun ${n}\n", "run -5\n",
                                   "region r block 0 1e400 0 1 -0.5 0.5\n",
                                   "variable big equal 3000000000\n"
                                   "create_atoms 1 random ${big} 12345 NULL\n"])
def test_other_count_and_number_errors_get_no_step_hint(tmp_path, lines):
    """On LAMMPS, a count refused for being a fraction or negative, a
    number out of a double's range, and a count beyond 32 bits that is no
    count of steps (atoms to create) are not a time step too short: no
    hint."""
    err = failing_run(tmp_path, "lammps", lines)
    assert "ERROR" in err and HINT not in err


@pytest.mark.engine
def test_liggghts_count_errors_get_a_hint_that_says_it_may_be_another(tmp_path):
    """LIGGGHTS refuses a negative run as it refuses one too long, without
    the value: the hint says it cannot tell."""
    err = failing_run(tmp_path, "liggghts", "run -5\n")
    assert "Invalid run command N value" in err
    assert "prints no value: if this is a count of steps" in err


LONG_DECK = """# a run that lasts until it is killed
units lj
atom_style atomic
region box block 0 20 0 20 0 20
create_box 1 box
create_atoms 1 random 4000 12345 box
mass 1 1.0
pair_style soft 1.0
pair_coeff * * 1.0
thermo 100
run 100000000
"""


@pytest.mark.engine
def test_killed_run_is_not_done(tmp_path):
    """Kill the runner mid-run: the engine dies with it, no done.json is
    written, and a previous done.json was removed when the run started."""
    deck = tmp_path / "long.in"
    deck.write_text(LONG_DECK)
    rundir = tmp_path / "r"
    rundir.mkdir()
    (rundir / "done.json").write_text("{}")  # a stale record of an old run
    proc = subprocess.Popen(RUN_PY + [str(deck), str(rundir), "--quiet"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    screen = rundir / "screen.log"
    deadline = time.time() + 60
    while time.time() < deadline:
        if screen.exists() and "Step" in screen.read_text():
            break
        time.sleep(0.2)
    else:
        proc.kill()
        pytest.fail("the long run never started")
    assert not (rundir / "done.json").exists()
    proc.send_signal(signal.SIGTERM)
    proc.wait(timeout=30)
    assert proc.returncode != 0
    assert not (rundir / "done.json").exists()
    time.sleep(0.5)
    left = subprocess.run(["pgrep", "-f", str(deck)], capture_output=True)
    assert left.returncode == 1, "the engine outlived the runner"


@pytest.mark.engine
def test_an_engine_left_running_is_not_joined(tmp_path):
    """A runner killed with SIGKILL cannot take its engine down: a new run
    in that directory refuses to start while the old engine's process group
    (engine.pid) lives, and starts once it is gone."""
    rundir = tmp_path / "r"
    rundir.mkdir()
    orphan = subprocess.Popen(["sleep", "60"], start_new_session=True)
    (rundir / runner.ENGINE_PID).write_text(f"{orphan.pid}\n")
    deck = tmp_path / "short.in"
    deck.write_text("print 'SHORT RESULT: ok 1'\n")
    try:
        with pytest.raises(runner.RunError, match="still running"):
            runner.run(deck, rundir, "lammps", 1, echo=None)
    finally:
        orphan.kill()
        orphan.wait()
    runner.run(deck, rundir, "lammps", 1, echo=None)
    assert (rundir / "done.json").exists() and not (rundir / runner.ENGINE_PID).exists()


@pytest.mark.engine
def test_a_rank_that_outlives_its_mpirun_keeps_the_directory(tmp_path):
    """OpenMPI's mpirun moves each rank to a process group of its own, so a
    SIGKILL of mpirun's group leaves the rank running (LIGGGHTS's did, and
    wrote on into its run directory). The rank stays in the engine's
    session: a new run there refuses to start while any process of that
    session lives, and starts once runner.end_session has ended them."""
    rundir = tmp_path / "r"
    rundir.mkdir()
    leader = subprocess.Popen(
        [sys.executable, "-c", "import os, subprocess, time; "
         "subprocess.Popen(['sleep', '60'], preexec_fn=lambda: os.setpgid(0, 0)); "
         "time.sleep(60)"], start_new_session=True)
    (rundir / runner.ENGINE_PID).write_text(f"{leader.pid}\n")
    deck = tmp_path / "short.in"
    deck.write_text("print 'SHORT RESULT: ok 1'\n")
    try:
        def ranks():    # processes of the session in a group of their own
            out = []
            for pid in runner.session_pids(leader.pid):
                try:
                    if pid != leader.pid and os.getpgid(pid) == pid:
                        out.append(pid)
                except ProcessLookupError:
                    pass
            return out
        deadline = time.time() + 10
        while not ranks():      # forked is not enough: it must have left the group
            assert time.time() < deadline
            time.sleep(0.02)
        os.killpg(leader.pid, signal.SIGKILL)               # mpirun's group only
        leader.wait()
        assert runner.session_pids(leader.pid), "the rank did not outlive its leader"
        with pytest.raises(runner.RunError, match="still running"):
            runner.run(deck, rundir, "lammps", 1, echo=None)
    finally:
        ended = runner.end_session(leader.pid)
    assert ended, "runner.end_session left the session running"
    runner.run(deck, rundir, "lammps", 1, echo=None)
    assert (rundir / "done.json").exists() and not (rundir / runner.ENGINE_PID).exists()


@pytest.mark.engine
def test_a_process_the_engine_leaves_behind_ends_with_its_run(tmp_path):
    """An engine that exits leaving a process of its session behind, in a
    process group of its own (as an mpirun killed alone leaves its ranks):
    the runner ends that process before it calls the run finished, and
    removes engine.pid only once the session is empty."""
    rundir = tmp_path / "r"
    marker = f"left-behind-{os.getpid()}-{time.time_ns()}"
    script = tmp_path / "leave.sh"
    script.write_text(f"{sys.executable} -c 'import os, time; os.setpgid(0, 0); "
                      f"time.sleep(60)' {marker} > /dev/null 2>&1 &\n")
    deck = tmp_path / "leave.in"
    deck.write_text(f"shell sh {script}\nprint 'SHORT RESULT: ok 1'\n")
    try:
        runner.run(deck, rundir, "lammps", 1, echo=None)
        assert (rundir / "done.json").exists() and not (rundir / runner.ENGINE_PID).exists()
        left = subprocess.run(["pgrep", "-f", marker], capture_output=True)
        assert left.returncode == 1, "a process of the engine's session outlived its run"
    finally:
        subprocess.run(["pkill", "-KILL", "-f", marker])

"""Run one deck on one engine in its own run directory.

    python -m workflow.run DECK RUNDIR [--engine lammps|liggghts] [--np N]
                          [-v NAME VALUE ...] [--require PATH ...] [--replace] [--quiet]

ENGINE and NP default to the environment variables of the same names
(lammps, 1). The engine runs with RUNDIR as its working directory, so its
output files never collide with another run's; its screen output goes to
RUNDIR/screen.log (the engines' own log files would repeat it). Two variables are
always passed to the deck: ``engine`` and ``decks`` (the absolute path of
decks/, for its include files); neither can be given with -v.

Before the engine starts, everything is checked, and a bad input is refused
with one line naming it and its valid values: the engine, NP and the deck;
every -v NAME must be an input the deck or its includes declare (a
`variable NAME index` line), with a value of its annotated type and range
(workflow.schema); a path input is read relative to the caller's directory;
a settled bed (-v bed FILE) must have been written by the same engine, with
velocities, with disks of the run's diameter D, by a settling run that came
to rest (unless allow_unsettled_bed 1); and the deck's own guards are
evaluated on the values (workflow.guards), so that a guard that would stop
the engine refuses the run before it starts (a run with record_failure 1,
the sweeps that map where runs fail, records the refusal in done.json as
`refused` instead). Then the runner takes an exclusive lock on RUNDIR
(RUNDIR/.lock): a second runner in the same directory is refused and told
who holds it. Under the lock it clears the outputs of an earlier attempt at
the same run (same deck and variables, or the workflow's same run name); a
directory that holds another run is refused unless --replace is given, and
one holding files that are no run's is refused, never cleared. It writes
params.json when the workflow gives it, and starts.

A killed run resumes from its checkpoint, if its deck writes one and it is
run again with the same deck, engine and variables (workflow/checkpoint.py;
done.json then records `resumed_from`). A run counts as finished only when
RUNDIR/done.json exists. It is written (atomically) only after the engine
exited cleanly, so a killed or failed run is never taken for a finished one
and the next build runs it again. done.json records the engine and its
version, the MPI processor grid, the variables, the wall time and the
engine's CPU seconds.

On failure the runner exits non-zero and prints the engine's own error lines
(lines with ERROR), or, when a deck's guard refused an input (GUARD
FAILED), the guard's message alone.
"""
from __future__ import annotations

import argparse
import fcntl
import json
import os
import re
import resource
import signal
import socket
import subprocess
import sys
import sysconfig
import time
from dataclasses import dataclass, field
from pathlib import Path

from workflow import checkpoint
from workflow import decks, guards, schema

REPO = Path(__file__).resolve().parent.parent
DECKS = REPO / "decks"
ENGINES = schema.ENGINES
DONE = "done.json"
PARAMS = "params.json"
SCREEN = "screen.log"
ENGINE_PID = "engine.pid"
LOCK = ".lock"
# what a run directory may hold besides the engine's outputs: a directory
# with none of these and other files in it is not a run directory
RUN_MARKERS = (DONE, PARAMS, SCREEN, LOCK, checkpoint.ATTEMPT)

# Debian's LIGGGHTS is linked against OpenMPI: it must be started by
# OpenMPI's own launcher (MPICH's would start N serial copies).
OPENMPI_MPIRUN = "/usr/bin/mpirun.openmpi"
LIGGGHTS = "/usr/bin/liggghts"

ERROR_LINE = re.compile(r"(ERROR|GUARD FAILED)")
# the input line LAMMPS names beside its error
CONTEXT_LINE = re.compile(r"^Last input line:")
# an engine refusing a count: LAMMPS prints the value and names the input
# line, LIGGGHTS does neither
COUNT_ERRORS_VALUED = (re.compile(r"ERROR: Integer (\S+) in input script .* is out of range"),
                       re.compile(r"ERROR: Expected integer parameter instead of '([^']+)'"),
                       re.compile(r"ERROR: Invalid run command N value: (\S+)"))
COUNT_ERRORS_VALUELESS = (re.compile(r"ERROR: Invalid run command N value \("),
                          re.compile(r"ERROR: Expected integer parameter in input script"))
# the commands whose counts are steps (a run's length, an output's interval)
STEP_COMMANDS = ("run", "dump", "thermo", "restart", "fix")
INT32_MAX = 2**31 - 1
# among the contact model's inputs its time step is derived from (contact_model.in)
DT_INPUTS = ("vmax", "kn", "D", "m", "e", "g", "overlap_tol", "dt_over_tc")
GUARD_LINE = re.compile(r"GUARD FAILED:\s*(.*)")
# lines worth showing as they come: the decks' tagged summaries, warnings
TAGGED_LINE = re.compile(r"^([A-Z][A-Z ]+:|WARNING)")
THERMO_LINE = re.compile(r"^\s*\d+\s+[-+\d.eE]")
PROGRESS_SECONDS = 5.0
GRID_LINE = re.compile(r"(\d+) by (\d+) by (\d+) MPI processor grid")
VERSION_LINE = re.compile(r"^(LAMMPS|LIGGGHTS|EDMD) \((.*)\)\s*$")
# the relative tolerance of a bed's diameters against the run's D
BED_DIAMETER_TOL = 0.02


class RunError(Exception):
    """A run could not be started or did not finish; the message says why."""


def lammps_paths() -> tuple[Path, Path, Path]:
    """The wheel's lmp binary, the MPICH mpirun beside it, and the venv lib/.

    The lmp binary needs libmpi.so.12 from the venv's lib/ on its library
    path; the wheel's own `lmp` wrapper sets it up the same way.
    """
    # the package's directory, not importlib's spec of it: a spec lookup
    # runs the venv's import hook, which loads libmpi into this process
    # (workflow/lammps_mpi_preload.pth), which the runner does not need
    package = Path(sysconfig.get_paths()["purelib"]) / "lammps"
    if not (package / "__init__.py").is_file():
        raise RunError("the lammps wheel is not installed in this Python "
                       f"({sys.executable}); run `make venv`")
    lmp = package / "lmp"
    mpirun = Path(sys.executable).parent / "mpirun"
    libdir = Path(sys.prefix) / "lib"
    for path in (lmp, mpirun, libdir / "libmpi.so.12"):
        if not path.exists():
            raise RunError(f"missing {path}: reinstall with `make venv`")
    return lmp, mpirun, libdir


def engine_command(engine: str, np_ranks: int, deck: Path,
                   variables: dict[str, str]) -> tuple[list[str], dict]:
    """The command line and environment that run `deck` on `engine`."""
    if engine == schema.HARD_ENGINE:
        variables = hard_disk_inputs(deck, variables)
    deck_vars = {"engine": engine, "decks": str(DECKS), **variables}
    var_args = [a for k, v in deck_vars.items() for a in ("-var", k, str(v))]
    env = dict(os.environ)
    if engine == schema.HARD_ENGINE:
        # edmd is a Python package of this repository; the run directory is
        # its working directory, so the repository goes on its path
        env["PYTHONPATH"] = os.pathsep.join(
            p for p in (str(REPO), env.get("PYTHONPATH", "")) if p)
        return [sys.executable, "-m", "edmd", str(deck)] + var_args, env
    if engine == "lammps":
        lmp, mpirun, libdir = lammps_paths()
        env["LD_LIBRARY_PATH"] = os.pathsep.join(
            p for p in (str(libdir), env.get("LD_LIBRARY_PATH", "")) if p)
        # one thread a rank: Snakemake exports OMP_NUM_THREADS = the job's
        # threads (= its ranks), which gave each of 2 ranks 2 threads
        env["OMP_NUM_THREADS"] = "1"
        # no log file: the runner keeps the whole output in screen.log
        exe = [str(lmp), "-in", str(deck), "-log", "none", "-nocite"]
        launcher = [str(mpirun), "-n", str(np_ranks)] if np_ranks > 1 else []
    else:
        for path in (LIGGGHTS, OPENMPI_MPIRUN):
            if not Path(path).exists():
                raise RunError(f"missing {path}: install LIGGGHTS with "
                               "`make liggghts`")
        # LIGGGHTS writes its error and calls MPI_Abort; with a piped stdout
        # the message would die in the stdio buffer, so stdout is line-buffered.
        exe = ["stdbuf", "-oL", "-eL", LIGGGHTS, "-in", str(deck),
               "-log", "none"]
        launcher = openmpi_launcher(np_ranks)
        # containers often forbid the cross-memory attach OpenMPI tries first
        env.setdefault("OMPI_MCA_btl_vader_single_copy_mechanism", "none")
        if np_ranks == 1:
            # a single rank sends no message, so its point-to-point layer
            # does not matter; left to choose, OpenMPI probes its cm (ofi,
            # psm) and ucx layers first, which took 0.2 s of every start
            # (measured: mpirun -np 1 liggghts on an empty deck 0.40 s, 0.19 s
            # with ob1, the layer it chose anyway). Ranks that talk keep
            # OpenMPI's choice (a cluster's ucx).
            env.setdefault("OMPI_MCA_pml", "ob1")
    return launcher + exe + var_args, env


def openmpi_launcher(np_ranks: int) -> list[str]:
    """OpenMPI's mpirun for LIGGGHTS. Unbound: by default each mpirun binds
    its rank 0 to core 0, so two runs side by side (CORES) shared one core
    and each took twice as long (measured: two 1-rank settling runs 13.5 s
    together, 7.7 s unbound, 6.1 s alone)."""
    return [OPENMPI_MPIRUN, "--allow-run-as-root", "--oversubscribe", "--bind-to", "none",
            "-np", str(np_ranks)]


def hard_disk_inputs(deck: Path, variables: dict[str, str]) -> dict[str, str]:
    """Every input of `deck` on edmd that has a value, given (checked) or
    the deck's default: edmd reads no deck, so it takes them all from here.
    The soft-contact inputs edmd refuses are left out at their defaults
    (Run.make refuses them when given: schema.check_hard)."""
    from edmd import inputs as hard
    declared = decks.inputs(deck, schema.HARD_ENGINE)
    specs = {k: schema.Spec.from_declaration(d) for k, d in declared.items() if d.annotation}
    values = schema.resolve(specs, {k: v for k, v in variables.items() if k in specs},
                            schema.HARD_ENGINE)
    values.update(variables)
    return {k: v for k, v in values.items()
            if v is not None and k not in decks.RESERVED
            and (k in variables or (k not in hard.SOFT_ONLY and k not in hard.ZERO_ONLY))}


# ---- checks before anything starts ------------------------------------------------
def check_variables(deck: Path, engine: str, variables: dict[str, str]) -> dict[str, str]:
    """The variables as the engine will get them (paths made absolute, numbers
    canonical), or RunError for a name the deck does not declare as an
    input, a reserved name, or a value outside its annotated range."""
    for name in variables:
        if name in decks.RESERVED:
            raise RunError(f"-v {name}: reserved, the runner sets it "
                           + ("(use --engine)" if name == "engine" else "(decks/)"))
    declared = decks.inputs(deck, engine)
    derived = decks.derived(deck, engine)
    out = dict(variables)
    for name in variables:
        if name not in declared:
            why = ("the deck derives it from its inputs" if name in derived else
                   "neither the deck nor its includes declare it")
            raise RunError(f"-v {name}: not an input of {deck.name} ({why}); "
                           f"its inputs: {', '.join(sorted(declared))}")
    values = {k: d.default for k, d in declared.items()}
    try:
        specs = {k: schema.Spec.from_declaration(d) for k, d in declared.items()
                 if d.annotation}
        resolved = schema.resolve(specs, {k: v for k, v in variables.items() if k in specs},
                                  engine)
    except schema.ParameterError as err:
        raise RunError(str(err)) from None
    out.update({k: resolved[k] for k in variables if k in specs})
    values.update({k: v for k, v in resolved.items() if v is not None})
    for name in variables:
        if declared[name].annotation == "path":
            path = Path(out[name]).expanduser()
            path = path if path.is_absolute() else Path.cwd() / path
            if not path.is_file():
                raise RunError(f"-v {name} {variables[name]}: no such file "
                               f"(read as {path})")
            out[name] = str(path.resolve())
    if "bed" in out and declared.get("bed") and declared["bed"].annotation == "path":
        check_bed(Path(out["bed"]), engine, values, out)
    return out


def check_default_paths(deck: Path, engine: str, variables: dict[str, str],
                        rundir: Path) -> None:
    """RunError for a file input left at its default: the engine would read
    it from its working directory, the run directory, which the runner
    clears of old outputs first and in which no file is checked as -v NAME
    FILE is (check_variables, check_bed). A default of `none` is no file:
    the deck reads one only when given it."""
    for name, d in decks.inputs(deck, engine).items():
        if d.annotation == "path" and name not in variables and d.default \
                and d.default != "none":
            raise RunError(f"{deck.name} reads {name} from a file: give -v {name} FILE "
                           f"(its default, {d.default} in the run directory {rundir}, is "
                           "not checked or kept)")


def guard_refusal(deck: Path, engine: str, variables: dict[str, str]) -> str | None:
    """The message of the deck's first guard that refuses these variables
    (checked by check_variables first), judged before the engine starts
    (workflow.guards), or None."""
    declared = decks.inputs(deck, engine)
    specs = {k: schema.Spec.from_declaration(d) for k, d in declared.items() if d.annotation}
    values = schema.resolve(specs, {k: v for k, v in variables.items() if k in specs}, engine)
    values.update({k: v for k, v in variables.items() if k not in specs})
    found = guards.refusal(deck, engine, values)
    return None if found is None else found.message


def check_bed(bed: Path, engine: str, values: dict, given: dict) -> None:
    """Refuse a settled bed this run cannot start from: written by another
    engine, without velocities, with disks of another diameter than the run's
    D, or from a settling run that did not come to rest (unless
    allow_unsettled_bed is 1)."""
    text = bed.read_text(errors="replace")
    first = text.split("\n", 1)[0]
    # both write "LAMMPS data file via write_data, version ..."; LIGGGHTS's
    # version names it
    writer = None if not first.startswith("LAMMPS data file") else \
        "liggghts" if "LIGGGHTS" in first else "edmd" if "EDMD" in first else "lammps"
    if writer is None:
        raise RunError(f"-v bed {bed}: not a data file written by write_data "
                       f"(first line: {first[:60]!r})")
    if writer != engine:
        raise RunError(f"-v bed {bed}: written by {writer}, but this run is on {engine}: "
                       f"settle the bed on {engine}")
    if "\nVelocities" not in text:
        raise RunError(f"-v bed {bed}: the data file has no Velocities section")
    diameters = _bed_diameters(text, bed)
    D = float(given.get("D", values.get("D") or "nan"))
    mean = sum(diameters) / len(diameters)
    if abs(mean / D - 1.0) > BED_DIAMETER_TOL:
        raise RunError(f"-v bed {bed}: its disks are {mean:.4g} across on average, but "
                       f"this run has D = {D:g} (they must agree within "
                       f"{100 * BED_DIAMETER_TOL:g}%): settle a bed with D = {D:g}")
    allow = str(given.get("allow_unsettled_bed", values.get("allow_unsettled_bed") or 0))
    if allow not in ("1", "1.0"):
        screen = bed.parent / SCREEN
        lines = [ln for ln in screen.read_text(errors="replace").splitlines()
                 if ln.startswith("SETTLE RESULT:")] if screen.is_file() else []
        if not lines:
            raise RunError(f"-v bed {bed}: no record that it came to rest (no SETTLE "
                           f"RESULT in {screen}); pass -v allow_unsettled_bed 1 to use "
                           "it anyway")
        if "settled 1" not in lines[-1]:
            raise RunError(f"-v bed {bed}: its settling run did not come to rest "
                           f"({lines[-1].split(':', 1)[1].strip()}); settle it longer "
                           "(t_max) or pass -v allow_unsettled_bed 1")


def _bed_diameters(text: str, bed: Path) -> list[float]:
    """The diameters of a data file's Atoms section (atom style sphere,
    LAMMPS: id type diameter density x y z; granular, LIGGGHTS: the same)."""
    head, sep, rest = text.partition("\nAtoms")
    if not sep:
        raise RunError(f"-v bed {bed}: the data file has no Atoms section")
    out = []
    for line in rest.split("\n")[1:]:
        words = line.split("#", 1)[0].split()
        if not words:
            if out:
                break
            continue
        try:
            out.append(float(words[2]))
        except (IndexError, ValueError):
            raise RunError(f"-v bed {bed}: cannot read the diameter on the Atoms "
                           f"line {line.strip()[:60]!r}") from None
    if not out:
        raise RunError(f"-v bed {bed}: the Atoms section is empty")
    return out


def validate(engine: str, np_ranks: int, deck: Path, requires: list[Path]):
    """Refuse bad runner input before anything starts."""
    if engine not in ENGINES:
        raise RunError(f"unknown ENGINE={engine!r}: choose one of "
                       f"{', '.join(ENGINES)}")
    if np_ranks < 1:
        raise RunError(f"NP={np_ranks} must be a whole number >= 1")
    if not deck.is_file():
        raise RunError(f"missing input file: deck {deck}")
    for path in requires:
        if not path.exists():
            raise RunError(f"missing input file: {path}")
        if path.is_dir() and not (path / DONE).exists():
            raise RunError(f"input run {path} has not finished "
                           f"(no {DONE}): run it first")


def prepare_rundir(rundir: Path) -> None:
    """Create RUNDIR, or refuse (one line) a path that is a file, lies under
    a file, or cannot be written."""
    for parent in [rundir, *rundir.parents]:
        if parent.exists() and not parent.is_dir():
            raise RunError(f"run directory {rundir}: {parent} is a file, not a directory")
    try:
        rundir.mkdir(parents=True, exist_ok=True)
    except OSError as err:
        raise RunError(f"run directory {rundir}: cannot create it ({err.strerror})") from None
    if not os.access(rundir, os.W_OK | os.X_OK):
        raise RunError(f"run directory {rundir}: not writable")


class RunLock:
    """An exclusive lock on a run directory (flock on RUNDIR/.lock), held
    while the run lasts; the lock file names its holder. The kernel drops
    it when the holder dies, however it dies."""

    def __init__(self, rundir: Path):
        self.path = rundir / LOCK
        self.fd = None

    def __enter__(self):
        try:
            self.fd = os.open(self.path, os.O_RDWR | os.O_CREAT, 0o644)
        except OSError as err:
            raise RunError(f"run directory {self.path.parent}: cannot create its lock "
                           f"({err.strerror})") from None
        try:
            fcntl.flock(self.fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            # the holder writes its name just after it took the lock
            holder = ""
            for _ in range(40):
                holder = self.path.read_text().strip()
                if holder:
                    break
                time.sleep(0.025)
            holder = holder or "another runner"
            os.close(self.fd)
            self.fd = None
            raise RunError(f"run directory {self.path.parent} is in use by {holder}: "
                           "two runs never share a directory; wait for it or stop it") from None
        os.ftruncate(self.fd, 0)
        os.write(self.fd, (f"runner pid {os.getpid()} on {socket.gethostname()}, "
                           f"started {time.strftime('%Y-%m-%dT%H:%M:%S%z')}\n").encode())
        return self

    def __exit__(self, *exc):
        if self.fd is not None:
            os.ftruncate(self.fd, 0)
            fcntl.flock(self.fd, fcntl.LOCK_UN)
            os.close(self.fd)
        return False


def session_pids(sid: int) -> list[int]:
    """The processes of session `sid` (Linux /proc). The runner starts each
    engine in a session of its own, and every process of the MPI job stays
    in it: OpenMPI's mpirun moves each rank to a process group of its own
    (measured: LIGGGHTS's rank outlived a SIGKILL of mpirun's group and
    wrote on), but not out of the session."""
    if not Path("/proc/self/stat").exists():
        # no /proc (BSD, macOS): pgrep reads the session from the kernel
        found = subprocess.run(["pgrep", "-s", str(sid)], capture_output=True, text=True)
        return [int(p) for p in found.stdout.split()]
    pids = []
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            # bytes: a command name cut at 15 bytes may not be UTF-8
            fields = stat.read_bytes().rpartition(b")")[2].split()
        except OSError:
            continue            # the process ended while the list was read
        # after the command: state, ppid, pgrp, session
        if len(fields) > 3 and fields[0] != b"Z" and int(fields[3]) == sid:
            pids.append(int(stat.parent.name))
    return pids


def session_alive(sid: int) -> bool:
    """Whether any process of the engine's session `sid` runs."""
    return bool(session_pids(sid))


def end_session(sid: int, timeout: float = 10.0) -> bool:
    """SIGKILL every process left of session `sid` (an engine's MPI job,
    its ranks included) until none is; False if some process of it still
    runs after `timeout` seconds."""
    deadline = time.time() + timeout
    while pids := session_pids(sid):
        if time.time() > deadline:
            return False
        for pid in pids:
            try:
                os.kill(pid, signal.SIGKILL)
            except (ProcessLookupError, PermissionError):
                pass
        time.sleep(0.05)
    return True


def refuse_if_engine_alive(rundir: Path) -> None:
    """Raise RunError if the engine of an earlier run in `rundir` is still
    running (its runner, or its mpirun, was killed without passing the
    signal on): two engines would write the same files."""
    pidfile = rundir / ENGINE_PID
    try:
        sid = int(pidfile.read_text())
    except (FileNotFoundError, ValueError):
        return
    if not session_alive(sid):
        pidfile.unlink(missing_ok=True)
        return
    raise RunError(f"an engine of an earlier run (session {sid}) is still "
                   f"running in {rundir}: stop it (pkill -KILL -s {sid}) or wait for it")


def clear_outputs(rundir: Path) -> None:
    """Remove what an earlier run left in RUNDIR (but the lock); refuse a
    directory that holds files but no sign of a run."""
    entries = [p for p in rundir.iterdir() if p.name != LOCK]
    if entries and not any((rundir / m).exists() for m in RUN_MARKERS if m != LOCK):
        raise RunError(f"run directory {rundir} holds files that are not a run's "
                       f"({entries[0].name}, ...): choose a new or empty directory")
    for p in entries:
        if p.is_dir():
            continue
        p.unlink()


def write_json_atomic(path: Path, data: dict):
    """Write JSON so that readers see the old file or the whole new one."""
    tmp = path.with_name(f".{path.name}.tmp{os.getpid()}")
    tmp.write_text(json.dumps(data, indent=2, sort_keys=True) + "\n")
    os.replace(tmp, path)


def refusal(errors: list[str]) -> str | None:
    """The guard's message if a deck refused an input, else None."""
    for line in errors:
        if m := GUARD_LINE.search(line):
            return m.group(1).strip()
    return None


def run(deck: Path, rundir: Path, engine: str = "lammps", np_ranks: int = 1,
        variables: dict[str, str] | None = None,
        requires: list[Path] = (), echo=print, params: dict | None = None,
        record_failure: bool = False, replace: bool = False) -> dict:
    """Run `deck` in `rundir`; return the done.json record, or raise RunError.

    `echo` receives the progress: the deck's tagged lines (CONTACT MODEL:,
    ... RESULT:), warnings, errors, and the latest thermo line every
    PROGRESS_SECONDS; pass None for silence. The whole output is in
    RUNDIR/screen.log. The engine's exit status, its error lines and the
    rundir are in the RunError message. `params` (the workflow's record of
    the run) is written to RUNDIR/params.json before the engine starts.
    With record_failure, an engine that fails, or a deck's guard that
    refuses the input, is a finished measurement (a sweep that maps where
    runs fail): done.json records the failure (`failed`; a guard's refusal
    also as `refused`, its message). `replace` lets the run replace another
    run's outputs in RUNDIR.
    """
    variables = {k: str(v) for k, v in (variables or {}).items()}
    deck = Path(deck).resolve()
    validate(engine, np_ranks, deck, [Path(p) for p in requires])
    variables = check_variables(deck, engine, variables)
    refused = guard_refusal(deck, engine, variables)
    if refused and not record_failure:
        raise RunError(f"{deck.name} refused its input: {refused}")
    rundir = Path(rundir).absolute()
    check_default_paths(deck, engine, variables, rundir)
    prepare_rundir(rundir)
    with RunLock(rundir):
        refuse_if_engine_alive(rundir)
        signature = {"deck": str(deck), "engine": engine, "variables": variables}
        if not replace:
            refuse_another_run(rundir, signature, params)
        (rundir / DONE).unlink(missing_ok=True)
        if not checkpoint.resumable(rundir, signature):
            clear_outputs(rundir)
        # a killed run of the same deck, engine and variables that left a
        # checkpoint goes on from it (workflow/checkpoint.py)
        resumed = checkpoint.prepare(rundir, signature)
        if params is not None:
            write_json_atomic(rundir / PARAMS, params)
        if refused:
            return finish(rundir, deck, engine, np_ranks, variables, None,
                          Outcome(refused=refused))
        outcome = _launch(deck, rundir, engine, np_ranks, variables, echo, resumed)
        if outcome.failure(deck, engine, rundir) and not record_failure:
            raise RunError(outcome.failure(deck, engine, rundir))
        # read once: done.json records the peaks of a failed run too
        outcome.peaks = overlap_peaks(rundir)
        breach = None if outcome.failure(deck, engine, rundir) else \
            breach_failure(outcome.peaks)
        if breach and not record_failure:
            raise RunError(f"{rundir}: {breach}")
        outcome.breach = breach
        return finish(rundir, deck, engine, np_ranks, variables, resumed, outcome)


def refuse_another_run(rundir: Path, signature: dict, params: dict | None) -> None:
    """RunError if RUNDIR holds the record of another run than this one: a
    params.json of another scene or name (the workflow's), or a done.json of
    another deck, engine or variables. A rerun of the same run replaces its
    own outputs; another run's are never wiped without --replace."""
    if params is not None and (rundir / PARAMS).is_file():
        try:
            old = json.loads((rundir / PARAMS).read_text())
        except json.JSONDecodeError:
            old = {}
        mine, theirs = (params.get("scene"), params.get("name")), \
            (old.get("scene"), old.get("name"))
        if None not in theirs and theirs != mine:
            raise RunError(f"run directory {rundir} holds the run {theirs[0]}/{theirs[1]} "
                           f"(its params.json), not {mine[0]}/{mine[1]}: refusing to replace "
                           "it (pass --replace to do so)")
    if (rundir / DONE).is_file():
        try:
            old = json.loads((rundir / DONE).read_text())
        except json.JSONDecodeError:
            return          # a half-written record is no finished run
        if not isinstance(old, dict) or "deck" not in old:
            return          # no record of a run: nothing of a run to keep
        deck = Path(signature["deck"])
        rel = str(deck.relative_to(REPO)) if deck.is_relative_to(REPO) else str(deck)
        same = (old.get("deck") == rel and old.get("engine") == signature["engine"]
                and (params is not None or old.get("variables") == signature["variables"]))
        if not same:
            raise RunError(f"run directory {rundir} holds a finished run of "
                           f"{old.get('deck')} on {old.get('engine')} with other inputs "
                           f"(its done.json): refusing to replace it (pass --replace "
                           "to do so)")


@dataclass
class Outcome:
    """What the engine did: exit status, error lines, what it printed of
    itself, its wall and CPU seconds; or a guard's refusal before it ran."""

    status: int = 0
    errors: list = field(default_factory=list)
    version: str | None = None
    grid: list | None = None
    wall: float = 0.0
    cpu: float = 0.0
    command: list = field(default_factory=list)
    refused: str | None = None
    breach: str | None = None
    peaks: dict | None = None       # overlap_peaks of its run directory

    def failure(self, deck: Path, engine: str, rundir: Path) -> str | None:
        """The failure's one-paragraph description, or None."""
        guard = self.refused or refusal(self.errors)
        if guard:
            return f"{deck.name} refused its input: {guard}"
        if self.status == 0 and not self.errors:
            return self.breach
        shown = "\n  ".join(self.errors) or ("(the engine printed no error line; "
                                              f"see {rundir / SCREEN})")
        hint = overflow_hint(self.errors, contact_model(rundir))
        return (f"{engine} failed in {rundir} ({exit_status(self.status)}):\n  {shown}"
                + (f"\n{hint}" if hint else ""))


def overflow_hint(errors: list[str], model: dict | None) -> str | None:
    """Why an engine refused a count of steps (a dump's interval, a run's
    length) that outgrew its 32-bit integers, in the contact model's terms;
    None for any other error, or without a contact model (model: the
    numbers of its CONTACT MODEL line). On LAMMPS the count must exceed
    2^31 - 1 in a command that counts steps; LIGGGHTS prints neither, so
    its hint says it may be another count."""
    if model is None or "dt" not in model:
        return None
    context = [line.split(":", 1)[1].split() for line in errors if CONTEXT_LINE.match(line)]
    command = context[0][0] if context and context[0] else None
    valued = [m.group(1) for line in errors for pattern in COUNT_ERRORS_VALUED
              if (m := pattern.search(line))]
    if valued:
        if command not in STEP_COMMANDS or not engine_number(valued[0]) > INT32_MAX:
            return None     # another count, or one refused as a fraction or a negative
        lead = "a count of steps outgrew the engine's 32-bit integers"
    elif any(pattern.search(line) for line in errors for pattern in COUNT_ERRORS_VALUELESS):
        lead = ("the engine prints no value: if this is a count of steps, it outgrew the "
                "engine's 32-bit integers")
    else:
        return None
    given = ", ".join(f"{k} {model[k]:g}" for k in DT_INPUTS if k in model)
    return (f"  {lead}: the contact model's time step dt = {model['dt']:g} is that short "
            f"({given}, among others; decks/common/contact_model.in derives dt from "
            "them, and a scene may derive vmax from its own speeds)")


def engine_number(text: str) -> float:
    """text as a number, nan when it is none (an engine's own spelling)."""
    try:
        return float(text)
    except ValueError:
        return float("nan")


def contact_model(rundir: Path) -> dict | None:
    """The numbers of the run's CONTACT MODEL line (screen.log), None when
    it printed none (LAMMPS's own benchmarks, the Lennard-Jones liquid)."""
    from analysis import printed
    try:
        return printed.read_printed(rundir, "CONTACT MODEL")
    except printed.DataError:
        return None


def exit_status(status: int) -> str:
    """An engine's exit status in words: a signal by its name and meaning."""
    if status >= 0:
        return f"exit status {status}"
    try:
        sig = signal.Signals(-status)
    except ValueError:
        return f"killed by signal {-status}"
    meaning = signal.strsignal(sig) or sig.name
    hint = {signal.SIGXFSZ: ": a file reached the size limit (ulimit -f)",
            signal.SIGXCPU: ": the CPU time limit (ulimit -t)",
            signal.SIGKILL: ": killed (out of memory, or by hand)"}.get(sig, "")
    return f"killed by signal {sig.name} ({meaning}){hint}"


def _launch(deck, rundir, engine, np_ranks, variables, echo, resumed) -> Outcome:
    if resumed:
        if echo:
            echo(f"[{rundir.name}] resuming from the checkpoint at step "
                 f"{resumed['step']} (t = {resumed['t']:g})")
        if (rundir / SCREEN).exists():
            os.replace(rundir / SCREEN, rundir / f"{SCREEN}.before_step{resumed['step']}")
    cmd, env = engine_command(engine, np_ranks, deck,
                              {**variables, "resume": 1} if resumed else variables)
    start = time.time()
    cpu_before = resource.getrusage(resource.RUSAGE_CHILDREN)
    with open(rundir / SCREEN, "w") as screen:
        proc = subprocess.Popen(cmd, cwd=rundir, env=env, text=True,
                                stdout=subprocess.PIPE, errors="replace",
                                stderr=subprocess.STDOUT,
                                start_new_session=True)
        # the engine's session (and its leader's process group), for a later
        # run in this directory to see whether it outlived a runner killed
        # with SIGKILL
        (rundir / ENGINE_PID).write_text(f"{proc.pid}\n")
        outcome = _follow(proc, screen, rundir, echo)
    cpu_after = resource.getrusage(resource.RUSAGE_CHILDREN)
    outcome.wall = time.time() - start
    outcome.cpu = (cpu_after.ru_utime - cpu_before.ru_utime) + \
        (cpu_after.ru_stime - cpu_before.ru_stime)
    outcome.command = cmd
    return outcome


def _follow(proc, screen, rundir: Path, echo) -> Outcome:
    """Copy the engine's output to screen.log, echo its tagged lines, and
    pass a SIGINT or SIGTERM of the runner on to the whole MPI job."""
    def stop(signum, _frame):
        try:
            os.killpg(proc.pid, signal.SIGTERM)
        except ProcessLookupError:
            pass
        signal.signal(signum, signal.SIG_DFL)
        os.kill(os.getpid(), signum)

    out = Outcome()
    last_progress = time.time()
    previous = {s: signal.signal(s, stop) for s in (signal.SIGINT, signal.SIGTERM)}
    try:
        for line in proc.stdout:
            screen.write(line)
            if match := GRID_LINE.search(line):
                out.grid = [int(n) for n in match.groups()]
            if out.version is None and (match := VERSION_LINE.match(line)):
                out.version = f"{match.group(1)} {match.group(2)}"
            if (ERROR_LINE.search(line) or CONTEXT_LINE.match(line)) and len(out.errors) < 20:
                out.errors.append(line.rstrip())
            if echo and (TAGGED_LINE.match(line) or ERROR_LINE.search(line)
                         or (THERMO_LINE.match(line) and time.time()
                             - last_progress > PROGRESS_SECONDS)):
                last_progress = time.time()
                echo(f"[{rundir.name}] {line.rstrip()}")
        out.status = proc.wait()
        # an mpirun killed on its own leaves its ranks running, each in a
        # process group of its own but in the engine's session: they end
        # here, or the engine.pid stays for the next run to refuse
        if end_session(proc.pid):
            (rundir / ENGINE_PID).unlink(missing_ok=True)
    finally:
        for s, handler in previous.items():
            signal.signal(s, handler)
    return out


# a run's largest overlap may exceed the spring's promise, overlap_tol D, by
# this factor before it counts as a breach (the impact guard derives the
# spring for vmax; a faster impact than the scene expects breaches it)
OVERLAP_SLACK = 1.1


def overlap_peaks(rundir: Path) -> dict | None:
    """The largest disk-disk and disk-wall overlap [D] of the run's overlap
    monitor (overlap.txt), its tolerance, and whether it breached it (more
    than OVERLAP_SLACK overlap_tol); None for a run without a contact model
    or a monitor (LAMMPS's own benchmarks, the Lennard-Jones liquid)."""
    table = rundir / "overlap.txt"
    model = contact_model(rundir)
    if model is None or not table.is_file() or "overlap_tol" not in model:
        return None
    rows = [line.split() for line in table.read_text().splitlines()
            if line.strip() and not line.startswith("#")]
    values = [[float(w) for w in row[1:3]] for row in rows if len(row) >= 3]
    dd = max((v[0] for v in values), default=float("nan")) / model["D"]
    dw = max((v[1] for v in values), default=float("nan")) / model["D"]
    worst = max(dd, dw)
    return {"disk_disk_over_D": dd, "disk_wall_over_D": dw,
            "overlap_tol": model["overlap_tol"], "samples": len(values),
            "breach": bool(worst > OVERLAP_SLACK * model["overlap_tol"]),
            "breach_allowed": bool(model.get("allow_overlap_breach", 0))}


def breach_failure(peaks: dict | None) -> str | None:
    if not peaks or not peaks["breach"] or peaks["breach_allowed"]:
        return None
    worst = max(peaks["disk_disk_over_D"], peaks["disk_wall_over_D"])
    return (f"overlap breach: the largest overlap was {worst:.3g} D, more than "
            f"{OVERLAP_SLACK:g} x overlap_tol = {OVERLAP_SLACK * peaks['overlap_tol']:.3g} D: "
            "the spring is too soft for the impacts this run met (raise vmax, lower "
            "overlap_tol), or pass allow_overlap_breach 1 to record it instead")


def finish(rundir, deck, engine, np_ranks, variables, resumed, outcome: Outcome) -> dict:
    """Write done.json (atomically, last): the run counts as finished."""
    record = {
        "deck": str(deck.relative_to(REPO)) if deck.is_relative_to(REPO) else str(deck),
        "engine": engine,
        "engine_version": outcome.version,
        "np": np_ranks,
        "processor_grid": outcome.grid,
        "variables": variables,
        "command": outcome.command,
        "wall_seconds": round(outcome.wall, 3),
        "engine_cpu_seconds": round(outcome.cpu, 3),
        "finished_at": time.strftime("%Y-%m-%dT%H:%M:%S%z"),
    }
    failure = outcome.failure(deck, engine, rundir)
    if failure:
        record["failed"] = failure
    record["peak_overlap"] = outcome.peaks
    guard = outcome.refused or refusal(outcome.errors)
    if guard:
        record["refused"] = guard
    if resumed:
        record["resumed_from"] = {"step": resumed["step"], "t": resumed["t"]}
    checkpoint.finish(rundir, resumed)
    write_json_atomic(rundir / DONE, record)
    return record


def parse_args(argv=None):
    parser = argparse.ArgumentParser(
        description=__doc__.split("\n\n")[0],
        formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("deck", type=Path)
    parser.add_argument("rundir", type=Path)
    parser.add_argument("--engine", default=os.environ.get("ENGINE", "lammps"))
    parser.add_argument("--np", dest="np_ranks",
                        default=os.environ.get("NP", "1"))
    parser.add_argument("-v", "--var", nargs=2, action="append", default=[],
                        metavar=("NAME", "VALUE"))
    parser.add_argument("--require", action="append", default=[], type=Path,
                        help="an input file or run directory that must exist")
    parser.add_argument("--replace", action="store_true",
                        help="replace the outputs of another run in RUNDIR")
    parser.add_argument("--quiet", action="store_true",
                        help="print only errors, not the engine's output")
    args = parser.parse_args(argv)
    try:
        args.np_ranks = int(args.np_ranks)
    except ValueError:
        parser.error(f"NP={args.np_ranks!r} must be a whole number >= 1")
    names = [k for k, _ in args.var]
    twice = sorted({k for k in names if names.count(k) > 1})
    if twice:
        parser.error(f"-v {twice[0]} is given twice")
    return args


def main(argv=None) -> int:
    args = parse_args(argv)
    try:
        record = run(args.deck, args.rundir, args.engine, args.np_ranks,
                     dict(args.var), args.require,
                     echo=None if args.quiet else print, replace=args.replace)
    except RunError as err:
        print(f"run: {err}", file=sys.stderr)
        return 1
    print(f"run: {args.rundir} done in {record['wall_seconds']:.1f} s "
          f"({record['engine_version']}, grid {record['processor_grid']})")
    return 0


if __name__ == "__main__":
    sys.exit(main())

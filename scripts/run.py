"""Run one deck on one engine in its own run directory.

    python scripts/run.py DECK RUNDIR [--engine lammps|liggghts] [--np N]
                          [-v NAME VALUE ...] [--require PATH ...] [--quiet]

ENGINE and NP default to the environment variables of the same names
(lammps, 1). The engine runs with RUNDIR as its working directory, so its
output files never collide with another run's; its screen output goes to
RUNDIR/screen.log (the engines' own log files would repeat it). Two variables are
always passed to the deck: ``engine`` and ``decks`` (the absolute path of
decks/, for its include files).

A killed run resumes from its checkpoint, if its deck writes one and it is
run again with the same deck, engine and variables (scripts/checkpoint.py;
done.json then records `resumed_from`). A run counts as finished only when RUNDIR/done.json exists. It is removed
when a run starts and written (atomically) only after the engine exited
cleanly, so a killed or failed run is never taken for a finished one and the
next ``make`` runs it again. done.json records the engine and its version,
the MPI processor grid, the variables and the wall time.

On failure the runner exits non-zero and prints the engine's own error lines
(lines with ERROR, or the decks' GUARD FAILED messages).
"""
from __future__ import annotations

import argparse
import importlib.util
import json
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO))
from scripts import checkpoint  # noqa: E402
DECKS = REPO / "decks"
ENGINES = ("lammps", "liggghts")
DONE = "done.json"
SCREEN = "screen.log"
ENGINE_PID = "engine.pid"

# Debian's LIGGGHTS is linked against OpenMPI: it must be started by
# OpenMPI's own launcher (MPICH's would start N serial copies).
OPENMPI_MPIRUN = "/usr/bin/mpirun.openmpi"
LIGGGHTS = "/usr/bin/liggghts"

ERROR_LINE = re.compile(r"(ERROR|GUARD FAILED)")
# lines worth showing as they come: the decks' tagged summaries, warnings
TAGGED_LINE = re.compile(r"^([A-Z][A-Z ]+:|WARNING)")
THERMO_LINE = re.compile(r"^\s*\d+\s+[-+\d.eE]")
PROGRESS_SECONDS = 5.0
GRID_LINE = re.compile(r"(\d+) by (\d+) by (\d+) MPI processor grid")
VERSION_LINE = re.compile(r"^(LAMMPS|LIGGGHTS) \((.*)\)\s*$")


class RunError(Exception):
    """A run could not be started or did not finish; the message says why."""


def lammps_paths() -> tuple[Path, Path, Path]:
    """The wheel's lmp binary, the MPICH mpirun beside it, and the venv lib/.

    The lmp binary needs libmpi.so.12 from the venv's lib/ on its library
    path; the wheel's own `lmp` wrapper sets it up the same way.
    """
    spec = importlib.util.find_spec("lammps")
    if spec is None or not spec.submodule_search_locations:
        raise RunError("the lammps wheel is not installed in this Python "
                       f"({sys.executable}); run `make venv`")
    lmp = Path(spec.submodule_search_locations[0]) / "lmp"
    mpirun = Path(sys.executable).parent / "mpirun"
    libdir = Path(sys.prefix) / "lib"
    for path in (lmp, mpirun, libdir / "libmpi.so.12"):
        if not path.exists():
            raise RunError(f"missing {path}: reinstall with `make venv`")
    return lmp, mpirun, libdir


def engine_command(engine: str, np_ranks: int, deck: Path,
                   variables: dict[str, str]) -> tuple[list[str], dict]:
    """The command line and environment that run `deck` on `engine`."""
    deck_vars = {"engine": engine, "decks": str(DECKS), **variables}
    var_args = [a for k, v in deck_vars.items() for a in ("-var", k, str(v))]
    env = dict(os.environ)
    if engine == "lammps":
        lmp, mpirun, libdir = lammps_paths()
        env["LD_LIBRARY_PATH"] = os.pathsep.join(
            p for p in (str(libdir), env.get("LD_LIBRARY_PATH", "")) if p)
        env.setdefault("OMP_NUM_THREADS", "1")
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
        launcher = [OPENMPI_MPIRUN, "--allow-run-as-root", "--oversubscribe",
                    "-np", str(np_ranks)]
        # containers often forbid the cross-memory attach OpenMPI tries first
        env.setdefault("OMPI_MCA_btl_vader_single_copy_mechanism", "none")
    return launcher + exe + var_args, env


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


def refuse_if_engine_alive(rundir: Path) -> None:
    """Raise RunError if the engine of an earlier run in `rundir` is still
    running (its runner was killed without passing the signal on): two
    engines would write the same files."""
    pidfile = rundir / ENGINE_PID
    try:
        pgid = int(pidfile.read_text())
    except (FileNotFoundError, ValueError):
        return
    try:
        os.killpg(pgid, 0)
    except ProcessLookupError:
        pidfile.unlink(missing_ok=True)
        return
    except PermissionError:
        pass
    raise RunError(f"an engine of an earlier run (process group {pgid}) is still "
                   f"running in {rundir}: stop it (kill -- -{pgid}) or wait for it")


def write_json_atomic(path: Path, data: dict):
    """Write JSON so that readers see the old file or the whole new one."""
    tmp = path.with_name(f".{path.name}.tmp{os.getpid()}")
    tmp.write_text(json.dumps(data, indent=2, sort_keys=True) + "\n")
    os.replace(tmp, path)


def run(deck: Path, rundir: Path, engine: str = "lammps", np_ranks: int = 1,
        variables: dict[str, str] | None = None,
        requires: list[Path] = (), echo=print) -> dict:
    """Run `deck` in `rundir`; return the done.json record, or raise RunError.

    `echo` receives the progress: the deck's tagged lines (CONTACT MODEL:,
    ... RESULT:), warnings, errors, and the latest thermo line every
    PROGRESS_SECONDS; pass None for silence. The whole output is in
    RUNDIR/screen.log. The engine's exit status, its error lines and the
    rundir are in the RunError message.
    """
    variables = dict(variables or {})
    deck = Path(deck).resolve()
    validate(engine, np_ranks, deck, [Path(p) for p in requires])
    rundir = Path(rundir)
    rundir.mkdir(parents=True, exist_ok=True)
    refuse_if_engine_alive(rundir)
    (rundir / DONE).unlink(missing_ok=True)
    # a killed run of the same deck, engine and variables that left a
    # checkpoint goes on from it (scripts/checkpoint.py)
    resumed = checkpoint.prepare(rundir, {"deck": str(deck), "engine": engine,
                                          "variables": variables})
    if resumed:
        if echo:
            echo(f"[{rundir.name}] resuming from the checkpoint at step "
                 f"{resumed['step']} (t = {resumed['t']:g})")
        if (rundir / SCREEN).exists():
            os.replace(rundir / SCREEN, rundir / f"{SCREEN}.before_step{resumed['step']}")
    cmd, env = engine_command(engine, np_ranks, deck,
                              {**variables, "resume": 1} if resumed else variables)

    start = last_progress = time.time()
    grid, version, errors = None, None, []
    with open(rundir / SCREEN, "w") as screen:
        proc = subprocess.Popen(cmd, cwd=rundir, env=env, text=True,
                                stdout=subprocess.PIPE, errors="replace",
                                stderr=subprocess.STDOUT,
                                start_new_session=True)
        # the engine's process group, for a later run in this directory to
        # see whether it outlived a runner killed with SIGKILL
        (rundir / ENGINE_PID).write_text(f"{proc.pid}\n")

        def stop(signum, _frame):
            # take the whole MPI job down with us, then die of the signal
            try:
                os.killpg(proc.pid, signal.SIGTERM)
            except ProcessLookupError:
                pass
            signal.signal(signum, signal.SIG_DFL)
            os.kill(os.getpid(), signum)

        previous = {s: signal.signal(s, stop)
                    for s in (signal.SIGINT, signal.SIGTERM)}
        try:
            for line in proc.stdout:
                screen.write(line)
                if match := GRID_LINE.search(line):
                    grid = [int(n) for n in match.groups()]
                if version is None and (match := VERSION_LINE.match(line)):
                    version = f"{match.group(1)} {match.group(2)}"
                if ERROR_LINE.search(line) and len(errors) < 20:
                    errors.append(line.rstrip())
                if echo and (TAGGED_LINE.match(line) or ERROR_LINE.search(line)
                             or (THERMO_LINE.match(line) and time.time()
                                 - last_progress > PROGRESS_SECONDS)):
                    last_progress = time.time()
                    echo(f"[{rundir.name}] {line.rstrip()}")
            status = proc.wait()
            (rundir / ENGINE_PID).unlink(missing_ok=True)
        finally:
            for s, handler in previous.items():
                signal.signal(s, handler)

    wall = time.time() - start
    if status != 0 or errors:
        shown = "\n  ".join(errors) or "(the engine printed no error line; " \
                                       f"see {rundir / SCREEN})"
        raise RunError(f"{engine} failed in {rundir} (exit status {status}):"
                       f"\n  {shown}")
    record = {
        "deck": str(deck.relative_to(REPO)) if deck.is_relative_to(REPO)
        else str(deck),
        "engine": engine,
        "engine_version": version,
        "np": np_ranks,
        "processor_grid": grid,
        "variables": variables,
        "command": cmd,
        "wall_seconds": round(wall, 3),
        "finished_at": time.strftime("%Y-%m-%dT%H:%M:%S%z"),
    }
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
    parser.add_argument("--quiet", action="store_true",
                        help="print only errors, not the engine's output")
    args = parser.parse_args(argv)
    try:
        args.np_ranks = int(args.np_ranks)
    except ValueError:
        parser.error(f"NP={args.np_ranks!r} must be a whole number >= 1")
    return args


def main(argv=None) -> int:
    args = parse_args(argv)
    try:
        record = run(args.deck, args.rundir, args.engine, args.np_ranks,
                     dict(args.var), args.require,
                     echo=None if args.quiet else print)
    except RunError as err:
        print(f"run.py: {err}", file=sys.stderr)
        return 1
    print(f"run.py: {args.rundir} done in {record['wall_seconds']:.1f} s "
          f"({record['engine_version']}, grid {record['processor_grid']})")
    return 0


if __name__ == "__main__":
    sys.exit(main())

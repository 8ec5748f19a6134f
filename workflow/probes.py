"""Bad input as users give it, and what each is told: the probes that
tests/test_refusals.py runs and docs/refusals.md lists (workflow/docs.py
renders the answers the code gives now, so the page cannot go stale).

Each probe is what a user types (`label`), how it reaches the code (`kind`
and `args`: the same calls make, the runner and a figure script make, in
process, before any engine starts) and a fragment its one-line answer must
hold (`expect`). No probe starts an engine.
"""
from __future__ import annotations

import json
import os
import tempfile
from dataclasses import dataclass
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent


@dataclass(frozen=True)
class Probe:
    label: str
    kind: str
    args: tuple
    expect: str


PROBES = (
    # a setting's value and name
    Probe("make fig6 HOLES=abc", "build", (("fig6",), "HOLES=abc"), "expected a list of numbers"),
    Probe("make fig6 HOLES=1", "build", (("fig6",), "HOLES=1"), "no wider than one disk"),
    Probe("make fig3 PD=2", "build", (("fig3",), "PD=2"), "dispersity = 2 is out of range"),
    Probe("make settle G=-40", "build", (("settle",), "G=-40"), "g = -40 is out of range"),
    Probe("make settle SIDE=0", "build", (("settle",), "SIDE=0"), "side = 0 is out of range"),
    Probe("make settle SEED=abc", "build", (("settle",), "SEED=abc"), "seed = 'abc' is not valid"),
    Probe("make settle SEED=3000000017", "build", (("settle",), "SEED=3000000017"),
          "whole numbers are 32-bit"),
    Probe("make settle T_MAX=abc", "build", (("settle",), "T_MAX=abc"),
          "t_max must be a number in [t_min, inf)"),
    Probe("make fig6 E=ten", "build", (("fig6",), "E=ten"), "e must be a number in (0, 1]"),
    Probe("make fig6 restitution=0.5", "build", (("fig6",), "restitution=0.5"),
          "unknown setting 'restitution'"),
    Probe("make fig1 HOLES=8", "build", (("fig1",), "HOLES=8"), "changes none of its runs"),
    Probe("make fig6 ENGINE=gromacs", "build", (("fig6",), "ENGINE=gromacs"),
          "engine must be one of"),
    Probe("make fig3 ENGINE=liggghts bed.seed=12", "build",
          (("fig3",), "ENGINE=liggghts bed.seed=12"), "needs a prime > 10000"),
    # the decks' own guards, judged before anything runs
    Probe("make settle D=0.04", "build", (("settle",), "D=0.04"),
          "does not fit the square lattice"),
    Probe("make fig6 HOLES=50", "build", (("fig6",), "HOLES=50"),
          "is not narrower than the box"),
    Probe("make settle T_MAX=1e9", "build", (("settle",), "T_MAX=1e9"),
          "more frames than the 32-bit loop counter"),
    Probe("make fig7 T_RUN=1e6", "build", (("fig7",), "T_RUN=1e6"),
          "more steps than one run command takes"),
    Probe("make settle SPC=5", "build", (("settle",), "SPC=5"), "time step too large"),
    # one precedence rule
    Probe("make fig6 E=0.8 e=0.9", "build", (("fig6",), "E=0.8 e=0.9"),
          "both set e, to different values"),
    Probe("make fig6 e=0.9 E=0.8", "build", (("fig6",), "e=0.9 E=0.8"),
          "both set e, to different values"),
    Probe("make fig6 MU=0.3 mu=0.5", "build", (("fig6",), "MU=0.3 mu=0.5"),
          "both set mu, to different values"),
    Probe("make fig6 a=8", "build", (("fig6",), "a=8"), "is set by its setting HOLES"),
    Probe("make fig6 HOLES='7 7'", "build", (("fig6",), "HOLES=7\\ 7"), "7 is given twice"),
    Probe("make clogging bed.seed=100003", "build", (("clogging",), "bed.seed=100003"),
          "is set by its setting SEEDS"),
    Probe("STUDY file with e: twice", "study", ("e: 0.9\ne: 0.8\n",), "e is given twice"),
    Probe("STUDY file with RUNS: elsewhere", "study", ("RUNS: elsewhere\n",),
          "RUNS is make's own variable"),
    Probe("STUDY file that is not UTF-8", "study", (b"e: 0.9 \xff\n",), "not UTF-8 text"),
    # resources and planning
    Probe("make fig6 CORES=0", "make", (("fig6",), {"CORES": "0"}),
          "give all or a whole number >= 1"),
    Probe("make fig6 CORES=-1", "make", (("fig6",), {"CORES": "-1"}),
          "give all or a whole number >= 1"),
    Probe("make fig6 NP=999", "make", (("fig6",), {"MAKEFLAGS": " -- NP=999"}),
          "cores of this machine"),
    Probe("make clogging SEEDS=100000", "make", (("clogging",), {"MAKEFLAGS": " -- SEEDS=100000"}),
          "takes at most 1000"),
    Probe("make fig6 DRY_RUN=yes", "make", (("fig6",), {"DRY_RUN": "yes"}), "give 1 (on) or 0"),
    Probe("make fig6 HOLES=<60 values>", "build",
          (("fig6",), "HOLES=" + "\\ ".join(f"{2 + 0.1 * k:.1f}" for k in range(60))),
          "spell a figure name of"),
    Probe("make run RUN=hopper/a~7_D~0.02", "run", ("hopper/a~7_D~0.02",),
          "the same run is hopper/D~0.02_a~7"),
    Probe("make run RUN=settle/e~0.95", "run", ("settle/e~0.95",),
          "the same run is settle/default"),
    Probe("make run RUN=hopper/a~8 a=9", "run", ("hopper/a~8", "a=9"), "give each input once"),
    Probe("make run RUN=hopper/", "run", ("hopper/",), "names no run"),
    Probe("make run RUN=settle/D~1e-09", "run", ("settle/D~1e-09",), "in [0.001, 0.5)"),
    Probe("make clogging bed.seed=100003", "build", (("clogging",), "bed.seed=100003"),
          "counts the runs here"),
    # the runner, by hand
    Probe("workflow.run decks/settle.in R -v restitution 0.5", "deck",
          ("settle.in", {"restitution": "0.5"}), "not an input of settle.in"),
    Probe("workflow.run decks/settle.in R -v engine liggghts", "deck",
          ("settle.in", {"engine": "liggghts"}), "reserved"),
    Probe("workflow.run decks/settle.in R -v dt 0.001", "deck", ("settle.in", {"dt": "0.001"}),
          "the deck derives it from its inputs"),
    Probe("workflow.run decks/settle.in R -v e ten", "deck", ("settle.in", {"e": "ten"}),
          "e = 'ten' is not valid"),
    Probe("workflow.run decks/hopper.in R -v a 1", "deck", ("hopper.in", {"a": "1"}),
          "no wider than one disk"),
    Probe("workflow.run decks/hopper.in R -v bed nowhere.data", "deck",
          ("hopper.in", {"bed": "nowhere.data"}), "no such file"),
    Probe("workflow.run decks/hopper.in R", "deck", ("hopper.in", {}),
          "reads bed from a file: give -v bed FILE"),
    Probe("workflow.run decks/settle.in R -v D 0.04", "deck", ("settle.in", {"D": "0.04"}),
          "settle.in refused its input: the largest disk, D (1 + dispersity) = 0.04, does not fit"),
    Probe("workflow.run decks/settle.in runs/hopper/a~7 (a finished hopper run)", "foreign",
          (), "holds the run hopper/a~7"),
    # figures and their runs
    Probe("a run directory copied over another (a~7 over a~12)", "copied", (),
          "its params.json is the run hopper/a~7, not hopper/a~12"),
    Probe("a figure script given no run", "figure", ('{"root": "runs", "runs": {}}',),
          "the manifest names no run"),
    # make clean-runs
    Probe("make clean-runs RUNS=.", "clean", (".",), "is not a folder inside this checkout"),
    Probe("make clean-runs RUNS=/", "clean", ("/",), "is not a folder inside this checkout"),
    Probe("make clean-runs RUNS=figures", "clean", ("figures",), "the checkout's figures/"),
    Probe("make clean-runs RUNS='runs figures'", "clean", ("runs figures",), "no such directory"),
)


def _build(args, tmp: Path) -> str:
    from workflow import build
    targets, text = args
    build.figure_targets(list(targets), build.settings_from(text, None), "figures")
    return "(accepted)"


def _study(args, tmp: Path) -> str:
    from workflow import build
    content, = args
    path = tmp / "study.yaml"
    (path.write_bytes if isinstance(content, bytes) else path.write_text)(content)
    build.settings_from("", str(path))
    return "(accepted)"


def _make(args, tmp: Path) -> str:
    """make's recipe: build.main with make's environment, --list (no build)."""
    import contextlib
    import io
    from workflow import build
    targets, environ = args
    saved = dict(os.environ)
    err = io.StringIO()
    try:
        os.environ.update({"MAKEFLAGS": "", **environ})
        with contextlib.redirect_stderr(err):
            status = build.main(["--from-make", "--list", *targets])
    finally:
        os.environ.clear()
        os.environ.update(saved)
    return err.getvalue().strip() if status else "(accepted)"


def _deck(args, tmp: Path) -> str:
    from workflow import run as runner
    deck, variables = args
    deck = runner.DECKS / deck
    variables = runner.check_variables(deck, "lammps", variables)
    refused = runner.guard_refusal(deck, "lammps", variables)
    if refused:
        return f"{deck.name} refused its input: {refused}"
    runner.check_default_paths(deck, "lammps", variables, tmp)
    return "(accepted)"


def _foreign(args, tmp: Path) -> str:
    from workflow import run as runner
    from workflow import schema
    hopper = schema.Run.make("hopper", {"a": 7})
    settle = schema.Run.make("settle", {})
    rundir = hopper.path(tmp)
    rundir.mkdir(parents=True)
    (rundir / runner.PARAMS).write_text(json.dumps(hopper.params()))
    (rundir / runner.DONE).write_text(json.dumps({"deck": "decks/hopper.in"}))
    with runner.RunLock(rundir):
        runner.refuse_another_run(rundir, {"deck": str(settle.deck), "engine": "lammps",
                                           "variables": {}}, settle.params())
    return "(accepted)"


def _copied(args, tmp: Path) -> str:
    from scripts import figio
    from workflow import schema
    a7, a12 = schema.Run.make("hopper", {"a": 7}), schema.Run.make("hopper", {"a": 12})
    rundir = a12.path(tmp)
    rundir.mkdir(parents=True)
    (rundir / "params.json").write_text(json.dumps(a7.params()))
    (rundir / "done.json").write_text("{}")
    figio.check_run(rundir, f"{a12.scene}/{a12.name}")
    return "(accepted)"


def _figure(args, tmp: Path) -> str:
    from scripts import figio
    manifest, = args
    figio.read_manifest(["figures/x", "--manifest", manifest])
    return "(accepted)"


def _clean(args, tmp: Path) -> str:
    from workflow import clean
    path, = args
    return clean.refusal(REPO / path if not Path(path).is_absolute() else Path(path)) \
        or "(accepted)"


def _run(args, tmp: Path) -> str:
    from workflow import build
    build.run_target(args[0], build.settings_from(args[1], None) if len(args) > 1 else {})
    return "(accepted)"


KINDS = {"build": _build, "study": _study, "make": _make, "deck": _deck, "run": _run,
         "foreign": _foreign, "copied": _copied, "figure": _figure, "clean": _clean}


def answer(probe: Probe) -> str:
    """The one line the code answers the probe with now."""
    from analysis.trajectory import DataError
    from workflow import build, figures, schema
    from workflow import run as runner
    # a probe's files go to a folder of its own, named RUNS in the answer
    with tempfile.TemporaryDirectory() as tmp:
        try:
            return KINDS[probe.kind](probe.args, Path(tmp))
        except (figures.SettingError, schema.ParameterError, runner.RunError, DataError,
                build.BuildError) as err:
            return str(err).replace(tmp, "RUNS").replace(str(REPO) + "/", "")

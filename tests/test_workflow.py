"""The workflow: runs named by their parameters, settings checked before
anything runs, one Snakemake build, and what a killed build leaves.

The build tests run Snakemake on a copy of decks/, workflow/, scripts/ and
analysis/ (PYTHONPATH puts the copy first), so that editing an include of
the copy cannot touch the repository's."""
import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from conftest import REPO
from workflow import build, decks, figures, schema

PARTS = ("decks", "workflow", "scripts", "analysis", "edmd")


# ---- names and parameters (no engine) -----------------------------------------
@pytest.mark.parametrize("scene_name", list(schema.SCENES))
def test_names_round_trip_for_every_scene(scene_name):
    """Every input of every scene, set to a value other than its default
    (the first the deck's guards accept), is spelled in the run's name and
    read back by name, not by position."""
    specs = schema.specs(scene_name)
    assert all(s.kind in ("real", "int", "seed", "flag", "choice", "path")
               for s in specs.values())
    for name, spec in specs.items():
        run, errors = None, []
        for value in other_values(spec):
            try:
                run = schema.Run.make(scene_name, {name: value})
                break
            except schema.ParameterError as err:
                errors.append(str(err))
        if run is None:
            # a bound that names another input, a deck's guard on another
            # input's default, or an input of another engine's decks only
            assert all("${" in spec.lo + spec.hi or "refuses these inputs" in e
                       or "runs on lammps only" in e or "is not an input of scene" in e
                       or "with Coulomb friction the disks spin" in e
                       for e in errors), errors
            continue
        assert f"{name}{schema.KV}" in run.name
        parsed = schema.parse(scene_name, run.name)
        assert parsed == run and parsed.name == run.name
        assert schema.parse_name(run.name)[name] == dict(run.given)[name]


@pytest.mark.parametrize("scene_name", list(schema.SCENES))
def test_every_engine_of_a_scene_reads_its_inputs(scene_name):
    """A scene's deck declares every input it may take on each engine it
    runs on with its annotation (the engines' include files differ, edmd
    has none), so that a run at the defaults can be made on each."""
    for engine in schema.scene(scene_name).engines:
        run = schema.Run.make(scene_name, {} if engine == "lammps" else {"engine": engine})
        assert run.engine == engine and run.values


def other_values(spec):
    """Valid values other than the default, nearest first."""
    if spec.kind == "path":
        return []
    if spec.kind == "choice":
        return [c for c in spec.choices if c != spec.default]
    if spec.kind == "flag":
        return ["1" if spec.default == "0" else "0"]
    if spec.kind == "seed":
        return ["100003"]
    lo = -1e9 if spec.lo.startswith("-") else float(spec.lo) if "$" not in spec.lo else 0
    hi = 1e9 if spec.hi == "inf" else float(spec.hi) if "$" not in spec.hi else 1e9
    base = float(spec.default) if spec.default else lo + 1
    out = []
    for candidate in (base * 1.1, base * 0.9, base * 1.5, base + 1, (lo + hi) / 2,
                      lo + 0.5, hi - 0.5):
        if spec.kind == "int":
            candidate = float(round(candidate))
        ok_lo = candidate > lo if spec.lo_open else candidate >= lo
        ok_hi = candidate < hi if spec.hi_open else candidate <= hi
        if ok_lo and ok_hi and candidate != base:
            out.append(schema.format_number(candidate))
    return out


def test_a_run_names_its_bed():
    """A hopper run's identity holds its bed's parameters; the values the
    two share (D, e, g) are the run's own and pass to the bed."""
    run = schema.Run.make("hopper", {"a": 8, "D": 0.02, "bed.seed": 32452843})
    assert run.name == "D~0.02_a~8_bed.seed~32452843"
    assert run.upstream().name == "D~0.02_seed~32452843"
    # the hopper's own default D passes to its bed as well
    own = schema.specs("hopper")["D"].default
    assert schema.Run.make("hopper", {"a": 8}).upstream() == schema.Run.make("settle", {"D": own})
    with pytest.raises(schema.ParameterError, match="give D instead"):
        schema.Run.make("hopper", {"bed.D": 0.02})


def test_non_canonical_names_are_refused():
    for scene_name, name, canonical in (("settle", "e~0.95", "default"),
                                        ("hopper", "a~7_D~0.02", "D~0.02_a~7"),
                                        ("settle", "e~0.950", "default")):
        with pytest.raises(schema.ParameterError, match=f"the same run is {scene_name}/{canonical}"):
            schema.parse(scene_name, name)


def test_dispersity_is_part_of_the_disordered_bed():
    """PD=0.2 and PD=0.15 give different run directories (the disordered
    bed's name spells its dispersity); the lattice bed stays monodisperse."""
    fig3 = figures.figure("fig3")
    default = figures.runs(fig3, {})
    wider = figures.runs(fig3, figures.canonical_settings({"PD": "0.2"}))
    assert default[0] == wider[0] and default[1] == wider[1]
    assert default[2] != wider[2]
    assert "dispersity~0.15" in default[2].name
    assert "dispersity~0.2" in wider[2].name
    assert "dispersity" not in default[0].name


def test_new_values_are_built_beside_the_defaults():
    """make fig6 D=0.02 HOLES="8 15": runs spelling D~0.02 and a~8, each
    hole from the three beds, a figure beside the paper's, and the default
    runs untouched."""
    settings = build.settings_from('D=0.02 HOLES=8\\ 15', None)
    fig6 = figures.figure("fig6")
    runs = figures.runs(fig6, settings)
    beds = ["", "_bed.seed~32452843", "_bed.seed~49979687"]
    assert [r.name for r in runs] == [f"D~0.02_a~{a}{b}" for a in (8, 15) for b in beds]
    assert {r.upstream().name for r in runs} == {f"D~0.02{b.replace('_bed.', '_')}"
                                                 for b in beds}
    [(fig, variant)] = build.figure_targets(["fig6"], settings, "figures")
    assert figures.stem(fig, variant) == Path("figures/fig6/D~0.02_holes~8+15")
    default = figures.runs(fig6, {})
    assert not set(default) & set(runs)
    assert figures.variant_name(fig6, {}) == ""


@pytest.mark.parametrize("settings,message", [
    ("PD=2", "dispersity = 2 is out of range"),
    ("HOLES=abc", "expected a list of numbers"),
    ("HOLES=1", "a hole no wider than one disk"),
    ("SEED=abc", "seed = 'abc' is not valid"),
    ("SIDE=0", "side = 0 is out of range"),
    ("G=-40", "g = -40 is out of range"),
    ("restitution=0.5", "unknown setting"),
])
def test_settings_are_checked_before_anything_runs(settings, message):
    """Every run of the target is checked; the refusal names the input."""
    with pytest.raises((figures.SettingError, schema.ParameterError), match=message):
        targets = ["fig3"] if "PD" in settings else ["fig6"]
        build.figure_targets(targets, build.settings_from(settings, None), "figures")


@pytest.mark.parametrize("target,settings", [("fig4", "SEEDS=0"), ("repose", "SEEDS=-1"),
                                              ("bench", "REPEATS=0")])
def test_a_count_of_runs_is_at_least_one(target, settings):
    """A figure's count of seeds or repeats of zero would plan no runs for
    it: refused, naming the setting."""
    with pytest.raises(figures.SettingError, match="takes at least 1"):
        build.figure_targets([target], build.settings_from(settings, None), "figures")


def test_the_bench_keeps_its_one_core_under_makes_cores():
    """make exports CORES (all, unless given): a recipe's own --cores, as
    `make bench` gives 1 to time one run at a time, wins over it; without
    one, CORES applies."""
    args = build.parse_args(["bench", "--cores", "1"])
    build.from_make(args, {"CORES": "all"})
    assert args.cores == "1"
    args = build.parse_args(["figures"])
    build.from_make(args, {"CORES": "2"})
    assert args.cores == "2"


@pytest.mark.parametrize("settings", ["REPEAT=2", "bed.repeat=2", "record_failure=1"])
def test_the_plans_own_runner_inputs_are_no_settings(settings):
    """repeat and record_failure name runs that only a figure's plan makes
    (make bench's repeats, a sweep's failures recorded): as settings they
    would make copies of a figure's runs, or skip its deck's guards."""
    with pytest.raises(figures.SettingError, match="set by a figure's plan"):
        build.figure_targets(["fig6"], build.settings_from(settings, None), "figures")
    with pytest.raises(figures.SettingError, match="set by a figure's plan"):
        build.run_target("hopper/a~7", build.settings_from(settings, None))


def test_a_setting_no_figure_takes_is_refused():
    with pytest.raises(figures.SettingError, match="changes none"):
        build.figure_targets(["fig1"], build.settings_from("HOLES=8", None), "figures")


def test_a_setting_left_in_the_environment_is_named_not_read(capsys):
    """E=1.5 make fig6 builds the default figure (make hands its recipes only
    the command line's settings) and says that it did not read E; make -e,
    whose MAKEFLAGS holds none of the command line's settings (make 4.3:
    `e -- $(MAKEOVERRIDES)`, or `e` alone), is refused; other switches
    (-k, -j2) are not."""
    args = build.parse_args(["fig6", "--from-make"])
    settings = build.from_make(args, {"E": "1.5", "MAKEFLAGS": ""})
    assert settings == {}
    assert "not read from the environment: E=1.5" in capsys.readouterr().err
    settings = build.from_make(args, {"E": "0.9", "mu": "0.5",
                                      "MAKEFLAGS": " -- E=0.9 mu=0.5"})
    assert settings == {"e": "0.9", "mu": "0.5"} and "not read" not in capsys.readouterr().err
    for flags in ("e -- $(MAKEOVERRIDES)", "e", "ke -- $(MAKEOVERRIDES)"):
        with pytest.raises(build.BuildError, match="make -e hides"):
            build.from_make(args, {"E": "0.9", "MAKEFLAGS": flags})
    for flags in ("k -- E=0.9", " -j2 --jobserver-auth=3,4 -- E=0.9"):
        assert build.from_make(args, {"E": "0.9", "MAKEFLAGS": flags}) == {"e": "0.9"}


def test_study_file(tmp_path):
    study = tmp_path / "study.yaml"
    study.write_text("D: 0.02\nHOLES: [8, 15]\nENGINE: liggghts\n")
    settings = build.settings_from("E=0.9", str(study))
    assert settings == {"D": "0.02", "holes": "8 15", "engine": "liggghts", "e": "0.9"}
    runs = figures.runs(figures.figure("fig6"), settings)
    assert runs[0].name == "D~0.02_a~8_e~0.9_engine~liggghts"


def test_paper_tier_launches_only_the_papers_runs():
    """`make figures` names the paper's figures and no study."""
    targets = build.figure_targets(["figures"], {}, "figures")
    assert [f.name for f, _ in targets] == ["contact", "settle", "fig1", "fig3", "fig4",
                                            "fig5", "fig6", "fig7"]
    assert all(v == "" for _, v in targets)


# ---- Snakemake builds (engines) ---------------------------------------------------
@pytest.fixture
def workspace(tmp_path):
    """A copy of the code and decks, with a runs/ and figures/ of its own."""
    for part in PARTS:
        shutil.copytree(REPO / part, tmp_path / part,
                        ignore=shutil.ignore_patterns("__pycache__"))
    return tmp_path


def build_in(ws: Path, *targets, dry=False, settings="", new_session=False, wait=True):
    cmd = [sys.executable, "-m", "workflow.build", *targets, "--set", settings,
           "--runs", str(ws / "runs"), "--figures", str(ws / "figures"), "--cores", "1"]
    if dry:
        cmd.append("--dry-run")
    env = dict(os.environ, PYTHONPATH=str(ws))
    if not wait:
        return subprocess.Popen(cmd, cwd=ws, env=env, stdout=subprocess.PIPE,
                                stderr=subprocess.STDOUT, text=True,
                                start_new_session=new_session)
    return subprocess.run(cmd, cwd=ws, env=env, capture_output=True, text=True, timeout=600)


def planned(out: str) -> list[str]:
    """The run directories a dry run lists (its `output:` lines)."""
    return sorted(line.split("output:", 1)[1].strip().split("/runs/", 1)[-1]
                  for line in out.splitlines() if "output:" in line and "/runs/" in line)


def test_a_figure_whose_runs_are_missing_is_rebuilt_with_them(workspace):
    """A fresh clone has the committed figures and no runs: Snakemake alone
    would call such a figure up to date (nothing it reads is newer) and
    make nothing. The build forces it, which plans its missing runs; a
    figure whose runs all exist is left alone."""
    (workspace / "figures").mkdir()
    fig = figures.figure("contact")
    for suffix in (".png", ".json"):
        shutil.copy(REPO / "figures" / f"contact{suffix}", workspace / "figures")
    wanted = sorted({f"{r.path('runs')}/done.json".removeprefix("runs/")
                    for r in figures.runs(fig, {})})
    dry = build_in(workspace, "contact", dry=True)
    assert dry.returncode == 0, dry.stdout + dry.stderr
    assert planned(dry.stdout) == wanted
    chosen = build.figure_targets(["contact"], {}, str(workspace / "figures"))
    for r in figures.runs(fig, {}):
        (r.path(workspace / "runs")).mkdir(parents=True, exist_ok=True)
        (r.path(workspace / "runs") / "done.json").write_text("{}")
    assert build.with_missing_runs(chosen, str(workspace / "runs"),
                                   str(workspace / "figures")) == []


STUDY = ("collision/default", "collision/engine~liggghts", "collision/kind~wall",
         "floor_probe/default", "floor_probe/engine~liggghts")


@pytest.mark.engine
def test_an_edited_include_reruns_exactly_its_runs(workspace):
    made = build_in(workspace, *STUDY)
    assert made.returncode == 0, made.stdout + made.stderr
    assert planned(build_in(workspace, *STUDY, dry=True).stdout) == []
    # a comment changes no command: nothing reruns
    with open(workspace / "decks/common/hole_geometry.in", "a") as f:
        f.write("# a comment, edited\n")
    assert planned(build_in(workspace, *STUDY, dry=True).stdout) == []
    # an include only LIGGGHTS runs read
    with open(workspace / "decks/liggghts/dump.in", "a") as f:
        f.write("variable edited equal 1\n")
    assert planned(build_in(workspace, *STUDY, dry=True).stdout) == sorted(
        f"{t}/done.json" for t in ("collision/engine~liggghts", "floor_probe/engine~liggghts"))
    # the hole's geometry: the floor probes, not the collisions
    shutil.copy(REPO / "decks/liggghts/dump.in", workspace / "decks/liggghts/dump.in")
    with open(workspace / "decks/common/hole_geometry.in", "a") as f:
        f.write("variable edited equal 1\n")
    assert planned(build_in(workspace, *STUDY, dry=True).stdout) == sorted(
        f"{t}/done.json" for t in ("floor_probe/default", "floor_probe/engine~liggghts"))


# four short settling runs, about 2.5 s each
SLOW_STUDY = tuple(f"settle/seed~{s}_side~10_t_max~1_t_min~1"
                   for s in (100003, 100019, 100043, 100049))


@pytest.mark.engine
@pytest.mark.parametrize("signum", [signal.SIGINT, signal.SIGKILL])
def test_an_interrupted_build_redoes_only_what_did_not_finish(workspace, signum):
    """Kill the build (Ctrl-C of make, or a SIGKILL of the whole process
    group) once one run has finished and another is under way: nothing that
    did not finish has a done.json, and the next build makes the missing
    runs and leaves the finished one as it was."""
    proc = build_in(workspace, *SLOW_STUDY, new_session=True, wait=False)
    dirs = [workspace / "runs" / t for t in SLOW_STUDY]
    deadline = time.time() + 120
    while time.time() < deadline:
        done = [d for d in dirs if (d / "done.json").exists()]
        started = [d for d in dirs if (d / "screen.log").exists() and d not in done]
        if done and started:
            break
        time.sleep(0.1)
    else:
        proc.kill()
        pytest.fail("the build never had one run done and one under way")
    os.killpg(proc.pid, signum)
    proc.wait(timeout=60)
    time.sleep(1.0)
    finished = {d: json.loads((d / "done.json").read_text())["finished_at"]
                for d in dirs if (d / "done.json").exists()}
    assert finished and len(finished) < len(dirs)
    for d in dirs:
        if d not in finished and (d / "screen.log").exists():
            assert "SETTLE RESULT" not in (d / "screen.log").read_text()
    left = subprocess.run(["pgrep", "-f", str(workspace / "runs")], capture_output=True)
    assert left.returncode == 1, "an engine outlived the build"
    again = build_in(workspace, *SLOW_STUDY)
    assert again.returncode == 0, again.stdout + again.stderr
    for d in dirs:
        record = json.loads((d / "done.json").read_text())
        if d in finished:
            assert record["finished_at"] == finished[d]
    assert planned(build_in(workspace, *SLOW_STUDY, dry=True).stdout) == []


def test_a_digest_reads_commands_not_comments():
    """What the engine executes, not how it is explained: a comment or a
    `#:` annotation outside quotes is no command; a `#` inside quotes is."""
    text = ('# header\nvariable a index 1   #: real [0,1]\n\n'
            'print "x # kept"  # dropped\nprint \'b\'   # dropped\n')
    assert decks.commands(text) == 'variable a index 1\nprint "x # kept"\nprint \'b\''
    assert decks.commands(text) != decks.commands(text.replace("index 1", "index 2"))


def test_a_deck_edited_within_one_clock_tick_is_read_anew(tmp_path):
    """decks.file_lines parses a text once, however often the runner and
    the workflow read it, but follows every edit: rewritten at once, the
    same size, the file's time stamp may not move, its text does."""
    deck = tmp_path / "edited.in"
    for value in ("1", "2", "3"):
        deck.write_text(f"variable a index {value}\n")
        assert decks.file_lines(deck) == ((1, f"variable a index {value}", None),)
        found, _ = decks.scan(deck)
        assert found["a"].default == value


def test_every_figure_at_its_defaults_names_runs_its_decks_accept():
    """Each figure's plan resolves at the defaults: every input it gives
    is one its deck declares, in range (a plan that names an input no deck
    has fails here, not when its target is first built)."""
    for name in figures.names():
        runs = figures.runs(figures.figure(name), {})
        assert runs, name

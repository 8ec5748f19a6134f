"""Reliability, round three (issue 26): each family of careless input, at
its root. The one-line answers to bad input are the probes of
workflow/probes.py (docs/refusals.md lists them): every probe is run here
and must answer as it says, without a traceback. The rest are behaviours:
a figure with a decimal in its name built end to end, settings whose order
does not matter, digests and code inputs that see every file a run or a
figure reads, and the make front door that never hands a value to a shell.
"""
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from conftest import REPO
from workflow import build, decks, figures, imports, probes, schema
from workflow import run as runner


# ---- every probe answers as docs/refusals.md says ---------------------------------
@pytest.mark.parametrize("probe", probes.PROBES, ids=[p.label for p in probes.PROBES])
def test_probe(probe):
    answer = probes.answer(probe)
    assert probe.expect in answer, answer
    assert "Traceback" not in answer and answer != "(accepted)"


# ---- 1: a figure whose name holds a decimal --------------------------------------
def test_a_stem_with_dots_keeps_its_name(tmp_path):
    from scripts import figio
    stem = tmp_path / "fig6" / "D~0.02_holes~8+15"
    assert figio.path_of(stem, ".json").name == "D~0.02_holes~8+15.json"


@pytest.mark.engine
@pytest.mark.slow
def test_a_variant_with_a_decimal_is_built_end_to_end(tmp_path):
    """make fig6 D=0.02 HOLES="8 15" (the README's example) on a small bed:
    Snakemake finds the figure under its full name, and its JSON holds the
    holes and the D asked for. 400 disks: with the paper's rule the disks
    of a bed only a few rows deep stop on the floor beside the 8 D hole
    (144 disks let 45 out, too few to find the stages of a discharge)."""
    settings = 'D=0.02 HOLES=8\\ 15 SIDE=20'
    cmd = [sys.executable, "-m", "workflow.build", "fig6", "--set", settings,
           "--runs", str(tmp_path / "runs"), "--figures", str(tmp_path / "figures"),
           "--cores", "2"]
    done = subprocess.run(cmd, cwd=REPO, capture_output=True, text=True, timeout=900)
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-3000:]
    stem = tmp_path / "figures" / "fig6" / "D~0.02_holes~8+15_side~20"
    data = json.loads(Path(f"{stem}.json").read_text())
    assert [h["a_over_D"] for h in data["holes"]] == [8, 15]
    assert data["parameters"]["D"] == 0.02
    assert data["settings"] == {"D": "0.02", "holes": "8 15", "side": "20"}
    assert Path(f"{stem}.png").stat().st_size > 10000


# ---- 3: runs by role, each checked --------------------------------------------
def test_a_figure_gets_its_runs_by_role_and_checks_each(tmp_path):
    from analysis.trajectory import DataError
    from scripts import figio
    run = schema.Run.make("hopper", {"a": 7})
    rundir = run.path(tmp_path)
    rundir.mkdir(parents=True)
    (rundir / "params.json").write_text(json.dumps(run.params()))
    manifest = json.dumps({"root": str(tmp_path), "runs": {"hole/7": "hopper/a~7"}})
    with pytest.raises(DataError, match="has not finished"):
        figio.read_manifest(["x", "--manifest", manifest])
    (rundir / "done.json").write_text("{}")
    stem, runs, facts = figio.read_manifest(["x", "--manifest", manifest])
    assert runs == {"hole/7": rundir}


def test_a_variant_figure_records_its_settings_and_a_default_none(tmp_path):
    """The settings a variant's manifest carries go into its JSON beside
    its numbers; a default figure built after it in the same process has
    none."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from scripts import figio
    run = schema.Run.make("hopper", {"a": 7})
    rundir = run.path(tmp_path)
    rundir.mkdir(parents=True)
    (rundir / "params.json").write_text(json.dumps(run.params()))
    (rundir / "done.json").write_text("{}")
    made = {}
    for name, extra in (("variant", {"settings": {"holes": "7", "e": "0.9"}}), ("default", {})):
        manifest = json.dumps({"root": str(tmp_path), "runs": {"hole/7": "hopper/a~7"}, **extra})
        figio.read_manifest(["x", "--manifest", manifest])
        figio.save(plt.figure(), tmp_path / name, {"W": 1.0})
        made[name] = json.loads((tmp_path / f"{name}.json").read_text())
    assert made["variant"] == {"W": 1.0, "settings": {"holes": "7", "e": "0.9"}}
    assert made["default"] == {"W": 1.0}


# ---- 4: one precedence rule -----------------------------------------------------
def test_the_command_line_beats_the_study_file(tmp_path):
    study = tmp_path / "study.yaml"
    study.write_text("e: 0.9\nD: 0.02\n")
    assert build.settings_from("E=0.8", str(study)) == {"e": "0.8", "D": "0.02"}


def test_equal_values_in_other_spellings_name_one_run_and_figure():
    fig = figures.figure("fig6")
    a = build.settings_from("E=0.9", None)
    b = build.settings_from("e=0.90", None)
    c = build.settings_from("E=0.9 e=0.900", None)
    assert a == b == c
    assert figures.variant_name(fig, a) == figures.variant_name(fig, b) == "e~0.9"


def test_np_names_its_own_figure():
    """Runs on other ranks are other runs: their figure is a variant, never
    the paper's figure in its place."""
    fig = figures.figure("settle")
    assert figures.variant_name(fig, {"np": "2"}) == "np~2"


def test_an_input_of_one_engine_is_judged_on_that_engine():
    """The README's `make fig6 ENGINE=edmd t_c=1e-4`: t_c is an input of the
    hard-disk engine only, so it names the figure on that engine (it was
    refused as no input of LAMMPS's hopper); on LAMMPS it is refused."""
    fig = figures.figure("fig6")
    assert figures.variant_name(fig, {"engine": "edmd", "t_c": "1e-4"}) \
        == "engine~edmd_t_c~0.0001"
    with pytest.raises(figures.SettingError,
                       match="t_c is not an input of scene hopper on lammps"):
        figures.variant_name(fig, {"t_c": "1e-4"})


def test_a_setting_is_judged_beside_the_others():
    """lammps_pair history holds Coulomb friction only: silo_depth's default
    MUS (0 and 0.5) give it a frictionless silo, which is refused, naming
    the input; beside MUS=0.5 every run holds it and the figure is a
    variant of both (it was refused there too, each setting having been
    judged alone, at the other's default)."""
    fig = figures.figure("silo_depth")
    assert figures.variant_name(fig, {"mus": "0.5", "lammps_pair": "history"}) \
        == "lammps_pair~history_mus~0.5"
    with pytest.raises(figures.SettingError, match="lammps_pair history holds Coulomb friction"):
        figures.variant_name(fig, {"lammps_pair": "history"})
    # a setting that changes no run beside the others is still left out
    assert figures.variant_name(fig, {"mus": "0.5", "e": "0.95"}) == "mus~0.5"
    # of two spellings of one input one names the figure (each alone leaves
    # the runs as they are beside the other; both were left out, and the
    # default figure built in the variant's place)
    fig6 = figures.figure("fig6")
    both = {"t_min": "0.2", "bed.t_min": "0.2"}
    name = figures.variant_name(fig6, both)
    assert name and figures.runs(fig6, figures.parse_variant(fig6, name)) == \
        figures.runs(fig6, both) != figures.runs(fig6, {})


# ---- 6: every file a run or a figure reads ------------------------------------
def test_a_mesh_is_in_the_digest_of_the_runs_that_read_it(tmp_path, monkeypatch):
    copy = tmp_path / "decks"
    shutil.copytree(REPO / "decks", copy)
    monkeypatch.setattr(decks, "DECKS", copy)
    before = {e: decks.digest(copy / "hopper.in", e) for e in ("lammps", "liggghts")}
    with open(copy / "liggghts" / "strip.stl", "a") as f:
        f.write("\n")
    after = {e: decks.digest(copy / "hopper.in", e) for e in ("lammps", "liggghts")}
    assert after["liggghts"] != before["liggghts"] and after["lammps"] == before["lammps"]


def test_a_figure_rule_reads_exactly_the_modules_its_script_imports():
    files = {str(p.relative_to(REPO)) for p in imports.code_files("scripts.paper_table")}
    assert {"scripts/paper_table.py", "scripts/figio.py", "analysis/fidelity.py",
            "analysis/drain.py", "analysis/paper.py", "analysis/hopper.py"} <= files
    assert not any(f.startswith("workflow/") for f in files)
    assert "scripts/fig3.py" not in files and "analysis/beverloo.py" not in files


# ---- 7: no traceback reaches a user --------------------------------------------
def test_a_figure_that_cannot_be_made_says_why_in_one_line(tmp_path):
    """A figure script on a run it cannot use: one line naming the figure
    and what is wrong, never a traceback (nor `__main__:`)."""
    manifest = json.dumps({"root": str(tmp_path), "runs": {"hole/7": "hopper/a~7"}})
    done = subprocess.run([sys.executable, "-m", "scripts.fig6", str(tmp_path / "fig6"),
                           "--manifest", manifest], cwd=REPO, capture_output=True, text=True)
    lines = done.stderr.strip().splitlines()
    assert done.returncode == 1 and len(lines) == 1, done.stderr
    assert lines[0].startswith("figure fig6: ") and "has not finished" in lines[0]


def test_docs_say_which_figure_a_page_lacks(tmp_path, monkeypatch, capsys):
    from workflow import docs
    monkeypatch.setenv("FIGURES", str(tmp_path))
    assert docs.main(["--check", "--no-notebooks"]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "cannot be rendered from the figures in" in err[0]


def test_an_engine_killed_by_a_signal_is_named():
    text = runner.exit_status(-25)
    assert "SIGXFSZ" in text and "size limit" in text
    assert runner.exit_status(1) == "exit status 1"


# ---- 10: the make front door --------------------------------------------------------
def make(*args, env=None, timeout=300):
    return subprocess.run(["make", "--no-print-directory", *args], cwd=REPO,
                          capture_output=True, text=True, timeout=timeout,
                          env={**os.environ, **(env or {})})


def test_a_value_never_reaches_a_shell():
    pwned = REPO / "pwned"
    done = make("fig6", 'E=";touch pwned;"')
    assert done.returncode != 0 and not pwned.exists()
    assert "e = '\";touch pwned;\"' is not valid" in done.stderr


def test_paths_with_spaces_and_dry_run_switches(tmp_path):
    where = tmp_path / "a b"
    done = make("fig4", "DRY_RUN=1", f"RUNS={where / 'runs'}", f"FIGURES={where / 'figs'}")
    assert done.returncode == 0, done.stderr
    assert f"{where / 'figs'}/fig4.png" in done.stdout
    assert "hopper/" in done.stdout and not (where / "figs" / "fig4.png").exists()
    assert build.flag("DRY_RUN", "0") is False and build.flag("DRY_RUN", "") is False


def test_clean_runs_removes_only_what_the_workflow_made(tmp_path):
    from workflow import clean
    mine = REPO / f".test-runs-{os.getpid()}"
    try:
        mine.mkdir()
        assert "has no .hm-runs" in clean.refusal(mine)
        build.mark_runs_root(str(mine))
        assert clean.refusal(mine) is None
        assert clean.main([str(mine)]) == 0 and not mine.exists()
    finally:
        shutil.rmtree(mine, ignore_errors=True)
    assert "not a folder inside this checkout" in clean.refusal(tmp_path)

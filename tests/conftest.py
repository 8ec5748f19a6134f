"""Shared fixtures: runs built through the workflow's schema and runner.

Every scene run of the tests is a workflow.schema.Run, made by
workflow.execute in a temporary root exactly as the Snakemake rules make it
(its directory is named by its parameters; its bed is made first when
missing). Runner-level tests call workflow/run.py directly.

Markers (pytest.ini): `engine` for tests that start LAMMPS or LIGGGHTS,
`slow` for those that take more than about half a minute;
`pytest -m "not engine"` runs the rest in seconds.
"""
import subprocess
import sys
from pathlib import Path

import pytest

from workflow import run as runner
from workflow import execute, schema

REPO = Path(__file__).resolve().parent.parent
# the soft engines every shared scene test runs on; the hard-disk engine
# (edmd) has its own tests (tests/test_edmd_*.py), on the scenes it runs
ENGINES = schema.SOFT_ENGINES
SEEDS = (15485863, 32452843)  # primes > 10000, as LIGGGHTS needs
# the settling deck's D: tests whose measured numbers (in their docstrings)
# were established on its bed pin their scene to it, whatever D the
# scene's own deck takes by default
SETTLED_D = float(schema.specs("settle")["D"].default)


def pytest_collection_modifyitems(items):
    """A test that asks for an engine fixture is an engine test."""
    engine_fixtures = {"run_scene", "shared_scene", "settled_bed", "raw_engine"}
    for item in items:
        if engine_fixtures & set(getattr(item, "fixturenames", ())):
            item.add_marker(pytest.mark.engine)


def make_run(scene, engine="lammps", np=1, bed=None, **params) -> schema.Run:
    """The Run of `scene` with these inputs (bed: its bed's own inputs)."""
    given = {**params, **{f"bed.{k}": v for k, v in (bed or {}).items()}}
    if engine != "lammps":
        given["engine"] = engine
    if np != 1:
        given["np"] = np
    return schema.Run.make(scene, given)


def _runner(root):
    def _run(scene, engine="lammps", np=1, bed=None, **params):
        run = make_run(scene, engine, np, bed, **params)
        execute.execute(run, root, upstream=True)
        return run.path(root)
    return _run


@pytest.fixture
def run_scene(tmp_path):
    """run_scene(scene, engine, np=1, bed={...}, **inputs) -> run directory,
    made in this test's own root."""
    return _runner(tmp_path / "runs")


@pytest.fixture(scope="session")
def shared_scene(tmp_path_factory):
    """The same, in one root for the whole session: a run with the same
    parameters is made once (settled beds feed most tests)."""
    root = tmp_path_factory.mktemp("shared") / "runs"
    made = {}
    run = _runner(root)

    def _shared(scene, engine="lammps", np=1, bed=None, **params):
        key = str(make_run(scene, engine, np, bed, **params))
        if key not in made:
            made[key] = run(scene, engine, np, bed, **params)
        return made[key]
    return _shared


@pytest.fixture(scope="session")
def settled_bed(shared_scene):
    """settled_bed(engine, seed=SEEDS[0], np=1, **inputs) -> run directory
    of decks/settle.in (the paper's parameters unless given)."""
    def _bed(engine, seed=SEEDS[0], np=1, **params):
        if seed != SEEDS[0]:
            params["seed"] = seed
        return shared_scene("settle", engine, np, **params)
    return _bed


@pytest.fixture
def raw_engine(tmp_path):
    """raw_engine(deck, engine, cwd=None, **variables) -> (exit status,
    output): the engine started on a deck (a name under decks/, or a path
    of a deck written by the test) as a user would start it by hand,
    with none of the runner's checks, to test the decks' own guards; in
    this test's directory, or in `cwd` (made here) to keep runs apart."""
    def _raw(deck, engine, cwd=None, **variables):
        if cwd is not None:
            cwd.mkdir(parents=True)
        # an absolute path stays itself under the join
        cmd, env = runner.engine_command(engine, 1, REPO / "decks" / deck,
                                         {k: str(v) for k, v in variables.items()})
        out = subprocess.run(cmd, cwd=cwd or tmp_path, env=env, capture_output=True,
                             text=True, timeout=300)
        return out.returncode, out.stdout + out.stderr
    return _raw


def run_notebook(name: str, **env) -> str:
    """Execute notebooks/NAME (jupytext percent format: plain Python) with
    the environment variables given; return its output, fail on error."""
    import os
    result = subprocess.run([sys.executable, str(REPO / "notebooks" / name)],
                            cwd=REPO, env=dict(os.environ, MPLBACKEND="Agg", **env),
                            capture_output=True, text=True, timeout=600)
    assert result.returncode == 0, result.stderr
    return result.stdout


def edmd_cli(scene, cwd, *args, **variables) -> subprocess.CompletedProcess:
    """python -m edmd decks/SCENE.in in `cwd`, with every input as the
    runner passes them (workflow.run.engine_command: the given ones and the
    decks' defaults), then `args`."""
    deck = REPO / "decks" / f"{scene}.in"
    cmd, env = runner.engine_command("edmd", 1, deck, {k: str(v) for k, v in variables.items()})
    return subprocess.run(cmd + list(args), cwd=cwd, env=env, capture_output=True, text=True,
                          timeout=300)

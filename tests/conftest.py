"""Shared fixtures: run a deck on an engine in a fresh directory."""
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO))

from scripts import run as runner  # noqa: E402

ENGINES = runner.ENGINES


@pytest.fixture
def run_deck(tmp_path):
    """run_deck(deck, engine, np=1, name=None, **variables) -> run directory.

    deck is relative to decks/; raises runner.RunError when the run fails.
    """
    def _run(deck, engine, np=1, name=None, **variables):
        rundir = tmp_path / (name or f"{Path(deck).stem}-{engine}-np{np}")
        runner.run(REPO / "decks" / deck, rundir, engine, np,
                   {k: str(v) for k, v in variables.items()}, echo=None)
        return rundir
    return _run


@pytest.fixture(scope="session")
def shared_run(tmp_path_factory):
    """shared_run(deck, engine, np=1, **variables) -> run directory, run once
    per session for each distinct set of arguments (settled beds feed the
    settling tests and every hopper test)."""
    root = tmp_path_factory.mktemp("shared")
    done = {}

    def _run(deck, engine, np=1, requires=(), **variables):
        key = (deck, engine, np, tuple(sorted(variables.items())))
        if key not in done:
            name = "-".join([Path(deck).stem, engine, f"np{np}"] +
                            [f"{k}{v}" for k, v in sorted(variables.items())
                             if k != "bed"] + [str(len(done))])
            rundir = root / name
            runner.run(REPO / "decks" / deck, rundir, engine, np,
                       {k: str(v) for k, v in variables.items()},
                       requires=requires, echo=None)
            done[key] = rundir
        return done[key]
    return _run


SEEDS = (15485863, 32452843)  # primes > 10000, as LIGGGHTS needs


@pytest.fixture(scope="session")
def settled_bed(shared_run):
    """settled_bed(engine, seed=SEEDS[0], np=1, **variables) -> run directory
    of decks/settle.in at the paper's parameters."""
    def _bed(engine, seed=SEEDS[0], np=1, **variables):
        return shared_run("settle.in", engine, np, seed=seed, **variables)
    return _bed


def run_notebook(name: str, **env) -> str:
    """Execute notebooks/NAME (jupytext percent format: plain Python) with
    the environment variables given; return its output, fail on error."""
    import os
    import subprocess
    result = subprocess.run([sys.executable, str(REPO / "notebooks" / name)],
                            cwd=REPO, env=dict(os.environ, MPLBACKEND="Agg", **env),
                            capture_output=True, text=True, timeout=600)
    assert result.returncode == 0, result.stderr
    return result.stdout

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

"""`make clean-runs`: remove the runs' root, and nothing else.

    python -m workflow.clean [RUNS]      (RUNS: the argument, or $RUNS, or runs)

RUNS is removed only if the workflow made it (it holds the marker
workflow/build.py writes, .hm-runs) and it lies inside this checkout,
strictly below it, and is neither one of the checkout's own folders (decks/,
figures/, workflow/, ...) nor holds one. Anything else is refused in one
line, and nothing is removed.
"""
from __future__ import annotations

import os
import shutil
import sys
from pathlib import Path

from workflow.build import REPO, RUNS_MARKER

# the checkout's own folders, never a root of runs
PROTECTED = ("analysis", "decks", "docs", "edmd", "figures", "notebooks", "scripts",
             "tests", "workflow", ".git", ".venv", ".ci")


def refusal(runs: Path) -> str | None:
    """Why RUNS may not be removed, or None."""
    target = runs.resolve()
    if not target.exists():
        return f"RUNS={runs}: no such directory (nothing to remove)"
    if not target.is_relative_to(REPO) or target == REPO:
        return (f"RUNS={runs}: {target} is not a folder inside this checkout ({REPO}); "
                "remove it yourself if you mean it")
    for name in PROTECTED:
        own = (REPO / name).resolve()
        if target == own or own.is_relative_to(target) or target.is_relative_to(own):
            return f"RUNS={runs}: {target} is, holds or lies in the checkout's {name}/"
    if not (target / RUNS_MARKER).is_file():
        return (f"RUNS={runs}: {target} has no {RUNS_MARKER}: the workflow did not make it "
                "(make writes the marker in every RUNS it builds in)")
    return None


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    runs = Path(argv[0] if argv else os.environ.get("RUNS") or "runs")
    why = refusal(runs)
    if why:
        print(f"make clean-runs: {why}", file=sys.stderr)
        return 2
    shutil.rmtree(runs)
    print(f"make clean-runs: removed {runs}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

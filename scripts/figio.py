"""Write a figure target's PNG and JSON, both atomically.

Every figure target T writes FIG/T.png and FIG/T.json: the numbers plotted,
the parameters, and the engine(s) with their versions; no timings or load
averages (they would change the committed JSON on every rebuild: the
benchmark, whose results they are, is the exception).
"""
from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np


def _plain(obj):
    """numpy scalars and arrays as JSON-ready Python objects."""
    if isinstance(obj, dict):
        return {str(k): _plain(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_plain(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return _plain(obj.tolist())
    if isinstance(obj, np.generic):
        return obj.item()
    if isinstance(obj, float) and not np.isfinite(obj):
        return None
    return obj


def save(fig, stem: str | Path, data: dict) -> None:
    """Save fig as STEM.png and data as STEM.json (write, then rename)."""
    stem = Path(stem)
    stem.parent.mkdir(parents=True, exist_ok=True)
    tmp_json = stem.with_name(f".{stem.name}.json.tmp{os.getpid()}")
    tmp_png = stem.with_name(f".{stem.name}.png.tmp{os.getpid()}")
    # sorted keys: a changed number changes its line, not the order of many
    tmp_json.write_text(json.dumps(_plain(data), indent=2, sort_keys=True) + "\n")
    fig.savefig(tmp_png, format="png", dpi=120)
    os.replace(tmp_json, stem.with_suffix(".json"))
    os.replace(tmp_png, stem.with_suffix(".png"))


def engines(records: list[dict]) -> dict[str, str]:
    """{engine: version} of the runs behind a figure."""
    return {r["engine"]: r["engine_version"] for r in records}


def cli(main, argv=None) -> None:
    """The command line every figure script shares,

        python -m scripts.NAME STEM RUNDIR...

    which calls main(stem, rundirs). A run that is missing, unfinished or
    unreadable ends in one line naming it (the project's DataError), not in
    a traceback."""
    import sys

    from analysis.trajectory import DataError
    argv = sys.argv[1:] if argv is None else argv
    if len(argv) < 2:
        print(f"usage: python -m {main.__module__} STEM RUNDIR...", file=sys.stderr)
        sys.exit(2)
    try:
        main(argv[0], argv[1:])
    except DataError as err:
        print(f"{main.__module__}: {err}", file=sys.stderr)
        sys.exit(1)

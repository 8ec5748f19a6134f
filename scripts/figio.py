"""What every figure script shares: its command line, and writing its PNG
and JSON, both atomically.

    python -m scripts.NAME STEM --manifest JSON

The manifest (the workflow writes it: workflow/Snakefile) names the runs by
role, {"root": RUNS, "runs": {role: "SCENE/NAME"}, "facts": {...},
"summaries": {role: path}, "settings": {KEY: VALUE} (a variant's)}; `cli` checks every run before the script
computes anything: it has finished (done.json) and its params.json names
the same scene and run as its directory (a directory copied over another is
refused). The script's main(stem, runs, facts) gets {role: run directory}.
A missing, unfinished or unreadable run, a figure that cannot be made from
its runs, or figures/ not writable ends in one line that names it, never in
a traceback.

Every figure target T writes FIG/T.png and FIG/T.json: the numbers plotted,
the parameters, the engines with their versions (`engines`: {engine:
version}) and, for a variant FIG/T/VARIANT, the settings it was built with
(`settings`: {KEY: VALUE}, as its name spells them); no timings or load averages (they would change the committed
JSON on every rebuild: the benchmark, whose results they are, is the
exception).
"""
from __future__ import annotations

import json
import os
import sys
import traceback
from pathlib import Path

import numpy as np

from analysis.results import plain
from analysis.trajectory import DataError, read_json


def path_of(stem: str | Path, suffix: str) -> Path:
    """STEM.suffix, the suffix appended (a stem may hold dots: D~0.02)."""
    stem = Path(stem)
    return stem.with_name(stem.name + suffix)


# the settings (make variables) of the variant figure being built, from its
# manifest (read_manifest): save records them in its JSON, whose numbers
# would otherwise not say which inputs they are of (a model option that
# leaves the printed contact model as it is: lammps_pair); {} for a default
# figure, whose JSON stays as it was
variant_settings: dict[str, str] = {}


# the size of a variant's settings in its picture [pt]
VARIANT_FONT = 8


def save(fig, stem: str | Path, data: dict) -> None:
    """Save fig as STEM.png and data as STEM.json (write, then rename),
    with the variant's `settings` when it has any, in the JSON and in the
    PNG's lower right corner (a variant's picture is not the default's)."""
    stem = Path(stem)
    if variant_settings:
        data = {**data, "settings": dict(variant_settings)}
        fig.text(0.998, 0.002, "variant: " + ", ".join(f"{k} = {v}" for k, v
                                                       in sorted(variant_settings.items())),
                 ha="right", va="bottom", fontsize=VARIANT_FONT, color="0.3")
        # a strip of one line at the bottom for it, the axes and their
        # labels above it (a long list of settings ran across them)
        from matplotlib.layout_engine import ConstrainedLayoutEngine
        engine = fig.get_layout_engine()
        if isinstance(engine, ConstrainedLayoutEngine):
            strip = 1.6 * VARIANT_FONT / 72 / fig.get_figheight()
            engine.set(rect=(0, strip, 1, 1 - strip))
    stem.parent.mkdir(parents=True, exist_ok=True)
    tmp_json = stem.with_name(f".{stem.name}.json.tmp{os.getpid()}")
    tmp_png = stem.with_name(f".{stem.name}.png.tmp{os.getpid()}")
    # sorted keys: a changed number changes its line, not the order of many
    tmp_json.write_text(json.dumps(plain(data), indent=2, sort_keys=True) + "\n")
    fig.savefig(tmp_png, format="png", dpi=120)
    os.replace(tmp_json, path_of(stem, ".json"))
    os.replace(tmp_png, path_of(stem, ".png"))


def draw_disks(ax, pos, D, colours, edge: float = 0.2):
    """Disks of diameter D [L] at pos, in data units, faces `colours`."""
    from matplotlib.collections import EllipseCollection
    ax.add_collection(EllipseCollection(
        np.full(len(pos), D), np.full(len(pos), D), np.zeros(len(pos)),
        offsets=pos, units="x", offset_transform=ax.transData,
        facecolors=colours, edgecolors="k", linewidths=edge))


def engines(records: list[dict]) -> dict[str, str]:
    """{engine: version} of the runs behind a figure."""
    return {r["engine"]: r["engine_version"] for r in records}


def check_run(rundir: Path, expected: str) -> None:
    """DataError unless RUNDIR is the finished run SCENE/NAME it is named."""
    params = rundir / "params.json"
    if not (rundir / "done.json").is_file():
        raise DataError(f"{rundir}: the run has not finished (no done.json)")
    if not params.is_file():
        raise DataError(f"{rundir}: no params.json: not a run the workflow made")
    record = read_json(params)
    found = f"{record.get('scene')}/{record.get('name')}"
    if found != expected or rundir.parent.name != record.get("scene") \
            or rundir.name != record.get("name"):
        raise DataError(f"{rundir}: its params.json is the run {found}, not {expected}: "
                        "a directory copied or moved over another; remove it and rebuild")


def read_manifest(argv: list[str]) -> tuple[str, dict[str, Path], dict]:
    """(stem, {role: run directory}, facts) of a figure's command line."""
    variant_settings.clear()        # until this manifest's are read
    if len(argv) != 3 or argv[1] != "--manifest":
        raise DataError("usage: python -m scripts.NAME STEM --manifest JSON "
                        "(make builds the figures: make NAME)")
    try:
        manifest = json.loads(argv[2])
    except json.JSONDecodeError as err:
        raise DataError(f"the manifest is not JSON ({err.msg})") from None
    root = Path(manifest.get("root", "runs"))
    runs = {}
    for role, run in manifest.get("runs", {}).items():
        rundir = root / run
        check_run(rundir, run)
        runs[role] = rundir
    if not runs:
        raise DataError("the manifest names no run")
    facts = dict(manifest.get("facts", {}))
    variant_settings.update(manifest.get("settings", {}))
    if "summaries" in manifest:
        facts["summaries"] = {role: Path(p) for role, p in manifest["summaries"].items()}
    return argv[0], runs, facts


def cli(main, name: str, argv=None) -> None:
    """Run a figure script's main(stem, runs, facts) from its command line;
    every failure is one line on stderr naming the figure (a bug's
    traceback goes to STEM.error.log beside the figure, not to the user)."""
    argv = sys.argv[1:] if argv is None else argv
    stem = argv[0] if argv else name
    try:
        main(*read_manifest(argv))
    except DataError as err:
        print(f"figure {name}: {err}", file=sys.stderr)
        sys.exit(1)
    except OSError as err:
        print(f"figure {name}: {err.filename or stem}: {err.strerror}", file=sys.stderr)
        sys.exit(1)
    except Exception as err:        # a bug: its traceback is kept, not shown
        log = path_of(stem, ".error.log")
        try:
            log.parent.mkdir(parents=True, exist_ok=True)
            log.write_text(traceback.format_exc())
            where = f"traceback in {log}"
        except OSError:
            where = "no traceback kept"
        print(f"figure {name}: failed ({type(err).__name__}: {err}); {where}",
              file=sys.stderr)
        sys.exit(1)

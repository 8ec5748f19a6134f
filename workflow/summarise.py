"""One run's measurement, for a figure that measures each of its runs as a
job of its own (FIGURE.summary: speed_accuracy, stability_map).

    python -m workflow.summarise FIGURE SCENE NAME [--runs RUNS]

Calls the figure's summary function (an analysis function of the run
directory and the figure's facts) on RUNS/SCENE/NAME and writes its result
to RUNS/.summaries/FIGURE/SCENE/NAME.json (atomically), which the figure's
script reads. Snakemake makes one such job per run, on every core, and
redoes it when the analysis it imports changes.
"""
from __future__ import annotations

import argparse
import importlib
import json
import sys
from pathlib import Path

from analysis.results import plain
from analysis.trajectory import DataError
from workflow import figures, schema
from workflow.run import write_json_atomic


def summary_path(root: Path | str, figure: str, run: schema.Run) -> Path:
    return Path(root) / ".summaries" / figure / run.scene / f"{run.name}.json"


def summarise(fig: figures.Figure, run: schema.Run, root: Path | str) -> dict:
    module, _, function = fig.summary.rpartition(".")
    measure = getattr(importlib.import_module(module), function)
    return plain(measure(run.path(root), figures.facts(fig, {})))


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("figure")
    parser.add_argument("scene")
    parser.add_argument("name")
    parser.add_argument("--runs", default="runs")
    args = parser.parse_args(argv)
    try:
        fig = figures.figure(args.figure)
        run = schema.parse(args.scene, args.name)
        result = summarise(fig, run, args.runs)
    except (figures.SettingError, schema.ParameterError, DataError) as err:
        print(f"summarise {args.figure} {args.scene}/{args.name}: {err}", file=sys.stderr)
        return 1
    target = summary_path(args.runs, fig.name, run)
    target.parent.mkdir(parents=True, exist_ok=True)
    write_json_atomic(target, json.loads(json.dumps(result)))
    return 0


if __name__ == "__main__":
    sys.exit(main())

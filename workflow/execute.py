"""Run one run of the workflow: the command every scene rule calls.

    python -m workflow.execute SCENE NAME [--runs RUNS] [--quiet]

NAME is the run's canonical name (workflow.schema); the run goes to
RUNS/SCENE/NAME. Its parameters are checked, the run it starts from (its
bed) must have finished (the workflow makes it first), params.json is
written, and workflow/run.py runs the deck (a directory that holds another run
is refused). A bad name or value, an
unfinished bed or an engine failure ends in one line on stderr and a
non-zero exit, never a traceback.

The same function serves the tests (tests/conftest.py), which build their
runs through this schema and runner without Snakemake: `execute` with
`upstream=True` first makes the bed if it is missing.
"""
from __future__ import annotations

import argparse
import hashlib
import sys
from pathlib import Path

from workflow import decks, imports, schema
from workflow import run as runner


def digest(run: schema.Run) -> str:
    """The hash of the deck and every include the run reads, and for edmd
    (an engine of this repository) of the engine's modules too: a changed
    file changes it, and Snakemake reruns the run (its params trigger)."""
    deck = decks.digest(run.deck, run.engine, {k: v for k, v in run.values.items()
                                               if v is not None})
    if run.engine != schema.HARD_ENGINE:
        return deck
    h = hashlib.sha256(deck.encode())
    for path in imports.code_files("edmd.__main__"):
        h.update(str(path.relative_to(imports.REPO)).encode() + b"\0" + path.read_bytes())
    return h.hexdigest()[:16]


def execute(run: schema.Run, root: Path | str, echo=None, upstream: bool = False) -> dict:
    """Run `run` in ROOT/SCENE/NAME; return its done.json record. With
    `upstream`, the run it starts from is made first if it has not finished
    (tests; the workflow makes it as a job of its own)."""
    root = Path(root)
    scene = schema.scene(run.scene)
    variables = run.variables()
    requires = []
    up = run.upstream()
    up_dir = up.path(root) if up else None
    if up is not None:
        if not (up_dir / runner.DONE).exists():
            if not upstream:
                raise runner.RunError(f"its {scene.upstream} run {up_dir} has not "
                                      "finished; make it first")
            execute(up, root, echo=echo, upstream=True)
        variables[scene.link] = str((up_dir / scene.output).resolve())
        requires.append(up_dir)
    params = {**run.params(), "deck_digest": digest(run),
              "upstream_dir": str(up_dir) if up_dir else None}
    return runner.run(run.deck, run.path(root), run.engine, run.np, variables, requires,
                      echo=echo, params=params, record_failure=run.record_failure)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("scene")
    parser.add_argument("name")
    parser.add_argument("--runs", default="runs", help="the root of the run directories")
    parser.add_argument("--quiet", action="store_true")
    args = parser.parse_args(argv)
    try:
        record = execute(schema.parse(args.scene, args.name), Path(args.runs),
                         echo=None if args.quiet else print)
    except (schema.ParameterError, runner.RunError) as err:
        print(f"{args.scene}/{args.name}: {err}", file=sys.stderr)
        return 1
    failed = record.get("failed")
    print(f"{args.scene}/{args.name}: done in {record['wall_seconds']:.1f} s"
          + (f" (its failure recorded: {failed.splitlines()[0]})" if failed else ""))
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""The front door behind `make`: settings checked, targets named, Snakemake run.

    python -m workflow.build TARGET... [--set "NAME=VALUE ..."] [--study FILE]
        [--runs DIR] [--figures DIR] [--executor local|slurm] [--cores N]
        [--dry-run] [--list] [-- SNAKEMAKE ARGS]

TARGET is a figure (contact, settle, fig1, ..., speed_accuracy), a tier
(figures: the paper's; studies; beverloo; fidelity; all), or one run,
SCENE/NAME (e.g. hopper/a~7). --set takes settings as make passes them
(MAKEOVERRIDES) and --study a study config file (YAML, the same names);
the command line wins over the file. Every setting of every figure is
checked before Snakemake starts: an unknown name, a value out of its
input's range, or a setting that changes none of the target's figures is
refused in one line (workflow.figures). A figure under other than the
default settings is built as figures/T/VARIANT.png, beside figures/T.png.

Snakemake then makes every run that is missing or out of date (a changed
deck, include or parameter: the rule's params) and the figures over them,
on every core (or --cores N), locally or as SLURM jobs (--executor slurm:
workflow/profiles/slurm). Its progress line ("N of M steps (P%) done")
counts the whole build. A build that was killed leaves no finished-looking
run behind (done.json is written last), and the next build redoes the
runs that did not finish (--rerun-incomplete) and only those.
"""
from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
from pathlib import Path

from workflow import figures, schema

REPO = Path(__file__).resolve().parent.parent
SNAKEFILE = REPO / "workflow" / "Snakefile"
PROFILES = REPO / "workflow" / "profiles"
TIER_TARGETS = {"figures": ("paper",), "studies": ("studies",), "beverloo": ("beverloo",),
                "fidelity": ("fidelity",), "all": figures.TIERS}


class BuildError(Exception):
    pass


def settings_from(overrides: str, study: str | None) -> dict[str, str]:
    raw = figures.read_study(study) if study else {}
    raw.update(figures.parse_overrides(overrides))
    return figures.canonical_settings(raw)


def figure_targets(names: list[str], settings: dict[str, str],
                   figures_dir: str) -> list[tuple[figures.Figure, str]]:
    """(figure, variant) of every figure target; a tier's figures take the
    settings each takes, a named figure must take them all."""
    chosen: list[tuple[figures.Figure, bool]] = []
    several = len(names) > 1
    for name in names:
        if name in TIER_TARGETS:
            chosen += [(f, True) for tier in TIER_TARGETS[name] for f in figures.figures_of(tier)]
        else:
            chosen.append((figures.figure(name.replace("-", "_")), several))
    known = figures.all_inputs() | {k for f in figures.names()
                                    for k in figures.figure(f).settings}
    for name in settings:
        base = name[len(schema.UPSTREAM_PREFIX):] if name.startswith(schema.UPSTREAM_PREFIX) \
            else name
        if base not in known:
            raise figures.SettingError(f"unknown setting {name!r}: not an input of any deck "
                                       "nor a figure's setting (make help lists them)")
    out, used = [], set()
    for fig, in_tier in chosen:
        mine = figures.taken(fig, settings) if in_tier else settings
        figures.runs(fig, mine)          # every value checked, every setting used
        used |= set(mine)
        out.append((fig, figures.variant_name(fig, mine)))
    unused = sorted(set(settings) - used)
    if unused:
        raise figures.SettingError(f"the setting {unused[0]} changes none of the figures "
                                   f"of {' '.join(names)}")
    seen, unique = set(), []
    for fig, variant in out:
        if (fig.name, variant) not in seen:
            seen.add((fig.name, variant))
            unique.append((fig, variant))
    return unique


def run_target(text: str, settings: dict[str, str]) -> schema.Run:
    scene_name, _, name = text.partition("/")
    run = schema.parse(scene_name, name or schema.DEFAULT_NAME)
    return run.with_params(**settings) if settings else run


def figure_runs(fig: figures.Figure, variant: str, np_ranks: str | None) -> list[schema.Run]:
    """The runs a figure rule reads (the Snakefile's inputs of a figure):
    the variant's settings, with NP, which no figure name holds."""
    settings = figures.parse_variant(fig, variant)
    if np_ranks:
        settings["np"] = str(np_ranks)
    return figures.runs(fig, settings)


def with_missing_runs(targets: list[tuple[figures.Figure, str]], runs_root: str,
                      np_ranks: str | None, figures_dir: str) -> list[str]:
    """The figure files to rebuild because some of their runs are missing.
    Snakemake leaves a figure whose file exists alone when its input runs
    are missing (nothing it reads is newer), so a fresh clone with the
    committed figures, or an emptied runs/, would rebuild nothing: such a
    figure is forced, which makes its missing runs and reuses the others."""
    out = []
    for fig, variant in targets:
        png = figures.stem(fig, variant, figures_dir).with_suffix(".png")
        if png.exists() and any(not (r.path(runs_root) / "done.json").exists()
                                for r in figure_runs(fig, variant, np_ranks)):
            out.append(str(png))
    return out


def forcing(extra: list[str], files: list[str]) -> list[str]:
    """Snakemake arguments with `files` added to --forcerun (merged into a
    --forcerun the caller gave, which takes every word up to the next
    option)."""
    if not files:
        return list(extra)
    extra = list(extra)
    if "--forcerun" in extra:
        at = extra.index("--forcerun") + 1
        return extra[:at] + files + extra[at:]
    return extra + ["--forcerun", *files]


def snakemake_command(targets: list[str], args) -> list[str]:
    exe = shutil.which("snakemake", path=str(Path(sys.executable).parent)) or "snakemake"
    config = [f"runs={args.runs}", f"figures={args.figures}"]
    if args.np:
        config.append(f"np={args.np}")
    cmd = [exe, "--snakefile", str(SNAKEFILE), "--directory", str(REPO),
           "--rerun-incomplete", "--config", *config, "--cores", str(args.cores)]
    if args.executor == "slurm":
        cmd += ["--executor", "slurm", "--profile", str(PROFILES / "slurm"),
                "--jobs", str(args.jobs)]
    elif args.executor != "local":
        raise BuildError(f"EXECUTOR={args.executor!r}: choose local or slurm")
    if args.dry_run:
        cmd += ["--dry-run"]
    return cmd + targets + list(args.snakemake)   # --forcerun takes every word after it


def snakemake_running(directory: Path) -> bool:
    """Whether a Snakemake process works on `directory` now (its command
    line names it)."""
    for proc in Path("/proc").iterdir():
        if not proc.name.isdigit() or int(proc.name) == os.getpid():
            continue
        try:
            words = (proc / "cmdline").read_bytes().split(b"\0")
        except OSError:
            continue
        if any(w.endswith(b"snakemake") for w in words[:2]) and str(directory).encode() in words:
            return True
    return False


def clear_stale_lock(cmd: list[str], directory: Path) -> None:
    """A build killed with SIGKILL (or a lost machine) leaves Snakemake's
    lock behind, and the next build would refuse to start. With no Snakemake
    running on the directory, the lock is stale: remove it (snakemake
    --unlock), so that the next build goes on where the killed one stopped."""
    locks = directory / ".snakemake" / "locks"
    if not locks.is_dir() or not any(locks.iterdir()) or snakemake_running(directory):
        return
    print("build: removing the lock a killed build left (no Snakemake is running here)",
          flush=True)
    unlock = [w for w in cmd if not w.endswith(".png") and not w.endswith("done.json")]
    subprocess.run(unlock + ["--unlock"], check=False, capture_output=True)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("targets", nargs="+")
    parser.add_argument("--set", default="", help="NAME=VALUE ... as make passes them")
    parser.add_argument("--study", default=None)
    parser.add_argument("--runs", default="runs")
    parser.add_argument("--figures", default="figures")
    parser.add_argument("--executor", default="local")
    parser.add_argument("--cores", default="all")
    parser.add_argument("--jobs", default="20", help="SLURM jobs at a time")
    parser.add_argument("--dry-run", action="store_true")
    parser.add_argument("--list", action="store_true",
                        help="print the target files and exit")
    argv = sys.argv[1:] if argv is None else argv
    if "--" in argv:
        cut = argv.index("--")
        argv, extra = argv[:cut], argv[cut + 1:]
    else:
        extra = []
    args = parser.parse_args(argv)
    args.snakemake = extra
    try:
        settings = settings_from(args.set, args.study)
        files, names = [], []
        for t in args.targets:
            if "/" in t:
                files.append(str(run_target(t, settings).path(args.runs) / "done.json"))
            else:
                names.append(t)
        args.np = settings.get("np")
        forced = []
        if names:
            chosen = figure_targets(names, settings, args.figures)
            files += [str(figures.stem(fig, variant, args.figures)) + ".png"
                      for fig, variant in chosen]
            forced = with_missing_runs(chosen, args.runs, args.np, args.figures)
        args.snakemake = forcing(args.snakemake, forced)
        cmd = snakemake_command(files, args)
    except (figures.SettingError, schema.ParameterError, BuildError) as err:
        print(f"make: {err}", file=sys.stderr)
        return 2
    if args.list:
        print("\n".join(files))
        return 0
    print(f"build: {len(files)} target(s): " + " ".join(files[:6])
          + (" ..." if len(files) > 6 else ""), flush=True)
    if forced:
        print(f"build: {len(forced)} figure(s) rebuilt because some of their runs are "
              "missing: " + " ".join(forced), flush=True)
    clear_stale_lock(cmd, REPO)
    os.execv(cmd[0], cmd)


if __name__ == "__main__":
    sys.exit(main())

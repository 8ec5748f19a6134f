"""The front door behind `make`: settings checked, targets named, Snakemake run.

    python -m workflow.build TARGET... [--from-make] [--set "NAME=VALUE ..."]
        [--study FILE] [--runs DIR] [--figures DIR] [--executor local|slurm]
        [--cores N] [--oversubscribe] [--dry-run] [--list] [-- SNAKEMAKE ARGS]

TARGET is a figure (contact, settle, fig1, ..., speed_accuracy), a tier
(figures: the paper's; studies; beverloo; fidelity; all), or one run,
SCENE/NAME (e.g. hopper/a~7). With --from-make the settings are the
variables given on make's command line, read from the MAKEFLAGS make hands
its recipes, and make's own (RUNS, FIGURES, EXECUTOR, CORES, STUDY, DRY_RUN,
OVERSUBSCRIBE) come from the environment: no setting ever passes through a
shell. --set takes settings as text (NAME=VALUE words) and --study a study
config file (YAML, the same names); the command line wins over the file
(workflow.figures: the precedence rule). Every setting of every figure is
checked before Snakemake starts: an unknown name, a value out of its
input's range or refused by a deck's guard, or a setting that changes none
of the target's figures is refused in one line. A figure under other than
the default settings is built as figures/T/VARIANT.png, beside
figures/T.png.

Resources: CORES is `all` (this machine's) or a whole number >= 1; a run's
NP may not exceed this machine's cores on a local build (MPI ranks that
share a core busy-wait for each other) unless OVERSUBSCRIBE=1.

Snakemake then makes every run that is missing or out of date (a changed
deck, include or parameter: the rule's params) and the figures over them,
locally or as SLURM jobs (--executor slurm: workflow/profiles/slurm). A
build that was killed leaves no finished-looking run behind (done.json is
written last), and the next build redoes the runs that did not finish
(--rerun-incomplete) and only those.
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
# the file that marks a directory as a root of runs the workflow made
# (make clean-runs removes nothing else)
RUNS_MARKER = ".hm-runs"


class BuildError(Exception):
    pass


def machine_cores() -> int:
    return len(os.sched_getaffinity(0))


def settings_from(overrides: str, study: str | None) -> dict[str, str]:
    """The settings of a --set text and a study file (the text wins)."""
    return figures.merged_settings(figures.parse_overrides(overrides),
                                   figures.read_study(study) if study else {})


def settings_from_make(environ) -> dict[str, str]:
    """The settings given on make's command line (MAKEFLAGS) and in its
    STUDY file; make's own variables are read apart (make_options)."""
    given = {k: v for k, v in figures.parse_makeflags(environ.get("MAKEFLAGS", "")).items()
             if k not in figures.MAKE_VARIABLES}
    study = environ.get("STUDY") or None
    return figures.merged_settings(given, figures.read_study(study) if study else {})


def flag(name: str, text: str | None) -> bool:
    """A make switch: empty or 0 is off, 1 on; anything else refused."""
    text = (text or "").strip()
    if text not in ("", "0", "1"):
        raise BuildError(f"{name}={text!r}: give 1 (on) or 0 (off)")
    return text == "1"


def cores(text: str) -> str:
    """CORES as Snakemake takes it: `all` or a whole number >= 1."""
    text = str(text).strip()
    if text == "all":
        return text
    try:
        n = int(text)
    except ValueError:
        n = 0
    if n < 1:
        raise BuildError(f"CORES={text!r}: give all or a whole number >= 1")
    return str(n)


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
    unique = {(fig.name, variant): (fig, variant) for fig, variant in out}
    return list(unique.values())


def run_target(text: str, settings: dict[str, str]) -> schema.Run:
    """The run RUN=SCENE/NAME names, with the settings given beside it; a
    setting that gives one of the name's own inputs another value is
    refused (which of the two was meant?)."""
    scene_name, _, name = text.partition("/")
    if not name:
        raise BuildError(f"make run: RUN={text!r} names no run: give RUN={scene_name}/NAME "
                         f"(RUN={scene_name}/{schema.DEFAULT_NAME} for the defaults)")
    run = schema.parse(scene_name, name)
    named = schema.parse_name(name)
    clash = sorted(k for k, v in settings.items()
                   if k in named and not schema.same_value(named[k], v))
    if clash:
        raise BuildError(f"make run: RUN={text} sets " + ", ".join(
            f"{k}={named[k]} and the command line {k}={settings[k]}" for k in clash)
            + ": give each input once")
    return run.with_params(**settings) if settings else run


def figure_manifest(fig: figures.Figure, variant: str) -> list[tuple[str, schema.Run]]:
    """(role, run) of a figure rule: the variant's settings (NP is one)."""
    return figures.manifest(fig, figures.parse_variant(fig, variant))


def figure_runs(fig: figures.Figure, variant: str) -> list[schema.Run]:
    """The runs a figure rule reads (the Snakefile's inputs of a figure)."""
    return [run for _, run in figure_manifest(fig, variant)]


def with_missing_runs(targets: list[tuple[figures.Figure, str]], runs_root: str,
                      figures_dir: str) -> list[str]:
    """The figure files to rebuild because some of their runs are missing.
    Snakemake leaves a figure whose file exists alone when its input runs
    are missing (nothing it reads is newer), so a fresh clone with the
    committed figures, or an emptied runs/, would rebuild nothing: such a
    figure is forced, which makes its missing runs and reuses the others."""
    out = []
    for fig, variant in targets:
        png = Path(f"{figures.stem(fig, variant, figures_dir)}.png")
        if png.exists() and any(not (r.path(runs_root) / "done.json").exists()
                                for r in figure_runs(fig, variant)):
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


def check_resources(runs: list[schema.Run], args) -> None:
    """NP within this machine's cores on a local build (or OVERSUBSCRIBE)."""
    if args.executor != "local" or args.oversubscribe:
        return
    have = machine_cores()
    wide = max(runs, key=lambda r: r.np, default=None)
    if wide is not None and wide.np > have:
        raise BuildError(f"NP={wide.np} ({wide}) is more than the {have} cores of this "
                         "machine: MPI ranks that share a core busy-wait for each other; "
                         f"give NP <= {have}, or OVERSUBSCRIBE=1 to run it anyway")


def check_writable(*dirs: str) -> None:
    for d in dirs:
        path = Path(d)
        try:
            path.mkdir(parents=True, exist_ok=True)
        except OSError as err:
            raise BuildError(f"{d}: cannot create it ({err.strerror})") from None
        if not os.access(path, os.W_OK | os.X_OK):
            raise BuildError(f"{d}: not writable")


def mark_runs_root(root: str) -> None:
    marker = Path(root) / RUNS_MARKER
    if not marker.exists():
        marker.write_text("runs made by workflow/build.py; make clean-runs removes "
                          "this directory\n")


def snakemake_command(targets: list[str], args) -> list[str]:
    exe = shutil.which("snakemake", path=str(Path(sys.executable).parent)) or "snakemake"
    config = [f"runs={args.runs}", f"figures={args.figures}"]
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


def parse_args(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("targets", nargs="*")
    parser.add_argument("--run", action="store_true",
                        help="the target is the run RUN=SCENE/NAME (make run)")
    parser.add_argument("--runs-below", default=None,
                        help="the runs go to RUNS/THIS (make bench)")
    parser.add_argument("--from-make", action="store_true",
                        help="settings from MAKEFLAGS, make's own variables from the environment")
    parser.add_argument("--set", default="", help="NAME=VALUE ... settings as text")
    parser.add_argument("--study", default=None)
    parser.add_argument("--runs", default="runs")
    parser.add_argument("--figures", default="figures")
    parser.add_argument("--executor", default="local")
    # given here, it wins over make's CORES (make bench times one run at a time)
    parser.add_argument("--cores", default=None)
    parser.add_argument("--jobs", default="20", help="SLURM jobs at a time")
    parser.add_argument("--oversubscribe", action="store_true")
    parser.add_argument("--dry-run", action="store_true")
    parser.add_argument("--list", action="store_true",
                        help="print the target files and exit")
    argv = sys.argv[1:] if argv is None else argv
    extra = []
    if "--" in argv:
        cut = argv.index("--")
        argv, extra = argv[:cut], argv[cut + 1:]
    args = parser.parse_args(argv)
    args.snakemake = extra
    return args


def from_make(args, environ) -> dict[str, str]:
    """Make's own variables into args; the settings of make's command line."""
    args.runs = environ.get("RUNS") or args.runs
    if args.run:
        run = (environ.get("RUN") or "").strip()
        if "/" not in run:
            raise BuildError(f"make run: RUN={run!r}: give RUN=SCENE/NAME, e.g. RUN=hopper/a~7")
        args.targets = [run]
    args.figures = environ.get("FIGURES") or args.figures
    args.executor = environ.get("EXECUTOR") or args.executor
    args.cores = args.cores or environ.get("CORES")
    args.dry_run = args.dry_run or flag("DRY_RUN", environ.get("DRY_RUN"))
    args.oversubscribe = args.oversubscribe or flag("OVERSUBSCRIBE", environ.get("OVERSUBSCRIBE"))
    if environment_overrides(environ):
        raise BuildError("make -e hides the settings of make's command line from the build "
                         "(its MAKEFLAGS holds none of them): run make without -e")
    unread = figures.environment_settings(environ)
    if unread:
        print("build: not read from the environment: "
              + ", ".join(f"{k}={environ[k]}" for k in unread)
              + " (settings go on make's command line, e.g. make TARGET "
              + f"{unread[0]}={environ[unread[0]]})", file=sys.stderr)
    return settings_from_make(environ)


def environment_overrides(environ) -> bool:
    """Whether make runs with -e (the environment overrides the makefile):
    its one-letter switches are MAKEFLAGS's first word, without a dash."""
    first = environ.get("MAKEFLAGS", "").split(" ", 1)[0]
    return bool(first) and first.isalpha() and "e" in first


def plan_targets(args, settings: dict[str, str]) -> tuple[list[str], list[str]]:
    """(target files, figures forced because runs are missing), checked."""
    files, names, runs = [], [], []
    for t in args.targets:
        if "/" in t:
            run = run_target(t, settings)
            runs.append(run)
            files.append(str(run.path(args.runs) / "done.json"))
        else:
            names.append(t)
    forced = []
    if names:
        chosen = figure_targets(names, settings, args.figures)
        files += [f"{figures.stem(fig, variant, args.figures)}.png" for fig, variant in chosen]
        runs += [r for fig, variant in chosen for r in figure_runs(fig, variant)]
        forced = with_missing_runs(chosen, args.runs, args.figures)
    check_resources(runs, args)
    return files, forced


def main(argv=None) -> int:
    args = parse_args(argv)
    try:
        settings = (from_make(args, os.environ) if args.from_make
                    else settings_from(args.set, args.study))
        if args.runs_below:
            args.runs = str(Path(args.runs) / args.runs_below)
        if not args.targets:
            raise BuildError("no target: name a figure, a tier or SCENE/NAME")
        args.cores = cores(args.cores or "all")
        files, forced = plan_targets(args, settings)
        check_writable(args.runs, args.figures)
        mark_runs_root(args.runs)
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

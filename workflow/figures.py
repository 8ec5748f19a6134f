"""Figures as rules over runs, and the settings a user gives them.

Every figure target T has a plan module, workflow/plans/T.py, that defines

    FIGURE = Figure("T", tier, plan, script="scripts.T", settings={...})
    def plan(settings) -> list[Plan]   the runs T reads, each under a role

and a figure script (scripts/, FIGURE.script) that receives those runs by
role, reads them and plots (no engine). A Plan is a scene and its
parameters (schema.Run.make's: own inputs by name, the bed's as
`bed.NAME`), the role the figure reads it under, and the names the figure
pins: inputs a user's setting must not change for this run (the lattice bed
of fig3 stays monodisperse when PD is set for its disordered bed).

Settings. A user sets any input of a figure's runs by its deck name
(D=0.025, overlap_tol=0.02, bed.seed=...), by one of the make-style
aliases below (E, G, SIDE, MU, PD, SEED, ...), or a figure-level setting
its FIGURE lists (HOLES="8 15"). One precedence rule: within one source (the
command line, a study file) a name and an alias of it that give different
values are refused, whatever their order; the command line beats a study
file; equal values in other spellings (0.9, 0.90) are one value and name one
run and one figure. A deck-input setting changes every run of the figure
that has that input (for a run that starts from a bed, an input only the
bed has changes its bed); pinned inputs stay. A figure-level setting and the
deck input it expands to (FIGURE.expands: HOLES sets a) cannot both be
given; a setting that changes no run, or one that makes two of a figure's
runs the same, is refused; so is an unknown name, before anything runs. With
the defaults a figure is written to figures/T.png and .json; with any other
setting (NP too: the runs differ) beside it, as figures/T/KEY~VALUE_....png
(lists joined by +), never over it.
"""
from __future__ import annotations

import importlib
import shlex
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

from workflow import schema

REPO = Path(__file__).resolve().parent.parent
TIERS = ("paper", "studies", "beverloo", "fidelity")   # and bench, apart
LIST_SEP = "+"
# a figure's runs at most: a bigger plan is refused before it is made
MAX_RUNS = 5000
# a figure variant's file name at most (most file systems allow 255 bytes)
MAX_NAME = 200

# make-style names of deck inputs (one name may set two inputs)
ALIASES = {
    "ENGINE": ("engine",), "NP": ("np",), "E": ("e",), "E_T": ("e_t",), "G": ("g",),
    "KT": ("kT",), "SIDE": ("side",), "SEED": ("seed",), "MU": ("mu", "mu_wall"),
    "MU_WALL": ("mu_wall",), "PD": ("dispersity",), "A": ("A_D",), "OMEGA": ("omega",),
    "FLOOR": ("floor",), "H": ("H",), "T_RUN": ("t_run",), "T_MAX": ("t_max",),
    "OVERLAP_TOL": ("overlap_tol",), "SPC": ("steps_per_contact",),
    "STEPS_PER_CONTACT": ("steps_per_contact",),
}
# make's own variables, which are no settings (Makefile)
MAKE_VARIABLES = ("RUNS", "FIGURES", "EXECUTOR", "CORES", "STUDY", "PYTEST_ARGS",
                  "DRY_RUN", "TIER_ORDER", "RUN", "OVERSUBSCRIBE")

# runner inputs that only a figure's plan sets, never a user's setting
PLAN_ONLY = ("record_failure", "repeat")
# a plan's pins: every setting but NP leaves this run alone
ALL_PINNED = frozenset({"*"})


class SettingError(ValueError):
    """A setting no figure of the target takes, or a bad value."""


class UnusedSetting(SettingError):
    """A setting that changes none of a figure's runs."""


@dataclass(frozen=True)
class Plan:
    """One run a figure reads, and the role it reads it under."""

    scene: str
    params: dict = field(default_factory=dict)
    pinned: frozenset = frozenset()
    role: str = ""


@dataclass(frozen=True)
class Figure:
    """A figure target: its name, tier, its runs, the figure-level settings
    it takes with their defaults (lists as tuples), the deck inputs each of
    them sets (expands), their largest values or lengths (limits), their
    smallest values (minimums: a count of runs is at least 1), what its
    script must know of the plan and the decks (facts(settings) -> dict),
    and the measurement each of its runs gets as a job of its own
    (summary: "module.function" of analysis/, called with the run directory
    and the facts)."""

    name: str
    tier: str
    plan: Callable[[dict], list]
    settings: dict = field(default_factory=dict)
    script: str = ""
    description: str = ""
    expands: dict = field(default_factory=dict)
    limits: dict = field(default_factory=dict)
    minimums: dict = field(default_factory=dict)
    facts: Callable[[dict], dict] | None = None
    summary: str = ""

    def script_path(self) -> Path:
        return REPO / (self.script.replace(".", "/") + ".py")


_REGISTRY: dict | None = None


def _registry() -> dict[str, Figure]:
    global _REGISTRY
    if _REGISTRY is None:
        from workflow import plans
        _REGISTRY = {}
        for name in plans.FIGURES:
            fig = importlib.import_module(f"workflow.plans.{name}").FIGURE
            _REGISTRY[fig.name] = fig
    return _REGISTRY


def figure(name: str) -> Figure:
    registry = _registry()
    if name not in registry:
        raise SettingError(f"unknown figure {name!r}: choose one of {', '.join(registry)}")
    return registry[name]


def names() -> list[str]:
    """Every figure target, in the registry's order."""
    return list(_registry())


def figures_of(tier: str) -> list[Figure]:
    return [figure(n) for n in names() if figure(n).tier == tier]


def taken(fig: Figure, settings: dict[str, str]) -> dict[str, str]:
    """The settings `fig` takes (a bad value is still an error)."""
    out = {}
    for name, value in settings.items():
        try:
            runs(fig, {name: value})
            out[name] = value
        except UnusedSetting:
            continue
    return out


# ---- settings ------------------------------------------------------------------
def _spec_of(name: str) -> schema.Spec | None:
    base = name[len(schema.UPSTREAM_PREFIX):] if name.startswith(schema.UPSTREAM_PREFIX) \
        else name
    for scene_name in schema.SCENES:
        spec = schema.specs(scene_name).get(base)
        if spec is not None:
            return spec
    return None


def canonical_value(name: str, text: str) -> str:
    """A setting's value in one spelling: numbers of a numeric input (and
    every word of a list) as schema.format_number writes them, so that 0.9
    and 0.90 name the same run and figure; anything else as given."""
    words = " ".join(str(text).replace(LIST_SEP, " ").split()).split(" ")
    spec = _spec_of(name)
    if spec is not None and spec.kind in ("choice", "path"):
        return " ".join(words)
    out = []
    for w in words:
        try:
            out.append(schema.format_number(schema.read_number(w)))
        except ValueError:
            out.append(w)           # the input's own check refuses it, as typed
    return " ".join(out)


def _deck_names(key: str, raw: dict) -> tuple[str, ...]:
    """The deck inputs (or figure setting) a key of a source sets."""
    inputs = all_inputs()
    if key in ALIASES:
        if key == "MU" and ("MU_WALL" in raw or "mu_wall" in raw):
            return ("mu",)        # MU sets mu_wall too unless mu_wall is given
        return ALIASES[key]
    # HOLES, SEEDS, ...: a figure-level setting's make-style name
    if key.isupper() and len(key) > 1 and key not in inputs:
        return (key.lower(),)
    return (key,)


def canonical_settings(raw: dict[str, str], source: str = "the command line") -> dict[str, str]:
    """The settings of one source by the deck's names (aliases expanded),
    values in one spelling. Two keys of the source that set one name to
    different values are refused, whatever their order; make's own
    variables are refused here (make reads them itself)."""
    out: dict[str, str] = {}
    origin: dict[str, str] = {}
    for key, value in raw.items():
        if key in MAKE_VARIABLES:
            raise SettingError(f"{key} in {source}: {key} is make's own variable, not a "
                               f"setting of the runs; give it on the make command line")
        for name in _deck_names(key, raw):
            if name.removeprefix(schema.UPSTREAM_PREFIX) in PLAN_ONLY:
                raise SettingError(f"{key} in {source}: {name} is set by a figure's plan "
                                   "(make bench's repeats: REPEATS), not as a setting")
            text = canonical_value(name, value)
            if name in out and out[name] != text:
                raise SettingError(
                    f"{origin[name]}={raw[origin[name]]} and {key}={value} in {source} both "
                    f"set {name}, to different values: give one of them")
            out[name], origin[name] = text, key
    return out


def merged_settings(command_line: dict[str, str], study: dict[str, str]) -> dict[str, str]:
    """The settings of a study file and of the command line: the command
    line wins."""
    return {**canonical_settings(study, "the study file"),
            **canonical_settings(command_line, "the command line")}


def all_inputs() -> set[str]:
    """Every input name of every scene."""
    names = set()
    for scene_name in schema.SCENES:
        names |= set(schema.specs(scene_name))
    return names


def parse_overrides(text: str) -> dict[str, str]:
    """NAME=VALUE words as make passes its command line (MAKEOVERRIDES:
    spaces inside a value escaped with a backslash)."""
    out = {}
    try:
        words = shlex.split(text or "")
    except ValueError as err:
        raise SettingError(f"cannot read the settings {text!r}: {err}") from None
    for word in words:
        name, sep, value = word.partition("=")
        if not sep or not name:
            raise SettingError(f"cannot read the setting {word!r}: expected NAME=VALUE")
        out[name.strip()] = value
    return out


def parse_makeflags(text: str) -> dict[str, str]:
    """The variables given on make's command line, from the MAKEFLAGS make
    hands its recipes (after ` -- `: NAME=VALUE words, a space or backslash
    inside a value escaped with a backslash). No shell ever reads them."""
    _, sep, assignments = (text or "").partition(" -- ")
    if not sep:
        assignments = text if text and "=" in text.split(" ", 1)[0] else ""
    words, word, escaped = [], "", False
    for ch in assignments:
        if escaped:
            word, escaped = word + ch, False
        elif ch == "\\":
            escaped = True
        elif ch == " ":
            if word:
                words.append(word)
            word = ""
        else:
            word += ch
    if word:
        words.append(word)
    out = {}
    for w in words:
        name, _, value = w.partition("=")
        out[name] = value
    return out


def environment_settings(environ) -> list[str]:
    """The make-style setting names (E, SEEDS, ...) set in the environment
    but not on make's command line: the build reads its settings from the
    command line and a study file only, so a user who exported one is told
    so (make -e, which would have the environment win, is refused:
    workflow.build)."""
    given = parse_makeflags(environ.get("MAKEFLAGS", ""))
    upper = set(ALIASES) | {k.upper() for n in names() for k in figure(n).settings}
    upper |= {k for k in all_inputs() if k.isupper()}
    return sorted(k for k in environ if k in upper and k not in given)


def read_study(path: str | Path) -> dict[str, str]:
    """A study config file: YAML, a mapping of setting names to values (a
    list for a figure-level list). A key given twice, a file that is not
    UTF-8 text, or one that is not a mapping is refused."""
    import yaml

    class Loader(yaml.SafeLoader):
        pass

    def mapping(loader, node):
        keys = [loader.construct_object(k) for k, _ in node.value]
        twice = sorted({str(k) for k in keys if keys.count(k) > 1})
        if twice:
            raise SettingError(f"STUDY={path}: {twice[0]} is given twice")
        return loader.construct_mapping(node)

    Loader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, mapping)
    path = Path(path)
    if not path.is_file():
        raise SettingError(f"STUDY={path}: no such file")
    try:
        data = yaml.load(path.read_bytes().decode("utf-8"), Loader=Loader) or {}
    except UnicodeDecodeError as err:
        raise SettingError(f"STUDY={path}: not UTF-8 text (byte {err.start})") from None
    except yaml.YAMLError as err:
        raise SettingError(f"STUDY={path}: not YAML ({str(err).splitlines()[0]})") from None
    if not isinstance(data, dict):
        raise SettingError(f"STUDY={path}: expected a mapping of settings to values")
    return {str(k): " ".join(map(str, v)) if isinstance(v, (list, tuple)) else str(v)
            for k, v in data.items()}


def _figure_value(fig: Figure, name: str, text: str):
    """A figure-level setting's value, of its default's type (a tuple for a
    list), within its limit."""
    default = fig.settings[name]
    is_list = isinstance(default, tuple)
    kind = (type(default[0]) if default else str) if is_list else type(default)

    def convert(word):
        if kind is int:
            number = schema.read_number(word)
            if not number.is_integer():
                raise ValueError(word)
            return int(number)
        return schema.read_number(word) if kind is float else kind(word)

    try:
        values = tuple(convert(w) for w in text.split())
    except ValueError:
        example = " ".join(map(_fmt, default)) if is_list else _fmt(default)
        what = {int: "whole number", float: "number", str: "word"}.get(kind, kind.__name__)
        raise SettingError(f"{name}={text!r}: expected {'a list of ' if is_list else 'one '}"
                           f"{what}{'s' if is_list else ''}, like {example}") from None
    if not values or (not is_list and len(values) != 1):
        raise SettingError(f"{name}={text!r}: expected "
                           + ("at least one value" if is_list else "one value"))
    twice = sorted({v for v in values if values.count(v) > 1}) if is_list else []
    if twice:
        raise SettingError(f"{name}={text}: {_fmt(twice[0])} is given twice (one run per "
                           "value)")
    limit, least = fig.limits.get(name), fig.minimums.get(name)
    size = len(values) if is_list else values[0]
    if limit is not None and size > limit:
        raise SettingError(f"{name}={text}: {fig.name} takes at most {limit}"
                           + (" values" if is_list else ""))
    if least is not None and size < least:
        raise SettingError(f"{name}={text}: {fig.name} takes at least {least}")
    return values if is_list else values[0]


def resolve_settings(fig: Figure, settings: dict[str, str]) -> dict:
    """The figure's settings: its figure-level ones (defaults, or the
    user's values) and the user's deck-input ones as text."""
    out = dict(fig.settings)
    for name, text in settings.items():
        if name in fig.settings:
            out[name] = _figure_value(fig, name, text)
        else:
            out[name] = text
    return out


def _check_expands(fig: Figure, deck_settings: dict) -> None:
    for setting, inputs in fig.expands.items():
        for name in inputs:
            if name not in deck_settings:
                continue
            default = fig.settings.get(setting)
            if isinstance(default, int) and not isinstance(default, bool):
                # a count of runs (their values drawn by the plan), not a list
                raise SettingError(
                    f"{fig.name}: {name} is set by its setting {setting.upper()}, which "
                    f"counts the runs here (default {default}): give {setting.upper()}=N "
                    f"for N of them instead of {name}")
            raise SettingError(
                f"{fig.name}: {name} is set by its setting {setting.upper()} "
                f"(one run per value); give {setting.upper()}={deck_settings[name]} "
                f"instead of {name}")


def manifest(fig: Figure, settings: dict[str, str]) -> list[tuple[str, schema.Run]]:
    """(role, run) of every run of `fig` under the user's settings, checked:
    every value against its input's range and the decks' guards, every
    setting used by some run, no two distinct runs made one."""
    resolved = resolve_settings(fig, settings)
    deck_settings = {k: v for k, v in settings.items() if k not in fig.settings}
    _check_expands(fig, deck_settings)
    plans = fig.plan(resolved)
    if len(plans) > MAX_RUNS:
        raise SettingError(f"{fig.name}: these settings plan {len(plans)} runs, more than "
                           f"{MAX_RUNS} in one figure: fewer SEEDS or values")
    used: set[str] = set()
    out = []
    try:
        for plan in plans:
            out.append((plan.role, apply(plan, deck_settings, used)))
    except schema.ParameterError as err:
        raise SettingError(f"{fig.name}: {err}") from None
    unused = sorted(set(deck_settings) - used)
    if unused:
        takes = sorted(set(fig.settings) | _inputs_of(fig, resolved))
        raise UnusedSetting(f"{fig.name}: the setting {unused[0]} changes none of its runs "
                            f"(it takes: {', '.join(takes)})")
    _check_distinct(fig, plans, out, deck_settings)
    return out


def _check_distinct(fig: Figure, plans: list, out: list, deck_settings: dict) -> None:
    """Settings that make two runs the figure plans apart one and the same
    (fig6 with a=8 for every hole) are refused."""
    if not deck_settings:
        return
    apart = {}
    for plan, (_, run) in zip(plans, out):
        key = (plan.scene, tuple(sorted((k, str(v)) for k, v in plan.params.items())))
        apart.setdefault(run, set()).add(key)
    merged = next((run for run, keys in apart.items() if len(keys) > 1), None)
    if merged is not None:
        raise SettingError(f"{fig.name}: the settings {', '.join(sorted(deck_settings))} make "
                           f"{len(apart[merged])} of its runs one ({merged}): the figure "
                           "compares them; leave that input to the figure")


def runs(fig: Figure, settings: dict[str, str]) -> list[schema.Run]:
    """The runs of `fig` under the user's settings, checked (manifest)."""
    return [run for _, run in manifest(fig, settings)]


def _inputs_of(fig: Figure, resolved: dict) -> set[str]:
    """The deck inputs a setting may change in this figure's runs."""
    names = set()
    for plan in fig.plan(resolved):
        if "*" in plan.pinned:
            continue
        s = schema.scene(plan.scene)
        names |= set(schema.specs(plan.scene)) - plan.pinned - {s.link, *PLAN_ONLY}
        if s.upstream:
            names |= set(schema.specs(s.upstream)) - set(s.inherit) - {"np", *PLAN_ONLY}
    return names


def default_run(name: str, k: int = 0) -> schema.Run:
    """Run k of figure `name` at the defaults (what its plan names first)."""
    return runs(figure(name), {})[k]


def role_run(name: str, role: str) -> schema.Run:
    """The run figure `name` reads under `role` at the defaults."""
    for r, run in manifest(figure(name), {}):
        if r == role:
            return run
    raise SettingError(f"figure {name} has no role {role!r}")


def apply(plan: Plan, deck_settings: dict[str, str], used: set) -> schema.Run:
    """The run of a plan with the user's deck-input settings applied."""
    s = schema.scene(plan.scene)
    own = schema.specs(plan.scene)
    up = schema.specs(s.upstream) if s.upstream else {}
    params = dict(plan.params)
    for name, value in deck_settings.items():
        if "*" in plan.pinned and name != "np":
            continue
        if name.startswith(schema.UPSTREAM_PREFIX):
            base = name[len(schema.UPSTREAM_PREFIX):]
            if s.upstream and base in up and name not in plan.pinned:
                params[name] = value
                used.add(name)
            continue
        if name in own and name not in plan.pinned and name != s.link:
            params[name] = value
            used.add(name)
        elif (s.upstream and name in up and name not in s.inherit and name != "np"
              and schema.UPSTREAM_PREFIX + name not in plan.pinned):
            params[schema.UPSTREAM_PREFIX + name] = value
            used.add(name)
    return schema.Run.make(plan.scene, params)


def variant_name(fig: Figure, settings: dict[str, str]) -> str:
    """'' for the default figure, else the canonical KEY~VALUE_... name of
    the settings that change it (settings that leave every run as it is are
    left out). NP is one of them: runs on other ranks are other runs."""
    # a setting is judged beside the others, not alone: an input of one
    # engine only (edmd's t_c) is no input of the default engine, and a
    # model's option may hold only beside another setting (lammps_pair
    # history beside the friction MUS gives). Settings are left out one at
    # a time, each only if the runs stay those of all of them (so the kept
    # ones always plan them): of two spellings of one input (t_min,
    # bed.t_min) one is kept.
    given_runs = runs(fig, settings)
    kept = dict(settings)
    for name, text in sorted(settings.items()):
        if name in fig.settings and \
                resolve_settings(fig, {name: text})[name] != fig.settings[name]:
            continue                # a figure setting off its default names the figure
        trial = {k: v for k, v in kept.items() if k != name}
        try:
            same = runs(fig, trial) == given_runs
        except SettingError:
            same = False            # the others are refused without it
        if same:
            kept = trial
    if not kept:
        return ""
    parts = []
    for name, text in sorted(kept.items()):
        if name in fig.settings:
            value = resolve_settings(fig, {name: text})[name]
            text = LIST_SEP.join(map(_fmt, value)) if isinstance(value, tuple) else _fmt(value)
        else:
            text = LIST_SEP.join(canonical_value(name, text).split())
        if "/" in text or schema.SEP in text.replace(LIST_SEP, "") or "\0" in text:
            raise SettingError(f"{name}={text!r}: a setting's value may hold no / or _")
        parts.append(f"{name}{schema.KV}{text}")
    name = schema.SEP.join(parts)
    if len(name.encode()) > MAX_NAME:
        raise SettingError(f"{fig.name}: these settings spell a figure name of "
                           f"{len(name.encode())} characters ({name[:40]}...), more than "
                           f"{MAX_NAME}: give fewer values in one figure")
    return name


def parse_variant(fig: Figure, variant: str) -> dict[str, str]:
    """The settings a variant name spells (the inverse of variant_name)."""
    if not variant:
        return {}
    return {k: v.replace(LIST_SEP, " ") for k, v in schema.parse_name(variant).items()}


def _fmt(x) -> str:
    return schema.format_number(x) if isinstance(x, (int, float)) else str(x)


def stem(fig: Figure, variant: str, figures_dir: str | Path = "figures") -> Path:
    """figures/T (default) or figures/T/VARIANT, without a suffix."""
    root = Path(figures_dir)
    return root / fig.name if not variant else root / fig.name / variant


def facts(fig: Figure, settings: dict[str, str]) -> dict:
    """What the figure's script and measurements must know of its plan and
    the decks, under these settings."""
    return fig.facts(resolve_settings(fig, settings)) if fig.facts else {}

"""Figures as rules over runs, and the settings a user gives them.

Every figure target T is a module of scripts/ (FIGURE_MODULES) that defines

    FIGURE = Figure("T", tier, plan, settings={...})
    def plan(settings) -> list[Plan]   the runs T reads
    def main(stem, rundirs)            reads them and plots (no engine)

A Plan is a scene and its parameters (schema.Run.make's: own inputs by name,
the bed's as `bed.NAME`), and the names the figure pins: inputs a user's
setting must not change for this run (the lattice bed of fig3 stays
monodisperse when PD is set for its disordered bed).

Settings. A user sets any input of a figure's runs by its deck name (D=0.025,
overlap_tol=0.02, bed.seed=...), by one of the make-style aliases below
(E, G, SIDE, MU, PD, SEED, ...), or a figure-level setting its FIGURE lists
(HOLES="8 15"). A deck-input setting changes every run of the figure that
has that input, and for a run that starts from a bed an input only the bed
has (side, seed, kT, dispersity) changes its bed; pinned inputs stay. A
setting that changes no run of a figure is refused, as is an unknown name,
before anything runs. With the defaults a figure is written to
figures/T.png and .json; with any other setting beside it, as
figures/T/KEY~VALUE_....png (lists joined by +), never over it.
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
FIGURE_MODULES = (
    "scripts.fig_contact", "scripts.fig_settle", "scripts.fig1", "scripts.fig3",
    "scripts.fig4", "scripts.fig5", "scripts.fig6", "scripts.fig7",
    "scripts.onset", "scripts.clogging", "scripts.speed_accuracy",
    "scripts.stability_map", "scripts.beverloo", "scripts.silo_depth", "scripts.paper_table",
    "scripts.bench",
)
LIST_SEP = "+"

# make-style names of deck inputs (one name may set two inputs)
ALIASES = {
    "ENGINE": ("engine",), "NP": ("np",), "E": ("e",), "G": ("g",), "KT": ("kT",),
    "SIDE": ("side",), "SEED": ("seed",), "MU": ("mu", "mu_wall"), "MU_WALL": ("mu_wall",),
    "PD": ("dispersity",), "A": ("A_D",), "OMEGA": ("omega",), "FLOOR": ("floor",),
    "H": ("H",), "T_RUN": ("t_run",), "T_MAX": ("t_max",), "OVERLAP_TOL": ("overlap_tol",),
    "SPC": ("steps_per_contact",), "STEPS_PER_CONTACT": ("steps_per_contact",),
}
# make's own variables, which are no settings
MAKE_VARIABLES = ("RUNS", "FIGURES", "EXECUTOR", "CORES", "STUDY", "PYTEST_ARGS",
                  "DRY_RUN", "PYTEST_MARK", "TIER_ORDER", "RUN")


# a plan's pins: every setting but NP leaves this run alone
ALL_PINNED = frozenset({"*"})


class SettingError(ValueError):
    """A setting no figure of the target takes, or a bad value."""


class UnusedSetting(SettingError):
    """A setting that changes none of a figure's runs."""


@dataclass(frozen=True)
class Plan:
    """One run a figure reads."""

    scene: str
    params: dict = field(default_factory=dict)
    pinned: frozenset = frozenset()


@dataclass(frozen=True)
class Figure:
    """A figure target: its name, tier, its runs, and the figure-level
    settings it takes with their defaults (lists as tuples)."""

    name: str
    tier: str
    plan: Callable[[dict], list]
    settings: dict = field(default_factory=dict)
    module: str = ""
    description: str = ""

    def script(self) -> Path:
        return REPO / (self.module.replace(".", "/") + ".py")


def registry() -> dict[str, Figure]:
    out = {}
    for mod in FIGURE_MODULES:
        fig = importlib.import_module(mod).FIGURE
        out[fig.name] = Figure(fig.name, fig.tier, fig.plan, fig.settings, mod,
                               fig.description)
    return out


_REGISTRY: dict | None = None


def figure(name: str) -> Figure:
    global _REGISTRY
    if _REGISTRY is None:
        _REGISTRY = registry()
    if name not in _REGISTRY:
        raise SettingError(f"unknown figure {name!r}: choose one of {', '.join(_REGISTRY)}")
    return _REGISTRY[name]


def names() -> list[str]:
    """Every figure target, in the registry's order."""
    figure("settle")
    return list(_REGISTRY)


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
def canonical_settings(raw: dict[str, str]) -> dict[str, str]:
    """Settings by the deck's names (aliases expanded; MU sets mu_wall too
    unless MU_WALL or mu_wall is given), values as text; make's own
    variables dropped. Lists are written with spaces or + between items."""
    out: dict[str, str] = {}
    explicit = {k for k in raw if k not in ALIASES}
    inputs = all_inputs()
    for key, value in raw.items():
        if key in MAKE_VARIABLES:
            continue
        value = str(value).strip()
        # HOLES, SEEDS, ...: a figure-level setting's make-style name
        plain = key.lower() if (key.isupper() and len(key) > 1 and key not in inputs
                                and key not in ALIASES) else key
        names = ALIASES.get(key, (plain,))
        if key == "MU" and ("MU_WALL" in raw or "mu_wall" in raw):
            names = ("mu",)
        for name in names:
            if name in out and out[name] != value and (name in explicit) == (key in explicit):
                raise SettingError(f"{key}={value}: {name} is given twice "
                                   f"({out[name]} and {value})")
            if name in out and name in explicit and key not in explicit:
                continue        # the deck name beats an alias
            out[name] = " ".join(value.replace(LIST_SEP, " ").split())
    return out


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
    for word in shlex.split(text or ""):
        name, sep, value = word.partition("=")
        if not sep or not name:
            raise SettingError(f"cannot read the setting {word!r}: expected NAME=VALUE")
        out[name.strip()] = value
    return out


def read_study(path: str | Path) -> dict[str, str]:
    """A study config file: YAML, a mapping of setting names to values
    (a list for a figure-level list)."""
    import yaml
    path = Path(path)
    if not path.is_file():
        raise SettingError(f"STUDY={path}: no such file")
    try:
        data = yaml.safe_load(path.read_text()) or {}
    except yaml.YAMLError as err:
        raise SettingError(f"STUDY={path}: not YAML ({err})") from None
    if not isinstance(data, dict):
        raise SettingError(f"STUDY={path}: expected a mapping of settings to values")
    return {str(k): " ".join(map(str, v)) if isinstance(v, (list, tuple)) else str(v)
            for k, v in data.items()}


def _figure_value(fig: Figure, name: str, text: str):
    """A figure-level setting's value, of its default's type (a tuple for a
    list)."""
    default = fig.settings[name]
    is_list = isinstance(default, tuple)
    kind = (type(default[0]) if default else str) if is_list else type(default)

    def convert(word):
        if kind is int:
            number = float(word)
            if not number.is_integer():
                raise ValueError(word)
            return int(number)
        return kind(word)

    try:
        values = tuple(convert(w) for w in text.split())
    except ValueError:
        example = " ".join(map(_fmt, default)) if is_list else _fmt(default)
        raise SettingError(f"{name}={text!r}: expected {'a list of ' if is_list else 'a '}"
                           f"{kind.__name__} value{'s' if is_list else ''}, "
                           f"like {example}") from None
    if not values or (not is_list and len(values) != 1):
        raise SettingError(f"{name}={text!r}: expected "
                           + ("at least one value" if is_list else "one value"))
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


def runs(fig: Figure, settings: dict[str, str]) -> list[schema.Run]:
    """The runs of `fig` under the user's settings, checked (every value
    against its input's range, every setting used by some run)."""
    resolved = resolve_settings(fig, settings)
    deck_settings = {k: v for k, v in settings.items() if k not in fig.settings}
    used: set[str] = set()
    out = []
    try:
        for plan in fig.plan(resolved):
            out.append(apply(plan, deck_settings, used))
    except schema.ParameterError as err:
        raise SettingError(f"{fig.name}: {err}") from None
    unused = sorted(set(deck_settings) - used)
    if unused:
        takes = sorted(set(fig.settings) | _inputs_of(fig, resolved))
        raise UnusedSetting(f"{fig.name}: the setting {unused[0]} changes none of its runs "
                           f"(it takes: {', '.join(takes)})")
    return out


def _inputs_of(fig: Figure, resolved: dict) -> set[str]:
    """The deck inputs a setting may change in this figure's runs."""
    names = set()
    for plan in fig.plan(resolved):
        if "*" in plan.pinned:
            continue
        s = schema.scene(plan.scene)
        names |= set(schema.specs(plan.scene)) - plan.pinned - {s.link, "record_failure"}
        if s.upstream:
            names |= set(schema.specs(s.upstream)) - set(s.inherit) - {"np", "record_failure"}
    return names


def default_run(name: str, k: int = 0) -> schema.Run:
    """Run k of figure `name` at the defaults (what its plan names first)."""
    return runs(figure(name), {})[k]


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
    left out, and NP: the number of ranks changes how the runs are made,
    not what the figure shows, so NP=2 rebuilds the figure in its place)."""
    default_runs = runs(fig, {})
    kept = {}
    for name, text in sorted(settings.items()):
        if name == "np":        # ranks change how a figure is made, not what it shows
            continue
        alone = runs(fig, {name: text})
        if alone != default_runs or (name in fig.settings and
                                     resolve_settings(fig, {name: text})[name]
                                     != fig.settings[name]):
            kept[name] = text
    if not kept:
        return ""
    parts = []
    for name, text in sorted(kept.items()):
        if name in fig.settings:
            value = resolve_settings(fig, {name: text})[name]
            text = LIST_SEP.join(map(_fmt, value)) if isinstance(value, tuple) else _fmt(value)
        else:
            text = LIST_SEP.join(text.split())
        if "/" in text or schema.SEP in text.replace(LIST_SEP, ""):
            raise SettingError(f"{name}={text!r}: a setting's value may hold no / or _")
        parts.append(f"{name}{schema.KV}{text}")
    return schema.SEP.join(parts)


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

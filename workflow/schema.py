"""The parameter schema: every scene's inputs, checked, and runs named by them.

An input's default, type, valid range and unit come from its deck
(workflow.decks: the `variable NAME index DEFAULT  #: TYPE RANGE [UNIT]`
lines); nothing about an input is typed here but the runner's own two,
`engine` and `np`. Annotation types:

    real RANGE [UNIT]   a number in RANGE, e.g. (0,1], [0,inf), [${t_min},inf)
                        (a bound may name another input of the run)
    int RANGE [UNIT]    a whole number in RANGE
    seed                a whole number >= 1; on LIGGGHTS a prime > 10000
                        (its random generator asks for one)
    flag                0 or 1
    choice A|B|...      one of the words
    path                a file (resolved against the caller's directory)

A run is its scene plus the inputs it gives that differ from the deck's
defaults, and, for a scene that starts from another run (a hopper or a
vibrated bed starts from a settled bed), that run: the values the two share
(Scene.inherit: engine, D, e, g, m, L) are the run's own, and the bed's
other inputs are spelled with the prefix `bed.`. Its directory is named by
`key~value` segments joined by `_`, own inputs first, each group sorted
(Snakemake's Paramspace convention):

    runs/settle/default                         every input at its default
    runs/hopper/a~7                             the 7 D hole, default bed
    runs/hopper/D~0.025_a~8_bed.seed~32452843   D 0.025 (its bed too), bed seed

Names are built and parsed by name, never by position; `parse(scene, name)`
refuses a name that is not the canonical spelling of its parameters.
"""
from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path

from workflow import decks, guards

# the soft-disk (DEM) engines, and the paper's own method: the event-driven
# hard-disk engine edmd (edmd/), for the scenes it holds
SOFT_ENGINES = ("lammps", "liggghts")
HARD_ENGINE = "edmd"
ENGINES = SOFT_ENGINES + (HARD_ENGINE,)
# the engines' whole numbers (counts, steps, seeds) are 32-bit
INT_MAX = 2147483647
DEFAULT_NAME = "default"
SEP, KV, UPSTREAM_PREFIX = "_", "~", "bed."


class ParameterError(ValueError):
    """A parameter a run cannot take; the message names it and its valid
    range."""


# ---- one input -----------------------------------------------------------------
_RANGE = re.compile(r"^([\[(])\s*([^,]+?)\s*,\s*([^,]+?)\s*([\])])$")
_ANNOTATION = re.compile(r"^(real|int)\s+(\S+)(?:\s+\[([^\]]*)\])?\s*(.*)$|^(seed|flag|path)\s*$"
                         r"|^choice\s+(\S+)\s*$")


@dataclass(frozen=True)
class Spec:
    """The type, range, unit and default of one input of a deck."""

    name: str
    kind: str                   # real | int | seed | flag | choice | path
    default: str | None         # the deck's text; None: derived by the deck
    lo: str = "-inf"
    hi: str = "inf"
    lo_open: bool = True
    hi_open: bool = True
    choices: tuple = ()
    unit: str = ""
    source: str = ""            # decks/FILE:LINE of its first definition
    why: str = ""               # why the range is what it is (optional)
    refers: str = ""            # a default that is another input's value (${NAME})

    @classmethod
    def from_declaration(cls, d: decks.Declaration) -> "Spec":
        where = f"{d.path.relative_to(decks.DECKS.parent)}:{d.line}" \
            if d.path.is_relative_to(decks.DECKS.parent) else f"{d.path}:{d.line}"
        if d.annotation is None:
            raise ParameterError(f"{where}: input {d.name} has no `#:` annotation "
                                 "(its type and valid range)")
        m = _ANNOTATION.match(d.annotation)
        if not m:
            raise ParameterError(f"{where}: cannot read the annotation of {d.name}: "
                                 f"#: {d.annotation}")
        default = None if d.default is None or "$" in d.default else d.default
        ref = re.fullmatch(r"\$\{(\w+)\}", d.default or "")
        if m.group(1):
            r = _RANGE.match(m.group(2))
            if not r:
                raise ParameterError(f"{where}: bad range {m.group(2)!r} for {d.name}")
            return cls(d.name, m.group(1), default, r.group(2), r.group(3),
                       r.group(1) == "(", r.group(4) == ")", unit=m.group(3) or "",
                       source=where, why=m.group(4).strip(),
                       refers=ref.group(1) if ref else "")
        if m.group(5):
            return cls(d.name, m.group(5), default, source=where)
        return cls(d.name, "choice", default, choices=tuple(m.group(6).split("|")),
                   source=where)

    def describe(self) -> str:
        """The valid values, in words."""
        unit = f" [{self.unit}]" if self.unit and self.unit != "-" else ""
        if self.kind in ("real", "int"):
            lo = "(" if self.lo_open else "["
            hi = ")" if self.hi_open else "]"
            what = "a whole number" if self.kind == "int" else "a number"
            lo_text, hi_text = (re.sub(r"\$\{(\w+)\}", r"\1", b) for b in (self.lo, self.hi))
            return f"{what} in {lo}{lo_text}, {hi_text}{hi}{unit}"
        if self.kind == "seed":
            return "a whole number >= 1 (on LIGGGHTS a prime > 10000)"
        if self.kind == "flag":
            return "0 or 1"
        if self.kind == "choice":
            return "one of " + ", ".join(self.choices)
        return "a file path"

    def bound(self, text: str, values: dict) -> float:
        text = text.strip()
        if m := re.fullmatch(r"\$\{(\w+)\}", text):
            ref = values.get(m.group(1))
            return float(ref) if ref is not None else math.nan
        return float(text)

    def check(self, value, values: dict | None = None, engine: str = "lammps") -> str:
        """The canonical text of `value` for this input, or ParameterError
        naming the input and its valid values. `values` resolves bounds
        that name other inputs."""
        values = values or {}
        text = str(value).strip()

        def bad() -> ParameterError:
            # made only when raised: describe() costs more than the check,
            # which the workflow makes for every input of every run it plans
            return ParameterError(f"{self.name} = {text!r} is not valid: "
                                  f"{self.name} must be {self.describe()}")

        if self.kind == "path":
            if not text:
                raise bad()
            return text
        if self.kind == "choice":
            if text not in self.choices:
                raise bad()
            return text
        try:
            number = read_number(text)
        except ValueError:
            raise bad() from None
        if self.kind in ("int", "seed", "flag"):
            if not number.is_integer():
                raise bad()
            number = int(number)
            if abs(number) > INT_MAX:
                raise ParameterError(f"{self.name} = {text} is out of range: the engines' "
                                     f"whole numbers are 32-bit, at most {INT_MAX}")
            if self.kind == "flag" and number not in (0, 1):
                raise bad()
            if self.kind == "seed":
                if number < 1:
                    raise bad()
                if engine == "liggghts" and not (number > 10000 and _is_prime(number)):
                    raise ParameterError(f"{self.name} = {number} is not valid on LIGGGHTS: "
                                         "its random generator needs a prime > 10000")
        if self.kind in ("real", "int"):
            lo, hi = self.bound(self.lo, values), self.bound(self.hi, values)
            low_ok = math.isnan(lo) or (number > lo if self.lo_open else number >= lo)
            high_ok = math.isnan(hi) or (number < hi if self.hi_open else number <= hi)
            if not (low_ok and high_ok):
                shown = self.describe()
                for ref in re.findall(r"\$\{(\w+)\}", self.lo + self.hi):
                    if values.get(ref) is not None:
                        shown += f" ({ref} = {values[ref]})"
                raise ParameterError(f"{self.name} = {text} is out of range: "
                                     f"{self.name} must be {shown}"
                                     + (f": {self.why}" if self.why else ""))
        return format_number(number)


def format_number(x) -> str:
    """The canonical text of a number: whole numbers without a point, others
    as the shortest text that reads back to the same float."""
    if isinstance(x, int):
        return str(x)
    if float(x).is_integer() and abs(x) < 1e15:
        return str(int(x))
    return repr(float(x))


def _is_prime(n: int) -> bool:
    if n < 2 or n % 2 == 0:
        return n == 2
    f = 3
    while f * f <= n:
        if n % f == 0:
            return False
        f += 2
    return True


# the runner's own inputs (workflow/run.py): which engine, how many ranks
RUNNER_INPUTS = {
    "engine": Spec("engine", "choice", ENGINES[0], choices=ENGINES, source="workflow/run.py"),
    "np": Spec("np", "int", "1", "1", "inf", False, True, unit="MPI ranks",
               source="workflow/run.py"),
    # 1: an engine failure is the run's result, recorded in done.json (the
    # sweeps that map where runs fail), not an error of the build
    "record_failure": Spec("record_failure", "flag", "0", source="workflow/run.py"),
    # which timed repeat of an otherwise identical run this is (make bench):
    # it names the run's own directory and reaches no engine
    "repeat": Spec("repeat", "int", "1", "1", "inf", False, True, source="workflow/run.py"),
}


# ---- scenes --------------------------------------------------------------------
@dataclass(frozen=True)
class Scene:
    """A deck run as a scene. `upstream`: the scene whose run this one
    starts from, passed as the input `link` (its bed.data); `inherit`: the
    inputs the two share, taken from this run; `engines`: where it runs."""

    name: str
    deck: str
    upstream: str | None = None
    link: str = "bed"
    inherit: tuple = ()
    engines: tuple = ENGINES
    output: str = ""            # the upstream's file that `link` points to

    @property
    def deck_path(self) -> Path:
        return decks.DECKS / self.deck


# a bed is settled with the disks and the contact model of the run it
# starts (its diameters' spread and its restitution rule too), in the same box
_BED_SHARES = ("engine", "D", "dispersity", "e", "e_t", "e_t_wall", "g", "m", "L")
SCENES = {s.name: s for s in (
    Scene("settle", "settle.in"),
    Scene("hopper", "hopper.in", upstream="settle", inherit=_BED_SHARES, output="bed.data"),
    Scene("vibrate", "vibrate.in", upstream="settle", inherit=_BED_SHARES, output="bed.data"),
    Scene("collision", "collision.in"),
    Scene("gas", "gas.in", engines=ENGINES),
    Scene("silo", "silo.in", engines=SOFT_ENGINES),
    Scene("fluid", "fluid_hopper.in", engines=("lammps",)),
    # the chute benchmark from a flowing state, and the run that makes it
    Scene("chute_start", "chute.in", engines=("lammps",)),
    Scene("chute", "chute.in", upstream="chute_start", link="state",
          inherit=("engine", "nx", "ny", "layers"), engines=("lammps",), output="state.data"),
    Scene("bench_lj", "bench_lj.in", engines=("lammps",)),
    Scene("slide", "slide.in", engines=SOFT_ENGINES),
    Scene("floor_kick", "floor_kick.in", engines=SOFT_ENGINES),
    Scene("floor_probe", "floor_probe.in", engines=SOFT_ENGINES),
)}


def scene(name: str) -> Scene:
    if name not in SCENES:
        raise ParameterError(f"unknown scene {name!r}: choose one of {', '.join(SCENES)}")
    return SCENES[name]


@lru_cache(maxsize=None)
def _deck_specs(deck: str, engine: str | None) -> dict:
    declared = decks.inputs(decks.DECKS / deck, engine)
    return {name: Spec.from_declaration(d) for name, d in declared.items()}


def deck_specs(deck: Path, engine: str | None = None) -> dict[str, Spec]:
    """The inputs of a deck file (any deck, also one outside decks/)."""
    deck = Path(deck).resolve()
    if deck.is_relative_to(decks.DECKS):
        return _deck_specs(str(deck.relative_to(decks.DECKS)), engine)
    declared = decks.inputs(deck, engine)
    return {name: Spec.from_declaration(d) for name, d in declared.items()}


def specs(scene_name: str) -> dict[str, Spec]:
    """Every input of a scene: the runner's and its deck's (the union over
    both engines)."""
    s = scene(scene_name)
    return {**RUNNER_INPUTS, **_deck_specs(s.deck, None)}


def resolve(specs_: dict[str, Spec], given: dict[str, str], engine: str) -> dict:
    """Check every given value, then return all inputs' values (given or
    default; None where the deck derives the default). Bounds that name
    another input are checked against its resolved value."""
    unknown = sorted(set(given) - set(specs_))
    if unknown:
        raise ParameterError(f"unknown input {unknown[0]!r}: not an input of this scene "
                             f"(its inputs: {', '.join(sorted(specs_))})")
    values = {k: given.get(k, s.default) for k, s in specs_.items()}
    # numbers first without cross-bounds (a bound naming another input is
    # not judged without its value), so that a bound can be resolved
    out = dict(values)
    for k in given:
        out[k] = specs_[k].check(given[k], {}, engine)
    for k in given:
        if "$" in specs_[k].lo + specs_[k].hi:
            out[k] = specs_[k].check(out[k], out, engine)
    # a default that is another input's value (e_t = e) takes it
    for _ in specs_:
        moved = False
        for k, spec in specs_.items():
            if k not in given and spec.refers in out and out[k] != out[spec.refers]:
                out[k], moved = out[spec.refers], True
        if not moved:
            break
    # a default may violate a bound set by a given value (t_max < t_min)
    for k, spec in specs_.items():
        if k not in given and out[k] is not None and "$" in spec.lo + spec.hi:
            spec.check(out[k], out, engine)
    return out


def effective_default(specs_: dict[str, Spec], values: dict, name: str) -> str | None:
    """The value `name` has when not given: its deck's default, or the
    value of the input its default names."""
    spec = specs_[name]
    return values.get(spec.refers) if spec.refers else spec.default


def check_hard(given: dict, np_ranks: int) -> None:
    """The inputs hard disks cannot honour (edmd/inputs.py says why, input
    by input), refused by name; and one rank (edmd runs serially)."""
    from edmd import inputs
    for name, value in given.items():
        if name in inputs.SOFT_ONLY:
            raise ParameterError(f"{name} = {value} is not an input of the hard-disk engine "
                                 f"edmd: {inputs.SOFT_ONLY[name]}")
        if name in inputs.ZERO_ONLY:
            raise ParameterError(f"{name} = {value}: edmd takes only {name} = 0: "
                                 f"{inputs.ZERO_ONLY[name]}")
    if np_ranks != 1:
        raise ParameterError(f"np = {np_ranks}: edmd runs on one core (np = 1)")


# the inputs of Coulomb friction, and the tangential rule of disks without
# spin it replaces (decks/common/contact_model.in)
FRICTION_INPUTS = ("mu", "mu_wall", "mu_roll")
SPINLESS_INPUTS = ("e_t", "e_t_wall")


def check_tangential(given: dict, values: dict) -> None:
    """e_t is the tangential restitution of disks that do not spin; with
    Coulomb friction (mu > 0) the disks spin and their tangential force is a
    spring with a slider: the two cannot be asked of one run."""
    friction = [k for k in FRICTION_INPUTS if float(values.get(k) or 0) > 0]
    spinless = [k for k in SPINLESS_INPUTS if k in given]
    if friction and spinless:
        raise ParameterError(
            f"{spinless[0]} = {given[spinless[0]]} with {friction[0]} = {values[friction[0]]}: "
            f"{spinless[0]} is the tangential restitution of disks that do not spin; with "
            "Coulomb friction the disks spin and their tangential force is a spring with "
            f"a slider: give one of the two")


# ---- runs ----------------------------------------------------------------------
@dataclass(frozen=True)
class Run:
    """One run of a scene: the inputs it gives that differ from the
    defaults (canonical text), and those of the run it starts from that it
    does not share with it. Build with Run.make or parse; never directly."""

    scene: str
    given: tuple = ()
    upstream_given: tuple = ()
    values: dict = field(default_factory=dict, compare=False, hash=False, repr=False)

    # -- construction
    @classmethod
    def make(cls, scene_name: str, params: dict | None = None, **kw) -> "Run":
        """The run of `scene_name` with these parameters: own inputs by
        name, the upstream run's by `bed.NAME`. Values equal to the defaults
        are dropped, so that one run has one name. Checked against its
        deck's guards and its upstream's (check_guards)."""
        run = cls.resolved(scene_name, {**(params or {}), **kw})
        if scene(scene_name).upstream:
            run.upstream()        # checks the inherited values against its deck
        run.check_guards()
        return run

    @classmethod
    def resolved(cls, scene_name: str, params: dict) -> "Run":
        """Run.make without the decks' guards: every input checked against
        its declared range, the name made, but no guard walked. For what
        needs a run's name and values alone (the schedule's chains of
        recorded runs: walking every recorded run's guards cost seconds
        before the first job started)."""
        s = scene(scene_name)
        own = {k: v for k, v in params.items() if not k.startswith(UPSTREAM_PREFIX)}
        up = {k[len(UPSTREAM_PREFIX):]: v for k, v in params.items()
              if k.startswith(UPSTREAM_PREFIX)}
        if up and not s.upstream:
            raise ParameterError(f"{sorted(up)[0]!r}: scene {scene_name} starts from no "
                                 f"other run, so it takes no {UPSTREAM_PREFIX}* inputs")
        if s.upstream and s.link in own:
            raise ParameterError(f"{s.link}: the workflow gives scene {scene_name} its "
                                 f"{s.link} (the {s.upstream} run named by its "
                                 f"{UPSTREAM_PREFIX}* inputs); it cannot be set")
        all_specs = specs(scene_name)
        engine = str(own.get("engine", RUNNER_INPUTS["engine"].default))
        RUNNER_INPUTS["engine"].check(engine)
        if engine not in s.engines:
            raise ParameterError(f"engine = {engine!r} is not valid for scene {scene_name}: "
                                 f"it runs on {', '.join(s.engines)} only")
        engine_specs = {**RUNNER_INPUTS, **_deck_specs(s.deck, engine)}
        # an input of the other engine's includes only
        for k in own:
            if k in all_specs and k not in engine_specs:
                raise ParameterError(f"{k} is not an input of scene {scene_name} on {engine}")
        values = resolve(engine_specs, {k: str(v) for k, v in own.items()}, engine)
        given = tuple(sorted((k, values[k]) for k in own
                             if not same_value(values[k], effective_default(engine_specs, values,
                                                                       k))))
        check_tangential(dict(given), values)
        upstream_given = ()
        if s.upstream:
            u = scene(s.upstream)
            u_specs = {**RUNNER_INPUTS, **_deck_specs(u.deck, engine)}
            shared = set(s.inherit)
            clash = sorted(shared & set(up))
            if clash:
                raise ParameterError(f"{UPSTREAM_PREFIX}{clash[0]}: the {s.upstream} run "
                                     f"shares {clash[0]} with this {scene_name} run; "
                                     f"give {clash[0]} instead")
            u_values = resolve(u_specs, {k: str(v) for k, v in up.items()}, engine)
            upstream_given = tuple(sorted(
                (k, u_values[k]) for k in up
                if not same_value(u_values[k], effective_default(u_specs, u_values, k))))
            check_tangential(dict(upstream_given), u_values)
        run = cls(scene_name, given, upstream_given, values)
        if engine == HARD_ENGINE:
            check_hard(dict(given), run.np)
        return run

    def check_guards(self) -> None:
        """The deck's own guards on these values, before any engine starts
        (workflow.guards); a run that records its failure (a sweep mapping
        where runs fail) is refused by its runner instead, which records it."""
        if self.record_failure or self.engine == HARD_ENGINE:
            return          # edmd judges its own inputs when it starts
        deck_values = {k: v for k, v in self.values.items() if k not in RUNNER_INPUTS}
        found = guards.refusal(self.deck, self.engine, deck_values)
        if found is not None:
            raise ParameterError(f"{self.deck.name} refuses these inputs: {found.message}")

    # -- naming
    @property
    def name(self) -> str:
        parts = [f"{k}{KV}{v}" for k, v in self.given] + \
                [f"{UPSTREAM_PREFIX}{k}{KV}{v}" for k, v in self.upstream_given]
        return SEP.join(parts) if parts else DEFAULT_NAME

    def path(self, root: Path | str) -> Path:
        return Path(root) / self.scene / self.name

    # -- what the run is
    @property
    def engine(self) -> str:
        return self.values.get("engine") or RUNNER_INPUTS["engine"].default

    @property
    def np(self) -> int:
        return int(self.values.get("np") or 1)

    @property
    def record_failure(self) -> bool:
        return str(self.values.get("record_failure") or "0") == "1"

    @property
    def deck(self) -> Path:
        return scene(self.scene).deck_path

    def variables(self) -> dict[str, str]:
        """The deck variables to pass (-var): the given inputs but the
        runner's own."""
        return {k: v for k, v in self.given if k not in RUNNER_INPUTS}

    def upstream(self, guarded: bool = True) -> "Run | None":
        """The run this one starts from, or None; `guarded` False: without
        its deck's guards (Run.resolved)."""
        s = scene(self.scene)
        if not s.upstream:
            return None
        shared = {k: self.values[k] for k in s.inherit
                  if k in self.values and self.values[k] is not None}
        # a bed is the setting up of a measurement, never itself one that may fail
        params = {**shared, **dict(self.upstream_given)}
        return Run.make(s.upstream, params) if guarded else Run.resolved(s.upstream, params)

    def params(self) -> dict:
        """What params.json records: the scene, its deck, every input's
        value (null: derived by the deck), and the run it starts from."""
        up = self.upstream()
        return {
            "scene": self.scene, "name": self.name, "deck": f"decks/{scene(self.scene).deck}",
            "engine": self.engine, "np": self.np,
            "given": dict(self.given), "values": dict(sorted(self.values.items())),
            "upstream": {"scene": up.scene, "name": up.name,
                         "given": dict(up.given)} if up else None,
        }

    def with_params(self, **changes) -> "Run":
        """This run with some parameters changed (bed.NAME for upstream)."""
        current = {**dict(self.given),
                   **{UPSTREAM_PREFIX + k: v for k, v in self.upstream_given}}
        return Run.make(self.scene, {**current, **changes})

    def __str__(self) -> str:
        return f"{self.scene}/{self.name}"


def read_number(text: str) -> float:
    """A finite number as the engines read one; ValueError for anything
    else, such as what Python's float() reads but they do not (1_000) and
    what is no finite number (inf, nan, 1e400)."""
    number = float(text) if "_" not in text else float("nan")
    if not math.isfinite(number):
        raise ValueError(text)
    return number


def same_value(value: str | None, default: str | None) -> bool:
    """Two inputs' texts name the same value (as numbers where both are)."""
    if value is None or default is None:
        return value == default
    try:
        return float(value) == float(default)
    except ValueError:
        return value == default


def parse_name(name: str) -> dict[str, str]:
    """{key: value} of a run name (keys of the upstream with `bed.`)."""
    if name == DEFAULT_NAME:
        return {}
    tokens = name.split(KV)
    if len(tokens) < 2:
        raise ParameterError(f"run name {name!r}: expected key{KV}value segments joined "
                             f"by {SEP!r} (or {DEFAULT_NAME!r})")
    out, key = {}, tokens[0]
    for token in tokens[1:-1]:
        value, sep, next_key = token.partition(SEP)
        if not sep or not value or not next_key:
            raise ParameterError(f"run name {name!r}: after {key}{KV} comes {token!r}, not "
                                 f"VALUE{SEP}NEXT_KEY: each key{KV}value is joined to the next "
                                 f"by {SEP!r} and holds one {KV!r}")
        if key in out:
            raise ParameterError(f"run name {name!r}: {key} appears twice")
        out[key], key = value, next_key
    if key in out or not tokens[-1]:
        raise ParameterError(f"run name {name!r}: {key} appears twice or has no value")
    out[key] = tokens[-1]
    return out


def parse(scene_name: str, name: str, guarded: bool = True) -> Run:
    """The run named `name` of `scene_name`; refuses a name that is not the
    canonical spelling of its parameters (defaults spelled out, another
    order or number format). `guarded` False: without the decks' guards
    (Run.resolved)."""
    params = parse_name(name)
    run = Run.make(scene_name, params) if guarded else Run.resolved(scene_name, params)
    if run.name != name:
        raise ParameterError(f"run name {scene_name}/{name} is not canonical: "
                             f"the same run is {scene_name}/{run.name}")
    return run

"""Which inputs edmd takes, per scene, and which it refuses, and why.

The runner (workflow/run.py) starts `python -m edmd DECK -var NAME VALUE ...`
with every input of the scene that has a value: the given ones and the
decks' defaults, read and range-checked by the schema (workflow/schema.py,
from the decks' `variable NAME index DEFAULT  #: TYPE RANGE [UNIT]` lines
with ENGINE=edmd, so decks/edmd/contact.in's inputs are among them). edmd's
own defaults live in decks/edmd/contact.in and nowhere else; edmd itself
reads no deck and takes no default: an input its scene uses that does not
reach it is refused by name, as is one it does not use.

Refused inputs: the soft contact model's (SOFT_ONLY) mean nothing for hard
disks and are refused whenever they reach edmd; a few (ZERO_ONLY) are
honoured at 0 (their default) and refused otherwise. The runner leaves them
out at their defaults and refuses them by name when a user gives them;
edmd refuses them too if one reaches it anyway. The few conditions the
kernel itself needs (a restitution in (0, 1], positive sizes, finite
numbers) are checked here as well, as LAMMPS checks its own coefficients.
"""
from __future__ import annotations

import math
from pathlib import Path

DECKS = Path(__file__).resolve().parent.parent / "decks"
CONTACT_IN = DECKS / "edmd" / "contact.in"

# the physical inputs the soft decks share with edmd, honoured as they are
SHARED = ("e", "e_t", "e_t_wall", "D", "m", "g")
# edmd's own (decks/edmd/contact.in)
OWN = ("t_c", "collapse_dt", "collapse_n", "max_events", "tick",
       "v_floor_min", "checkpoint_every_t", "wall_clearance")
# set by the runner
RUNNER = ("engine", "decks", "resume")

# per scene: the inputs edmd uses (besides SHARED, OWN and RUNNER)
SCENES = {
    "settle": ("side", "L", "kT", "seed", "ke_rest", "t_min", "t_max", "frames_per_t",
               "dispersity", "dispersity_seed"),
    # allow_unsettled_bed is the runner's check (the bed came to rest); the
    # stir_* inputs only shape the taps that n_stirs > 0 would ask for,
    # which edmd refuses: accepted, unused
    # dispersity: the bed's disks may be at most this far off D
    # (decks/common/bed_check.in)
    "hopper": ("bed", "a", "L", "t_max", "t_quiet", "ke_rest", "frames_per_t", "n_stop",
               "jitter", "jitter_seed", "allow_unsettled_bed", "dispersity", "stir_Gamma",
               "stir_A_D", "stir_cycles"),
    "vibrate": ("bed", "A_D", "omega", "floor", "L", "H", "kT_start", "kT_start_seed",
                "t_run", "frames_per_t", "a", "allow_unsettled_bed", "dispersity",
                "contacts_window"),
    # g is taken and not applied: decks/collision.in applies no gravity
    "collision": ("kind", "v", "impact_angle", "copies", "dispersity", "dispersity_seed"),
    # g and dispersity are taken to be refused unless 0 (edmd/gas.py)
    "gas": ("side", "eta", "kT", "seed", "t_equil", "t_run", "samples_per_t", "frames_per_t",
            "dispersity", "dispersity_seed"),
}

# refused whenever given: they configure the soft contact model or its time step
SOFT_ONLY = {
    "overlap_tol": "the soft spring's overlap bound; hard disks never overlap",
    "steps_per_contact": "time steps per soft contact; an event-driven run has no time "
                         "step (every collision is exact)",
    "kn": "the soft spring's stiffness; a hard disk has none",
    "kn_scale": "a factor on the soft spring's stiffness; a hard disk has none",
    "kt_over_kn": "the tangential spring of the friction model; hard disks here are "
                  "frictionless (their tangential rule is e_t, e_t_wall)",
    "gammat_over_gamman": "the soft tangential damping; the hard rule's tangential "
                          "restitution is e_t (and e_t_wall)",
    "vmax": "the impact speed the soft spring is made stiff enough for; hard disks take "
            "any speed",
    "load_layers": "the static load the soft spring is made stiff enough for",
    "lammps_pair": "a LAMMPS pair style",
    "allow_unstable_dt": "lets a soft run pass its time-step guard; edmd has no time step",
    "allow_soft_spring": "lets a soft run pass its spring guards; edmd has no spring",
    "allow_overlap_breach": "lets a soft run whose overlaps exceed 1.1 overlap_tol D pass; "
                            "hard disks do not overlap (overlap.txt: zero to round-off)",
    "overlap_every": "soft time steps between two overlap samples; edmd writes overlap.txt "
                     "every frame (hard-disk overlaps are zero to round-off)",
    "exit_every": "soft time steps between two exit checks; edmd logs every exit at the "
                  "event itself (exact crossing of the exit plane)",
}
# honoured at 0 (their defaults), refused otherwise
ZERO_ONLY = {
    "mu": "Coulomb friction between disks: edmd's disks are frictionless and do not spin "
          "(the paper's model); tangential losses are e_t",
    "mu_wall": "Coulomb friction at the walls: edmd's walls are frictionless; tangential "
               "losses are e_t_wall",
    "mu_roll": "rolling resistance: edmd's disks do not spin",
    "n_stirs": "tapping the silo with a time-dependent gravity: edmd's gravity is "
               "constant (flights are exact parabolas)",
    "loop_timing": "the LAMMPS and LIGGGHTS timing tables of the short runs of an exit "
                   "loop or a settling or vibrated bed (make bench); edmd prints none: "
                   "its log gives its loop time and events",
    "contacts_every": "the step of contacts.dump, the pairs in contact, which edmd does "
                      "not write: a hard contact lasts no time; edmd counts the collisions "
                      "of the contacts_window exactly (the VIBRATE COLLISIONS line)",
}


class InputError(ValueError):
    """A refused input; str() is the GUARD FAILED message (without the tag)."""


def scene_of(deck: Path) -> str:
    scene = Path(deck).stem
    if scene not in SCENES:
        raise InputError(f"deck = {deck}: edmd runs the scenes {', '.join(SCENES)} "
                         f"(decks/SCENE.in), not {scene!r}")
    return scene


def used(scene: str) -> tuple:
    """Every input edmd uses for `scene`."""
    return SHARED + OWN + SCENES[scene]


def refusal(name: str, value: str) -> str | None:
    """Why edmd refuses NAME = VALUE (a soft-contact input, or a ZERO_ONLY
    one other than 0), or None."""
    if name in SOFT_ONLY:
        return f"{name} = {value}: not an input of the hard-disk engine edmd: {SOFT_ONLY[name]}"
    if name in ZERO_ONLY:
        try:
            zero = float(value) == 0.0
        except ValueError:
            zero = False
        if not zero:
            return f"{name} = {value}: edmd takes only {name} = 0: {ZERO_ONLY[name]}"
    return None


# the kernel's own conditions: (lowest, lowest allowed?, highest)
_KERNEL_RANGES = {"e": (0.0, False, 1.0), "e_t": (0.0, False, 1.0),
                  "e_t_wall": (0.0, False, 1.0), "D": (0.0, False, math.inf),
                  "m": (0.0, False, math.inf), "g": (0.0, True, math.inf),
                  "t_c": (0.0, True, math.inf), "tick": (0.0, False, math.inf)}


def resolve(deck: Path, given: dict[str, str]) -> dict:
    """The typed values of every input edmd uses for the scene of `deck`,
    all of which must be given (the runner passes them). Raises
    InputError naming the first refused, unknown or missing input."""
    scene = scene_of(deck)
    given = dict(given)
    engine = given.pop("engine", "edmd")
    given.pop("decks", None)
    resume = given.pop("resume", "0")
    if engine != "edmd":
        raise InputError(f"engine = {engine}: this is edmd; it runs only as engine edmd")
    if resume not in ("0", "1"):
        raise InputError(f"resume = {resume}: must be 0 or 1 (set by the runner)")
    for name, value in given.items():
        if (why := refusal(name, value)) is not None:
            raise InputError(why)
    checked = {k: v for k, v in given.items() if k not in SOFT_ONLY and k not in ZERO_ONLY}
    # an input of the deck edmd neither uses nor refuses (one added to the
    # decks since): refused, not silently ignored
    for name in sorted(checked):
        if name not in used(scene):
            raise InputError(f"{name} = {checked[name]}: not an input edmd takes for "
                             f"{Path(deck).name} (edmd/inputs.py lists what it takes "
                             f"and refuses)")
    for name in used(scene):
        if name not in checked:
            raise InputError(f"{name}: not given; edmd takes every input of its scene from "
                             f"the runner, which reads the defaults from the decks "
                             f"(python -m workflow.run DECK RUNDIR --engine edmd)")
    values = typed(scene, checked)
    for name, (low, low_ok, high) in _KERNEL_RANGES.items():
        v = values[name]
        if v < low or (v == low and not low_ok) or v > high:
            bracket = "[" if low_ok else "("
            raise InputError(f"{name} = {checked[name]}: must lie in {bracket}{low:g}, {high:g}]")
    values["resume"] = resume
    return values


_INTS = ("side", "seed", "collapse_n", "max_events", "n_stop", "jitter_seed",
         "kT_start_seed", "copies", "allow_unsettled_bed", "stir_cycles")
_TEXT = ("bed", "floor", "kind", "resume")


def typed(scene: str, values: dict) -> dict:
    """Numbers as float or int, words and paths as text."""
    out = {}
    for k, v in values.items():
        if k in _TEXT:
            out[k] = str(v)
            continue
        try:
            number = float(v)
        except ValueError:
            raise InputError(f"{k} = {v}: must be a number") from None
        if not math.isfinite(number):
            raise InputError(f"{k} = {v}: must be a finite number")
        if k in _INTS and not number.is_integer():
            raise InputError(f"{k} = {v}: must be a whole number")
        out[k] = int(number) if k in _INTS else number
    out["scene"] = scene
    return out

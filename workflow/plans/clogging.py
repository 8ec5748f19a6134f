"""Figure `clogging`: how often a hole jams, and the avalanches between jams.

Ensemble members (no taps) end jammed or once MEMBER's n_stop disks are
out, SEEDS of them per hole and tangential model (MODELS: the paper's rule,
frictionless disks, Coulomb friction; workflow/plans/models.py); each
settles its own polydisperse bed (BED: SIDE^2 disks, about 12 layers,
dispersity PD drawn with the member's seed, settled with the member's
restitution rule and without Coulomb friction). Tapped runs (n_stirs > 0, Coulomb friction: a frictionless hole
hardly jams) give avalanche sizes."""
from workflow.figures import Figure, Plan
from workflow.plans import models

MEMBER = {"n_stop": 50, "t_max": 3, "t_quiet": 0.1}
TAPPED = {"t_max": 6, "t_quiet": 0.1}
BED = {"side": 20}
DISPERSITY = 0.15


def primes(n: int, start: int = 100003) -> list[int]:
    """The first n primes from `start` on (LIGGGHTS wants prime seeds): one
    per ensemble member."""
    out, p = [], start
    while len(out) < n:
        if all(p % d for d in range(3, int(p ** 0.5) + 1, 2)):
            out.append(p)
        p += 2
    return out


def member(seed: int, params: dict, role: str) -> Plan:
    bed = {f"bed.{k}": v for k, v in BED.items()}
    return Plan("hopper", {**params, **bed, "dispersity": DISPERSITY, "bed.seed": seed,
                           "bed.dispersity_seed": seed},
                frozenset({"bed.mu", "bed.mu_wall"}), role)


def plan(settings: dict) -> list[Plan]:
    seeds = primes(settings["seeds"])
    out = [member(s, {**MEMBER, "a": a, **models.inputs(name)}, f"member/{name}/{a:g}/{s}")
           for name in settings["models"] for a in settings["holes"] for s in seeds]
    out += [member(s, {**TAPPED, "a": settings["stir_hole"], "mu": settings["stir_mu"],
                       "mu_wall": settings["stir_mu"], "n_stirs": settings["stir_max"]},
                   f"tapped/{s}")
            for s in primes(settings["stir_seeds"])]
    return out


FIGURE = Figure("clogging", "studies", plan, script="scripts.clogging", settings={
    "holes": (2.0, 3.0, 4.0, 5.0, 6.0, 7.0), "models": tuple(models.MODELS), "seeds": 20,
    "stir_hole": 3.0, "stir_mu": 0.5, "stir_seeds": 10, "stir_max": 12},
    expands={"holes": ("a",), "models": ("mu", "mu_wall", "e_t"), "seeds": ("bed.seed",),
             "stir_hole": ("a",), "stir_mu": ("mu", "mu_wall"), "stir_max": ("n_stirs",)},
    limits={"seeds": 1000, "stir_seeds": 1000},
    minimums={"seeds": 1, "stir_seeds": 1},
    description="jamming probability against the hole (SEEDS members per tangential "
                "model MODELS: rule frictionless coulomb) and avalanche sizes under "
                "repeated tapping")

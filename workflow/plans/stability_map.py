"""Figure `stability_map`: where in the (stiffness, dt/tc) plane the soft
disks are stable and accurate, stable but inaccurate, or unstable, and where
the contact model's guards sit.

Each point is a short settling run (900 disks, paper parameters, t_max
T_MAX) with the guards switched off, the spring kn_scale times the one the
deck derives (from sqrt(10) times the impact guard's stiffness down by 5.5
decades in half-decade steps) and dt/tc = 1/steps_per_contact in STEPS
(past the Verlet limit 2/pi); points costing more than MAX_RELATIVE_COST
times the default are skipped. The reference is the stiffest, finest
setting, over three lattice seeds; one collision (16 phases) per dt/tc; and
every point outside the guards again with the guards on (each must be
refused before its first step: its done.json records the refusal).

Where the hard disks fail: event-driven disks (edmd) of the paper's rule in
the cooling gas (decks/gas.in, kT = 1 at the start, T_COLLAPSE long) over
restitutions COLLAPSE_E and area fractions COLLAPSE_ETA, with the plain
inelastic model (t_c = 0: inelastic collapse ends the run, recorded) and
with the TC model's default t_c, each within COLLAPSE_EVENTS events."""
import math

from workflow import schema
from workflow.figures import Figure, Plan

T_MAX = 0.3
SEEDS = (int(schema.specs("settle")["seed"].default), 32452843, 49979687)
COLLISION = {"kind": "pair", "v": 5.0, "vmax": 15.0, "copies": 16}
KN_HALF_DECADES = range(1, -11, -1)           # kn = kn_guard * 10^(k/2)
STEPS = (40, 20, 10, 5, 3, 2.5, 2, 1.5)       # dt/tc 0.025 ... 0.67
MAX_RELATIVE_COST = 2.0
T_ENERGY = 0.04
TOLERANCE = 0.01
TOL = float(schema.specs("settle")["overlap_tol"].default)
DEFAULT_SPC = float(schema.specs("collision")["steps_per_contact"].default)


COLLAPSE_E = (0.3, 0.5, 0.7, 0.8, 0.9, 0.95)
COLLAPSE_ETA = (0.05, 0.2, 0.4, 0.6)
T_COLLAPSE = 2.0
COLLAPSE_EVENTS = 20_000_000
T_C_DEFAULT = float(schema.specs("gas")["t_c"].default)


def scale(k: int) -> float:
    """kn_scale of half-decade k: the spring over the one the deck derives."""
    return float(f"{10 ** (k / 2):.4g}")


def grid() -> list[tuple[float, float]]:
    """(kn_scale, steps_per_contact) of the map, costly corner skipped."""
    return [(scale(k), spc) for k in KN_HALF_DECADES for spc in STEPS
            if math.sqrt(scale(k)) * spc / DEFAULT_SPC <= MAX_RELATIVE_COST + 1e-9]


def reference_setting() -> tuple[float, float]:
    return scale(max(KN_HALF_DECADES)), DEFAULT_SPC


def point(kn_scale: float, spc: float, seed: int, guards_off: bool = True) -> dict:
    v = {"kn_scale": kn_scale, "steps_per_contact": spc, "overlap_tol": TOL, "t_max": T_MAX,
         "seed": seed, "overlap_every": max(1, int(spc // 4)), "record_failure": 1,
         "allow_overlap_breach": 1}
    if guards_off:
        v.update(allow_unstable_dt=1, allow_soft_spring=1)
    return v


def outside_guards(kn_scale: float, spc: float) -> bool:
    """Would a run with the guards on refuse this point?"""
    return kn_scale < 1.0 or spc < DEFAULT_SPC / 2 - 1e-9


def plan(settings: dict) -> list[Plan]:
    pin = frozenset({"kn_scale", "steps_per_contact", "overlap_tol", "engine",
                     "allow_unstable_dt", "allow_soft_spring"})
    out = [Plan("settle", point(k, s, SEEDS[0]), pin, f"map/{k:g}/{s:g}") for k, s in grid()]
    out += [Plan("settle", point(*reference_setting(), seed), pin, f"reference/{seed}")
            for seed in SEEDS[1:]]
    out += [Plan("collision", {**COLLISION, "steps_per_contact": s, "allow_unstable_dt": 1,
                               "allow_overlap_breach": 1, "record_failure": 1}, pin,
                 f"collision/{s:g}") for s in STEPS]
    out += [Plan("settle", point(k, s, SEEDS[0], guards_off=False), pin, f"guarded/{k:g}/{s:g}")
            for k, s in grid() if outside_guards(k, s)]
    return out + collapse_plans()


def collapse_plans() -> list[Plan]:
    """The cooling hard-disk gas over (e, eta), with and without the TC model."""
    return [Plan("gas", {"engine": schema.HARD_ENGINE, "e": e, "eta": eta, "t_c": t_c,
                         "t_run": T_COLLAPSE, "max_events": COLLAPSE_EVENTS,
                         "record_failure": 1}, frozenset({"engine", "t_c"}),
                 f"collapse/{t_c:g}/{e:g}/{eta:g}")
            for t_c in (0.0, T_C_DEFAULT) for e in COLLAPSE_E for eta in COLLAPSE_ETA]


def facts(settings: dict) -> dict:
    return {"t_max": T_MAX, "seeds": SEEDS, "steps": STEPS, "tol": TOL,
            "t_energy": T_ENERGY, "tolerance": TOLERANCE,
            "reference": reference_setting(), "default": (1.0, DEFAULT_SPC),
            "max_relative_cost": MAX_RELATIVE_COST,
            "collapse": {"e": COLLAPSE_E, "eta": COLLAPSE_ETA, "t_run": T_COLLAPSE,
                         "max_events": COLLAPSE_EVENTS, "t_c_default": T_C_DEFAULT},
            "skipped": [(scale(k), s) for k in KN_HALF_DECADES for s in STEPS
                        if (scale(k), s) not in grid()]}


FIGURE = Figure("stability_map", "studies", plan, script="scripts.stability_map",
                facts=facts, summary="analysis.stability.measure",
                description="stable / inaccurate / unstable over (kn, dt/tc); the guards")

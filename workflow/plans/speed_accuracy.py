"""Figure `speed_accuracy`: what the soft contact model's two knobs cost and
how far each setting is from the hard-disk limit.

The knobs: the spring stiffness through overlap_tol (kn = m (vmax /
(overlap_tol D))^2, so overlap_tol is the softness) and the time step
dt/tc = 1/steps_per_contact. The grid: overlap_tol in TOLS and
steps_per_contact in STEPS (past the blow-up), plus one stiffer spring
STIFF_TOL at the default dt for the settling bed and the discharge; points
that would cost more than MAX_RELATIVE_COST times the contact model's
default (REFERENCE) are skipped. Noise members at REFERENCE: two more
lattice seeds (settle), two velocity jitters (hopper), the beds of the two
seeds (vibrate). LAMMPS, but the collision on both engines (pinned). Points
past the time-step guard record their failure when they blow up.

The hard-disk reference: each case edmd can run (HARD_CASES) once more on
the event-driven engine (the same inputs without the soft knobs, with the
same noise members): the value the soft disks stand in for, and its cost.

Every run is measured by its own job (SUMMARY: analysis.speed_accuracy.
measure, with the facts below), so that Snakemake spreads the measuring
over the cores and redoes it when the analysis changes.
"""
from workflow import decks, schema
from workflow.figures import Figure, Plan
from workflow.plans import fig7

TOLS = (0.01, 0.0316, 0.1, 0.316)
STIFF_TOL = 0.00562
STEPS = (100, 40, 20, 10, 5, 3, 2, 1.5)
LIGGGHTS_TOLS = (0.01, 0.1)
MAX_RELATIVE_COST = 1.5
SEEDS = (int(schema.specs("settle")["seed"].default), 32452843, 49979687)
JITTER = 0.5
JITTER_SEEDS = (100003, 100019)
COLLISION = {"kind": "pair", "v": 5.0, "vmax": 15.0, "copies": 16}
SETTLE = {"t_max": 1.5}
HOPPER_T_MAX = 0.6
HOPPER = {"a": 10, "t_max": HOPPER_T_MAX}
HOPPER_WINDOW = (0.15, HOPPER_T_MAX)
VIBRATE_GAMMA, VIBRATE_OMEGA = 3.0, 50.0
VIB_PERIODS = 2
# fig 7's fast floor: omega = 3000 on the paper's stationary floor, from its
# hot start, in its unit box
VIBRATE_FAST = {**fig7.regime(3000, 0.1), "e": fig7.BOX["e"], "t_run": 0.2,
                "H": fig7.HEIGHT["stationary"], "floor": "stationary"}
# a small constant-head silo, swept on a grid of its own (its runs cost the
# most): long enough for a steady window after sqrt(A/g)
SILO = {"N": 2500, "width": 40, "a": 10, "t_run": 0.6}
SILO_GRID = tuple((t, s) for t in (0.01, 0.0316, 0.1) for s in (20, 10, 5))
# a case of the sweep and the scene (deck) it runs
CASES = {"collision": "collision", "settle": "settle", "hopper": "hopper",
         "vibrate": "vibrate", "vibrate_fast": "vibrate", "silo": "silo"}
SCENES = tuple(dict.fromkeys(CASES.values()))
# the cases with a hard-disk reference (edmd has no silo, and measures no
# soft contact)
HARD_CASES = ("settle", "hopper", "vibrate", "vibrate_fast")


def contact_default(name: str) -> float:
    """A contact-model input's default (the collision deck sets neither
    knob itself)."""
    return float(schema.specs("collision")[name].default)


REFERENCE = (contact_default("overlap_tol"), contact_default("steps_per_contact"))
MAX_DT_OVER_TC = decks.constant(schema.scene("collision").deck_path, "max_dt_over_tc")


def vibrate_settings() -> dict:
    """The vibrated bed at Gamma = A omega^2 / g = 3, A in the deck's D."""
    D, g = (float(schema.specs("vibrate")[k].default) for k in ("D", "g"))
    A_D = VIBRATE_GAMMA * g / (VIBRATE_OMEGA ** 2 * D)
    return {"A_D": float(f"{A_D:.4g}"), "omega": VIBRATE_OMEGA, "t_run": 0.6, "H": 1.5,
            "floor": "moving"}


def relative_cost(tol: float, spc: float) -> float:
    """Steps per unit time relative to REFERENCE: kn ~ tol^-2, dt ~ 1/spc."""
    return (REFERENCE[0] / tol) * (spc / REFERENCE[1])


def grid(scene: str, engine: str = "lammps") -> list[tuple[float, float]]:
    """(overlap_tol, steps_per_contact) of a case's sweep."""
    if scene == "silo":
        return list(SILO_GRID)
    tols = LIGGGHTS_TOLS if engine == "liggghts" else TOLS
    pts = [(t, s) for t in tols for s in STEPS
           if scene == "collision" or relative_cost(t, s) <= MAX_RELATIVE_COST]
    if scene in ("settle", "hopper") or (scene == "collision" and engine == "lammps"):
        pts.append((STIFF_TOL, REFERENCE[1]))
    return pts


def skipped() -> dict:
    out = {}
    for scene in ("settle", "hopper", "vibrate", "vibrate_fast"):
        out[scene] = [{"overlap_tol": t, "steps_per_contact": s,
                       "relative_cost": relative_cost(t, s)}
                      for t in TOLS for s in STEPS
                      if relative_cost(t, s) > MAX_RELATIVE_COST]
    for scene in ("vibrate", "vibrate_fast"):
        out[scene].append({"overlap_tol": STIFF_TOL, "steps_per_contact": REFERENCE[1],
                           "relative_cost": relative_cost(STIFF_TOL, REFERENCE[1])})
    return out


def knobs(tol: float, spc: float) -> dict:
    """The two knobs of a point; past the time-step guard the guard is
    switched off and the run may blow up: its failure is its result."""
    beyond = 1.0 / spc > MAX_DT_OVER_TC + 1e-12
    # a sweep's overlaps are its data: a breach is recorded, not a failure
    return {"overlap_tol": tol, "steps_per_contact": spc, "allow_overlap_breach": 1,
            **({"allow_unstable_dt": 1, "record_failure": 1} if beyond else {})}


def _point(case: str, params: dict, tol: float, spc: float, member: str = "sweep",
           engine: str = "lammps") -> Plan:
    pin = frozenset({"engine", "overlap_tol", "steps_per_contact"})
    role = f"{case}/{engine}/{member}/{tol:g}/{spc:g}"
    return Plan(CASES[case], {**params, **knobs(tol, spc)}, pin, role)


def _hard(case: str, params: dict, member: str) -> Plan:
    """A case on edmd (no soft knobs; a fast floor's failure is no longer a
    soft spring's: not recorded)."""
    params = {k: v for k, v in params.items() if k != "record_failure"}
    return Plan(CASES[case], {**params, "engine": schema.HARD_ENGINE}, frozenset({"engine"}),
                f"{case}/{schema.HARD_ENGINE}/{member}/0/0")


def hard_plans() -> list[Plan]:
    out = [_hard("settle", SETTLE, "hard")]
    out += [_hard("settle", {**SETTLE, "seed": s}, f"seed {s}") for s in SEEDS[1:]]
    out += [_hard("hopper", HOPPER, "hard")]
    out += [_hard("hopper", {**HOPPER, "jitter": JITTER, "jitter_seed": js}, f"jitter seed {js}")
            for js in JITTER_SEEDS]
    for case, params in (("vibrate", vibrate_settings()), ("vibrate_fast", VIBRATE_FAST)):
        out += [_hard(case, params, "hard")]
        out += [_hard(case, {**params, "bed.seed": s}, f"bed seed {s}") for s in SEEDS[1:]]
    return out


def plan(settings: dict) -> list[Plan]:
    out = hard_plans()
    for engine in schema.SOFT_ENGINES:
        out += [_point("collision", {**COLLISION, "engine": engine}, t, s, engine=engine)
                for t, s in grid("collision", engine)]
    out += [_point("settle", SETTLE, t, s) for t, s in grid("settle")]
    out += [_point("settle", {**SETTLE, "seed": seed}, *REFERENCE, f"seed {seed}")
            for seed in SEEDS[1:]]
    out += [_point("hopper", HOPPER, t, s) for t, s in grid("hopper")]
    out += [_point("hopper", {**HOPPER, "jitter": JITTER, "jitter_seed": js}, *REFERENCE,
                   f"jitter seed {js}") for js in JITTER_SEEDS]
    out += [_point("vibrate", vibrate_settings(), t, s) for t, s in grid("vibrate")]
    out += [_point("vibrate", {**vibrate_settings(), "bed.seed": seed}, *REFERENCE,
                   f"bed seed {seed}") for seed in SEEDS[1:]]
    # a spring too soft for the fast floor is refused by its deck (the floor's
    # period must hold 10 contacts): recorded, not an error of the build
    fast = {**VIBRATE_FAST, "record_failure": 1}
    out += [_point("vibrate_fast", fast, t, s) for t, s in grid("vibrate_fast")]
    out += [_point("vibrate_fast", {**VIBRATE_FAST, "bed.seed": seed}, *REFERENCE,
                   f"bed seed {seed}") for seed in SEEDS[1:]]
    # (a coarse step lets an exit fall past its check: refused, recorded)
    out += [_point("silo", {**SILO, "record_failure": 1}, t, s) for t, s in grid("silo")]
    out += [_point("silo", {**SILO, "seed": seed}, *REFERENCE, f"seed {seed}")
            for seed in SEEDS[1:]]
    return out


def scene_default(scene: str) -> tuple[float, float]:
    """(overlap_tol, steps_per_contact) the scene's deck runs with."""
    spec = schema.specs(scene)
    return float(spec["overlap_tol"].default), float(spec["steps_per_contact"].default)


def facts(settings: dict) -> dict:
    """What the figure and its measurements need to know of the plan and
    the decks (they import neither)."""
    return {"reference": REFERENCE, "max_dt_over_tc": MAX_DT_OVER_TC,
            "hard_engine": schema.HARD_ENGINE, "hard_cases": HARD_CASES,
            "scene_defaults": {c: scene_default(s) for c, s in CASES.items()},
            "decks": {c: schema.scene(s).deck for c, s in CASES.items()},
            "grid": {"overlap_tol": TOLS, "stiff_overlap_tol": STIFF_TOL,
                     "steps_per_contact": STEPS, "liggghts_overlap_tol": LIGGGHTS_TOLS,
                     "max_relative_cost": MAX_RELATIVE_COST},
            "skipped": skipped(),
            "scenes": {"collision": COLLISION, "settle": {**SETTLE, "seeds": SEEDS},
                       "hopper": {**HOPPER, "window": HOPPER_WINDOW, "jitter": JITTER,
                                  "jitter_seeds": JITTER_SEEDS},
                       "vibrate": {**vibrate_settings(), "Gamma": VIBRATE_GAMMA,
                                   "averaged_over_periods": VIB_PERIODS},
                       "vibrate_fast": {**VIBRATE_FAST, "averaged_over": "the second half"},
                       "silo": {**SILO, "grid": SILO_GRID}}}


FIGURE = Figure("speed_accuracy", "studies", plan, script="scripts.speed_accuracy",
                facts=facts, summary="analysis.speed_accuracy.measure",
                description="error against cost over stiffness and dt/tc, per scene")

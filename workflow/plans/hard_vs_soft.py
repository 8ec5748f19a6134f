"""Figure `hard_vs_soft`: the soft disks of LAMMPS and LIGGGHTS against the
paper's own method, event-driven hard disks (edmd), on the same scenes
with the same inputs.

- The paper's scenes with the paper's rule (workflow/plans/paper_table.py's
  runs of the rule at D = D_SCENES): the settled bed, fig 6's discharges,
  fig 7's vibrated beds on the paper's stationary floor, from each of SEEDS
  lattice seeds, on every engine of ENGINES; and fig 4's jamming at 3 D
  and 5 D (its runs of the rule, 10 velocity jitters per hole).
- How the hard disks depend on the TC model's t_c (decks/edmd/contact.in):
  the settled bed and the 10 D discharge at each of TC (edmd only; the
  beds settle at the default t_c, so a discharge differs by its t_c
  alone), and the 3 D discharge at t_c = 0, where the plain inelastic
  model collapses (its failure recorded).
- The equation of state: the elastic gas (decks/gas.in, EOS) at the area
  fractions ETAS, hard and soft at each overlap_tol of GAS_TOLS (softer
  than the decks' 0.01, to resolve the trend), and at STIFF_TOLS for
  ETA_STIFF on LAMMPS: below 0.01 the deficit is a few tenths of a
  percent, and each such run costs minutes (kn ~ 1/overlap_tol^2).
"""
from workflow import schema
from workflow.figures import Figure, Plan
from workflow.plans import fig4, fig6, paper_table

# the discharge deck's D (the paper-table D its numbers fit best), read
# from the deck: the settled bed and the vibrated beds are compared at it too
D_SCENES = float(schema.specs("hopper")["D"].default)
SEEDS = fig6.SEEDS
TC = (1e-5, 1e-4)
ETAS = (0.2, 0.5, 0.65)
GAS_TOLS = (0.1, 0.03, 0.01)
STIFF_TOLS = (0.003, 0.001)
ETA_STIFF = 0.5
EOS = {"t_equil": 0.5, "t_run": 5}
PINNED = frozenset({"engine"})


def on(engine: str, plans: list[Plan], prefix: str) -> list[Plan]:
    """Another figure's runs on `engine` (pinned: a make ENGINE= setting
    does not move them), under roles PREFIX/ENGINE/ROLE."""
    return [Plan(p.scene, {**p.params, "engine": engine}, p.pinned | PINNED,
                 f"{prefix}/{engine}/{p.role}") for p in plans]


def scene_plans(engine: str, seeds) -> list[Plan]:
    rule = paper_table.model_plans("rule", D_SCENES, seeds)
    arches = [p for p in fig4.plan(fig4.FIGURE.settings) if p.role.startswith("rule/")]
    return on(engine, rule, "scenes") + on(engine, arches, "arches")


def tc_plans(seeds) -> list[Plan]:
    """edmd at other t_c: the settled bed, the 10 D discharge; the 3 D
    discharge at t_c = 0 (it collapses: recorded)."""
    out = []
    for t_c in TC:
        for p in paper_table.model_plans("rule", D_SCENES, seeds):
            if p.scene == "settle" or p.role.split("/")[3:4] == ["10"]:
                out.append(Plan(p.scene, {**p.params, "t_c": t_c}, p.pinned,
                                f"{t_c:g}/{p.role}"))
    collapse = {**fig4.RULE, "a": 3, "t_c": 0, "record_failure": 1}
    out.append(Plan("hopper", collapse, frozenset(), "0/hole/3"))
    return on("edmd", out, "tc")


def gas_point(engine: str, eta: float, tol: float | None) -> Plan:
    knob = {} if tol is None else {"overlap_tol": tol}
    return Plan("gas", {**EOS, "eta": eta, **knob, "engine": engine},
                PINNED | {"overlap_tol"}, f"gas/{engine}/{tol or 0:g}/{eta:g}")


def gas_plans(engines) -> list[Plan]:
    """The elastic gas: hard at ETAS, soft at GAS_TOLS x ETAS, and LAMMPS
    at STIFF_TOLS for ETA_STIFF."""
    out = []
    for engine in engines:
        tols = GAS_TOLS if engine in schema.SOFT_ENGINES else (None,)
        out += [gas_point(engine, eta, tol) for tol in tols for eta in ETAS]
        if engine == "lammps":
            out += [gas_point(engine, ETA_STIFF, tol) for tol in STIFF_TOLS]
    return out


def plan(settings: dict) -> list[Plan]:
    out = []
    for engine in settings["engines"]:
        out += scene_plans(engine, settings["seeds"])
    if schema.HARD_ENGINE in settings["engines"]:
        out += tc_plans(settings["seeds"])
    return out + gas_plans(settings["engines"])


def facts(settings: dict) -> dict:
    return {"D": D_SCENES, "tc": TC, "etas": ETAS, "gas_overlap_tols": GAS_TOLS,
            "gas_stiff_overlap_tols": STIFF_TOLS, "eta_stiff": ETA_STIFF, "eos": EOS,
            "hard_engine": schema.HARD_ENGINE,
            "t_c_default": float(schema.specs("settle")["t_c"].default)}


FIGURE = Figure("hard_vs_soft", "fidelity", plan, script="scripts.hard_vs_soft", facts=facts,
                settings={"engines": schema.ENGINES, "seeds": SEEDS},
                expands={"seeds": ("seed", "bed.seed")}, limits={"seeds": 20},
                description="soft disks (LAMMPS, LIGGGHTS) against event-driven hard disks "
                            "on the paper's scenes and the equation of state")

"""Figure `silo_depth`: does the exit velocity of the constant-head silo
depend on the depth of the bed? The silo of `make beverloo` (80 D wide,
a = HOLE) filled with N disks (COUNTS), frictionless and with mu = 0.5
(MUS)."""
from workflow.figures import Figure, Plan
from workflow.plans import beverloo

HOLE = 10


def plan(settings: dict) -> list[Plan]:
    return [Plan("silo", {**beverloo.SILO, "N": n, "a": HOLE, "t_run": beverloo.t_run(HOLE),
                          "mu": mu, "mu_wall": mu}, role=f"{mu:g}/{n}")
            for mu in settings["mus"] for n in settings["counts"]]


def facts(settings: dict) -> dict:
    return {"a_over_D": HOLE, "width_over_D": beverloo.SILO["width"]}


FIGURE = Figure("silo_depth", "fidelity", plan, script="scripts.silo_depth", facts=facts,
                settings={"counts": (2500, 5000, 10000, 20000), "mus": (0.0, 0.5)},
                expands={"counts": ("N",), "mus": ("mu", "mu_wall")},
                description="exit velocity against the depth of the constant-head silo, "
                            "mu 0 and 0.5")

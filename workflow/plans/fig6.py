"""Figure `fig6` (paper fig 6): exit velocity against time, one discharge
per hole of setting HOLES (in D) from each of SEEDS settled beds (lattice
seeds: their spread is the error of a hole's numbers)."""
from workflow import schema
from workflow.figures import Figure, Plan

SEEDS = (int(schema.specs("settle")["seed"].default), 32452843, 49979687)


def plan(settings: dict) -> list[Plan]:
    return [Plan("hopper", {"a": a, "bed.seed": seed}, role=f"hole/{a:g}/{seed}")
            for a in settings["holes"] for seed in settings["seeds"]]


FIGURE = Figure("fig6", "paper", plan, script="scripts.fig6",
                settings={"holes": (7.0, 10.0, 12.0), "seeds": SEEDS},
                expands={"holes": ("a",), "seeds": ("bed.seed",)}, limits={"seeds": 50},
                description="exit velocity against time, holes HOLES (in D), a discharge "
                            "from each bed of SEEDS")

"""Figure `fig5` (paper fig 5): flow patterns through a 10 D hole, one
discharge from each of SEEDS settled beds (fig 6's: the same runs); the
pictures are of the first, the flowing/resting boundary's angle is read on
each (their spread is its error)."""
from workflow.figures import Figure, Plan
from workflow.plans.fig6 import SEEDS


def plan(settings: dict) -> list[Plan]:
    return [Plan("hopper", {"a": 10, "bed.seed": seed}, role=f"discharge/{seed}")
            for seed in settings["seeds"]]


FIGURE = Figure("fig5", "paper", plan, script="scripts.fig5", settings={"seeds": SEEDS},
                expands={"seeds": ("bed.seed",)}, limits={"seeds": 50},
                description="flow patterns through a 10 D hole, a discharge from each bed "
                            "of SEEDS")

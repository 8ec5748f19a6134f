"""Figure `fig5` (paper fig 5): flow patterns through a 10 D hole."""
from workflow.figures import Figure, Plan


def plan(settings: dict) -> list[Plan]:
    return [Plan("hopper", {"a": 10}, role="discharge")]


FIGURE = Figure("fig5", "paper", plan, script="scripts.fig5",
                description="flow patterns through a 10 D hole")

"""Figure `fig1` (paper fig 1): the 10 D discharge of fig 5 beside a
Lennard-Jones liquid in a box of the same shape (its own units and engine:
no setting of the disks applies to it)."""
from workflow.figures import ALL_PINNED, Figure, Plan


def plan(settings: dict) -> list[Plan]:
    return [Plan("hopper", {"a": 10}, role="granular"),
            Plan("fluid", {}, ALL_PINNED, "fluid")]


FIGURE = Figure("fig1", "paper", plan, script="scripts.fig1",
                description="a Lennard-Jones liquid drains like Torricelli, grains do not")

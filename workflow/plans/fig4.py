"""Figure `fig4` (paper fig 4): an arch blocks a 3 D hole. The arch needs
friction: frictionless disks do not jam at 3 D."""
from workflow.figures import Figure, Plan

ARCH = {"a": 3, "mu": 0.5, "mu_wall": 0.5, "t_max": 5, "t_quiet": 0.1}


def plan(settings: dict) -> list[Plan]:
    return [Plan("hopper", ARCH, role="arch")]


FIGURE = Figure("fig4", "paper", plan, script="scripts.fig4",
                description="an arch blocks a 3 D hole (friction MU)")

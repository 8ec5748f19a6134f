"""Figure `fig6` (paper fig 6): exit velocity against time, one discharge
per hole (setting HOLES, in D)."""
from workflow.figures import Figure, Plan


def plan(settings: dict) -> list[Plan]:
    return [Plan("hopper", {"a": a}, role=f"hole/{a:g}") for a in settings["holes"]]


FIGURE = Figure("fig6", "paper", plan, script="scripts.fig6",
                settings={"holes": (7.0, 10.0, 12.0)}, expands={"holes": ("a",)},
                description="exit velocity against time, holes HOLES (in D)")

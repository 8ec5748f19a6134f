"""Figure `settle`: the square lattice settles into a triangular packing;
beside it the same lattice with e = 1 (pinned: the contrast), run as long
as the inelastic bed needs to settle."""
from workflow.figures import Figure, Plan

ELASTIC = {"e": 1, "t_max": 1}


def plan(settings: dict) -> list[Plan]:
    return [Plan("settle", {}, role="settled"),
            Plan("settle", ELASTIC, frozenset({"e"}), "elastic")]


FIGURE = Figure("settle", "paper", plan, script="scripts.fig_settle",
                description="the lattice settles into a triangular packing")

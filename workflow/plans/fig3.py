"""Figure `fig3` (paper figs 1b and 3): the free surface during discharge.

Three beds drained alike through an 8 D hole with Coulomb friction (a pile
needs static friction to keep a slope: the paper's rule has none) until
the flow stops: the lattice bed (monodisperse and settled without
friction, pinned), one settled with the drain's friction, one of
polydisperse disks (diameters within DISPERSITY of D, drawn with the bed's
seed) settled without. The angle of repose against the rolling resistance
is its own figure (workflow/plans/repose.py)."""
from workflow import schema
from workflow.figures import Figure, Plan

DRAIN = {"a": 8, "mu": 0.5, "mu_wall": 0.5, "t_max": 5, "t_quiet": 0.1}
DISPERSITY = 0.15


def plan(settings: dict) -> list[Plan]:
    mu = settings.get("mu", DRAIN["mu"])
    mu_wall = settings.get("mu_wall", DRAIN["mu_wall"])
    seed = settings.get("seed", schema.specs("settle")["seed"].default)
    lattice = frozenset({"dispersity", "bed.mu", "bed.mu_wall"})
    disordered = {**DRAIN, "dispersity": DISPERSITY, "bed.dispersity_seed": seed}
    return [
        Plan("hopper", DRAIN, lattice, "lattice"),
        Plan("hopper", {**DRAIN, "bed.mu": mu, "bed.mu_wall": mu_wall},
             frozenset({"dispersity"}), "friction_bed"),
        Plan("hopper", disordered, frozenset({"bed.mu", "bed.mu_wall"}), "polydisperse"),
    ]


def facts(settings: dict) -> dict:
    return {"dispersity": DISPERSITY}


FIGURE = Figure("fig3", "paper", plan, script="scripts.fig3", facts=facts,
                description="free surface, tip and repose angles (8 D hole, Coulomb "
                            "friction MU)")

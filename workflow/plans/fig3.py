"""Figure `fig3` (paper figs 1b and 3): the free surface during discharge.

Three beds drained alike through an 8 D hole with friction until the flow
stops: the lattice bed (monodisperse and settled without friction,
pinned), one settled with the drain's friction, one of polydisperse disks
(diameters within DISPERSITY of D, drawn with the bed's seed) settled
without; and the polydisperse bed again at each rolling resistance of
MU_ROLLS."""
from workflow import schema
from workflow.figures import Figure, Plan

DRAIN = {"a": 8, "mu": 0.5, "mu_wall": 0.5, "t_max": 5, "t_quiet": 0.1}
DISPERSITY = 0.15


def plan(settings: dict) -> list[Plan]:
    mu = settings.get("mu", DRAIN["mu"])
    mu_wall = settings.get("mu_wall", DRAIN["mu_wall"])
    seed = settings.get("seed", schema.specs("settle")["seed"].default)
    lattice = frozenset({"bed.dispersity", "bed.mu", "bed.mu_wall"})
    disordered = {**DRAIN, "bed.dispersity": DISPERSITY, "bed.dispersity_seed": seed}
    return [
        Plan("hopper", DRAIN, lattice, "lattice"),
        Plan("hopper", {**DRAIN, "bed.mu": mu, "bed.mu_wall": mu_wall},
             frozenset({"bed.dispersity"}), "friction_bed"),
        Plan("hopper", disordered, frozenset({"bed.mu", "bed.mu_wall"}), "polydisperse"),
    ] + [Plan("hopper", {**disordered, "mu_roll": mr}, frozenset({"bed.mu", "bed.mu_wall"}),
              f"rolling/{mr:g}") for mr in settings["mu_rolls"]]


def facts(settings: dict) -> dict:
    return {"dispersity": DISPERSITY}


FIGURE = Figure("fig3", "paper", plan, script="scripts.fig3", facts=facts,
                settings={"mu_rolls": (0.02, 0.05, 0.1, 0.2, 0.3)},
                expands={"mu_rolls": ("mu_roll",)},
                description="free surface, tip and repose angles (8 D hole, MU); the "
                            "angle of repose against the rolling resistance MU_ROLLS")

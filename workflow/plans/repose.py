"""Figure `repose`: the angle of repose of the residual piles against the
rolling resistance mu_roll (settings MU_ROLLS, 0: none), each from SEEDS
polydisperse beds (diameters and lattice drawn with the seed), drained
through fig 3's 8 D hole with its Coulomb friction until the flow stops."""
from workflow.figures import Figure, Plan
from workflow.plans import fig3
from workflow.plans.clogging import primes


def plan(settings: dict) -> list[Plan]:
    out = []
    for mr in settings["mu_rolls"]:
        for seed in primes(settings["seeds"], 15485863):
            params = {**fig3.DRAIN, "dispersity": fig3.DISPERSITY, "bed.seed": seed,
                      "bed.dispersity_seed": seed, **({"mu_roll": mr} if mr else {})}
            out.append(Plan("hopper", params, frozenset({"bed.mu", "bed.mu_wall"}),
                            f"rolling/{mr:g}/{seed}"))
    return out


FIGURE = Figure("repose", "studies", plan, script="scripts.repose",
                settings={"mu_rolls": (0.0, 0.02, 0.05, 0.1, 0.2, 0.3), "seeds": 5},
                expands={"mu_rolls": ("mu_roll",), "seeds": ("bed.seed",)},
                limits={"seeds": 100}, minimums={"seeds": 1},
                description="the angle of repose against the rolling resistance MU_ROLLS, "
                            "SEEDS beds each")

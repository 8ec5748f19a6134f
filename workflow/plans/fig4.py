"""Figure `fig4` (paper fig 4): does an arch block a small hole?

The paper's rule (its disks: normal and tangential restitution e, no spin)
at its 3 D and 5 D holes, SEEDS discharges each from the paper's settled
bed, each with its own velocity jitter (JITTER sqrt(g D): an ensemble from
one bed), ended jammed or once N_STOP disks are out; and, as the variant it
is, the arch Coulomb friction builds at 3 D (mu = 0.5, run until the flow
stops)."""
from workflow.figures import Figure, Plan
from workflow.plans import models
from workflow.plans.clogging import primes

HOLES = (3, 5)
RULE = {"t_max": 3, "t_quiet": 0.1, "n_stop": 100, "jitter": 0.5}
ARCH = {"a": 3, **models.inputs("coulomb"), "t_max": 5, "t_quiet": 0.1}


def plan(settings: dict) -> list[Plan]:
    out = [Plan("hopper", {**RULE, "a": a, "jitter_seed": seed}, role=f"rule/{a:g}/{seed}")
           for a in settings["holes"] for seed in primes(settings["seeds"])]
    return out + [Plan("hopper", ARCH, role="arch")]


FIGURE = Figure("fig4", "paper", plan, script="scripts.fig4",
                settings={"holes": tuple(float(a) for a in HOLES), "seeds": 10},
                expands={"holes": ("a",), "seeds": ("jitter_seed",)}, limits={"seeds": 200},
                minimums={"seeds": 1},
                description="does an arch block a 3 D or 5 D hole? The paper's rule (SEEDS "
                            "discharges per hole of HOLES), and Coulomb friction's arch")

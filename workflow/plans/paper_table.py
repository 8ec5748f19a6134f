"""Figure `paper_table`: every number the paper reports, beside ours at
each disk diameter D of its range, 0.02-0.03 L (setting DIAMETERS), with
nothing else changed, SEEDS lattice seeds each, for each tangential model
of MODELS (the paper's rule and frictionless disks, workflow/plans/
models.py): the settled bed, fig 6's discharges (HOLES; the 10 D one is fig
5's, where the paper reads its flowing/resting boundary), fig 7's regimes on the paper's
stationary floor in its unit box (omega = 3000 over the 5 D hole the text
mentions)."""
from analysis.fidelity import regime_key
from workflow.figures import Figure, Plan
from workflow.plans import fig7, models

HOLES = (7, 10, 12)
# fig 7's regimes and box, on its stationary floor (with its hole where it has one)
VIBRATED = {**fig7.BOX, "H": fig7.HEIGHT["stationary"], "floor": "stationary"}
REGIMES = {regime_key(r): {**r, **fig7.hole_of(r)} for r in fig7.REGIMES}
assert len(REGIMES) == len(fig7.REGIMES), "two of fig 7's regimes share a key"


def model_plans(name: str, D: float, seeds) -> list[Plan]:
    model = models.inputs(name)
    out = []
    for seed in seeds:
        bed = {"bed.seed": seed}
        out.append(Plan("settle", {"D": D, "seed": seed, **model},
                        role=f"{name}/{D:g}/settle/{seed}"))
        out += [Plan("hopper", {"D": D, "a": a, **bed, **model},
                     role=f"{name}/{D:g}/hole/{a:g}/{seed}") for a in HOLES]
        out += [Plan("vibrate", {"D": D, **VIBRATED, **regime, "bed.seed": seed, **model},
                     role=f"{name}/{D:g}/vibrate/{key}/{seed}")
                for key, regime in REGIMES.items()]
    return out


def plan(settings: dict) -> list[Plan]:
    out = []
    for D in settings["diameters"]:
        for name in settings["models"]:
            out += model_plans(name, D, settings["seeds"])
    return out


def facts(settings: dict) -> dict:
    return {"holes": HOLES, "vibrated": VIBRATED, "regimes": REGIMES}


FIGURE = Figure("paper_table", "fidelity", plan, script="scripts.paper_table", facts=facts,
                settings={"diameters": (0.02, 0.025, 0.03), "seeds": (15485863, 32452843),
                          "models": ("rule", "frictionless")},
                expands={"diameters": ("D",), "seeds": ("seed", "bed.seed"),
                         "models": ("e_t", "mu", "mu_wall")},
                description="every number the paper reports, beside ours at D = 0.02, "
                            "0.025, 0.03")

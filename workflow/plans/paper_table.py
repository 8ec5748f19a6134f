"""Figure `paper_table`: every number the paper reports, beside ours at
each disk diameter D of its range, 0.02-0.03 L (setting DIAMETERS), with
nothing else changed, SEEDS lattice seeds each, for each tangential model
of MODELS (the paper's rule and frictionless disks, workflow/plans/
models.py): the settled bed, fig 6's discharges (HOLES), fig 3's drain
(Coulomb friction, as fig 3 drains), fig 7's regimes on the paper's
stationary floor in its unit box (omega = 3000 over the 5 D hole the text
mentions)."""
from workflow.figures import Figure, Plan
from workflow.plans import fig3, models

HOLES = (7, 10, 12)
VIBRATED = {"e": 0.97, "H": 1, "floor": "stationary", "contacts_window": 0.02}
REGIMES = {"3000_0.1": {"A_D": 0.1, "omega": 3000, "t_run": 0.5, "kT_start": 1.4, "a": 5},
           "3000_0.2": {"A_D": 0.2, "omega": 3000, "t_run": 0.5, "kT_start": 1.4, "a": 5},
           "22": {"A_D": 11.5, "omega": 22, "t_run": 2, "kT_start": 3.1}}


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
        out.append(Plan("hopper", {"D": D, **fig3.DRAIN}, frozenset({"dispersity"}),
                        f"coulomb/{D:g}/drain"))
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

"""Figure `paper_table`: every number the paper reports, beside ours at
each disk diameter D of its range, 0.02-0.03 L (setting DIAMETERS), with
nothing else changed, SEEDS lattice seeds each: the settled bed, fig 6's
discharges (HOLES), fig 3's drain, fig 7's regimes on the paper's
stationary floor in its unit box (omega = 3000 over the 5 D hole the text
mentions)."""
from workflow.figures import Figure, Plan
from workflow.plans import fig3

HOLES = (7, 10, 12)
VIBRATED = {"e": 0.97, "H": 1, "floor": "stationary", "contacts_window": 0.02}
REGIMES = {"3000_0.1": {"A_D": 0.1, "omega": 3000, "t_run": 0.5, "kT_start": 1.4, "a": 5},
           "3000_0.2": {"A_D": 0.2, "omega": 3000, "t_run": 0.5, "kT_start": 1.4, "a": 5},
           "22": {"A_D": 11.5, "omega": 22, "t_run": 2, "kT_start": 3.1}}


def plan(settings: dict) -> list[Plan]:
    out = []
    for D in settings["diameters"]:
        for seed in settings["seeds"]:
            bed = {"bed.seed": seed}
            out.append(Plan("settle", {"D": D, "seed": seed}, role=f"{D:g}/settle/{seed}"))
            out += [Plan("hopper", {"D": D, "a": a, **bed}, role=f"{D:g}/hole/{a:g}/{seed}")
                    for a in HOLES]
            out += [Plan("vibrate", {"D": D, **VIBRATED, **regime, "bed.seed": seed},
                         role=f"{D:g}/vibrate/{key}/{seed}") for key, regime in REGIMES.items()]
        out.append(Plan("hopper", {"D": D, **fig3.DRAIN}, frozenset({"bed.dispersity"}),
                        f"{D:g}/drain"))
    return out


def facts(settings: dict) -> dict:
    return {"holes": HOLES, "vibrated": VIBRATED, "regimes": REGIMES}


FIGURE = Figure("paper_table", "fidelity", plan, script="scripts.paper_table", facts=facts,
                settings={"diameters": (0.02, 0.025, 0.03), "seeds": (15485863, 32452843)},
                expands={"diameters": ("D",), "seeds": ("seed", "bed.seed")},
                description="every number the paper reports, beside ours at D = 0.02, "
                            "0.025, 0.03")

"""Figure `fig7` (paper fig 7): a bed fluidized by a vibrated floor, with
omega far above and far below the collision rate.

The paper's two regimes with its e = 0.97, each from its initial
temperature (its beds start hot; the stationary floor cannot set a bed at
rest in motion): omega = 3000 at both amplitudes it gives (text: 0.1 D,
caption: 0.2 D), omega = 22 at 11.5 D; each on the paper's stationary floor
in its unit box (H = L = 1) and on a moving floor in a box 2 L tall (room
for the 11.5 D stroke); collisions counted over the last 0.02 tau as the
paper counts them (contacts that begin). The omega = 3000 runs again on the
stationary floor with the 5 D hole the text mentions (disks that fall
through leave the bed). The paper's stationary floor, with and without the
hole, from each of SEEDS settled beds (their spread is the error of the
collision rates and temperatures); the moving floor from the first."""
from workflow.figures import Figure, Plan
from workflow.plans.fig6 import SEEDS

REGIMES = ({"A_D": 0.1, "omega": 3000, "t_run": 0.5, "kT_start": 1.4},
           {"A_D": 0.2, "omega": 3000, "t_run": 0.5, "kT_start": 1.4},
           {"A_D": 11.5, "omega": 22, "t_run": 2, "kT_start": 3.1})
FLOORS = ("stationary", "moving")
BOX = {"e": 0.97, "contacts_window": 0.02}
HEIGHT = {"stationary": 1, "moving": 2}
HOLE = 5


def regime_name(regime: dict) -> str:
    return f"{regime['omega']:g}/{regime['A_D']:g}"


def regime(omega: float, A_D: float) -> dict:
    """The regime of REGIMES at this omega and amplitude [D]."""
    found = [r for r in REGIMES if r["omega"] == omega and r["A_D"] == A_D]
    if len(found) != 1:
        raise KeyError(f"fig 7 has no regime omega = {omega:g}, A = {A_D:g} D")
    return found[0]


def hole_of(regime: dict) -> dict:
    """The hole the text mentions, for the regimes it mentions it in
    (omega = 3000); none for the others."""
    return {"a": HOLE} if regime["omega"] == 3000 else {}


def plan(settings: dict) -> list[Plan]:
    seeds = settings["seeds"]
    out = []
    for regime in REGIMES:
        for floor in FLOORS:
            for seed in (seeds if floor == "stationary" else seeds[:1]):
                out.append(Plan("vibrate", {**BOX, **regime, "floor": floor, "H": HEIGHT[floor],
                                            "bed.seed": seed},
                                role=f"{floor}/{regime_name(regime)}/{seed}"))
        if hole_of(regime):
            out += [Plan("vibrate", {**BOX, **regime, "floor": "stationary",
                                     "H": HEIGHT["stationary"], **hole_of(regime),
                                     "bed.seed": seed},
                         role=f"holed/{regime_name(regime)}/{seed}") for seed in seeds]
    return out


FIGURE = Figure("fig7", "paper", plan, script="scripts.fig7", settings={"seeds": SEEDS},
                expands={"seeds": ("bed.seed",)}, limits={"seeds": 50},
                description="vibrated floor, omega >> and << the collision rate")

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
through leave the bed)."""
from workflow.figures import Figure, Plan

REGIMES = ({"A_D": 0.1, "omega": 3000, "t_run": 0.5, "kT_start": 1.4},
           {"A_D": 0.2, "omega": 3000, "t_run": 0.5, "kT_start": 1.4},
           {"A_D": 11.5, "omega": 22, "t_run": 2, "kT_start": 3.1})
FLOORS = ("stationary", "moving")
BOX = {"e": 0.97, "contacts_window": 0.02}
HEIGHT = {"stationary": 1, "moving": 2}
HOLE = 5


def regime_name(regime: dict) -> str:
    return f"{regime['omega']:g}/{regime['A_D']:g}"


def plan(settings: dict) -> list[Plan]:
    return [Plan("vibrate", {**BOX, **regime, "floor": floor, "H": HEIGHT[floor]},
                 role=f"{floor}/{regime_name(regime)}")
            for floor in FLOORS for regime in REGIMES] + \
        [Plan("vibrate", {**BOX, **regime, "floor": "stationary", "H": HEIGHT["stationary"],
                          "a": HOLE}, role=f"holed/{regime_name(regime)}")
         for regime in REGIMES if regime["omega"] == 3000]


FIGURE = Figure("fig7", "paper", plan, script="scripts.fig7",
                description="vibrated floor, omega >> and << the collision rate")

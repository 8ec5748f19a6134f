"""Figure `onset`: the onset of fluidization, A omega^2 > g, reached two
ways: omega fixed at OMEGA with A rising, and A fixed at A_D_PATH (in D)
with omega rising (on to omega above the collision rate); each on the
moving and on the paper's stationary floor, each 1 tau from the settled bed
stirred to kT = KT_START. A (in D) and omega follow from Gamma with the
runs' own D and g."""
from workflow import schema
from workflow.figures import Figure, Plan

OMEGA = 50.0
A_D_PATH = 0.1
# Gamma from 0.8 to 2.0 in steps of 0.1 resolves the onset near Gamma = 1
GAMMA = (0.5,) + tuple(round(0.8 + 0.1 * k, 1) for k in range(13)) + (4, 8)
GAMMA_HIGH = (32, 128)       # fixed A only: on to omega tau_c ~ 1
KT_START = 0.1
# the last 0.02 tau's contacts are dumped, so that omega tau_c reads the
# collisions themselves (analysis.vibration.window_collision_rate), as fig 7's
RUN = {"H": 1.5, "t_run": 1, "kT_start": KT_START, "contacts_window": 0.02}
FLOORS = ("moving", "stationary")


def _number(settings: dict, name: str) -> float:
    return float(settings.get(name, schema.specs("vibrate")[name].default))


def plan(settings: dict) -> list[Plan]:
    D, g = _number(settings, "D"), _number(settings, "g")
    out = []
    for floor in FLOORS:
        for G in GAMMA:
            out.append(Plan("vibrate", {**RUN, "floor": floor, "omega": OMEGA,
                                        "A_D": float(f"{G * g / (OMEGA**2 * D):.4g}")},
                            frozenset({"omega", "A_D"}), f"fixed_omega/{floor}/{G:g}"))
        for G in GAMMA + GAMMA_HIGH:
            out.append(Plan("vibrate", {**RUN, "floor": floor, "A_D": A_D_PATH,
                                        "omega": float(f"{(G * g / (A_D_PATH * D)) ** 0.5:.4g}")},
                            frozenset({"omega", "A_D"}), f"fixed_A/{floor}/{G:g}"))
    return out


def facts(settings: dict) -> dict:
    return {"omega": OMEGA, "A_over_D": A_D_PATH}


FIGURE = Figure("onset", "studies", plan, script="scripts.onset", facts=facts,
                description="expansion and temperature against Gamma: fixed A vs fixed omega")

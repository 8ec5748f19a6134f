"""Every number Hong & McLennan (Physica A, 1992) report, once.

Each is a value with the paper's words for it; every figure, table and page
that compares with the paper reads it from here (through the figures' JSON).
Units: the paper's. Velocities in L/tau with tau = L sqrt(m/kT) = 1 (its
"time unit" tau = 1/sqrt(2) is that of its initial kT = 1 read as m v^2;
we keep L sqrt(m/kT)), g = 40 the only gravity it states, D the disk
diameter, which it gives only as "ranged from 0.02 to 0.03".
"""
from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Number:
    value: float
    says: str


N_DISKS = 900
G = 40.0
D_RANGE = (0.02, 0.03)
E = 0.95
E_VIBRATED = 0.97

NUMBERS = {
    "ordered_layers": Number(27, "clear ordering through about 27 layers (settling)"),
    "bottom_density_over_nc": Number(0.97, "density near the bottom within a few percent "
                                           "of n_c (0.97 is our reading of 'a few')"),
    "top_height_over_L": Number(0.85, "the top most particles lie about 85% of the way up"),
    "top_height_at_opening_over_L": Number(0.5, "fig 5: the hole is opened once the disks "
                                                "occupy approximately the half of the box"),
    "v_exit_7": Number(3.2, "mean exit velocity, 7 D hole (fig 6)"),
    "v_exit_10": Number(3.6, "mean exit velocity, 10 D hole (fig 6)"),
    "v_exit_12": Number(4.0, "mean exit velocity, 12 D hole (fig 6)"),
    "steady_fraction_10": Number(0.70, "most (about 70%) of the emptying in the second stage"),
    "density_third_out_10": Number(0.80, "density near the bottom ~95% -> ~80% of close "
                                         "packing by a third removed"),
    "alpha_above_hole_10": Number(0.5, "alpha above the hole, 5 D high, drops to about 0.5"),
    "boundary_angle_deg": Number(60.0, "the active/passive boundary angle, 60 degrees "
                                       "(fig 5)"),
    "expansion_3000_0.1": Number(0.15, "omega = 3000, A = 0.1 D: volume expansion about 15%"),
    "T_30000_3000_0.1": Number(4.4795, "omega = 3000: T 1.403 -> 4.4795 after 30 000 "
                                       "collisions"),
    "T_30000_3000_0.2": Number(4.4795, "the same run, A = 0.2 D as the caption says"),
    "rate_3000_0.1": Number(332.0, "omega = 3000: 1/tau = 332"),
    "rate_3000_0.2": Number(332.0, "the same, A = 0.2 D"),
    "T_150000_22": Number(7.327, "omega = 22, A = 11.5 D: T 3.10 -> 7.327 after 150 000 "
                                 "collisions"),
    "rate_22": Number(279.0, "omega = 22: 1/tau = 279"),
}

# the density above the 10 D hole before the flow, of "~95% -> ~80% of close
# packing" (its end is density_third_out_10)
DENSITY_ABOVE_HOLE_START = 0.95

# fig 6: the mean exit velocity per hole (in D)
EXIT_VELOCITY = {7: NUMBERS["v_exit_7"].value, 10: NUMBERS["v_exit_10"].value,
                 12: NUMBERS["v_exit_12"].value}

# fig 7: the two vibrated runs, by omega (text and caption)
VIBRATED = {3000.0: {"A_over_D": [0.1, 0.2], "T_initial": 1.403,
                     "T_final": NUMBERS["T_30000_3000_0.1"].value,
                     "collision_rate": NUMBERS["rate_3000_0.1"].value,
                     "expansion": NUMBERS["expansion_3000_0.1"].value},
            22.0: {"A_over_D": [11.5], "T_initial": 3.10,
                   "T_final": NUMBERS["T_150000_22"].value,
                   "collision_rate": NUMBERS["rate_22"].value}}
# the collisions after which fig 7 states its final temperatures
VIBRATED_COLLISIONS = {"3000_0.1": 30000, "3000_0.2": 30000, "22": 150000}

# the settled bed as the settling figure states it
SETTLED = {"bottom_density_over_nc": "within a few % of 1",
           "ordered_layers": NUMBERS["ordered_layers"].value,
           "top_height_over_L": NUMBERS["top_height_over_L"].value}

# the angles of repose the paper compares with: glass beads (Jaeger, Liu
# and Nagel 1989, its ref. [3]: 15-20 degrees) and its own experiment at
# Lehigh (about 40 degrees); its own boundary between the flowing and the
# resting grains (fig 5)
REPOSE_EXPERIMENTS = {"reported (ref. [3])": (15.0, 20.0), "Lehigh experiment": (40.0, 40.0)}
BOUNDARY_DEG = NUMBERS["boundary_angle_deg"].value

# fig 5: "about 1.1 million collisions, of which about 90% are usually binary"
DISCHARGE_COLLISIONS = 1.1e6
BINARY_FRACTION = 0.90

# the table's numbers by the figure (scene) they describe
GROUPS = {
    "settling": ("ordered_layers", "bottom_density_over_nc", "top_height_over_L"),
    "discharge": ("top_height_at_opening_over_L", "v_exit_7", "v_exit_10", "v_exit_12",
                  "steady_fraction_10", "density_third_out_10", "alpha_above_hole_10"),
    "flow pattern": ("boundary_angle_deg",),
    "vibrated floor": ("expansion_3000_0.1", "T_30000_3000_0.1", "T_30000_3000_0.2",
                       "rate_3000_0.1", "rate_3000_0.2", "T_150000_22", "rate_22"),
}


def table() -> dict[str, tuple[float, str]]:
    """{key: (value, what the paper says)} of every number."""
    return {k: (n.value, n.says) for k, n in NUMBERS.items()}

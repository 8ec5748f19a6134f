"""Figure `contact`: the soft contact model against hard-disk collisions.

Both engines (pinned), both contact kinds; dt/tc swept at v = 5 and the
impact speed swept at the contact model's default steps per contact, every
collision at the stiffness derived for vmax = 15, 16 contact phases; and
the paper's rule on oblique collisions, impact angles ANGLES at the
relative speed RULE_SPEED (its normal part RULE_SPEED cos(angle))."""
import math

from workflow import schema
from workflow.figures import Figure, Plan

SWEPT_SPC = (40, 20, 10, 5, 3, 2, 1.5)   # steps per contact at v = 5
SWEPT_V = (1, 5, 15)                      # impact speeds at the default dt
KINDS = ("pair", "wall")
ANGLES = (0, 30, 45, 60, 70, 80)
RULE_SPEED = 5.0
# past the time-step guard a collision may overlap beyond the tolerance:
# the sweep measures that (allow_overlap_breach)
COLLISION = {"vmax": 15, "copies": 16, "allow_unstable_dt": 1, "allow_overlap_breach": 1}


def default_spc() -> float:
    """The contact model's default steps per contact (its deck's)."""
    return float(schema.specs("collision")["steps_per_contact"].default)


def plan(settings: dict) -> list[Plan]:
    out = []
    for engine in schema.SOFT_ENGINES:
        for kind in KINDS:
            base = {"engine": engine, "kind": kind, **COLLISION}
            out += [Plan("collision", {**base, "v": 5, "steps_per_contact": s},
                         frozenset({"engine"}), f"dt/{engine}/{kind}/{s:g}") for s in SWEPT_SPC]
            out += [Plan("collision", {**base, "v": v, "steps_per_contact": default_spc()},
                         frozenset({"engine"}), f"v/{engine}/{kind}/{v:g}") for v in SWEPT_V]
            out += [Plan("collision", {**base, "impact_angle": angle,
                                       "v": float(f"{RULE_SPEED * math.cos(math.radians(angle)):.12g}")},
                         frozenset({"engine"}), f"angle/{engine}/{kind}/{angle:g}")
                    for angle in ANGLES]
    return out


FIGURE = Figure("contact", "paper", plan, script="scripts.fig_contact",
                description="restitution, contact time and overlap against dt/tc")

"""Figure `beverloo`: the 2D Beverloo flow-rate law from constant-head
silos (decks/silo.in): 20 000 disks in a silo 80 D wide (or
MIN_HOLES_ACROSS holes wide if that is wider, with as many disks as keep
the 80 D silo's rows, on 2 ranks), each hole run for T_RUN, long enough for
a steady window after the start-up; SEEDS runs per hole."""
import numpy as np

from workflow.figures import Figure, Plan

# the widest holes run long enough that their start-up, 3 sqrt(A/g)
# (analysis.beverloo.t_skip), ends before half the run, so that the
# steady window is no shorter than the start-up (at 0.6, 0.55 and 0.55 the
# cap at half the run cut it short, and the window's halves differed by up
# to 5 standard errors)
T_RUN = {5: 1.75, 7: 1.1, 10: 0.75, 14: 0.7, 20: 0.75, 30: 0.9}
SILO = {"N": 20000, "width": 80}
LATTICE_GAP = 0.01          # decks/silo.in's default: rows of disks 1.01 D apart


def t_run(a: float) -> float:
    """A hole's run length: the table's, or interpolated in log a."""
    holes = sorted(T_RUN)
    return float(f"{np.interp(np.log(a), np.log(holes), [T_RUN[h] for h in holes]):.3g}")


def per_row(width: float) -> int:
    """Disks per lattice row of a silo `width` D wide (decks/silo.in)."""
    return int(np.floor(width / (1.0 + LATTICE_GAP) - 0.5))


def silo_of(a: float, min_holes_across: float) -> dict:
    width = max(SILO["width"], min_holes_across * a)
    if width == SILO["width"]:
        return SILO
    rows = int(np.ceil(SILO["N"] / per_row(SILO["width"])))
    return {**SILO, "width": float(f"{width:g}"), "N": per_row(width) * rows, "np": 2}


def plan(settings: dict) -> list[Plan]:
    return [Plan("silo", {**silo_of(a, settings["min_holes_across"]), "a": a,
                          "t_run": t_run(a), "seed": seed}, role=f"{a:g}/{seed}")
            for seed in settings["seeds"] for a in settings["holes"]]


FIGURE = Figure("beverloo", "beverloo", plan, script="scripts.beverloo", settings={
    "holes": tuple(float(h) for h in T_RUN), "seeds": (15485863, 32452843),
    "min_holes_across": 0.0},
    expands={"holes": ("a",), "seeds": ("seed",)},
    description="beyond the paper: the 2D Beverloo law from 2e4-disk silos (HOLES, SEEDS; "
                "MU=0.5 for the frictional silo; MIN_HOLES_ACROSS=8 widens the silo for "
                "the wide holes)")

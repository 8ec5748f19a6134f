"""Benchmark `bench`: the scenes per atom-step at the settings the decks and
figures use, against LAMMPS's own benchmarks as published and this machine:
the settling run with the paper's rule (LAMMPS gran/hooke, LAMMPS pair
granular holding the same rule, LIGGGHTS hooke/stiffness); the discharge
through 10 D with each tangential model (the paper's rule, frictionless,
Coulomb friction on pair granular and on the classic gran/hooke/history,
rolling resistance on the polydisperse bed, as fig 3 and `repose` drain
it); the vibrated bed on both floors at fig 7's omega = 3000;
the constant-head silo at the size of `make beverloo`; LAMMPS's
bench/in.chute from a flowing state made once by the deck's own start
(CHUTE_STATE; not remade), and bench/in.lj (the machine's calibration). One
rank each, and the settling run, the silo, the chute and lj on two; the
event-driven engine on 900 disks, dense and dilute, in events/s. Every
setting, NP too, leaves the benchmark alone."""
from workflow.figures import ALL_PINNED, Figure, Plan
from workflow.plans import fig7, models

RANKS = (1, 2)
# the exit loops and the settling and vibrated beds' parts of a run print
# their timing tables (loop_timing): the profile of a scene below the goal
SILO = {"N": 20000, "width": 80, "a": 10, "t_run": 0.15, "loop_timing": 1}
# the silo is timed from SILO_TIMED_FROM_T on, once its bed has come down
# from the lattice it starts on. Until then its upper part falls freely and
# costs little (measured by hand on 1 rank: 5.5e7 atom-steps/s over the first
# 0.025 T, 2e7 from 0.1 T on and within 10% of it to 0.3 T; on 2 ranks the
# start's Pair time differed 2.2-fold between the ranks), so that a bench
# of the collapse alone timed neither a make beverloo run, which flows for
# most of its t_run (workflow/plans/beverloo.py), nor its split over ranks
SILO_TIMED_FROM_T = 0.1
CHUTE_STATE = {"bed.settle_steps": 100000, "bed.steps": 100, "bed.np": 2}
CHUTE = {"settle_steps": 200, "steps": 1000}
LJ = {"steps": 500}
HOPPER = {"a": 10, "t_max": 0.3, "loop_timing": 1}
SETTLE = {"loop_timing": 1}
VIBRATE = {**fig7.regime(3000, 0.1), "e": fig7.BOX["e"], "t_run": 0.05, "loop_timing": 1}
EDMD_DENSE = {"engine": "edmd", "side": 30, "eta": 0.65, "t_run": 3, "frames_per_t": 1}
EDMD_DILUTE = {"engine": "edmd", "side": 30, "eta": 0.05, "t_run": 30, "samples_per_t": 20,
               "frames_per_t": 1}
CONFIGURATIONS = (   # (scene, label, inputs, ranks)
    ("settle", "LAMMPS gran/hooke, the paper's rule", SETTLE, RANKS),
    ("settle", "LAMMPS granular, the paper's rule", {**SETTLE, "lammps_pair": "granular"}, (1,)),
    ("settle", "LIGGGHTS hooke/stiffness, the paper's rule", {**SETTLE, "engine": "liggghts"},
     (1,)),
    ("hopper", "hopper, the paper's rule", HOPPER, (1,)),
    ("hopper", "hopper, frictionless", {**HOPPER, "e_t": 1}, (1,)),
    ("hopper", "hopper, Coulomb friction", {**HOPPER, **models.inputs("coulomb")}, (1,)),
    ("hopper", "hopper, Coulomb friction on gran/hooke/history",
     {**HOPPER, **models.inputs("coulomb"), "lammps_pair": "history"}, (1,)),
    ("hopper", "hopper, rolling resistance", {**HOPPER, **models.inputs("coulomb"),
                                              "mu_roll": 0.1, "dispersity": 0.15}, (1,)),
    ("vibrate", "vibrate, moving floor", {**VIBRATE, "floor": "moving", "H": 2}, (1,)),
    ("vibrate", "vibrate, stationary floor", {**VIBRATE, "floor": "stationary", "H": 1},
     (1,)),
    ("silo", "LAMMPS silo (tiled, rcb)", SILO, RANKS),
    ("silo", "LIGGGHTS silo (static split)", {**SILO, "engine": "liggghts"}, RANKS),
    ("chute", "LAMMPS chute (gran/hooke/history)", {**CHUTE, **CHUTE_STATE}, RANKS),
    ("bench_lj", "LAMMPS lj (calibration)", LJ, RANKS),
    # the event-driven engine, in events per second (issue 22's goal: 1e6
    # dense): 900 elastic disks of the gas deck, dense and dilute (one
    # trajectory frame per tau, the dilute gas sampled less often: the loop
    # times events, not the Python that writes frames and rows), and the
    # paper's settling run
    ("gas", "edmd dense fluid (eta 0.65)", EDMD_DENSE, (1,)),
    ("gas", "edmd dilute gas (eta 0.05)", EDMD_DILUTE, (1,)),
    ("settle", "edmd settling, the paper's rule", {"engine": "edmd"}, (1,)),
)
EDMD_GOAL_EVENTS_PER_SECOND = 1e6
# issue 25's goal for the runs that spread over ranks: at least this
# speed-up from 1 to 2 ranks for these scenes (the 900-disk settling run is
# benched on 2 ranks to show why the paper's scenes run on one)
TWO_RANK_GOAL = 1.8
TWO_RANK_GOAL_SCENES = ("silo", "chute")


# timed runs per configuration (REPEATS=...): one run's rate moves by up to
# 40% between runs on a shared machine, so a ratio near its goal is judged
# on the spread of several
REPEATS = 3


def plan(settings: dict) -> list[Plan]:
    """Every configuration on its ranks, `repeats` times (the repeats take
    turns: workflow/scheduling.py starts a second repeat only after every
    first one, so that a slow spell of the machine falls on several
    configurations rather than on one configuration's every repeat)."""
    return [Plan(scene, {**inputs, "np": n, **({"repeat": k} if k > 1 else {})},
                 ALL_PINNED | {"np"}, f"{label}/{n}/{k}")
            for k in range(1, int(settings["repeats"]) + 1)
            for scene, label, inputs, ranks in CONFIGURATIONS for n in ranks]


def facts(settings: dict) -> dict:
    return {"silo": SILO, "chute": CHUTE, "chute_state": CHUTE_STATE, "lj": LJ,
            "timed_from_t": {"silo": SILO_TIMED_FROM_T},
            "edmd_goal_events_per_second": EDMD_GOAL_EVENTS_PER_SECOND,
            "two_rank_goal": TWO_RANK_GOAL, "two_rank_goal_scenes": TWO_RANK_GOAL_SCENES}


FIGURE = Figure("bench", "bench", plan, script="scripts.bench", facts=facts,
                settings={"repeats": REPEATS}, limits={"repeats": 20},
                minimums={"repeats": 1},
                description="atom-steps per second of the scenes, LAMMPS's chute and lj")

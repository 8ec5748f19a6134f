"""Benchmark `bench`: the scenes per atom-step, on both engines and 1 and 2
ranks, against LAMMPS's own benchmarks as published and this machine: the
settling run (gran/hooke, pair granular with the same frictionless contact,
LIGGGHTS hooke/stiffness), the constant-head silo at the size of `make
beverloo`, LAMMPS's bench/in.chute from a flowing state made once by the
deck's own start (CHUTE_STATE; not remade), and bench/in.lj (the machine's
calibration). Every setting, NP too, leaves the benchmark alone."""
from workflow.figures import ALL_PINNED, Figure, Plan

RANKS = (1, 2)
SILO = {"N": 20000, "width": 80, "a": 10, "t_run": 0.05, "steps_per_contact": 10}
CHUTE_STATE = {"bed.settle_steps": 100000, "bed.steps": 100, "bed.np": 2}
CHUTE = {"settle_steps": 200, "steps": 1000}
LJ = {"steps": 500}
CONFIGURATIONS = (   # (scene, label, inputs)
    ("settle", "LAMMPS gran/hooke", {}),
    ("settle", "LAMMPS granular (frictionless hooke)", {"lammps_pair": "granular"}),
    ("settle", "LIGGGHTS hooke/stiffness", {"engine": "liggghts"}),
    ("silo", "LAMMPS silo (tiled, rcb)", SILO),
    ("silo", "LIGGGHTS silo (static split)", {**SILO, "engine": "liggghts"}),
    ("chute", "LAMMPS chute (gran/hooke/history)", {**CHUTE, **CHUTE_STATE}),
    ("bench_lj", "LAMMPS lj (calibration)", LJ),
)


def plan(settings: dict) -> list[Plan]:
    return [Plan(scene, {**inputs, "np": n}, ALL_PINNED | {"np"}, f"{label}/{n}")
            for scene, label, inputs in CONFIGURATIONS for n in RANKS]


def facts(settings: dict) -> dict:
    return {"silo": SILO, "chute": CHUTE, "chute_state": CHUTE_STATE, "lj": LJ}


FIGURE = Figure("bench", "bench", plan, script="scripts.bench", facts=facts,
                description="atom-steps per second of the scenes, LAMMPS's chute and lj")

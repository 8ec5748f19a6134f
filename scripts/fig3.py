"""Figure `fig3` (paper figs 1b and 3): the free surface during discharge.

    python -m scripts.fig3 FIGURES/fig3 LATTICE_RUN [FRICTION_BED_RUN [DISORDERED_RUN]]

Each RUN is a decks/hopper.in run (with friction, so that a pile remains).
For each: the free surface h(x) at a sequence of times, the dip's tip
angles fitted on both flanks, the residual pile's angle of repose, and the
boundary between the flowing and the resting disks while the bed drains.
LATTICE_RUN starts from the triangular packing of decks/settle.in;
FRICTION_BED_RUN from a bed settled with friction, which crystallizes less;
DISORDERED_RUN from a bed of polydisperse disks (diameters within 15% of D),
which cannot crystallize: it tells the lattice's 60 degrees from an angle
that belongs to the grains. Each bed's crystalline fraction at the opening
of the hole is reported with it.
"""
from __future__ import annotations


import matplotlib.pyplot as plt
import numpy as np

from analysis import hopper, settling, structure, surface
from scripts import figio
from workflow import schema
from workflow.figures import Figure, Plan

# an 8 D hole with friction, run until the flow stops
DRAIN = {"a": 8, "mu": 0.5, "mu_wall": 0.5, "t_max": 5, "t_quiet": 0.1}
DISPERSITY = 0.15           # the disordered bed's diameters: D (1 -+ 0.15)
# the experiments' angles of repose the paper compares with: glass beads
# (Jaeger, Liu and Nagel 1989, its ref. [3]: 15-20 degrees) and its own
# experiment at Lehigh (about 40 degrees)
EXPERIMENTS = {"reported (ref. [3])": (15.0, 20.0), "Lehigh experiment": (40.0, 40.0)}
# the paper's boundary between the flowing and the resting grains (fig 5)
PAPER_BOUNDARY_DEG = 60.0


def plan(settings: dict) -> list[Plan]:
    """Three beds drained alike: the lattice bed (monodisperse and settled
    without friction, pinned), one settled with the drain's friction, one of
    polydisperse disks (PD, drawn with the bed's seed) settled without."""
    mu = settings.get("mu", DRAIN["mu"])
    mu_wall = settings.get("mu_wall", DRAIN["mu_wall"])
    seed = settings.get("seed", schema.specs("settle")["seed"].default)
    lattice = frozenset({"bed.dispersity", "bed.mu", "bed.mu_wall"})
    disordered = {**DRAIN, "bed.dispersity": DISPERSITY, "bed.dispersity_seed": seed}
    return [
        Plan("hopper", DRAIN, lattice),
        Plan("hopper", {**DRAIN, "bed.mu": mu, "bed.mu_wall": mu_wall},
             frozenset({"bed.dispersity"})),
        Plan("hopper", disordered, frozenset({"bed.mu", "bed.mu_wall"})),
    ] + [Plan("hopper", {**disordered, "mu_roll": mr}, frozenset({"bed.mu", "bed.mu_wall"}))
         for mr in settings["mu_rolls"]]


FIGURE = Figure("fig3", "paper", plan, settings={"mu_rolls": (0.02, 0.05, 0.1, 0.2, 0.3)},
                description="free surface, tip and repose angles (8 D hole, MU); the "
                            "angle of repose against the rolling resistance MU_ROLLS")

N_PROFILES = 7
ACTIVE_SPEED = 0.2   # a disk flows when faster than this many sqrt(g D)
ACTIVE_AT = 0.3      # fraction of the disks out when the boundary is taken


def extract(run: hopper.HopperRun) -> dict:
    D, L = run.model["D"], run.scene["L"]
    N = run.traj.n_atoms
    height = 0.9 * L
    last = run.traj.n_frames - 1
    frames = np.unique(np.linspace(0, last, N_PROFILES).astype(int))
    profiles, tips = [], []
    for k in frames:
        play = run.traj.types[k] == 1
        x, h = surface.free_surface(run.traj.pos[k][play], D, L, height)
        dip = surface.find_dip(x, h, margin=2 * D)
        profiles.append({"t": float(run.t[k]), "out": int(run.out[k]), "x": x, "h": h})
        tips.append({"t": float(run.t[k]), "x": dip.x, "depth": dip.depth,
                     "left": dip.left, "right": dip.right})
    final = tips[-1]
    # nan when no pile is left to have an angle (both flanks unfittable)
    flanks = [a for a in (final["left"], final["right"]) if np.isfinite(a)]
    repose = float(np.mean(flanks)) if flanks else float("nan")
    k = int(np.argmax(run.out >= ACTIVE_AT * N))
    play = run.traj.types[k] == 1
    rows = np.arange(1, 25) * structure.ROW * D
    speed = ACTIVE_SPEED * np.sqrt(run.model["g"] * D)
    left, right, a_left, a_right = surface.active_boundary(
        run.traj.pos[k][play], run.traj.vel[k][play], D, L, 0.5 * L, speed, rows)
    crystalline = settling.bed_summary(run.traj.pos[0], run.traj.radius[0], D, L)[
        "crystalline_fraction"]
    return {"profiles": profiles, "tips": tips, "repose_angle_deg": repose,
            "crystalline_fraction": crystalline,
            "active": {"t": float(run.t[k]), "rows": rows, "left": left, "right": right,
                       "angle_left": a_left, "angle_right": a_right},
            "disks_left": int(N - run.out[-1]), "N": N}


def main(stem: str, rundirs: list[str]) -> None:
    loaded = [hopper.load(d) for d in dict.fromkeys(rundirs)]
    runs = [r for r in loaded if r.model.get("mu_roll", 0.0) == 0.0]
    rolling = sorted((r for r in loaded if r.model.get("mu_roll", 0.0) > 0.0),
                     key=lambda r: r.model["mu_roll"])
    names = ["lattice bed", "bed settled with friction",
             "polydisperse bed"][: len(runs)]
    results = [extract(r) for r in runs]
    repose = [dict(extract(r), mu_roll=r.model["mu_roll"], jammed=jammed(r)) for r in rolling]
    fig, axes = plt.subplots(len(runs) + bool(rolling), 2,
                             figsize=(13, 4.6 * (len(runs) + bool(rolling))),
                             layout="constrained", squeeze=False)
    if rolling:
        plot_repose(axes[-1], rolling, repose, results[names.index("polydisperse bed")]
                    if "polydisperse bed" in names[:len(results)] else None)
    for (ax_p, ax_a), run, res, name in zip(axes, runs, results, names):
        D, L = run.model["D"], run.scene["L"]
        cmap = plt.get_cmap("viridis")
        for i, (p, tip) in enumerate(zip(res["profiles"], res["tips"])):
            c = cmap(i / max(1, len(res["profiles"]) - 1))
            ax_p.plot(p["x"], p["h"], color=c,
                      label=f"t = {p['t']:.2f} ({p['out']} out): tip "
                            f"{tip['left']:.0f}/{tip['right']:.0f} deg")
        lo, hi = run.scene["hole_lo"], run.scene["hole_hi"]
        ax_p.plot([0, lo], [0, 0], "k", [hi, L], [0, 0], "k", lw=2)
        ax_p.set_xlim(0, L)
        ax_p.set_ylim(-0.02, 0.85 * L)
        ax_p.set_aspect("equal")
        ax_p.set_xlabel("x / L")
        ax_p.set_ylabel("free surface h / L")
        angle = (f"final angle of repose {res['repose_angle_deg']:.0f} deg"
                 if np.isfinite(res["repose_angle_deg"]) else "no pile left to have an angle")
        ax_p.set_title(f"{name} ({100 * res['crystalline_fraction']:.0f}% crystalline): "
                       f"surface profiles;\n{angle}, {res['disks_left']} disks left",
                       fontsize=9)
        ax_p.legend(fontsize=6, loc="upper right")
        k = int(np.argmax(run.t >= res["active"]["t"]))
        play = run.traj.types[k] == 1
        speed = np.hypot(*run.traj.vel[k][play].T) / np.sqrt(run.model["g"] * D)
        sc = ax_a.scatter(*run.traj.pos[k][play].T, c=speed, s=8, cmap="magma",
                          vmin=0, vmax=np.percentile(speed, 95))
        act = res["active"]
        ax_a.plot(act["left"], act["rows"], "c.-", act["right"], act["rows"], "c.-")
        ax_a.set_xlim(0, L)
        ax_a.set_ylim(-0.02, 0.85 * L)
        ax_a.set_aspect("equal")
        fig.colorbar(sc, ax=ax_a, label="speed / sqrt(g D)", shrink=0.8)
        ax_a.set_title(f"{name}, t = {act['t']:.2f}: flowing (> {ACTIVE_SPEED} "
                       f"sqrt(gD)) vs resting; boundary {act['angle_left']:.0f} / "
                       f"{act['angle_right']:.0f} deg", fontsize=9)
    fig.suptitle(f"Free surface during discharge through {runs[0].a:g} D, mu = "
                 f"{runs[0].model['mu']:g}; paper: lattice 60 deg, experiment ~40 deg",
                 fontsize=11)
    first = results[0]
    figio.save(fig, stem, {
        "times": [p["t"] for p in first["profiles"]],
        "profiles": [{"x": p["x"], "h": p["h"]} for p in first["profiles"]],
        "tip_angle_deg": [{"t": t["t"], "left": t["left"], "right": t["right"]}
                          for t in first["tips"]],
        "dip_depth": [t["depth"] for t in first["tips"]],
        "repose_angle_deg": first["repose_angle_deg"],
        "active_boundary_angle_deg": float(np.nanmean([first["active"]["angle_left"],
                                                       first["active"]["angle_right"]])),
        "runs": [{"name": n, "repose_angle_deg": r["repose_angle_deg"],
                  "active_boundary_angle_deg": [r["active"]["angle_left"],
                                                r["active"]["angle_right"]],
                  "tips": r["tips"], "disks_left": r["disks_left"],
                  "crystalline_fraction": r["crystalline_fraction"]}
                 for n, r in zip(names, results)],
        "engine": runs[0].record["engine"],
        "engine_version": runs[0].record["engine_version"],
        "parameters": runs[0].model, "a_over_D": runs[0].a,
        "active_speed_over_sqrt_gD": ACTIVE_SPEED,
        "rolling_resistance": [{"mu_roll": r["mu_roll"], "jammed": r["jammed"],
                                "repose_angle_deg": None if r["jammed"] else r["repose_angle_deg"],
                                "flanks_deg": [r["tips"][-1]["left"], r["tips"][-1]["right"]],
                                "disks_left": r["disks_left"]} for r in repose],
        "experiments_repose_deg": EXPERIMENTS,
        "paper_boundary_deg": PAPER_BOUNDARY_DEG, "dispersity": DISPERSITY,
    })


def jammed(run: hopper.HopperRun) -> bool:
    """The hole jammed behind an arch while most of the bed was still in it
    (the residual piles then have no angle of repose to read)."""
    return int(run.result["ended"]) == 2 and run.result["n_in"] > 0.5 * run.traj.n_atoms


def plot_repose(axes, rolling, repose, without) -> None:
    """The residual piles of the polydisperse bed against mu_roll: the
    angle of repose (both flanks) beside the experiments', and the last
    frame of the one whose angle is nearest 15-20 degrees."""
    ax, ax_bed = axes
    piles = [r for r in repose if not r["jammed"]]
    mus = [r["mu_roll"] for r in piles]
    for side, marker in (("left", "<"), ("right", ">")):
        ax.plot(mus, [r["tips"][-1][side] for r in piles], marker, color="C0", ms=7,
                label=f"{side} pile")
    ax.plot(mus, [r["repose_angle_deg"] for r in piles], "o-", color="k",
            label="angle of repose (mean of the flanks)")
    for r in repose:
        if r["jammed"]:
            ax.plot([r["mu_roll"]], [57], "x", color="C3", ms=9)
            ax.annotate(f"jammed: an arch after {r['N'] - r['disks_left']} out",
                        (r["mu_roll"], 57), textcoords="offset points", xytext=(-60, -14),
                        fontsize=7, color="C3")
    if without is not None:
        ax.axhline(without["repose_angle_deg"] if np.isfinite(without["repose_angle_deg"])
                   else 0.0, color="grey", ls=":",
                   label=f"without rolling resistance ({without['disks_left']} disks left)")
    for (name, (lo, hi)), c in zip(EXPERIMENTS.items(), ("C2", "C3")):
        ax.axhspan(lo - 0.5, hi + 0.5, color=c, alpha=0.2, label=f"{name}: "
                   + (f"{lo:g}-{hi:g}" if hi > lo else f"{lo:g}") + " deg")
    ax.set_xlabel("rolling resistance mu_roll (torque <= mu_roll R* Fn)")
    ax.set_ylabel("angle of the residual piles [deg]")
    ax.set_ylim(0, 60)
    ax.legend(fontsize=7, loc="upper left")
    ax.set_title("(angle of repose) the polydisperse bed, drained with mu = "
                 f"{rolling[0].model['mu']:g} and rolling resistance", fontsize=9)
    # the pile shown is the one nearest the reported range's middle
    reported = np.mean(EXPERIMENTS["reported (ref. [3])"])
    k = int(np.argmin([abs(r["repose_angle_deg"] - reported)
                       if np.isfinite(r["repose_angle_deg"]) and not r["jammed"]
                       else np.inf for r in repose]))
    run, res = rolling[k], repose[k]
    L = run.scene["L"]
    play = run.traj.types[-1] == 1
    ax_bed.scatter(*run.traj.pos[-1][play].T, s=6, color="C1")
    final = res["profiles"][-1]
    ax_bed.plot(final["x"], final["h"], "k", lw=1)
    ax_bed.set_xlim(0, L)
    ax_bed.set_ylim(-0.02, 0.5 * L)
    ax_bed.set_aspect("equal")
    ax_bed.set_title(f"mu_roll = {res['mu_roll']:g}: {res['disks_left']} disks left, "
                     f"flanks {res['tips'][-1]['left']:.0f} / "
                     f"{res['tips'][-1]['right']:.0f} deg", fontsize=9)


if __name__ == "__main__":
    figio.cli(main)

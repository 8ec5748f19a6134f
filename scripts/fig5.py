"""Figure `fig5` (paper fig 5): flow patterns of the discharge through a hole.

    make fig5      (roles `discharge/SEED`, one per settled bed: workflow/plans/fig5.py)

Disks are coloured by the horizontal band (3 lattice rows) they started in,
like dyed layers in an experiment, so the free-falling wedge above the hole,
the radial flow towards it and the slower regions at the sides show as the
bands bend. Two snapshots (about 15% and 45% of the disks out) of the first
bed, and the speed of every disk when 30% are out (analysis.drain's
ACTIVE_AT) with the edge of the flow faster than drain.ACTIVE_SPEED, where
the paper reads a boundary between active and passive regions at 60
degrees: read on every bed, its mean and 95% interval over them, and again
at other thresholds and runs of slow disks (drain.SPEED_FACTORS,
drain.SLOW_RUNS). Also writes FIGURES/fig5.gif, an animation of the first
bed's discharge.
"""
from __future__ import annotations

import os
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.collections import EllipseCollection
from matplotlib.colors import ListedColormap
from PIL import Image

from analysis import contact, drain, hopper, paper, results, structure
from scripts import figio

BAND_ROWS = 3
FRACTIONS_OUT = (0.15, 0.45)
BANDS = ListedColormap(["#1f4e9c", "#f2c12e"])


def disks(ax, pos, D, values, cmap, clim):
    coll = EllipseCollection(np.full(len(pos), D), np.full(len(pos), D),
                             np.zeros(len(pos)), offsets=pos, units="x",
                             offset_transform=ax.transData, cmap=cmap,
                             edgecolors="none")
    coll.set_array(values)
    coll.set_clim(*clim)
    ax.add_collection(coll)
    return coll


def frame_axes(ax, run, title):
    L, lo, hi = run.scene["L"], run.scene["hole_lo"], run.scene["hole_hi"]
    ax.plot([lo, 0, 0, L, L, hi], [0, 0, L, L, 0, 0], color="k", lw=1.5)
    ax.set_xlim(-0.02, L + 0.02)
    ax.set_ylim(-0.05, 0.85 * L)
    ax.set_aspect("equal")
    ax.set_title(title, fontsize=9)


def draw_boundary(ax, fig, run, active: dict, angles: dict, per_bed: list) -> None:
    """The first bed's speeds when the boundary is read, its boundary, and
    the angle over the beds in the title (per_bed: each bed's angle)."""
    D = run.model["D"]
    k = active["frame"] if active["frame"] is not None else run.traj.n_frames - 1
    play = run.traj.types[k] == 1
    speed = np.hypot(*run.traj.vel[k][play].T) / np.sqrt(run.model["g"] * D)
    coll = disks(ax, run.traj.pos[k][play], D, speed, "magma",
                 (0, np.percentile(speed, 98)))
    bar = fig.colorbar(coll, ax=ax, label="speed / sqrt(g D)", shrink=0.7)
    bar.ax.axhline(drain.ACTIVE_SPEED, color="c", lw=2)  # the flowing threshold
    ax.plot(active["left"], active["rows"], "c.-", active["right"], active["rows"], "c.-")
    # the paper's boundary, from the hole's rims outward up to the top row read
    top = active["rows"][-1]
    run_out = top / np.tan(np.radians(paper.BOUNDARY_DEG))
    lo_x, hi_x = run.scene["hole_lo"], run.scene["hole_hi"]
    ax.plot([lo_x, lo_x - run_out], [0, top], [hi_x, hi_x + run_out], [0, top],
            color="lime", ls="--", lw=1.2, zorder=3)
    lo, hi = angles["interval"]
    n, beds = angles["n"], len(per_bed)
    spread = (f"{angles['mean']:.0f} deg [{lo:.0f}, {hi:.0f}] over {n} of {beds} beds" if n > 1
              else f"{angles['mean']:.0f} deg ({n} of {beds} beds)" if n == 1
              else f"none read ({beds} beds)")
    frame_axes(ax, run, f"(c) t = {run.t[k]:.2f}, {run.out[k]} out: the edge of the flow "
                        f"faster than {drain.ACTIVE_SPEED} sqrt(gD) (cyan);\n"
                        f"{spread} (paper's boundary {paper.BOUNDARY_DEG:g}, green dashed)")


def main(stem: str, runs: dict, facts: dict) -> None:
    loaded = [hopper.load(d) for d in runs.values()]
    run = loaded[0]
    D, N = run.model["D"], run.traj.n_atoms
    band = np.floor(run.traj.pos[0, :, 1] / (structure.ROW * D * BAND_ROWS)) % 2
    # a bed that never has that many out shows its last frame (the title says how many are)
    last = run.traj.n_frames - 1
    frames = [k if (k := hopper.first_frame_out(run.out, N, f)) is not None else last
              for f in FRACTIONS_OUT]
    active = [drain.active_boundary_at(r) for r in loaded]
    per_bed = [drain.boundary_angle(a) for a in active]
    angles = results.mean_interval(per_bed)
    # the choice's sensitivity: the same reading at other thresholds and
    # at other runs of slow disks ending the flow
    def over_beds(**choice) -> dict:
        return results.mean_interval([drain.boundary_angle(drain.active_boundary_at(r, **choice))
                                      for r in loaded])
    by_speed = [{"active_speed_over_sqrt_gD": f * drain.ACTIVE_SPEED,
                 "angle_deg": over_beds(speed=f * drain.ACTIVE_SPEED)}
                for f in drain.SPEED_FACTORS]
    by_run = [{"slow_run": n, "angle_deg": over_beds(slow_run=n)} for n in drain.SLOW_RUNS]

    fig, axes = plt.subplots(1, 3, figsize=(14, 5.2), layout="constrained")
    for ax, k, letter in zip(axes[:2], frames, "ab"):
        play = run.traj.types[k] == 1
        disks(ax, run.traj.pos[k][play], D, band[play], BANDS, (0, 1))
        frame_axes(ax, run, f"({letter}) t = {run.t[k]:.2f}: {run.out[k]} of {N} "
                            f"out ({100 * run.out[k] / N:.0f}%), first bed")
    draw_boundary(axes[2], fig, run, active[0], angles, per_bed)
    fig.suptitle(f"Discharge through a {run.a:g} D hole, {contact.model_name(run.model)}, "
                 f"g = {run.model['g']:g}; "
                 f"{run.record['engine']}", fontsize=11)
    figio.save(fig, stem, {
        "a_over_D": run.a, "times": [run.t[k] for k in frames],
        "disks_out": [run.out[k] for k in frames], "N": N,
        "band_rows": BAND_ROWS, "engines": figio.engines([r.record for r in loaded]),
        "parameters": run.model,
        "boundary": {"fraction_out": drain.ACTIVE_AT, "active_speed_over_sqrt_gD":
                     drain.ACTIVE_SPEED, "slow_run": drain.SLOW_RUN, "paper_deg": paper.BOUNDARY_DEG,
                     "t": [a["t"] for a in active],
                     "flanks_deg": [[a["angle_left"], a["angle_right"]] for a in active],
                     "angle_deg_seeds": per_bed, "angle_deg": angles,
                     "wall_band_D": drain.WALL_BAND_D,
                     "wall_drift": [a["wall_drift"] for a in active],
                     "angle_deg_at_other_speeds": by_speed,
                     "angle_deg_at_other_slow_runs": by_run},
        "animation": f"{Path(stem).name}.gif",
    })
    plt.close(fig)
    animate(run, band, figio.path_of(stem, ".gif"))


def animate(run, band, path: Path, max_frames: int = 80, fps: int = 10, dpi: int = 70) -> None:
    """The discharge as a GIF of up to max_frames frames, to 95% out."""
    last = hopper.first_frame_out(run.out, run.traj.n_atoms, 0.95)
    last = run.traj.n_frames - 1 if last is None else last
    ks = np.unique(np.linspace(0, last, min(max_frames, last + 1)).astype(int))
    fig, ax = plt.subplots(figsize=(4.5, 4.2), layout="constrained", dpi=dpi)
    D = run.model["D"]
    play = run.traj.types[ks[0]] == 1
    coll = disks(ax, run.traj.pos[ks[0]][play], D, band[play], BANDS, (0, 1))
    frame_axes(ax, run, f"t = {run.t[ks[0]]:.2f}, {run.out[ks[0]]} out")
    # the frame is laid out once (the axes do not move between frames) and
    # each frame drawn once: only the disks and the title change
    fig.canvas.draw()
    fig.set_layout_engine("none")
    frames = []
    for k in ks:
        coll.remove()
        play = run.traj.types[k] == 1
        coll = disks(ax, run.traj.pos[k][play], D, band[play], BANDS, (0, 1))
        ax.set_title(f"t = {run.t[k]:.2f}, {run.out[k]} out", fontsize=9)
        fig.canvas.draw()
        frames.append(Image.fromarray(np.asarray(fig.canvas.buffer_rgba())).convert("RGB"))
    plt.close(fig)
    tmp = path.with_name(f".{path.name}.tmp{os.getpid()}.gif")
    frames[0].save(tmp, save_all=True, append_images=frames[1:], duration=1000 // fps, loop=0)
    os.replace(tmp, path)


if __name__ == "__main__":
    figio.cli(main, "fig5")

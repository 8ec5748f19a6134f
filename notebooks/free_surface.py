# ---
# jupyter:
#   jupytext:
#     formats: py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
# ---

# %% [markdown]
# # The free surface during discharge, and the angle of repose
#
# Hong & McLennan's fig 3 (glass beads): a dip appears on the free surface
# above the hole, sharpens into a tip that moves down keeping its angle, and
# when it reaches the bottom the beads below the surface stay, at an angle
# of repose: 60 degrees in their lattice simulation, about 40 in their own
# experiment, 15-20 in others.
#
# This notebook extracts h(x, t), the tip angles, the final angle and the
# boundary between flowing and resting disks from any hopper run, named by
# `HOPPER_RUN` (default: the lattice run of `make fig3`).

# %%
import os
from pathlib import Path

import matplotlib
import numpy as np

matplotlib.use(os.environ.get("MPLBACKEND", "Agg"))
import matplotlib.pyplot as plt

from workflow import figures
from analysis import drain, hopper, surface

REPO = Path.cwd() if (Path.cwd() / "analysis").is_dir() else Path.cwd().parent
# the runs of the default build (make docs passes its RUNS)
RUNS = Path(os.environ.get("RUNS") or REPO / "runs")
RUNS = RUNS if RUNS.is_absolute() else REPO / RUNS



rundir = Path(os.environ.get(
    "HOPPER_RUN", figures.role_run("fig3", "lattice").path(RUNS)))
run = hopper.load(rundir)
D, L = run.model["D"], run.scene["L"]
print(f"hole {run.a:g} D, mu = {run.model['mu']:g}, {len(run.exits)} of "
      f"{run.traj.n_atoms} disks out")

# %% [markdown]
# ## h(x) from the coarse-grained density
# The surface of a column is the highest point where the smoothed density
# still reaches half of close packing; a lone disk above the bed never does.

# %%
frames = np.unique(np.linspace(0, run.traj.n_frames - 1, 6).astype(int))
for k in frames:
    play = run.traj.types[k] == 1
    x, h = surface.free_surface(run.traj.pos[k][play], D, L, 0.9 * L)
    dip = surface.find_dip(x, h, margin=2 * D)
    plt.plot(x, h, label=f"t = {run.t[k]:.2f}")
    print(f"t = {run.t[k]:.2f}: dip at x = {dip.x:.3f}, {dip.depth / D:.1f} D deep, "
          f"flanks {dip.left:.0f} and {dip.right:.0f} deg")
plt.xlabel("x / L")
plt.ylabel("h / L")
plt.legend(fontsize=7);

# %% [markdown]
# ## Flowing and resting regions
# When analysis.drain.ACTIVE_AT of the disks are out, each row of disks
# is walked out from the hole: the flow ends at the last disk faster than
# drain.ACTIVE_SPEED sqrt(g D) before drain.SLOW_RUN slower ones in a row.
# Each side's angle is that of the line of the boundary's x against height.

# %%
active = drain.active_boundary_at(run)
if active["frame"] is None:
    raise SystemExit(f"{rundir}: never {drain.ACTIVE_AT:.0%} of the disks out (a jam): "
                     "no flowing region to read")
k = active["frame"]
play = run.traj.types[k] == 1
print(f"t = {active['t']:.2f}: boundary at {active['angle_left']:.0f} (left) and "
      f"{active['angle_right']:.0f} (right) deg; drift towards the hole by the walls "
      f"{active['wall_drift']:.3f} sqrt(g D)")
speed = np.hypot(*run.traj.vel[k][play].T)
plt.scatter(*run.traj.pos[k][play].T, c=speed, s=6, cmap="magma")
plt.plot(active["left"], active["rows"], "c.-", active["right"], active["rows"], "c.-")
plt.gca().set_aspect("equal");

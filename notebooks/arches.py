# ---
# jupyter:
#   jupytext:
#     formats: py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
# ---

# %% [markdown]
# # Arches over a small hole
#
# Hong & McLennan's fig 4: over a hole of 3 D an arch forms after a few
# disks have left, and the flow stops. Frictionless soft disks do not jam at
# 3 D; with Coulomb friction mu = 0.5 they do. This notebook reads a jammed
# run, named by `ARCH_RUN` (default: the run of `make fig4`), finds the arch
# in its contact network and looks at the contacts that hold it.

# %%
import os
from pathlib import Path

import matplotlib
import numpy as np

matplotlib.use(os.environ.get("MPLBACKEND", "Agg"))
import matplotlib.pyplot as plt

from workflow import figures
from analysis import arches, hopper

REPO = Path.cwd() if (Path.cwd() / "analysis").is_dir() else Path.cwd().parent
# the runs of the default build (make docs passes its RUNS)
RUNS = Path(os.environ.get("RUNS") or REPO / "runs")
RUNS = RUNS if RUNS.is_absolute() else REPO / RUNS



rundir = Path(os.environ.get(
    "ARCH_RUN", figures.role_run("fig4", "arch").path(RUNS)))
run = hopper.load(rundir)
D = run.model["D"]
lo, hi = run.scene["hole_lo"], run.scene["hole_hi"]
print(f"hole {run.a:g} D, mu = {run.model['mu']:g}: {len(run.exits)} disks out, "
      f"run ended {'jammed' if int(run.result['ended']) == 2 else 'flowing'} "
      f"at t = {run.t[-1]:.2f}")

# %% [markdown]
# ## The arch: the lowest chain of touching disks across the hole
# Supports are disks resting on the floor, or on the hole's corners, on
# either side; Dijkstra's search through the contact network, each disk
# costing its height, gives the lowest chain between them.

# %%
play = run.traj.types[-1] == 1
pos, radius = run.traj.pos[-1][play], run.traj.radius[-1][play]
arch = arches.find_arch(pos, radius, D, lo, hi)
assert arch is not None, "no arch over the hole"
print(f"{arch.size} disks, feet {arch.span_over_D:.2f} D apart, "
      f"top {arch.height_over_D:.2f} D above the floor")
chain = pos[arch.members]
bonds = np.hypot(*np.diff(chain, axis=0).T) / D
print("centre distances along the chain / D:", np.round(bonds, 4))
print("bond angles from the horizontal (deg):",
      np.round(np.degrees(np.arctan2(*np.diff(chain, axis=0).T[::-1])), 0))

# %% [markdown]
# ## Around the hole

# %%
near = np.abs(pos[:, 0] - 0.5 * (lo + hi)) < 6 * D
fig, ax = plt.subplots(figsize=(6, 4))
for p in pos[near & (pos[:, 1] < 7 * D)]:
    ax.add_patch(plt.Circle(p, D / 2, fc="0.8", ec="k", lw=0.3))
for p in chain:
    ax.add_patch(plt.Circle(p, D / 2, fc="tab:red", ec="k", lw=0.3))
ax.plot(*chain.T, "k-", lw=1)
ax.plot([lo - 6 * D, lo], [0, 0], "k", [hi, hi + 6 * D], [0, 0], "k", lw=2)
ax.set_xlim(lo - 5 * D, hi + 5 * D)
ax.set_ylim(-D, 7 * D)
ax.set_aspect("equal");

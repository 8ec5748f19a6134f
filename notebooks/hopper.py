# ---
# jupyter:
#   jupytext:
#     formats: py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
# ---

# %% [markdown]
# # Discharge through a hole: exit velocity, stages, and the state above the hole
#
# Hong & McLennan (1992), figs 5 and 6: once a hole opens in the floor of the
# settled bed, the disks leave with a velocity that fluctuates strongly but
# whose mean stays constant while the box empties (a fluid's would follow
# sqrt(2 g h)). The flow goes through stages: a free-falling wedge, a
# steady radial flow that carries about 70% of the disks, a final
# fluid-like stage.
#
# This notebook reads one hopper run, named by the environment variable
# `HOPPER_RUN` (default: the 10 D run `make fig6` makes). Open it with
# jupytext, or run it as a script.

# %%
import os
from pathlib import Path

import matplotlib
import numpy as np

matplotlib.use(os.environ.get("MPLBACKEND", "Agg"))
import matplotlib.pyplot as plt

from workflow import figures
from analysis import hopper, structure

REPO = Path.cwd() if (Path.cwd() / "analysis").is_dir() else Path.cwd().parent
# the runs of the default build (make docs passes its RUNS)
RUNS = Path(os.environ.get("RUNS") or REPO / "runs")
RUNS = RUNS if RUNS.is_absolute() else REPO / RUNS



rundir = Path(os.environ.get(
    "HOPPER_RUN", figures.default_run("fig5").path(RUNS)))

# %% [markdown]
# ## Loading checks conservation
# `hopper.load` refuses an unfinished run, extrapolates every logged exit
# back to the hole's plane, and checks in every frame that the disks in play
# plus the disks out make N, with each exit logged once.

# %%
run = hopper.load(rundir)
g, D = run.model["g"], run.model["D"]
print(f"{run.record['engine_version']}: hole {run.a:g} D, {len(run.exits)} of "
      f"{run.traj.n_atoms} disks out by t = {run.t[-1]:.2f}")

# %% [markdown]
# ## Exit velocity against time, and the stages

# %%
stages = hopper.find_stages(run.exits)
for s in hopper.stage_statistics(run.exits, stages):
    print(f"{s['stage']:7s} t {s['t_start']:.2f}-{s['t_end']:.2f}: {s['n']:4d} disks, "
          f"v = {s['v_mean']:.2f} +- {s['v_std']:.2f}")
plt.plot(run.exits.t, run.exits.speed, ".", ms=2)
plt.plot(run.exits.t, hopper.running_mean(run.exits.speed, 25), "k")
for t in (stages.t1, stages.t2):
    plt.axvline(t, color="grey", ls="--")
plt.xlabel("t / tau")
plt.ylabel("exit velocity");

# %% [markdown]
# ## Rate and cumulative count

# %%
edges = np.arange(0.0, run.exits.t[-1] + 0.05, 0.05)
fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(9, 3.5))
ax1.step(edges[:-1], hopper.discharge_rate(run.exits.t, edges), where="post")
ax1.set_xlabel("t / tau")
ax1.set_ylabel("disks out per tau")
ax2.plot(run.t, run.out)
ax2.set_xlabel("t / tau")
ax2.set_ylabel("disks out");

# %% [markdown]
# ## Does the exit velocity depend on the depth?
# Fill height h: the mean height of the free surface. Torricelli's fluid
# would give v = sqrt(2 g h), a slope sqrt(2 g) against sqrt(h).

# %%
summary = hopper.steady_summary(run)
print(f"steady stage: v = {summary['v_mean']:.2f} +- {summary['v_sem']:.2f}, "
      f"v / sqrt(g a) = {summary['v_over_sqrt_ga']:.2f}")
print(f"slope of v against sqrt(h): {summary['depth_slope']:.2f} +- "
      f"{summary['depth_slope_err']:.2f}; Torricelli: {summary['torricelli_slope']:.2f}")
h = np.interp(run.exits.t, run.t, run.fill_heights)
steady = (run.exits.t >= stages.t1) & (run.exits.t < stages.t2)
plt.plot(np.sqrt(h[steady]), run.exits.speed[steady], ".", ms=2)
x = np.linspace(0, np.sqrt(h.max()), 20)
plt.plot(x, np.sqrt(2 * g) * x, "k--", label="sqrt(2 g h)")
plt.xlabel("sqrt(h / L)")
plt.ylabel("exit velocity")
plt.legend();

# %% [markdown]
# ## Density, granular temperature and alpha above the hole
# The paper: the density near the bottom falls from ~95% to ~80% of close
# packing by the time a third of the disks are out; the temperature rises by
# orders of magnitude; alpha = m g D / T settles near 0.5.

# %%
state = run.above_hole()
nc = structure.close_packing_density(D)
frac = run.out / run.traj.n_atoms
dens = np.array([s["density"] for s in state]) / nc
temp = np.array([s["T"] for s in state])
third = int(np.argmax(frac >= 1 / 3))
print(f"density above the hole: {dens[0]:.2f} n_c at the start, "
      f"{dens[third]:.2f} n_c when a third is out")
flowing = (frac > 0.1) & (frac < 0.6)
print(f"alpha while flowing: median {np.nanmedian(g * D / temp[flowing]):.2f}")
assert np.all(run.out + (run.traj.types == 1).sum(axis=1) == run.traj.n_atoms)

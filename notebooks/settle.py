# ---
# jupyter:
#   jupytext:
#     formats: py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
# ---

# %% [markdown]
# # Settling: from a square lattice to a triangular packing
#
# Hong & McLennan (1992) start every run from 900 disks on a square lattice
# with Maxwellian velocities (kT = 1), which settle under gravity. Near the
# bottom the density comes within a few percent of close packing
# n_c = 2/(sqrt(3) D^2); about 27 layers are ordered; with elastic
# collisions the fall heats the disks and no solid forms.
#
# This notebook walks through those observables for one settled run and its
# elastic contrast. It reads the run directories named by the environment
# variables `SETTLED_RUN` and `ELASTIC_RUN` (default: the runs `make settle`
# makes). Open it with jupytext, or run it as a script.

# %%
import os
from pathlib import Path

import matplotlib

matplotlib.use(os.environ.get("MPLBACKEND", "Agg"))
import matplotlib.pyplot as plt

from workflow import figures
from analysis import contact, settling, structure, trajectory

REPO = Path.cwd() if (Path.cwd() / "analysis").is_dir() else Path.cwd().parent
# the runs of the default build (make docs passes its RUNS)
RUNS = Path(os.environ.get("RUNS") or REPO / "runs")
RUNS = RUNS if RUNS.is_absolute() else REPO / RUNS



settled_dir = Path(os.environ.get(
    "SETTLED_RUN", figures.role_run("settle", "settled").path(RUNS)))
elastic_dir = Path(os.environ.get(
    "ELASTIC_RUN", figures.role_run("settle", "elastic").path(RUNS)))

# %% [markdown]
# ## The run and its contact model
# `done.json` exists only for a finished run; `load_run` refuses others.

# %%
record, traj = trajectory.load_run(settled_dir)
model = contact.read_contact_model(settled_dir)
scene = trajectory.read_printed(settled_dir, "SETTLE PARAMETERS")
D, L = model["D"], scene["L"]
print(f"{record['engine_version']}, {traj.n_atoms} disks, {traj.n_frames} frames")
print(f"D = {D}, e = {model['e']}, g = {model['g']}, alpha = mgD/kT = {model['g'] * D:.2f}")
print(f"kn = {model['kn']:.3g}, contact time {model['tc_dd']:.3g}, dt = {model['dt']:.3g}")

# %% [markdown]
# ## Kinetic energy: the bed comes to rest
# The fall first converts potential energy into kinetic energy; inelastic
# collisions then drain it. The run stops once the kinetic energy per disk
# is below `ke_rest * m g D`.

# %%
energy = settling.read_columns(settled_dir / "energy.txt", 3)
result = trajectory.read_printed(settled_dir, "SETTLE RESULT")
t_rest = settling.settle_time(energy[:, 0], energy[:, 1], result["ke_limit"])
print(f"at rest (KE per disk < {result['ke_limit']:.3g}) from t = {t_rest:.3f}")
plt.semilogy(energy[:, 0], energy[:, 1])
plt.axhline(result["ke_limit"], color="grey", ls="--")
plt.xlabel("t / tau")
plt.ylabel("kinetic energy per disk / kT");

# %% [markdown]
# ## Packing and order of the settled bed
# psi6 = mean of exp(6 i theta) over a disk's neighbours; a disk is
# crystalline when at least 4 of its bonds join disks whose psi6 agree.

# %%
summary = settling.bed_summary(traj.pos[-1], traj.radius[-1], D, L)
lay = summary["layers"]
for key in ("bottom_density_over_nc", "ordered_layers", "filled_layers",
            "top_height_over_L", "crystalline_fraction"):
    print(f"{key:28s} {summary[key]:.3f}")
fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(9, 4), sharey=True)
ax1.step(lay.density, lay.y, where="mid")
ax1.axvline(1.0, color="grey")
ax1.set_xlabel("density / n_c")
ax1.set_ylabel("y / L")
ax2.plot(lay.crystalline, lay.y, marker=".")
ax2.set_xlabel("crystalline fraction per layer");

# %% [markdown]
# The coarse-grained density profile smooths over the lattice rows:

# %%
grid, n = structure.density_profile(traj.pos[-1][:, 1], D, L, summary["top_height_over_L"] * L)
plt.plot(n, grid)
plt.xlabel("n(y) / n_c")
plt.ylabel("y / L");

# %% [markdown]
# ## Contrast: elastic disks (e = 1)
# Same deck and seed, e = 1. Nothing drains the energy the fall releases.

# %%
_, gas = trajectory.load_run(elastic_dir)
gas_energy = settling.read_columns(elastic_dir / "energy.txt", 3)
gas_summary = settling.bed_summary(gas.pos[-1], gas.radius[-1], D, L)
print(f"elastic: KE per disk at the end {gas_energy[-1, 1]:.3g} "
      f"(inelastic: {energy[-1, 1]:.3g})")
print(f"ordered layers: elastic {gas_summary['ordered_layers']}, "
      f"inelastic {summary['ordered_layers']}")
print(f"top of the bed: elastic {gas_summary['top_height_over_L']:.3f} L, "
      f"inelastic {summary['top_height_over_L']:.3f} L")
assert gas_energy[:, 1].min() > result["ke_limit"], "the elastic gas came to rest"

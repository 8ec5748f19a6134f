# ---
# jupyter:
#   jupytext:
#     formats: py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
# ---

# %% [markdown]
# # A bed on a vibrated floor
#
# Hong & McLennan's fig 7: when the floor vibrates with A omega^2 > g the
# bed fluidizes and expands. This notebook reads one decks/vibrate.in run,
# named by `VIBRATE_RUN` (default: the high-frequency run of `make fig7`,
# on the paper's stationary floor), and follows its height, temperature
# and collision rate in time, then its profiles once it is steady.

# %%
import os
from pathlib import Path

import matplotlib
import numpy as np

matplotlib.use(os.environ.get("MPLBACKEND", "Agg"))
import matplotlib.pyplot as plt

from workflow import figures
from analysis import vibration

REPO = Path.cwd() if (Path.cwd() / "analysis").is_dir() else Path.cwd().parent
# the runs of the default build (make docs passes its RUNS)
RUNS = Path(os.environ.get("RUNS") or REPO / "runs")
RUNS = RUNS if RUNS.is_absolute() else REPO / RUNS



# the first of fig 7's seeds, on the paper's stationary floor, omega = 3000, A = 0.1 D
first_seed = figures.figure("fig7").settings["seeds"][0]
rundir = Path(os.environ.get("VIBRATE_RUN", figures.role_run(
    "fig7", f"stationary/3000/0.1/{first_seed}").path(RUNS)))
s, traj, model, scene = vibration.load(rundir)
D, L, H = model["D"], scene["L"], scene["H"]
print(f"{scene['floor']} floor: A = {scene['A_D']:g} D, omega = {scene['omega']:g}, "
      f"Gamma = {s['Gamma']:.3g}; {traj.n_atoms} disks, e = {model['e']:g}, "
      f"run of {scene['t_run']:g} tau")

# %% [markdown]
# ## The contact model for this floor
# The spring comes from the fastest impact the scene expects: the floor's
# top speed twice over plus a fall through the box. The floor's period must
# span many contacts, or the floor would move during one.

# %%
print(f"vmax = {model['vmax']:.3g}, kn = {model['kn']:.3g}, tc_dw = {model['tc_dw']:.3g}, "
      f"floor period = {scene['period']:.3g} = {scene['period'] / model['tc_dw']:.0f} contacts")

# %% [markdown]
# ## In time: bed height, centre of mass, temperature, collision rate
# Heights are measured from the floor. The temperature is kT = (m/2)<|v - u|^2>
# with u the mean velocity of each 2 D slab, so the bed riding the floor is
# not counted as heat. The collision rate is z / tc (contacts per disk over
# the contact time): it counts enduring contacts too, so it is an upper
# bound while the bed is at rest.

# %%
fig, axes = plt.subplots(1, 3, figsize=(14, 3.8), layout="constrained")
axes[0].plot(s["t"], s["bed_height"], label="bed height")
axes[0].plot(s["t"], s["com_height"], label="centre of mass")
axes[0].set_ylabel("height above the floor [L]")
axes[0].legend()
axes[1].semilogy(s["t"], np.maximum(s["temperature"], 1e-6))
axes[1].set_ylabel("kT")
axes[2].plot(s["record_t"], s["collision_rate"])
axes[2].set_ylabel("collisions per disk per tau (z / tc)")
for ax in axes:
    ax.set_xlabel("t [tau]")
plt.show()
print(f"expansion {100 * s['expansion']:.1f}% (bed height), "
      f"{100 * s['com_expansion']:.1f}% (centre of mass); "
      f"kT {s['T_initial']:.3g} -> {s['T_final']:.3g}; "
      f"collision rate {s['collision_rate_mean']:.0f} per tau, "
      f"omega tau_c = {s['omega_tau_c']:.3g}")

# %% [markdown]
# ## Profiles over the second half of the run
# A fluidized bed is densest some way above the floor, where the floor's
# kicks have cooled by collisions, and hottest at the floor.

# %%
late = np.flatnonzero(s["t"] >= 0.5 * scene["t_run"])
prof = vibration.profiles(traj, s["floor_y"], late, D, L, H)
first = vibration.profiles(traj, s["floor_y"], np.array([0]), D, L, H)
fig, (ax_n, ax_T) = plt.subplots(1, 2, figsize=(9, 4), layout="constrained", sharey=True)
ax_n.plot(first["density"], first["y"], color="0.5", label="t = 0")
ax_n.plot(prof["density"], prof["y"], label="late")
ax_n.set_xlabel("n / n_c")
ax_n.set_ylabel("height above the floor [L]")
ax_n.legend()
ax_T.plot(prof["temperature"], prof["y"])
ax_T.set_xlabel("kT")
plt.show()
hot = np.nanargmax(prof["temperature"])
dense = np.argmax(prof["density"])
print(f"hottest slab at {prof['y'][hot]:.3f} L (kT {prof['temperature'][hot]:.3g}); "
      f"densest at {prof['y'][dense]:.3f} L (n/n_c {prof['density'][dense]:.2f})")
# the profiles hold every disk: density integrates to N
n_total = np.sum(prof["density"] * np.diff(vibration.height_bins(H, D))) * L * (
    2 / (np.sqrt(3) * D**2))
print(f"disks in the averaged profile: {n_total:.1f} of {traj.n_atoms}")

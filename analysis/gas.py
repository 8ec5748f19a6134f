"""The granular gas (decks/gas.in): its table, window means, and the
theory it is checked against.

Units are the run's (m = kT = 1 at the start): lengths [L] (D the disk
diameter, A the box area), times [T], temperatures T = E_kin / N, the
kinetic energy per disk (2D: one kT per disk) [M L^2/T^2], pressures
P [M/T^2] (2D: force per length), Z = P A / (N T) [-].

References
  Luding, Phys. Rev. E 63, 042201 (2001): the pair correlation at contact
      of 2D hard disks, Henderson's (Mol. Phys. 30, 971 (1975))
      (1 - 7 eta/16) / (1 - eta)^2 with a fourth-order term, and the
      equation of state of the fluid Z = 1 + 2 eta g(eta).
  Haff, J. Fluid Mech. 134, 401 (1983): the homogeneous cooling state,
      T(t) = T0 / (1 + t/t0)^2.
  Barker & Henderson, J. Chem. Phys. 47, 4714 (1967): the hard-disk
      diameter that stands in for a soft repulsion to first order.
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from .trajectory import DataError

COLUMNS = ("t", "T", "T_avg", "P", "Z", "contacts", "collisions")


# ---- the table ---------------------------------------------------------------------
def read_gas(path: str | Path) -> dict[str, np.ndarray]:
    """gas.txt as arrays by column name (COLUMNS; t [T], T and T_avg
    [M L^2/T^2], P [M/T^2], Z [-], contacts [pairs], collisions
    [cumulative count]). Rows without an interval behind them are dropped:
    LAMMPS's fix print also prints at the start of each run, which gives a
    row at t = 0 (its means 0) and repeats the row at t_equil."""
    path = Path(path)
    if not path.is_file():
        raise DataError(f"{path}: missing file")
    try:
        data = np.loadtxt(path, comments="#", ndmin=2)
    except ValueError as err:
        raise DataError(f"{path}: unreadable table (truncated?): {err}") from err
    if data.size == 0 or data.shape[1] != len(COLUMNS):
        raise DataError(f"{path}: expected {len(COLUMNS)} columns {COLUMNS}")
    keep = data[:, 2] > 0.0                      # T_avg: an interval was averaged
    keep[1:] &= np.diff(data[:, 0]) > 0.0        # a repeated time
    data = data[keep]
    return {name: data[:, k] for k, name in enumerate(COLUMNS)}


def block_mean(x, blocks: int = 10) -> tuple[float, float]:
    """(mean, standard error) of a correlated series: the standard error
    of the means of `blocks` consecutive blocks (rows left over at the
    start are dropped). Blocks must be longer than the correlation time of
    x for the error to hold; same unit as x."""
    x = np.asarray(x, dtype=float)
    per = len(x) // blocks
    if blocks < 2 or per < 1:
        raise ValueError(f"{len(x)} values cannot make {blocks} blocks")
    means = x[len(x) - per * blocks:].reshape(blocks, per).mean(axis=1)
    return float(means.mean()), float(means.std(ddof=1) / math.sqrt(blocks))


def window_Z(table: dict, t_from: float, t_to: float = math.inf,
             blocks: int = 10) -> tuple[float, float]:
    """(mean Z, block standard error) over the rows with t_from < t <= t_to
    (each row is the mean over its own sample interval, so the window
    starts with the row after t_from)."""
    sel = (table["t"] > t_from + 1e-12) & (table["t"] <= t_to + 1e-12)
    return block_mean(table["Z"][sel], blocks)


# ---- hard disks -------------------------------------------------------------------
def luding_g(eta: float) -> float:
    """Pair correlation at contact of 2D hard disks at area fraction eta
    [-] (Luding 2001: Henderson's with a fourth-order correction)."""
    return (1 - 7 * eta / 16) / (1 - eta) ** 2 - eta ** 3 / (128 * (1 - eta) ** 4)


def luding_Z(eta: float) -> float:
    """Z = P A / (N kT) of 2D hard disks, Luding 2001, fluid branch
    (within 0.2% of event-driven runs up to eta = 0.65:
    tests/test_edmd_eos.py)."""
    return 1 + 2 * eta * luding_g(eta)


def enskog_rate(eta: float, D: float, T: float, m: float = 1.0) -> float:
    """Collisions per disk per unit time [1/T] of 2D hard disks of
    diameter D [L] and mass m [M] at temperature T [M L^2/T^2] (Enskog):
    2 D n g(eta) sqrt(pi T / m), n = 4 eta / (pi D^2)."""
    n = 4 * eta / (math.pi * D * D)
    return 2 * D * n * luding_g(eta) * math.sqrt(math.pi * T / m)


def haff_t0(eta: float, D: float, T0: float, e: float, e_t: float = 1.0,
            m: float = 1.0) -> float:
    """Haff's time t0 [T] of the 2D homogeneous cooling state from T0
    (Enskog rate): per collision the normal motion loses (1 - e^2) T and
    the tangential (1 - e_t^2) T / 2 on average over a Maxwellian, so
    dT/dt = -omega (T) [(1 - e^2) + (1 - e_t^2)/2] T / 2 and
    t0 = 4 / (((1 - e^2) + (1 - e_t^2) / 2) omega(T0))."""
    return 4 / (((1 - e * e) + (1 - e_t * e_t) / 2) * enskog_rate(eta, D, T0, m))


def haff_T(t, T0: float, t0: float):
    """Haff's law T0 / (1 + t / t0)^2 [M L^2/T^2] at times t [T] after
    the cooling started."""
    return T0 / (1 + np.asarray(t, dtype=float) / t0) ** 2


def fit_haff_t0(t, T, T0: float) -> float:
    """t0 [T] of Haff's law fitted to T(t) (t [T] since the cooling
    started): the least-squares slope through the origin of
    sqrt(T0 / T) - 1 = t / t0."""
    t = np.asarray(t, dtype=float)
    y = np.sqrt(T0 / np.asarray(T, dtype=float)) - 1
    return float(t @ t / (t @ y))


# ---- soft disks -------------------------------------------------------------------
def barker_henderson_D(D: float, kn: float, T: float) -> float:
    """The hard-disk diameter [L] of disks of diameter D [L] that repel
    with the linear spring kn [M/T^2] (V = kn (D - r)^2 / 2 for r < D) at
    temperature T: D - int_0^D exp(-V/T) dr = D - sqrt(pi T / (2 kn)) (the
    spring's range is far below D)."""
    return D - math.sqrt(math.pi * T / (2 * kn))


def soft_Z(eta: float, D: float, kn: float, T: float) -> float:
    """Z of elastic spring disks (decks/gas.in at e = 1), estimated as the
    hard-disk Z at the Barker-Henderson area fraction
    eta (D_BH / D)^2 (first order in the softness; Z is still counted with
    the nominal N, A)."""
    return luding_Z(eta * (barker_henderson_D(D, kn, T) / D) ** 2)


# ---- one run -----------------------------------------------------------------------
def run_summary(rundir: str | Path, blocks: int = 10) -> dict:
    """An elastic gas run's equation-of-state numbers: eta, Z over the
    measurement window (t_equil, t_run] with its block standard error, the
    hard-disk Z of Luding at eta and, for soft disks, the Barker-Henderson
    estimate (soft_Z) at the run's kn and T; the largest disk-disk overlap
    over D and the contact model's overlap_tol (None for hard disks)."""
    from . import contact, settling, trajectory
    rundir = Path(rundir)
    scene = trajectory.read_printed(rundir, "GAS PARAMETERS")
    model = contact.read_contact_model(rundir)
    table = read_gas(rundir / "gas.txt")
    Z, Z_err = window_Z(table, scene["t_equil"], scene["t_run"], blocks)
    sel = table["t"] > scene["t_equil"] + 1e-12
    T = float(table["T"][sel].mean())
    overlap = settling.read_columns(rundir / "overlap.txt", 3)
    hard = bool(model.get("hard"))
    return {"eta": scene["eta"], "N": int(scene["N"]), "Z": Z, "Z_err": Z_err, "T": T,
            "Z_luding": luding_Z(scene["eta"]),
            "Z_barker_henderson": None if hard else soft_Z(scene["eta"], model["D"],
                                                           model["kn"], T),
            "overlap_tol": None if hard else model["overlap_tol"],
            "peak_overlap_over_D": float(np.nanmax(overlap[:, 1]) / model["D"]),
            "hard": hard}

"""Observables of a settling run (decks/settle.in).

The deck writes energy.txt (t, kinetic energy per disk, centre-of-mass
height) and overlap.txt (t, largest disk-disk and disk-wall overlap) beside
its trajectory. Times are in tau = L sqrt(m/kT), energies in kT.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from . import structure
from .trajectory import DataError

WALL_MARGIN = 2.0  # disks within this many D of a side wall are left out of
                   # the bottom density: the box is not a whole number of D
                   # wide, so the lattice meets the walls with gaps


def read_columns(path: str | Path, n_columns: int) -> np.ndarray:
    """(rows, n_columns) of a whitespace table with a # header line."""
    path = Path(path)
    if not path.is_file():
        raise DataError(f"{path}: missing file")
    try:
        data = np.loadtxt(path, comments="#", ndmin=2)
    except ValueError as err:  # a ragged last line: the writer was cut off
        raise DataError(f"{path}: unreadable table (truncated?): {err}") from err
    if data.size == 0:
        raise DataError(f"{path}: empty file")
    if data.shape[1] != n_columns:
        raise DataError(f"{path}: {data.shape[1]} columns, expected "
                              f"{n_columns} (truncated?)")
    return data


def read_named_columns(path: str | Path, names: tuple[str, ...]) -> dict[str, np.ndarray]:
    """The columns `names` of a whitespace table whose first line, a
    '# name name ...' header, names its columns; a clear error when the
    file is missing, truncated, or has no column of one of the names."""
    path = Path(path)
    if not path.is_file():
        raise DataError(f"{path}: missing file")
    with open(path) as f:
        header = f.readline().lstrip("#").split()
    missing = [n for n in names if n not in header]
    if missing:
        raise DataError(f"{path}: no column {', '.join(missing)} in its header line")
    data = read_columns(path, len(header))
    return {n: data[:, header.index(n)] for n in names}


def settle_time(t: np.ndarray, ke: np.ndarray, threshold: float,
                t_min: float = 0.0) -> float:
    """First time after t_min at which the kinetic energy per disk is below
    threshold (nan if never)."""
    below = np.flatnonzero((t >= t_min) & (ke < threshold))
    return float(t[below[0]]) if below.size else float("nan")


def bottom_density(pos: np.ndarray, D: float, width: float,
                   n_layers: int = 5) -> float:
    """Number density / n_c of the bottom n_layers, away from the side walls."""
    h = structure.ROW * D
    x0, x1 = WALL_MARGIN * D, width - WALL_MARGIN * D
    inside = (pos[:, 0] > x0) & (pos[:, 0] < x1) & (pos[:, 1] < n_layers * h)
    return float(inside.sum() / ((x1 - x0) * n_layers * h)
                 / structure.close_packing_density(D))


def bed_summary(pos: np.ndarray, radius: np.ndarray, D: float, L: float) -> dict:
    """The paper's observables of one configuration in an L-wide box."""
    psi6 = structure.hexatic_order(pos, D)
    lay = structure.layers(pos, D, L, psi6)
    top = structure.top_height(pos, radius, D)
    return {
        "psi6": psi6,
        "layers": lay,
        "bottom_density_over_nc": bottom_density(pos, D, L),
        "bottom_density_full_width_over_nc": float(lay.density[:5].mean()),
        "ordered_layers": structure.ordered_layers(lay),
        "ordered_from_floor": structure.ordered_from_floor(lay),
        "filled_layers": int(np.sum(lay.count > 0)),
        "top_height_over_L": top / L,
        "mean_order": float(np.abs(psi6).mean()),
        "crystalline_fraction": float(np.mean(structure.crystalline(pos, D, psi6))),
    }



def load(rundir: str | Path) -> dict:
    """A settling run (decks/settle.in): its record, trajectory, contact
    model, scene parameters, result line, energy and overlap tables, and
    the paper's observables of its last frame (`final`, bed_summary)."""
    from . import contact, trajectory
    rundir = Path(rundir)
    record, traj = trajectory.load_run(rundir)
    model = contact.read_contact_model(rundir)
    scene = trajectory.read_printed(rundir, "SETTLE PARAMETERS")
    result = trajectory.read_printed(rundir, "SETTLE RESULT")
    energy = read_columns(rundir / "energy.txt", 3)
    overlap = read_columns(rundir / "overlap.txt", 3)
    D, L = model["D"], scene["L"]
    final = bed_summary(traj.pos[-1], traj.radius[-1], D, L)
    return dict(record=record, traj=traj, model=model, scene=scene,
                result=result, energy=energy, overlap=overlap, final=final,
                D=D, L=L)


def smooth_density(case: dict) -> tuple[np.ndarray, np.ndarray]:
    """(y / L, n / n_c) of load's last frame: structure.density_profile with
    a kernel one D wide, which the rows (sqrt(3)/2 D apart) do not alias as
    bands one row tall do where a grain's rows tilt."""
    pos = case["traj"].pos[-1]
    grid, n = structure.density_profile(pos[:, 1], case["D"], case["L"],
                                        float(pos[:, 1].max() + case["D"]))
    return grid / case["L"], n


def statistics(case: dict) -> dict:
    """The numbers a settled bed is judged by (load's `final`), its peak
    overlaps [D], its layers, its smooth density profile and its energy
    series."""
    f, D, L = case["final"], case["D"], case["L"]
    y_smooth, n_smooth = smooth_density(case)
    return {k: f[k] for k in ("bottom_density_over_nc",
                              "bottom_density_full_width_over_nc",
                              "ordered_layers", "ordered_from_floor", "filled_layers",
                              "top_height_over_L", "mean_order",
                              "crystalline_fraction")} | {
        "peak_overlap_disk_disk_over_D": case["overlap"][:, 1].max() / D,
        "peak_overlap_disk_wall_over_D": case["overlap"][:, 2].max() / D,
        "layer_y_over_L": f["layers"].y / L,
        "layer_density_over_nc": f["layers"].density,
        "layer_order": f["layers"].order,
        "layer_crystalline_fraction": f["layers"].crystalline,
        "density_profile_y_over_L": y_smooth, "density_profile_over_nc": n_smooth,
        "energy_t": case["energy"][:, 0],
        "energy_ke_per_disk": case["energy"][:, 1],
    }

"""Observables of a vibrated bed (decks/vibrate.in).

The deck writes vibrate.txt every frame beside its trajectory: t, the
floor's height y_w and velocity, kinetic energy per disk, centre-of-mass
height and contacts per disk. Lengths in L, times in tau, energies in kT
(m = 1), temperatures as kT = (m/2) <|v - u|^2> per disk (two degrees of
freedom, u the local mean velocity).
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from . import surface
from .settling import read_columns, read_named_columns
from .structure import close_packing_density

RECORD_COLUMNS = ("t", "floor_y", "floor_vy", "ke", "com", "contacts", "n_below")
# a bed whose free surface comes within this many D of its lid has its
# expansion bounded by the box as much as by its own dynamics
LID_REACH_D = 2.0


def read_record(path: str | Path) -> dict[str, np.ndarray]:
    """vibrate.txt as columns named RECORD_COLUMNS; a clear error when the
    file is missing, empty or truncated."""
    data = read_columns(path, len(RECORD_COLUMNS))
    return {name: data[:, i] for i, name in enumerate(RECORD_COLUMNS)}


def bed_height(pos: np.ndarray, D: float, width: float, floor_y: float,
               height: float) -> float:
    """Mean free-surface height above the floor [L]: the height the bed
    occupies (analysis.surface's half-close-packing surface, averaged over
    the columns away from the side walls that hold one). nan when most
    columns hold no cell at half close packing: a bed blown into a gas has
    no free surface, and counting its empty columns as height 0 would
    report a bed that grew tenfold as one that shrank."""
    x, h = surface.free_surface(pos - [0.0, floor_y], D, width, height)
    inner = h[(x > 2 * D) & (x < width - 2 * D)]
    dense = inner > 0.0
    if dense.mean() < 0.5:
        return float("nan")
    return float(inner[dense].mean())


def lid_gap(heights: np.ndarray, floor_y: np.ndarray, H: float, D: float) -> float:
    """How close a bed's free surface comes to its lid at height H [L], in
    D: the least of H - (bed_height + floor_y) over the frames with a
    surface (heights above the floor at floor_y [L], nan in a frame
    without one); nan when no frame has one."""
    top = np.asarray(heights, dtype=float) + np.asarray(floor_y, dtype=float)
    top = top[np.isfinite(top)]
    return float((H - top.max()) / D) if top.size else float("nan")


def reaches_lid(gap_D: float) -> bool:
    """Whether a bed comes within LID_REACH_D diameters of its lid (gap_D:
    lid_gap); a bed without a surface (nan) does not."""
    return bool(gap_D < LID_REACH_D)


def expansion(t: np.ndarray, heights: np.ndarray, t_from: float) -> float:
    """Mean of h(t)/h(0) - 1 over t >= t_from: the bed's volume expansion;
    nan unless the bed has a free surface (bed_height) at t = 0 and in every
    frame of the window: a bed thrown up as a slug has one only at some
    phases, and a mean over those alone would be a mean over the phases
    where it is packed."""
    late = heights[t >= t_from]
    if np.isnan(heights[0]) or np.isnan(late).any():
        return float("nan")
    return float(late.mean() / heights[0] - 1.0)


def over_a_period(t: np.ndarray, values: np.ndarray, t0: float, omega: float) -> float:
    """The mean of a time series over the floor period 2 pi / omega centred
    on t0 [T]: a vibrated bed's temperature swings several-fold with the
    floor's phase at omega = 22, so its value at one instant is the
    phase's, not the bed's. Frames are taken as samples; where the period
    holds fewer than two of them, the series interpolated at t0. nan when
    t0 lies beyond the series."""
    t, values = np.asarray(t, dtype=float), np.asarray(values, dtype=float)
    if not t[0] <= t0 <= t[-1]:
        return float("nan")
    half = np.pi / omega
    near = np.abs(t - t0) <= half
    if near.sum() < 2:
        return float(np.interp(t0, t, values))
    return float(values[near].mean())


def at_collision_count(t: np.ndarray, temperature: np.ndarray, omega: float, count: float,
                       n_disks: int, rate: float) -> tuple[float, float]:
    """(t_count [T], kT there [M L^2/T^2]): when a bed of n_disks, each
    colliding `rate` times per unit time [1/T], has had `count` collisions
    (each of two disks: N rate / 2 of them per T), and its temperature over
    the floor period centred there (over_a_period). The paper quotes its
    vibrated beds' final temperatures after a count of collisions. nan, nan
    without collisions; kT nan when the run ends before the count."""
    if not rate > 0:
        return float("nan"), float("nan")
    t_count = count / (0.5 * n_disks * rate)
    return t_count, over_a_period(t, temperature, t_count, omega)


def count_reached(t: np.ndarray, cumulative: np.ndarray, count: float) -> float:
    """The time [T] a run's cumulative count (recorded at times t) first
    reaches `count`, interpolated linearly within the frame where it does
    (the first frame's own time where that frame already holds it); nan
    when no frame reaches it."""
    t = np.asarray(t, dtype=float)
    c = np.asarray(cumulative, dtype=float)
    hit = np.flatnonzero(c >= count)
    if not hit.size:
        return float("nan")
    k = int(hit[0])
    if k == 0:
        return float(t[0])
    return float(t[k - 1] + (count - c[k - 1]) / (c[k] - c[k - 1]) * (t[k] - t[k - 1]))


def hard_collision_counts(rundir: str | Path, count: float, n_disks: int,
                          window: float) -> dict:
    """When an event-driven (edmd) run's own count of disk-disk collisions,
    summed from t = 0 (events.txt, its columns named by its header line),
    reaches the paper's `count` [T]: every collision (`t_count_all`), and
    those the TC model left inelastic (`t_count_inelastic`: a collision
    within t_c of a disk's last one is made elastic, the rattling of a
    dense bed that would otherwise collapse), nan when the run ends first;
    and the count dated, as the soft beds' is, by a late rate, here that of
    the inelastic collisions alone over the run's last `window` [T] among
    n_disks (`t_count_inelastic_late_rate`: count / (N rate / 2))."""
    col = read_named_columns(Path(rundir) / "events.txt",
                             ("t", "collisions_disk_disk", "tc_elastic_disk_disk"))
    t, every, elastic = col["t"], col["collisions_disk_disk"], col["tc_elastic_disk_disk"]
    inelastic = every - elastic
    late = float(np.interp(t[-1] - window, t, inelastic))
    rate = 2.0 * (inelastic[-1] - late) / (n_disks * window) if window > 0 else float("nan")
    return {"t_count_all": count_reached(t, every, count),
            "t_count_inelastic": count_reached(t, inelastic, count),
            "t_count_inelastic_late_rate": count / (0.5 * n_disks * rate) if rate > 0
            else float("nan")}


def height_bins(height: float, D: float, bin_D: float = 2.0) -> np.ndarray:
    """Edges of horizontal slabs bin_D diameters thick from 0 up to (at
    least) height [L]."""
    thick = bin_D * D
    return thick * np.arange(int(np.ceil(height / thick - 1e-9)) + 1)


def granular_temperature(y: np.ndarray, vel: np.ndarray, edges: np.ndarray,
                         m: float = 1.0) -> tuple[np.ndarray, np.ndarray]:
    """Per slab of heights y (above the floor, [L]) between edges: the
    number of disks and kT = (m/2) <|v - u|^2>, u the slab's mean velocity
    (vel: (n, components) [L/T]), so that the bed's motion with the floor
    is not counted as heat. Disks outside the edges are left out; slabs
    with fewer than two disks get nan."""
    slab = np.digitize(y, edges) - 1
    n_slabs = len(edges) - 1
    inside = (slab >= 0) & (slab < n_slabs)
    slab, vel = slab[inside], np.asarray(vel, dtype=float).reshape(len(y), -1)[inside]
    count = np.bincount(slab, minlength=n_slabs)
    with np.errstate(invalid="ignore", divide="ignore"):
        # two passes (the slab means, then the spread about them), as a
        # variance is best summed: no cancellation of a fast slab's mean
        mean = np.stack([np.bincount(slab, vel[:, k], n_slabs) for k in range(vel.shape[1])],
                        axis=1) / count[:, None]
        spread = np.bincount(slab, np.sum((vel - mean[slab]) ** 2, axis=1), n_slabs)
        temp = np.where(count >= 2, 0.5 * m * spread / count, np.nan)
    return count, temp


def bed_temperature(y: np.ndarray, vel: np.ndarray, edges: np.ndarray,
                    m: float = 1.0) -> float:
    """The bed's kT: the slab temperatures weighted by their disks."""
    count, temp = granular_temperature(y, vel, edges, m)
    ok = count >= 2
    return float(np.sum(count[ok] * temp[ok]) / max(np.sum(count[ok]), 1))


def profiles(traj, floor_y: np.ndarray, frames: np.ndarray, D: float,
             width: float, height: float, m: float = 1.0,
             bin_D: float = 2.0) -> dict:
    """Time-averaged profiles above the floor over the given frames:
    number density n / n_c and kT per slab of bin_D diameters. Returns
    {"y": slab centres [L], "density", "temperature"}."""
    edges = height_bins(height, D, bin_D)
    counts, temps = [], []
    for f in frames:
        c, T = granular_temperature(traj.pos[f, :, 1] - floor_y[f], traj.vel[f], edges, m)
        counts.append(c)
        temps.append(np.where(c >= 2, c * np.nan_to_num(T), 0.0))
    counts, temps = np.array(counts), np.array(temps)
    total = counts.sum(axis=0)
    density = total / len(frames) / (width * np.diff(edges)) / close_packing_density(D)
    with np.errstate(invalid="ignore", divide="ignore"):
        temperature = np.where(total > 0, temps.sum(axis=0) / total, np.nan)
    return {"y": 0.5 * (edges[1:] + edges[:-1]), "density": density,
            "temperature": temperature}


def contacts_begun(pair_frames: list[np.ndarray]) -> np.ndarray:
    """Contacts that begin between each frame and the next: the pairs of a
    frame that the frame before did not have. pair_frames: (P_k, 2) disk ids
    of the pairs in contact in frame k (either order). Frames must be closer
    than the shortest contact, or a contact could begin and end unseen."""
    out = np.zeros(max(len(pair_frames) - 1, 0), dtype=int)
    before = None
    for k, pairs in enumerate(pair_frames):
        pairs = np.sort(np.asarray(pairs, dtype=np.int64).reshape(-1, 2), axis=1)
        now = set(map(tuple, pairs.tolist()))
        if before is not None:
            out[k - 1] = len(now - before)
        before = now
    return out


def collision_events_rate(pair_frames: list[np.ndarray], frame_dt: float,
                          n_disks: int) -> float:
    """Disk-disk collisions per disk per unit time [1/T], counted as the
    paper counts collisions, as events: contacts that begin, each involving
    two disks, over the frames' span (frame_dt [T] apart)."""
    begun = contacts_begun(pair_frames)
    span = frame_dt * len(begun)
    return float(2.0 * begun.sum() / (n_disks * span)) if span > 0 else float("nan")


def read_contact_pairs(rundir: str | Path) -> tuple[list[np.ndarray], float, int, int]:
    """(pair frames, time between frames [T], disks, step of the first
    frame) of a vibrate.in run with a contacts window (contacts.dump, the
    VIBRATE CONTACTS line)."""
    from . import trajectory
    rundir = Path(rundir)
    info = trajectory.read_printed(rundir, "VIBRATE CONTACTS")
    dump = trajectory.read_text_dump(rundir / "contacts.dump", "contact dump",
                                     allow_empty=True)
    cols = list(dump.columns)
    if len(cols) < 2:
        raise trajectory.DataError(f"{rundir / 'contacts.dump'}: expected two id columns")
    ids = np.stack([dump[cols[0]], dump[cols[1]]], axis=1)
    # the rows come frame by frame: cut them where the frame index steps
    cuts = np.searchsorted(dump.frame, np.arange(1, dump.n_frames))
    frames = np.split(ids, cuts) if dump.n_frames else []
    first = int(dump.steps[0]) if dump.n_frames else 0
    return frames, info["every"] * info["dt"], int(info["n_disks"]), first


def in_bed(y: np.ndarray, floor_y: float, D: float) -> np.ndarray:
    """Which disks, at heights y [L], are the bed's: those whose centre lies
    less than R = D/2 below the floor at floor_y [L] (a floor with a hole
    loses the others through it)."""
    return np.asarray(y) > floor_y - 0.5 * D


def fallen_ids(traj, floor_y: np.ndarray, D: float, before_step: int) -> np.ndarray:
    """Ids of the disks that have left the bed through the floor's hole by
    `before_step`: in the last trajectory frame at or before it, those
    whose centre lies R = D/2 or more below the floor (floor_y: its height
    in each frame [L]), the complement of the bed `summary` takes. Empty
    for a floor without a hole."""
    k = max(int(np.searchsorted(traj.steps, before_step, side="right")) - 1, 0)
    return traj.frame_ids[k][~in_bed(traj.pos[k][:, 1], floor_y[k], D)]


def bed_pairs(pair_frames: list[np.ndarray], out: np.ndarray) -> list[np.ndarray]:
    """Each frame's pairs between disks of the bed: those with neither disk
    among the ids `out` (fallen through the floor's hole: fallen_ids)."""
    out = np.asarray(out, dtype=np.int64)
    kept = []
    for pairs in pair_frames:
        pairs = np.asarray(pairs, dtype=np.int64).reshape(-1, 2)
        kept.append(pairs[~np.isin(pairs, out).any(axis=1)])
    return kept


def window_collision_rate(rundir: str | Path, traj=None, floor_y=None,
                          D: float | None = None) -> tuple[float, int]:
    """(disk-disk collisions per disk of the bed per unit time [1/T], the
    bed's disks) over a vibrate.in run's last contacts_window, counted as
    the paper counts them, as events. Soft disks: the contacts that begin
    (contacts.dump) between disks of the bed, over the bed's disks, given
    the run's trajectory, the floor's height in each frame and D [L]: the
    disks that fell through a floor's hole by the window's start
    (fallen_ids) lie on the catch floor below, and their contacts there and
    their number would otherwise be counted as the bed's. Without them,
    every disk. Hard disks (edmd): the collisions the engine counted over
    the window among the disks in play at its start, over their number (its
    VIBRATE COLLISIONS line; a disk fallen through the hole has left play)."""
    from . import trajectory
    if trajectory.read_printed(rundir, "CONTACT MODEL").get("hard"):
        c = trajectory.read_printed(rundir, "VIBRATE COLLISIONS")
        return float(2.0 * c["disk_disk"] / (c["n_disks"] * c["window"])), int(c["n_disks"])
    frames, frame_dt, n, first = read_contact_pairs(rundir)
    if traj is not None:
        out = fallen_ids(traj, floor_y, D, first)
        frames, n = bed_pairs(frames, out), n - len(out)
    return collision_events_rate(frames, frame_dt, n), n


def collision_rate(contacts: np.ndarray, model: dict) -> np.ndarray:
    """Disk-disk collisions per disk per unit time [1/T] from vibrate.txt's
    contacts column. Soft disks: the column is the mean number of contacts
    a disk of the bed has (the disks above the floor: decks/vibrate.in),
    and a binary collision keeps a disk in contact for tc_dd, so the
    fraction of time in contact, z, equals rate * tc (enduring
    contacts count as collisions too, so in a bed at rest this is an upper
    bound, not a rate). Hard disks (edmd, `hard 1` in its CONTACT MODEL
    line) touch for no time: edmd counts the collisions themselves and its
    column is this rate already."""
    if model.get("hard"):
        return np.asarray(contacts, dtype=float)
    return np.asarray(contacts) / model["tc_dd"]


def summary(traj, record: dict, model: dict, scene: dict, t_from: float,
            m: float = 1.0) -> dict:
    """A vibrate.in run: time series of bed height, centre-of-mass height
    (both above the floor), temperature and collision rate, and their
    means over t >= t_from (the expansions relative to t = 0); the kinetic
    energy per disk at its largest and on average over t >= t_from."""
    D, L, H = model["D"], scene["L"], scene["H"]
    t = (traj.steps - traj.steps[0]) * model["dt"]
    y_w = np.interp(t, record["t"], record["floor_y"])
    bed = [in_bed(p[:, 1], yw, D) for p, yw in zip(traj.pos, y_w)]
    h = np.array([bed_height(p[k], D, L, yw, H) for p, k, yw in zip(traj.pos, bed, y_w)])
    com = np.array([p[k, 1].mean() for p, k in zip(traj.pos, bed)]) - y_w
    edges = height_bins(H, D)
    temp = np.array([bed_temperature(p[k, 1] - yw, v[k], edges, m)
                     for p, v, k, yw in zip(traj.pos, traj.vel, bed, y_w)])
    rate = collision_rate(record["contacts"], model)
    late = t >= t_from
    late_rec = record["t"] >= t_from
    rate_late = float(rate[late_rec].mean())
    return {"t": t, "floor_y": y_w, "bed_height": h, "com_height": com,
            "temperature": temp, "record_t": record["t"], "collision_rate": rate,
            "expansion": expansion(t, h, t_from),
            "com_expansion": float(com[late].mean() / com[0] - 1.0),
            "T_initial": float(temp[0]), "T_final": float(temp[late].mean()),
            "collision_rate_mean": rate_late,
            # kinetic energy per disk [M L^2/T^2], every record
            "ke_max": float(record["ke"].max()),
            "ke_late": float(record["ke"][late_rec].mean()),
            # no contact in any late frame: no measured rate, tau_c unbounded
            "omega_tau_c": float(scene["omega"] / rate_late) if rate_late > 0 else float("inf"),
            "Gamma": scene["Gamma"],
            # disks that fell through the floor's hole, at the end
            "disks_out": int(record["n_below"][-1]), "disks_in_bed": int(bed[-1].sum())}


def load(rundir: str | Path, t_from_fraction: float = 0.5, m: float = 1.0):
    """(summary, trajectory, model, scene) of a vibrate.in run directory;
    the means are taken over the last 1 - t_from_fraction of the run."""
    from . import trajectory
    rundir = Path(rundir)
    _, traj = trajectory.load_run(rundir)
    model = trajectory.read_printed(rundir, "CONTACT MODEL")
    scene = trajectory.read_printed(rundir, "VIBRATE PARAMETERS")
    scene["floor"] = trajectory.read_printed_text(rundir, "VIBRATE FLOOR")
    record = read_record(rundir / "vibrate.txt")
    s = summary(traj, record, model, scene, t_from_fraction * scene["t_run"], m)
    return s, traj, model, scene


def onset_bracket(gamma, fluid) -> dict:
    """The onset of fluidization along one path of Gamma = A omega^2 / g [-]:
    `first_fluid`, the smallest Gamma from which every bed on the grid is
    fluid, and `last_at_rest`, the grid point below it (nan where the grid
    does not bracket the onset: no bed fluid at its top, or fluid from its
    first point). Beds at one Gamma count together: the onset is above a
    Gamma where any bed is at rest."""
    g = np.asarray(gamma, dtype=float)
    f = np.asarray(fluid, dtype=bool)
    # by Gamma, and at one Gamma the fluid beds before those at rest, so that
    # the last bed at rest is the last of its Gamma (an unstable sort left
    # the order of such ties to its implementation)
    order = np.lexsort((~f, g))
    g, f = g[order], f[order]
    out = {"last_at_rest": float("nan"), "first_fluid": float("nan")}
    if g.size == 0 or not f[-1]:
        return out
    # the last bed at rest: every point above it is fluid
    rest = np.flatnonzero(~f)
    k = rest[-1] + 1 if rest.size else 0
    out["first_fluid"] = float(g[k])
    if k > 0:
        out["last_at_rest"] = float(g[k - 1])
    return out

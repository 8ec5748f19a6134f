"""Measure single collisions written by decks/collision.in.

The deck runs K copies of one collision side by side; copy i (0-based here)
is the moving disk with index i and, for kind "pair", its partner with
index K + i. Velocities before and after are the first and last frames
(there is no gravity), so e is exact to the dump's digits.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .trajectory import Trajectory, DataError


@dataclass(frozen=True)
class Collision:
    """One measured collision.

    e: restitution, -v_n(after)/v_n(before) along the normal at the peak
    overlap (a soft contact's normal turns by ~ v_t tc / D while it lasts;
    the impulse is centred on the peak, so that normal is the hard-disk one);
    tangential_ratio: v_t(after)/v_t(before) (nan for head-on);
    contact_time [T] from the interpolated zero crossings of the overlap;
    peak_overlap [L]; speed: normal approach speed [L/T]; energy_lost: the
    kinetic energy of the relative motion lost, per unit effective mass,
    (|v_rel before|^2 - |v_rel after|^2) / 2 [L^2/T^2].
    """

    e: float
    tangential_ratio: float
    contact_time: float
    peak_overlap: float
    speed: float
    energy_lost: float = float("nan")


def rule_energy_lost(vn: float, vt: float, e: float, e_t: float) -> float:
    """The energy per unit effective mass [L^2/T^2] a collision loses under
    the rule v_n' = -e v_n, v_t' = e_t v_t (the paper's: e_t = e) at normal
    and tangential approach speeds vn, vt."""
    return 0.5 * ((1 - e * e) * vn * vn + (1 - e_t * e_t) * vt * vt)


def _crossings(t: np.ndarray, overlap: np.ndarray) -> tuple[float, float]:
    """Times where the overlap turns positive and back, interpolated."""
    inside = np.flatnonzero(overlap > 0)
    if inside.size == 0:
        raise DataError("the disks never touched")
    first, last = inside[0], inside[-1]
    if first == 0 or last == len(t) - 1:
        raise DataError("the contact is not inside the trajectory")
    if np.any(overlap[first:last + 1] <= 0):
        raise DataError("more than one contact in one collision")

    def zero(k0, k1):
        return t[k0] - overlap[k0] * (t[k1] - t[k0]) / (overlap[k1] - overlap[k0])

    return zero(first - 1, first), zero(last, last + 1)


def measure(traj: Trajectory, kind: str, copies: int, dt: float) -> list[Collision]:
    """Every copy's collision, from a trajectory dumped every step.

    kind: "pair" or "wall" (floor at y = 0); dt: the time step [T].
    """
    expected = copies * (2 if kind == "pair" else 1)
    if traj.n_atoms != expected:
        raise DataError(f"{traj.path}: {traj.n_atoms} disks, expected "
                              f"{expected} for {copies} {kind} collisions")
    t = (traj.steps - traj.steps[0]) * dt
    out = []
    for i in range(copies):
        pos, vel, r = traj.pos[:, i], traj.vel[:, i], traj.radius[:, i]
        if kind == "pair":
            j = copies + i
            sep = traj.pos[:, j] - pos
            dist = np.hypot(sep[:, 0], sep[:, 1])
            overlap = r + traj.radius[:, j] - dist
            rel_before = vel[0] - traj.vel[0, j]
            rel_after = vel[-1] - traj.vel[-1, j]
        elif kind == "wall":
            overlap = r - pos[:, 1]
            sep = np.tile([0.0, -1.0], (len(t), 1))
            rel_before, rel_after = vel[0], vel[-1]
        else:
            raise ValueError(f"kind must be pair or wall, not {kind!r}")
        t_on, t_off = _crossings(t, overlap)
        peak = int(np.argmax(overlap))
        normal = sep[peak] / np.linalg.norm(sep[peak])
        tangent = np.array([-normal[1], normal[0]])
        vn0, vn1 = rel_before @ normal, rel_after @ normal
        vt0, vt1 = rel_before @ tangent, rel_after @ tangent
        out.append(Collision(
            e=float(-vn1 / vn0),
            tangential_ratio=float(vt1 / vt0) if abs(vt0) > 1e-12 * abs(vn0)
            else float("nan"),
            contact_time=float(t_off - t_on),
            peak_overlap=float(overlap.max()),
            speed=float(vn0),
            energy_lost=float(0.5 * (rel_before @ rel_before - rel_after @ rel_after))))
    return out


def run_summary(rundir) -> dict:
    """One decks/collision.in run of K copies: the engine, kind, speed,
    steps per contact and dt/tc, the restitution asked and its mean and
    range over the contact phases, contact time and peak overlap against
    the spring-dashpot theory (analysis.contact), the largest overlap [D]."""
    from . import contact, trajectory
    record, traj = trajectory.load_run(rundir)
    model = contact.read_contact_model(rundir)
    var = record["inputs"]
    kind, copies = var["kind"], int(var["copies"])
    hits = measure(traj, kind, copies, model["dt"])
    m_eff = model["m"] / 2 if kind == "pair" else model["m"]
    v = float(var["v"])
    angle = float(var.get("impact_angle") or 0.0)
    e = np.array([h.e for h in hits])
    t = np.array([h.tangential_ratio for h in hits])
    vt = v * np.tan(np.radians(angle))
    lost = np.mean([h.energy_lost for h in hits])
    tc_theory = contact.contact_time(model["kn"], m_eff, model["e"])
    return {
        "engine": record["engine"], "engine_version": record["engine_version"],
        "kind": kind, "v": v, "steps_per_contact": float(var["steps_per_contact"]),
        "impact_angle": angle, "e_t_target": model.get("e_t", 1.0),
        "e_t_mean": float(np.mean(t)) if angle else float("nan"),
        "e_t_worst": float(np.max(np.abs(t / model.get("e_t", 1.0) - 1))) if angle
        else float("nan"),
        "energy_lost_over_rule": float(lost / rule_energy_lost(v, vt, model["e"],
                                                               model.get("e_t", 1.0))),
        "dt_over_tc": model["dt"] / tc_theory, "e_target": model["e"],
        "e_mean": e.mean(), "e_min": e.min(), "e_max": e.max(),
        "contact_time_over_theory": np.mean([h.contact_time for h in hits]) / tc_theory,
        "peak_overlap_over_theory": np.mean([h.peak_overlap for h in hits])
        / contact.peak_overlap(v, model["kn"], m_eff, model["e"]),
        "peak_overlap_over_D": max(h.peak_overlap for h in hits) / model["D"],
        "max_dt_over_tc": model["max_dt_over_tc"],
    }

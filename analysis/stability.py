"""Where the soft disks are stable and accurate (figure `stability_map`):
each run's measurement, and the classes over the map.

A map point is a short settling run with the guards off; its measurement
is its spring and what the guards judged (the deck's CONTACT SPRING line,
printed before the guards, so a refused run has it too), the largest
overlaps, the energy it dissipated between the facts' t_energy and t_max,
its cost, or its failure. A collision run at each dt/tc gives the
restitution error of one collision. A point outside the guards is run again
with the guards on: its done.json says whether they refused it (`refused`).
Classes: analysis.sweep.classify. Units: reduced (L = m = kT = 1).
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from . import collision, contact, cost, settling, sweep, trajectory


def records(d: Path, g: float):
    """(t, E, overlap_dd max, overlap_dw max) of a run, finished or not;
    E = kinetic + potential energy per disk (m = 1)."""
    t = energy = None
    dd = dw = None
    try:
        en = settling.read_columns(d / "energy.txt", 3)
        t, energy = en[:, 0], en[:, 1] + g * en[:, 2]
    except trajectory.DataError:
        pass
    try:
        ov = settling.read_columns(d / "overlap.txt", 3)
        dd, dw = float(np.nanmax(ov[:, 1])), float(np.nanmax(ov[:, 2]))
    except trajectory.DataError:
        pass
    return t, energy, dd, dw


def dissipated(t, energy, t_from: float, t_to: float) -> float:
    """Energy per disk lost between t_from and t_to (nan if the record does
    not reach t_to)."""
    if t is None or len(t) < 2 or t[-1] < t_to - 1e-9 or not np.all(np.isfinite(energy)):
        return float("nan")
    return float(np.interp(t_from, t, energy) - np.interp(t_to, t, energy))


def measure_point(d: Path, facts: dict) -> dict:
    """One map run: its spring, class inputs, cost, or its failure."""
    params = trajectory.read_json(d / "params.json")["values"]
    record = trajectory.read_json(d / "done.json")
    sp = trajectory.read_printed(d, "CONTACT SPRING")
    model = contact.read_contact_model(d)
    D, tol = model["D"], sp["overlap_tol"]
    t, energy, dd, dw = records(d, model["g"])
    p = {"kn": sp["kn"], "kn_scale": sp["kn_scale"],
         "steps_per_contact": float(params["steps_per_contact"]),
         "dt_over_tc": sp["dt_over_tc"], "seed": int(params["seed"]),
         "dt": model["dt"], "overlap_tol": tol,
         "overlap_over_tol": sp["impact_over_tol"],
         "load_overlap_over_tol": sp["load_over_tol"],
         "measured_overlap_over_tol": (max(x for x in (dd, dw) if x is not None) / (tol * D)
                                       if dd is not None else None),
         "overlap_dd_over_D": dd / D if dd is not None else None,
         "overlap_dw_over_D": dw / D if dw is not None else None,
         "inside_guards": bool(sp["dt_over_tc"] <= sp["max_dt_over_tc"] + 1e-12
                               and sp["impact_over_tol"] <= 1.000001
                               and sp["load_over_tol"] <= 1.000001),
         "failure": (record.get("failed") or "").strip().splitlines()[-1][:200]
         if record.get("failed") else None,
         "dissipated": dissipated(t, energy, facts["t_energy"], facts["t_max"]),
         "t": t, "energy": energy}
    p.update(cost.loop_cost(d, model["dt"]) if not record.get("failed")
             else {"cost_s_per_tau": None, "steps_per_tau": 1.0 / model["dt"]})
    return p


def restitution_errors(rundir: Path) -> tuple[float, float, float]:
    """(|phase-mean e / e - 1|, worst phase, largest e) of a collision run;
    inf when it failed (the disks blew apart)."""
    record = trajectory.read_json(rundir / "done.json")
    if record.get("failed"):
        return float("inf"), float("inf"), float("inf")
    record, traj = trajectory.load_run(rundir)
    model = contact.read_contact_model(rundir)
    try:
        hits = collision.measure(traj, "pair", int(record["inputs"]["copies"]), model["dt"])
    except trajectory.DataError:
        return float("inf"), float("inf"), float("inf")
    e = np.array([h.e for h in hits])
    err = e / model["e"] - 1
    return float(abs(err.mean())), float(np.abs(err).max()), float(e.max())


COLLAPSE = "inelastic collapse at t = "


def collapse_time(failure: str) -> float:
    """When a hard-disk run collapsed [T], from its recorded failure (edmd's
    "ERROR: inelastic collapse at t = T: ..."); nan for any other ending."""
    if COLLAPSE not in failure:
        return float("nan")
    return float(failure.split(COLLAPSE, 1)[1].split()[0].rstrip(":,"))


def recorded_collapse(d: Path) -> dict:
    """A hard-disk run recorded with its failure (record_failure): the
    failure's text (empty for a run that finished), whether it was an
    inelastic collapse and when [T] (nan otherwise), and its last line."""
    failed = trajectory.read_json(Path(d) / "done.json").get("failed") or ""
    t = collapse_time(failed)
    return {"failed": failed, "collapsed": bool(np.isfinite(t)), "t": t,
            "message": failed.strip().splitlines()[-1:]}


def collapse_point(d: Path, values: dict) -> dict:
    """A hard-disk gas run of the collapse map: its (e, eta, t_c), how it
    ended (finished, inelastic collapse at t, or its event budget spent)
    and the collisions per disk it made (its last GAS row, or its events)."""
    ended = recorded_collapse(d)
    failed, t_end = ended["failed"], ended["t"]
    outcome = "collapse" if ended["collapsed"] else "budget" if "event limit" in failed else \
        "failed" if failed else "finished"
    events = (settling.read_named_columns(d / "events.txt", ("collisions_disk_disk",))
              if (d / "events.txt").exists() else None)
    n = int(trajectory.read_printed(d, "GAS PARAMETERS")["N"])
    collisions = events["collisions_disk_disk"] if events is not None else []
    per_disk = float(2 * collisions[-1] / n) if len(collisions) else float("nan")
    return {"kind": "collapse", "e": float(values["e"]), "eta": float(values["eta"]),
            "t_c": float(values["t_c"]), "outcome": outcome, "t_collapse": t_end,
            "collisions_per_disk": per_disk, "message": ended["message"]}


def measure(rundir: Path, facts: dict) -> dict:
    """A run of the map by what it is: a collision's restitution errors, a
    guarded run's verdict (refused before its first step, and the guard's
    message), or a map point's measurement."""
    d = Path(rundir)
    params = trajectory.read_json(d / "params.json")
    values = params["values"]
    if params["scene"] == "gas":
        return collapse_point(d, values)
    if params["scene"] == "collision":
        return {"kind": "collision", "steps_per_contact": float(values["steps_per_contact"]),
                "restitution": restitution_errors(d)}
    if values["allow_unstable_dt"] == "0":
        refused = trajectory.read_json(d / "done.json").get("refused")
        return {"kind": "guarded", "kn_scale": float(values["kn_scale"]),
                "steps_per_contact": float(values["steps_per_contact"]),
                "refused": refused is not None, "guard_message": refused}
    point = measure_point(d, facts)
    point["kind"] = "map"
    point["model"] = contact.read_contact_model(d)
    point["spring"] = trajectory.read_printed(d, "CONTACT SPRING")
    point["scene"] = trajectory.read_printed(d, "SETTLE PARAMETERS")
    point["run_record"] = trajectory.read_json(d / "done.json")
    return point


def reference_noise(points: list[dict], reference: tuple[float, float]
                    ) -> tuple[list, float, float, float]:
    """(the reference setting's points, their mean dissipated energy, its
    relative sigma over them, the bound below which a point's relative
    error is noise). points: measure()'s dicts; reference: (kn_scale,
    steps_per_contact). One run against the mean of n scatters by
    sigma sqrt(1 + 1/n); an error within sweep.NOISE_BOUND times that is
    noise."""
    ref_scale, ref_spc = reference
    refs = [p for p in points if math.isclose(p["kn_scale"], ref_scale)
            and p["steps_per_contact"] == ref_spc]
    if not refs:
        raise ValueError(f"no point at the reference kn_scale {ref_scale:g}, "
                         f"steps_per_contact {ref_spc:g}")
    values = np.array([p["dissipated"] for p in refs], dtype=float)
    mean = float(np.mean(values))
    sigma = float(np.std(values, ddof=1) / mean) if len(refs) > 1 else float("nan")
    return refs, mean, sigma, sweep.NOISE_BOUND * sigma * math.sqrt(1.0 + 1.0 / len(refs))

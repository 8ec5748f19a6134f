"""Soft disks against hard ones on the same scenes (figure hard_vs_soft).

The paper's numbers of each run (analysis.fidelity.run_numbers: the
settled bed's layers, bottom density and top; fig 6's steady exit
velocities; fig 7's expansions, collision rates and temperatures) gathered
per engine over its seeds, and each soft engine's difference from the
event-driven hard disks (edmd) with its 95% Welch interval; fig 4's
jamming counts per engine with Wilson intervals and Newcombe's interval of
the difference. Values keep their runs' units (L, tau, kT, D).
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from . import clogging, fidelity, hopper, paper, results, stability, trajectory

Z95 = 1.96


def numbers_over_seeds(rundirs: list[Path]) -> dict[str, list[float]]:
    """{number: [its value in each run]} (fidelity.run_numbers), in the
    order of the runs."""
    out: dict[str, list[float]] = {}
    for d in rundirs:
        _, found = fidelity.run_numbers(Path(d))
        for key, (value, _) in found.items():
            out.setdefault(key, []).append(float(value))
    return out


# numbers that are draws of an input, not outcomes of the model: a vibrated
# bed's starting temperature is its engine's own draw of N Maxwellian
# velocities from kT_start_seed (one seed for every bed seed), so the two
# engines differ by their random streams (about 1/sqrt(N) in kT), with no
# spread over the bed seeds for a Welch interval to see
INPUT_DRAWS = ("T_initial_",)


def compare(soft: dict[str, list[float]], hard: dict[str, list[float]]) -> dict:
    """Per number both engines have (but INPUT_DRAWS): each side's
    mean_interval and the soft - hard difference
    (results.unpaired_difference: relative to the hard value, resolved when
    its 95% interval excludes 0)."""
    out = {}
    for key in sorted(set(soft) & set(hard)):
        if key.startswith(INPUT_DRAWS):
            continue
        out[key] = {"soft": results.mean_interval(soft[key]),
                    "hard": results.mean_interval(hard[key]),
                    "soft_minus_hard": results.unpaired_difference(hard[key], soft[key])}
    return out


def hard_collision_counts(hard: dict[str, list[float]]) -> dict:
    """Per vibrated regime of the hard disks' numbers (numbers_over_seeds
    of edmd runs): when the paper's count of collisions is reached, dated
    four ways, each a results.mean_interval over the runs [T]: by the late
    window's rate (`t_rate_dated`, as the soft beds are), by the run's own
    count from t = 0 of every collision (`t_all`) and of those the TC model
    left inelastic (`t_inelastic`), and by the late window's rate of those
    inelastic ones (`t_inelastic_late_rate`); the bed's kT at the rate-dated and at
    the inelastic count; beside them the paper's final kT and the time its
    count takes at its own collision rate, N 1/tau / 2 collisions per T
    (`t_paper_rate`: its run's length, if its 1/tau is the run's mean)."""
    out = {}
    regimes = [(omega, A) for omega, ref in paper.VIBRATED.items() for A in ref["A_over_D"]]
    for omega, A in regimes:
        key = fidelity.regime_key({"omega": omega, "A_D": A})
        if f"t_count_inelastic_{key}" not in hard:
            continue
        count = paper.VIBRATED_COLLISIONS[key]
        rate = paper.NUMBERS[f"rate_{key}"].value
        out[key] = {"omega": omega, "A_over_D": A, "count": count,
                    "t_rate_dated": results.mean_interval(hard[f"t_count_{key}"]),
                    "t_all": results.mean_interval(hard[f"t_count_all_{key}"]),
                    "t_inelastic": results.mean_interval(hard[f"t_count_inelastic_{key}"]),
                    "t_inelastic_late_rate": results.mean_interval(
                        hard[f"t_count_inelastic_late_rate_{key}"]),
                    "T_rate_dated": results.mean_interval(hard[f"T_{count}_{key}"]),
                    "T_inelastic": results.mean_interval(hard[f"T_at_inelastic_count_{key}"]),
                    "T_paper": paper.NUMBERS[f"T_{count}_{key}"].value,
                    "t_paper_rate": count / (0.5 * paper.N_DISKS * rate)}
    return out


def jam_counts(rundirs: list[Path]) -> dict:
    """{hole: k jammed of n, the probability and its 95% Wilson interval}
    of hopper runs (clogging.hole_jams: fig 4's table)."""
    by_hole: dict[float, list] = {}
    for d in rundirs:
        run = hopper.load(d)
        by_hole.setdefault(run.a, []).append(run)
    return clogging.hole_jams(by_hole, Z95)


def jam_difference(soft: dict, hard: dict) -> dict:
    """Per hole both have: the soft - hard jamming probability with
    Newcombe's 95% interval, resolved when it excludes 0."""
    out = {}
    for hole in sorted(set(soft) & set(hard), key=float):
        s, h = soft[hole], hard[hole]
        lo, hi = clogging.difference_interval(h["jammed"], h["n_seeds"], s["jammed"],
                                              s["n_seeds"], Z95)
        out[hole] = {"difference": s["jam_probability"] - h["jam_probability"],
                     "interval_95": [lo, hi], "resolved": bool(lo > 0 or hi < 0)}
    return out


def collapse(rundir: Path) -> dict:
    """A hard-disk run at t_c = 0 recorded with its failure: whether it
    collapsed (edmd's "inelastic collapse at t = T" error), when [tau], and
    the failure's last line (stability.recorded_collapse)."""
    ended = stability.recorded_collapse(rundir)
    return {k: ended[k] for k in ("collapsed", "t", "message")}


def tc_series(by_tc: dict[float, list[Path]], keys: tuple[str, ...]) -> dict:
    """{number: {t_c: mean_interval over seeds}} of the hard disks at each
    t_c of the TC model."""
    out: dict[str, dict] = {}
    for t_c, dirs in sorted(by_tc.items()):
        found = numbers_over_seeds(dirs)
        for key in keys:
            if key in found:
                out.setdefault(key, {})[f"{t_c:g}"] = results.mean_interval(found[key])
    return out


def tc_moves(by_tc: dict[float, list[Path]], keys: tuple[str, ...], default: float) -> dict:
    """{number: {t_c: results.unpaired_difference}}: each number at every
    other t_c minus its value at the default t_c, with Welch's 95%
    interval over the seeds (resolved: the number moves with t_c)."""
    base = numbers_over_seeds(by_tc[default])
    out: dict[str, dict] = {}
    for t_c, dirs in sorted(by_tc.items()):
        if t_c == default:
            continue
        found = numbers_over_seeds(dirs)
        for key in keys:
            if key in found and key in base:
                out.setdefault(key, {})[f"{t_c:g}"] = results.unpaired_difference(
                    base[key], found[key])
    return out


def relative_rows(comparison: dict) -> list[dict]:
    """The comparison as rows for a forest plot: number, relative
    difference soft/hard - 1 and its 95% interval (finite ones only)."""
    rows = []
    for key, c in comparison.items():
        d = c["soft_minus_hard"]
        if np.isfinite(d["relative"]):
            rows.append({"number": key, "relative": d["relative"],
                         "interval": d["relative_interval"], "resolved": d["resolved"]})
    return rows


def eos_deficits(eos: dict, hard: str) -> dict:
    """{soft engine: {eta: [{overlap_tol, relative, error, peak overlap}]}}:
    the soft gas's Z / the hard gas's Z - 1 at the same area fraction, with
    its standard error (the two block errors in quadrature), from eos
    ({engine: {overlap_tol: [gas.run_summary rows]}}; the hard engine's
    under "0")."""
    hard_rows = {r["eta"]: r for r in eos.get(hard, {}).get("0", [])}
    out: dict = {}
    for engine, by_tol in eos.items():
        if engine == hard:
            continue
        for tol, rows in by_tol.items():
            for r in rows:
                h = hard_rows.get(r["eta"])
                if h is None:
                    continue
                out.setdefault(engine, {}).setdefault(f"{r['eta']:g}", []).append(
                    {"overlap_tol": float(tol), "relative": r["Z"] / h["Z"] - 1,
                     "error": abs(r["Z"] / h["Z"]) * float(np.hypot(r["Z_err"] / r["Z"],
                                                                    h["Z_err"] / h["Z"])),
                     "peak_overlap_over_D": r.get("peak_overlap_over_D")})
    for by_eta in out.values():
        for rows in by_eta.values():
            rows.sort(key=lambda p: p["overlap_tol"])
    return out


def wall_seconds(members_by_kind: dict[str, list[Path]]) -> dict:
    """{scene kind: mean_interval of its runs' wall seconds [s]} (done.json)."""
    return {kind: results.mean_interval([trajectory.read_run(d)["wall_seconds"]
                                         for d in dirs])
            for kind, dirs in members_by_kind.items()}


def contact_settings(members_by_kind: dict[str, list[Path]]) -> dict:
    """{scene kind: [{overlap_tol, dt_over_tc}, ...]}: the soft contact
    settings its runs used (CONTACT MODEL lines; each distinct one once),
    so that a page can say which deck settings its numbers are of."""
    out = {}
    for kind, dirs in members_by_kind.items():
        seen = []
        for d in dirs:
            model = trajectory.read_printed(d, "CONTACT MODEL")
            row = {"overlap_tol": model["overlap_tol"], "dt_over_tc": model["dt_over_tc"]}
            if row not in seen:
                seen.append(row)
        out[kind] = seen
    return out

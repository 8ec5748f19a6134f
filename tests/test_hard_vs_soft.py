"""analysis.hard_vs_soft: soft against hard disks, each difference with its
interval. Pure functions on numbers and on done.json records."""
import json

import numpy as np
import pytest

from analysis import hard_vs_soft


def test_compare_resolves_a_shift_many_times_the_spread_and_not_noise():
    """Three seeds a side: a 10% shift with 1% scatter is resolved, with the
    relative interval around it; two draws of one distribution are not."""
    rng = np.random.default_rng(5)
    hard = {"v_exit_10": list(3.6 + 0.036 * rng.standard_normal(3)),
            "rate_22": list(600 + 60 * rng.standard_normal(3))}
    soft = {"v_exit_10": list(3.96 + 0.036 * rng.standard_normal(3)),
            "rate_22": list(600 + 60 * rng.standard_normal(3))}
    out = hard_vs_soft.compare(soft, hard)
    shift = out["v_exit_10"]["soft_minus_hard"]
    assert shift["resolved"] and shift["relative"] == pytest.approx(0.10, abs=0.03)
    lo, hi = shift["relative_interval"]
    assert lo < shift["relative"] < hi
    assert not out["rate_22"]["soft_minus_hard"]["resolved"]


def test_compare_leaves_out_the_drawn_inputs_and_unshared_numbers():
    """A vibrated bed's starting temperature is each engine's own draw of
    its velocities (the same seed in every run: no spread), so it is not
    compared; a number only one engine has is not either."""
    soft = {"T_initial_22": [1.345] * 3, "ordered_layers": [23.0] * 3, "only_soft": [1.0] * 3}
    hard = {"T_initial_22": [1.443] * 3, "ordered_layers": [23.0] * 3}
    out = hard_vs_soft.compare(soft, hard)
    assert set(out) == {"ordered_layers"}
    assert out["ordered_layers"]["soft_minus_hard"]["difference"] == 0.0


def test_hard_counts_date_the_papers_count_four_ways():
    """Only the regimes with the hard disks' own counts are listed; each of
    the four datings is the mean over the runs, and the paper's count at its own
    rate, 30 000 / (900 x 332 / 2) = 0.2008 T, stands beside them."""
    key = "3000_0.2"
    hard = {f"t_count_{key}": [0.12, 0.14], f"t_count_all_{key}": [0.003, 0.005],
            f"t_count_inelastic_{key}": [0.05, 0.07], f"T_30000_{key}": [12.0, 14.0],
            f"t_count_inelastic_late_rate_{key}": [0.2, 0.3],
            f"T_at_inelastic_count_{key}": [10.0, 12.0], "t_count_22": [0.5, 0.6]}
    out = hard_vs_soft.hard_collision_counts(hard)
    assert list(out) == [key]
    row = out[key]
    assert row["t_inelastic"]["mean"] == pytest.approx(0.06)
    assert row["t_all"]["mean"] == pytest.approx(0.004)
    assert row["T_inelastic"]["mean"] == pytest.approx(11.0)
    assert row["t_rate_dated"]["mean"] == pytest.approx(0.13)
    assert row["T_rate_dated"]["mean"] == pytest.approx(13.0)
    assert row["t_inelastic_late_rate"]["mean"] == pytest.approx(0.25)
    assert row["t_paper_rate"] == pytest.approx(30000 / (450 * 332))
    assert row["T_paper"] == pytest.approx(4.4795)


def test_jam_difference_uses_newcombe_intervals():
    """0 of 10 against 10 of 10 is resolved; 0 of 10 against 1 of 10 is not
    (Newcombe's 95% interval holds 0)."""
    def count(k, n):
        return {"jammed": k, "n_seeds": n, "jam_probability": k / n}
    out = hard_vs_soft.jam_difference({"3": count(10, 10), "5": count(1, 10)},
                                      {"3": count(0, 10), "5": count(0, 10)})
    assert out["3"]["resolved"] and out["3"]["difference"] == 1.0
    lo, hi = out["5"]["interval_95"]
    assert not out["5"]["resolved"] and lo < 0 < hi < 0.5


def test_collapse_reads_the_time_from_the_recorded_failure(tmp_path):
    """A t_c = 0 run recorded with its failure: collapsed at edmd's t; a
    run that failed otherwise did not collapse (t is nan)."""
    message = ("edmd failed (exit status 1):\n  ERROR: inelastic collapse at t = 0.0130815: "
               "disk 30 (with the floor) had 1000 consecutive collisions")
    (tmp_path / "done.json").write_text(json.dumps({"failed": message}))
    out = hard_vs_soft.collapse(tmp_path)
    assert out["collapsed"] and out["t"] == pytest.approx(0.0130815)
    (tmp_path / "done.json").write_text(json.dumps({"failed": "ERROR: Lost atoms"}))
    out = hard_vs_soft.collapse(tmp_path)
    assert not out["collapsed"] and np.isnan(out["t"])


def test_relative_rows_keep_only_finite_differences():
    """A forest plot's rows: finite relative differences only (a number whose
    hard value is 0 has none)."""
    comparison = {"a": {"soft_minus_hard": {"relative": 0.1, "relative_interval": [0.0, 0.2],
                                            "resolved": False}},
                  "b": {"soft_minus_hard": {"relative": float("nan"),
                                            "relative_interval": [float("nan")] * 2,
                                            "resolved": False}}}
    rows = hard_vs_soft.relative_rows(comparison)
    assert [r["number"] for r in rows] == ["a"]


def test_eos_deficits_are_soft_over_hard_at_the_same_eta():
    """Soft Z / hard Z - 1 per engine and area fraction, in overlap_tol
    order, its error the two block errors in quadrature; an area fraction
    the hard gas lacks is left out."""
    def row(eta, Z, err):
        return {"eta": eta, "Z": Z, "Z_err": err, "peak_overlap_over_D": 0.0}
    eos = {"edmd": {"0": [row(0.5, 4.0, 0.04)]},
           "lammps": {"0.1": [row(0.5, 3.6, 0.03), row(0.2, 1.5, 0.01)],
                      "0.01": [row(0.5, 3.96, 0.03)]}}
    out = hard_vs_soft.eos_deficits(eos, "edmd")
    assert set(out) == {"lammps"} and set(out["lammps"]) == {"0.5"}
    rows = out["lammps"]["0.5"]
    assert [r["overlap_tol"] for r in rows] == [0.01, 0.1]
    assert rows[1]["relative"] == pytest.approx(-0.1)
    assert rows[1]["error"] == pytest.approx(0.9 * np.hypot(0.03 / 3.6, 0.04 / 4.0))

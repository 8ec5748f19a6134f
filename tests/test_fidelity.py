"""analysis.fidelity: which disk diameter D each paper number fits, and
whether that nearest D is resolved from the others at 95%."""
import pytest
from scipy import stats

from analysis import fidelity, paper


def test_deviation_interval_uses_student_t_on_the_seeds():
    # |1.1 / 1 - 1| = 0.1 with half-width t(0.975, 2) * 0.05
    lo, hi = fidelity.deviation_interval(1.1, 0.05, 3, 1.0)
    half = stats.t.ppf(0.975, 2) * 0.05
    assert lo == pytest.approx(0.1 - half) and hi == pytest.approx(0.1 + half)
    # one run: the normal quantile of the run's own error
    lo1, hi1 = fidelity.deviation_interval(0.8, 0.01, 1, 1.0)
    assert hi1 - lo1 == pytest.approx(2 * 1.959964 * 0.01, rel=1e-6)
    assert (lo1 + hi1) / 2 == pytest.approx(0.2)


def _ours(key, near, far):
    """One paper number at two D: `near` and `far` as (value, error, runs)."""
    return {key: {D: {"value": v, "error": e, "runs": [v] * n}
                  for D, (v, e, n) in ((0.02, near), (0.03, far))}}


def test_nearest_D_is_resolved_only_when_its_interval_lies_below_the_others():
    key, (ref, _) = next(iter(paper.table().items()))
    sharp = fidelity.rows(_ours(key, (ref * 1.01, ref * 0.001, 3),
                                (ref * 1.30, ref * 0.001, 3)), [0.02, 0.03])[0]
    assert sharp["best_D"] == 0.02 and sharp["best_D_resolved"]
    # the same means with errors wide enough that the intervals overlap
    blurred = fidelity.rows(_ours(key, (ref * 1.01, ref * 0.05, 3),
                                  (ref * 1.30, ref * 0.05, 3)), [0.02, 0.03])[0]
    assert blurred["best_D"] == 0.02 and not blurred["best_D_resolved"]
    assert blurred["deviation_95"]["0.02"][1] > blurred["deviation_95"]["0.03"][0]


def test_a_scenes_best_D_carries_its_error_and_resolution():
    names = paper.GROUPS["settling"]
    table = paper.table()
    ours = {}
    for key in names:
        ref = table[key][0]
        ours[key] = {0.02: {"value": ref * 1.2, "error": abs(ref) * 0.01, "runs": [0, 0]},
                     0.03: {"value": ref * 1.02, "error": abs(ref) * 0.01, "runs": [0, 0]}}
    rows = fidelity.rows(ours, [0.02, 0.03])
    g = fidelity.group_fits(rows, [0.02, 0.03])["settling"]
    n = len(names)
    assert g["mean_abs_deviation"]["0.03"] == pytest.approx(0.02)
    assert g["mean_abs_deviation_err"]["0.03"] == pytest.approx(0.01 * n ** 0.5 / n)
    assert g["best_D"] == 0.03 and g["best_D_resolved"]
    # errors as large as the gap leave it unresolved
    for key in names:
        for D in (0.02, 0.03):
            ours[key][D]["error"] = abs(table[key][0]) * 0.3
    g = fidelity.group_fits(fidelity.rows(ours, [0.02, 0.03]), [0.02, 0.03])["settling"]
    assert g["best_D"] == 0.03 and not g["best_D_resolved"]


def test_a_sum_of_errors_is_read_on_its_fewest_degrees_of_freedom():
    """Terms of 4 and 1 degrees: 1; a known error (dof 0: a run's own)
    counts for none; all known gives None (the normal quantile)."""
    assert fidelity.least_dof([(3.0, 4), (1.0, 1)]) == 1
    assert fidelity.least_dof([(1.0, 0), (1.0, 3)]) == 3
    assert fidelity.least_dof([(1.0, 0)]) is None


def test_a_scenes_best_D_from_two_seeds_needs_students_t():
    """A gap between two D's that the normal interval resolves and Student's
    t on one degree of freedom (two seeds a number) does not: the scene's
    best D is not resolved. The same errors from one run each (a run's own
    error, known) resolve it."""
    from analysis import results
    names = paper.GROUPS["settling"]
    table = paper.table()
    n = len(names)
    gap = 0.18
    # the difference's error, between the normal and the t factor
    diff_err = gap / (0.5 * (results.coverage_factor(0.95) + results.coverage_factor(0.95, 1)))
    e = diff_err * (n / 2) ** 0.5             # each number's relative error
    for runs in ([0, 0], [0]):
        ours = {key: {0.02: {"value": table[key][0] * (1 + 0.02 + gap),
                             "error": abs(table[key][0]) * e, "runs": runs},
                      0.03: {"value": table[key][0] * 1.02, "error": abs(table[key][0]) * e,
                             "runs": runs}} for key in names}
        g = fidelity.group_fits(fidelity.rows(ours, [0.02, 0.03]), [0.02, 0.03])["settling"]
        assert g["best_D"] == 0.03
        assert g["best_D_resolved"] == (len(runs) == 1)
        assert g["resolved_against"] == {"0.02": len(runs) == 1}
        assert g["resolved_dof"]["0.02"] == (1 if len(runs) == 2 else None)


@pytest.mark.parametrize("omega,A_D,count", [(3000, 0.1, 30000), (3000, 0.2, 30000),
                                             (22, 11.5, 150000), (50, 0.1, None),
                                             (3000, 0.3, None), (22, 2.0, None)])
def test_the_papers_count_of_collisions_belongs_to_its_regimes_alone(omega, A_D, count):
    """The paper states its collision counts for its two vibrated regimes
    (fig 7's caption); a vibrated bed at another omega or amplitude (make
    fig7 OMEGA=50) has none to be read at."""
    assert fidelity.paper_collisions({"omega": omega, "A_D": A_D}) == count
    if count is None:
        with pytest.raises(KeyError, match="no vibrated regime"):
            fidelity.regime_key({"omega": omega, "A_D": A_D})

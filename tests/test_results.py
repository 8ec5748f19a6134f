"""analysis.results: the intervals every compared number carries.

The 95% intervals are checked by coverage over many synthetic samples whose
truth is known (a nominal 95% interval must cover the truth in 93-97% of
2000 draws), and the resolved flag against a difference that is there and
one that is not."""
import math

import numpy as np
import pytest

from analysis import clogging, results, stability, sweep

DRAWS = 2000


@pytest.mark.parametrize("n_a,n_b,sigma_b", [(3, 3, 1.0), (3, 10, 3.0), (5, 5, 0.2)])
def test_welch_interval_covers_the_difference(n_a, n_b, sigma_b):
    """Unequal sizes and spreads (Welch, not the pooled t): 95% coverage."""
    rng = np.random.default_rng(11)
    hits = 0
    for _ in range(DRAWS):
        a = rng.normal(10.0, 1.0, n_a)
        b = rng.normal(10.5, sigma_b, n_b)
        lo, hi = results.unpaired_difference(a, b)["interval"]
        hits += lo <= 0.5 <= hi
    assert 0.93 <= hits / DRAWS <= 0.97


def test_welch_resolves_a_real_difference_and_not_a_null_one():
    rng = np.random.default_rng(3)
    big = results.unpaired_difference(rng.normal(1.0, 0.01, 5), rng.normal(1.1, 0.01, 5))
    assert big["resolved"] and big["relative"] == pytest.approx(0.1, abs=0.02)
    null = [results.unpaired_difference(rng.normal(0, 1, 4), rng.normal(0, 1, 4))["resolved"]
            for _ in range(DRAWS)]
    assert 0.03 <= np.mean(null) <= 0.07
    assert not results.unpaired_difference([1.0], [2.0, 3.0])["resolved"]


@pytest.mark.parametrize("p1,p2,n", [(0.1, 0.3, 20), (0.5, 0.5, 10), (0.0, 0.2, 30)])
def test_newcombe_interval_covers_the_difference(p1, p2, n):
    """Newcombe's interval of p2 - p1 at z = 1.96: at least nominal 95%
    coverage for small n (it is conservative there), within 93-99.5%."""
    rng = np.random.default_rng(5)
    hits = 0
    for _ in range(DRAWS):
        k1, k2 = rng.binomial(n, p1), rng.binomial(n, p2)
        lo, hi = clogging.difference_interval(k1, n, k2, n, 1.96)
        hits += lo <= p2 - p1 <= hi
    assert 0.93 <= hits / DRAWS <= 0.995


def test_a_collapse_is_read_from_its_failure():
    msg = ("edmd failed (exit status 1):\n  ERROR: inelastic collapse at t = 0.153009392028: "
           "disk 88 (with disk 84) had 1000 consecutive collisions")
    assert stability.collapse_time(msg) == pytest.approx(0.153009392028)
    assert np.isnan(stability.collapse_time("ERROR: event limit: max_events = 10"))


def test_coverage_factor_is_students_t_or_the_normal_quantile():
    # tabulated: t(0.975; 2) = 4.303, t(0.975; 10) = 2.228, z(0.975) = 1.960
    assert results.coverage_factor(0.95, 2) == pytest.approx(4.303, abs=5e-4)
    assert results.coverage_factor(0.95, 10) == pytest.approx(2.228, abs=5e-4)
    assert results.coverage_factor(0.95) == pytest.approx(1.960, abs=5e-4)
    assert results.coverage_factor(0.90) == pytest.approx(1.645, abs=5e-4)


def test_coverage_level_is_how_often_an_exact_setting_passes():
    """The pass probability the docs quote: erf(k / sqrt 2) for a noise
    known exactly; for a noise that is the scatter of three members,
    Student's t on 2 degrees of freedom, P(|t| < k) = k / sqrt(2 + k^2);
    and simulated draws pass that often (a test draw against the scatter
    of three others, 20 000 times: the binomial s.e. is 0.003)."""
    assert results.coverage_level(2.0) == pytest.approx(0.9545, abs=1e-4)
    assert results.coverage_level(1.0) == pytest.approx(0.6827, abs=1e-4)
    assert results.coverage_level(2.0, 2) == pytest.approx(2 / math.sqrt(6), rel=1e-9)
    with pytest.raises(ValueError, match="dof"):
        results.coverage_level(2.0, 0)
    rng = np.random.default_rng(1992)
    draws = rng.normal(0.0, 1.0, (20000, 4))
    noise = np.std(draws[:, 1:], axis=1, ddof=1)
    passed = np.mean(np.abs(draws[:, 0]) < sweep.NOISE_BOUND * noise)
    expected = results.coverage_level(sweep.NOISE_BOUND, 2)
    assert passed == pytest.approx(expected, abs=0.012)
    # and clearly not the known noise's rate
    assert abs(passed - results.coverage_level(sweep.NOISE_BOUND)) > 0.1


def test_coverage_level_inverts_the_coverage_factor():
    for dof in (2, 5, 30):
        k = results.coverage_factor(0.95, dof)
        assert results.coverage_level(k, dof) == pytest.approx(0.95, abs=1e-9)
    with pytest.raises(ValueError, match="factor"):
        results.coverage_level(-1.0)


def test_relative_to_a_published_number_is_resolved_only_past_students_interval():
    # three seeds 1.1, 1.2, 1.3 against 1: +20%, its standard error 5.8%,
    # Student's 4.30 on 2 degrees of freedom: [-4.8%, +45%], not resolved
    near = results.relative_to([1.1, 1.2, 1.3], 1.0)
    assert near["mean"] == pytest.approx(0.2)
    assert near["interval"] == pytest.approx([0.2 - 0.2484, 0.2 + 0.2484], abs=1e-3)
    assert not near["resolved"]
    assert results.relative_to([2.0, 2.1, 1.9], 1.0)["resolved"]
    one = results.relative_to([1.5], 1.0)
    assert one["n"] == 1 and not one["resolved"]

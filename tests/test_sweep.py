"""The speed-accuracy rule's choice of each scene's setting
(analysis/speed_accuracy.py: choose_defaults, on made-up points)."""
import json
from pathlib import Path

import numpy as np
import pytest

from analysis import speed_accuracy as rule
from analysis import results, sweep
from workflow import schema

FACTS = {"max_dt_over_tc": 0.1, "reference": (0.01, 20),
         "scene_defaults": {s: (0.0316, 10) for s in rule.OBSERVABLES},
         "decks": {s: f"{s}.in" for s in rule.OBSERVABLES}}


def point(scene, tol, spc, cost, errors, kn=None):
    """A swept point as measure() leaves it: cost in s per tau, relative
    errors per headline observable."""
    return {"scene": scene, "engine": "lammps", "member": "sweep", "ok": True,
            "overlap_tol": tol, "steps_per_contact": spc, "dt_over_tc": 1.0 / spc,
            "kn": kn if kn is not None else 1.0 / tol**2, "cost_s_per_tau": cost,
            "steps_per_tau": cost * 1000, "errors": dict(errors),
            "labels": {o: "resolved" for o in errors}, "values": {}}


def hopper(tol, spc, cost, err):
    return point("hopper", tol, spc, cost, {"v_exit": err, "rate": err})


def settle(tol, spc, cost, err):
    p = point("settle", tol, spc, cost,
              {"bottom_density": err, "ordered_layers": err, "top_height": err})
    p["values"] = {"rest_time": 0.5}
    return p


def test_the_cheapest_within_tolerance_inside_the_guard():
    """A point past the time-step guard is never chosen, however good its
    headline errors; one error above the tolerance rules a point out."""
    pts = [hopper(0.01, 20, 30.0, 0.002), hopper(0.0316, 10, 6.0, 0.008),
           hopper(0.0316, 5, 3.0, 0.001),      # dt/tc 0.2: beyond the guard
           hopper(0.1, 10, 2.5, 0.03)]         # too far from the stiff limit
    d = rule.choose_defaults(pts, {}, 0.01, FACTS)["hopper"]
    assert d["cheapest_within_tolerance"]["overlap_tol"] == 0.0316
    assert d["cheapest_within_tolerance"]["steps_per_contact"] == 10
    assert d["cheapest_ignoring_the_guard"]["steps_per_contact"] == 5
    assert d["speedup_over_default"] == pytest.approx(5.0)


def test_an_error_below_the_noise_counts_as_within():
    pts = [hopper(0.01, 20, 30.0, 0.002), hopper(0.1, 10, 2.5, 0.03)]
    noise = {"hopper/v_exit": {"relative_noise": 0.05}, "hopper/rate": {"relative_noise": 0.05}}
    d = rule.choose_defaults(pts, noise, 0.01, FACTS)["hopper"]
    assert d["cheapest_within_tolerance"]["overlap_tol"] == 0.1


@pytest.mark.parametrize("err, accepted", [(0.15, True), (0.25, False)])
def test_an_error_is_noise_below_twice_its_noise(err, accepted):
    """Noise 10% (far above the 1% tolerance): an error of 1.5 sigma is not
    resolved and is accepted; 2.5 sigma is resolved and refused."""
    pts = [hopper(0.01, 20, 30.0, 0.002), hopper(0.1, 10, 2.5, err)]
    noise = {"hopper/v_exit": {"relative_noise": 0.1}, "hopper/rate": {"relative_noise": 0.1}}
    d = rule.choose_defaults(pts, noise, 0.01, FACTS)["hopper"]
    assert (d["cheapest_within_tolerance"]["overlap_tol"] == 0.1) is accepted


def test_an_exact_setting_is_accepted_in_most_draws_and_a_biased_one_refused():
    """The rule's two statistical errors, on simulated draws of two
    headline observables with noise sigma far above the tolerance: a setting
    with no error (each draw N(0, sigma)) is accepted in at least 85% of
    draws (0.95^2 = 90% expected; at one sigma 0.68^2 = 46%), and one biased
    by 3 sigma in one observable refused in at least 75% (84% expected)."""
    rng = np.random.default_rng(2026)
    sigma, draws = 0.1, 4000
    bound = rule.noise_bound({"x": {"relative_noise": sigma}}, "x")

    def accepted(errors):
        return np.mean([all(sweep.within(abs(e), 0.01, bound) for e in pair)
                        for pair in errors])
    exact = rng.normal(0.0, sigma, (draws, 2))
    biased = exact + np.array([3 * sigma, 0.0])
    assert accepted(exact) >= 0.85
    assert accepted(biased) <= 0.25


def test_the_pass_rates_follow_the_fewest_finite_members():
    """A member without a value (nan) adds no degree of freedom."""
    noise = {"a/x": {"members": [1.0, 1.1, float("nan"), 0.9], "relative_noise": 0.1},
             "a/y": {"members": [1.0, 1.1, 0.9, 1.05], "relative_noise": 0.1}}
    out = rule.exact_pass(noise)
    assert out["members"] == 3 and out["dof"] == 2
    assert out["measured_noise"] == pytest.approx(results.coverage_level(2.0, 2))
    assert out["known_noise"] > out["measured_noise"] > out["known_noise_at_one_noise"]
    none = rule.exact_pass({"a/x": {"members": [1.0]}})
    assert none["members"] is None and "measured_noise" not in none


def test_the_bed_is_no_softer_than_the_hopper_that_reads_it():
    """The settling bed's cheapest good point has a softer spring than the
    hopper's choice: the next one that is no softer is taken instead."""
    pts = [hopper(0.01, 20, 30.0, 0.002), hopper(0.0316, 10, 6.0, 0.008),
           settle(0.01, 20, 50.0, 0.001), settle(0.01, 10, 25.0, 0.004),
           settle(0.1, 20, 6.0, 0.005)]
    d = rule.choose_defaults(pts, {}, 0.01, FACTS)["settle"]
    assert d["kn_floor"] == pytest.approx(1.0 / 0.0316**2)
    assert d["cheapest_within_tolerance"]["overlap_tol"] == 0.01
    assert d["cheapest_within_tolerance"]["steps_per_contact"] == 10


def vibrated(scene, tol, spc, cost, err):
    return point(scene, tol, spc, cost, {o: err for o in rule.HEADLINE[scene]})


SHARED = dict(FACTS, decks={**FACTS["decks"], "vibrate_fast": "vibrate.in"})


def test_a_shared_deck_takes_a_setting_every_case_accepted():
    """vibrate and vibrate_fast run one deck: each accepts its own cheapest
    setting and one in common; the deck takes the common one, not the
    stiffest spring of one with the finest step of the other."""
    pts = [vibrated("vibrate", 0.0316, 10, 6.0, 0.005),
           vibrated("vibrate", 0.01, 20, 35.0, 0.002),
           vibrated("vibrate", 0.1, 100, 18.0, 0.3),
           vibrated("vibrate_fast", 0.1, 100, 40.0, 0.004),
           vibrated("vibrate_fast", 0.01, 20, 80.0, 0.003),
           vibrated("vibrate_fast", 0.0316, 10, 14.0, 0.3)]
    d = rule.choose_defaults(pts, {}, 0.01, SHARED)
    assert d["vibrate"]["cheapest_within_tolerance"]["overlap_tol"] == 0.0316
    assert d["vibrate_fast"]["cheapest_within_tolerance"]["overlap_tol"] == 0.1
    deck = rule.deck_choices(d, SHARED["decks"])["vibrate.in"]
    assert (deck["overlap_tol"], deck["steps_per_contact"]) == (0.01, 20)
    assert sorted(deck["cases"]) == ["vibrate", "vibrate_fast"]
    # the deck's default (FACTS: 0.0316, tc/10) fails vibrate_fast
    assert deck["default"] == [0.0316, 10] and not deck["default_accepted"]


def test_a_shared_deck_without_a_common_setting_has_no_choice():
    pts = [vibrated("vibrate", 0.0316, 10, 6.0, 0.005),
           vibrated("vibrate", 0.1, 100, 18.0, 0.3),
           vibrated("vibrate_fast", 0.1, 100, 40.0, 0.004),
           vibrated("vibrate_fast", 0.0316, 10, 14.0, 0.3)]
    deck = rule.deck_choices(rule.choose_defaults(pts, {}, 0.01, SHARED),
                             SHARED["decks"])["vibrate.in"]
    assert deck["overlap_tol"] is None and deck["steps_per_contact"] is None
    assert "vibrate_fast accepts [(0.1, 100)]" in deck["reason"]


def test_the_decks_carry_a_setting_the_rule_accepts():
    """Each scene deck's spring and time step are accepted by `make
    speed-accuracy`'s rule for every case that runs the deck, and the
    sweep saw the decks as they are (figures/speed_accuracy.json,
    deck_choices: a deck changed since would fail here until rebuilt)."""
    choices = json.loads((Path(__file__).parents[1] / "figures" / "speed_accuracy.json")
                         .read_text())["deck_choices"]
    assert set(choices) == {"hopper.in", "settle.in", "silo.in", "vibrate.in"}
    for deck, c in choices.items():
        spec = schema.specs(deck.removesuffix(".in"))
        assert [float(spec["overlap_tol"].default), float(spec["steps_per_contact"].default)] \
            == c["default"], deck
        assert c["default_accepted"], deck


def hard_runs(values):
    return [{"scene": "hopper", "engine": "edmd", "hard": True, "ok": True,
             "cost_s_per_tau": 1.0, "values": {"v_exit": v, "rate": v}} for v in values]


@pytest.mark.parametrize("stiff, resolved", [(3.78, False), (3.5, True)])
def test_a_gap_from_the_hard_disks_is_resolved_at_95_percent_on_their_runs(stiff, resolved):
    # three hard runs: mean 4, s.e. 0.1; 95% on 2 degrees of freedom is
    # 4.30 s.e. (2 s.e. would call a gap of 0.22 resolved)
    fits = {f"hopper/{o}": {"y0": stiff, "y0_err": 0.0, "n": 5, "model": "line"}
            for o in ("v_exit", "rate")}
    out = rule.hard_reference(hard_runs([4 - 0.1 * 3 ** 0.5, 4.0, 4 + 0.1 * 3 ** 0.5]), fits)
    d = out["hopper"]["observables"]["v_exit"]["stiff_limit_over_hard_minus_1"]
    assert d["value"] == pytest.approx(stiff / 4 - 1)
    assert d["error"] == pytest.approx(0.1 / 4)
    assert d["interval_95"][1] - d["value"] == pytest.approx(4.303 * 0.1 / 4, rel=1e-3)
    assert d["resolved"] is resolved


def test_the_gap_from_the_hard_disks_takes_welchs_degrees_of_freedom():
    # equal errors, 2 degrees of freedom each (a line through 4 points,
    # 3 hard runs): Welch-Satterthwaite gives 4, t = 2.776
    fit = {"y0": 3.9, "y0_err": 0.1, "n": 4, "model": "line"}
    hard = {"mean": 4.0, "sem": 0.1, "n": 3}
    d = rule.gap_from_hard(fit, hard)
    assert d["dof"] == pytest.approx(4.0)
    assert d["error"] == pytest.approx(0.1 * 2 ** 0.5 / 4)
    assert d["interval_95"][1] - d["value"] == pytest.approx(2.776 * d["error"], rel=1e-3)


def test_one_hard_run_gives_no_gap():
    fits = {f"hopper/{o}": {"y0": 3.0, "y0_err": 0.0, "n": 3, "model": "line"}
            for o in ("v_exit", "rate")}
    out = rule.hard_reference(hard_runs([4.0]), fits)
    assert "stiff_limit_over_hard_minus_1" not in out["hopper"]["observables"]["v_exit"]

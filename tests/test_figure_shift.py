"""analysis.figure_shift: a figure's seed ensembles under two settings."""
import numpy as np
import pytest

from analysis.figure_shift import ensembles, pairs_below, path_name, setting_pairs, shifts
from analysis.results import ensemble


def figure(rate_seeds, speed_seeds, single=(1.0,)):
    """A figure JSON with two ensembles in a list and one of a single seed."""
    many = ensemble([{"rate": r, "v": v} for r, v in zip(rate_seeds, speed_seeds)],
                    ("rate", "v"))
    return {"holes": [many, ensemble([{"rate": 1.0, "v": 1.0}] * 3, ("rate", "v"))],
            "moving": {"floor": ensemble([{"T": t} for t in single], ("T",))},
            "parameters": {"kn": 1e6}}


def test_ensembles_are_found_where_they_sit():
    paths = [path_name(keys) for keys, _ in ensembles(figure([1, 2, 3], [1, 2, 3]))]
    assert paths == ["holes[0]", "holes[1]", "moving/floor"]


def test_a_shift_of_many_standard_errors_is_resolved_and_none_is_not():
    rng = np.random.default_rng(1)
    noise = rng.normal(0.0, 0.01, 3)
    base = figure(100 + noise, 3 + noise)
    moved = figure(110 + noise[::-1], 3 + noise[::-1])   # rate +10%, v the same seeds
    s = shifts(base, moved)
    by = {(r["path"], r["quantity"]): r for r in s["rows"]}
    assert by[("holes[0]", "rate")]["resolved"]
    assert by[("holes[0]", "rate")]["relative"] == pytest.approx(0.10, rel=1e-3)
    assert not by[("holes[0]", "v")]["resolved"]
    # the ensemble of one seed is left out and named
    assert s["single_seed"] == ["moving/floor"]
    assert s["compared"] == 4 and s["resolved"] == 1 and s["resolved_familywise"] == 1


def test_the_family_correction_is_stricter_than_each_interval():
    # means 0 and 1.5 on three seeds of scatter 0.5 a side: a shift of 3.7
    # standard errors, beyond Student's 2.78 at 95% on 4 degrees of freedom,
    # within the 6.0 at the 99.6% that 12 comparisons ask of each
    a = [-0.5, 0.0, 0.5]
    b = [1.0, 1.5, 2.0]
    base, moved = figure(a, a), figure(b, a)
    for i in range(2, 6):       # more quantities in the family
        for fig, seeds in ((base, a), (moved, a)):
            fig[f"extra{i}"] = ensemble([{"x": x, "y": x} for x in seeds], ("x", "y"))
    s = shifts(base, moved)
    row = next(r for r in s["rows"] if r["path"] == "holes[0]" and r["quantity"] == "rate")
    assert s["compared"] == 12
    assert row["resolved"] and not row["resolved_familywise"]


def test_figures_of_different_plans_are_refused():
    other = figure([1, 2, 3], [1, 2, 3])
    del other["moving"]
    with pytest.raises(ValueError, match="moving/floor"):
        shifts(figure([1, 2, 3], [1, 2, 3]), other)


def test_a_setting_is_paired_with_the_build_that_lacks_it_the_widest_first():
    three, five = figure([1, 2, 3], [1, 2, 3]), figure([1, 2, 3, 4, 5], [1, 2, 3, 4, 5])
    seeds = {"seeds": "1 2 3 4 5"}
    figs = {"fig6": three,
            "fig6/soft": {**three, "settings": {"overlap_tol": "0.1"}},
            "fig6/wide": {**five, "settings": seeds},
            "fig6/wide_soft": {**five, "settings": {**seeds, "overlap_tol": "0.1"}},
            # a variant without its sibling at the default spring pairs with nothing
            "fig6/lone": {**five, "settings": {"holes": "7", "overlap_tol": "0.1"}},
            "fig6/stiff": {**three, "settings": {"overlap_tol": "0.01"}},
            "fig7/soft": {**five, "settings": {"overlap_tol": "0.1"}}}
    pairs = setting_pairs(figs, "fig6", "overlap_tol", "0.1")
    assert [(p["default"], p["variant"], p["seeds"]) for p in pairs] == [
        ("fig6/wide", "fig6/wide_soft", 5), ("fig6", "fig6/soft", 3)]
    assert pairs[0]["settings"] == seeds
    assert setting_pairs(figs, "fig6", "overlap_tol", "0.3") == []
    every = setting_pairs(figs, "fig6", "overlap_tol")
    assert sorted((p["value"], p["variant"]) for p in every) == [
        ("0.01", "fig6/stiff"), ("0.1", "fig6/soft"), ("0.1", "fig6/wide_soft")]


def test_the_stiffer_springs_come_nearest_the_deck_first_of_one_seed_set():
    three, five = figure([1, 2, 3], [1, 2, 3]), figure([1, 2, 3, 4, 5], [1, 2, 3, 4, 5])
    seeds = {"seeds": "1 2 3 4 5"}
    figs = {"fig7": three, "fig7/wide": {**five, "settings": seeds},
            "fig7/stiff3": {**three, "settings": {"overlap_tol": "0.01"}}}
    for tol in ("0.00316", "0.01", "0.1"):
        figs[f"fig7/wide_{tol}"] = {**five, "settings": {**seeds, "overlap_tol": tol}}
    # the widest seed set's, 0.1 (softer than the deck's 0.0316) left out
    assert [p["variant"] for p in pairs_below(figs, "fig7", "overlap_tol", 0.0316)] == [
        "fig7/wide_0.01", "fig7/wide_0.00316"]
    assert [p["variant"] for p in pairs_below(figs, "fig7", "overlap_tol", 0.0316, {})] == [
        "fig7/stiff3"]
    assert pairs_below(figs, "fig7", "overlap_tol", 0.001) == []

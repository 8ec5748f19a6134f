"""Clogging: jams, taps that restart the flow, and the statistics of both
(analysis/clogging.py, the stirring loop of decks/common/discharge.in)."""
import numpy as np
import pytest

from analysis import clogging, hopper
from conftest import ENGINES

SMALL_BED = {"side": 20}  # 400 disks, 12 layers: cheap enough for the tests


@pytest.mark.parametrize("engine", ENGINES)
def test_a_tap_restarts_a_jammed_hole(shared_scene, engine):
    """A 2 D hole with friction (mu = 0.5) jams: it did in all 20 members of
    `make clogging` (without friction in only half of them, so that a
    frictionless bed is no reliable start). Tapping the silo (two periods
    at Gamma = 2, up to two taps: one tap in about 17 of `make clogging`'s
    and fig4's left the arch standing) breaks the arch and the flow
    resumes: more disks leave after the first jam, and no disk is lost or
    counted twice through it. (Measured: jams after 2 and 3 disks on LAMMPS
    and LIGGGHTS, 16 and 21 out after the two taps.)"""
    rundir = shared_scene("hopper", engine, bed=SMALL_BED, a=2, mu=0.5, mu_wall=0.5,
                          n_stirs=2, t_max=1.5, t_quiet=0.1)
    run = hopper.load(rundir)  # checks conservation in every frame
    outcome = clogging.read_outcome(rundir)
    assert 1 <= len(outcome.jams) <= 2
    assert 0 < outcome.jams[0] < 400
    assert outcome.n_out > outcome.jams[0]
    resumed = run.exits.t[outcome.jams[0]:]
    assert len(resumed) == outcome.n_out - outcome.jams[0]


# ---- the statistics on synthetic outcomes -------------------------------------

def test_jam_counts_only_jams_before_the_limit():
    runs = [clogging.Outcome(True, 10, 1.0, ()), clogging.Outcome(True, 150, 2.0, ()),
            clogging.Outcome(False, 100, 0.5, ()), clogging.Outcome(False, 40, 3.0, ())]
    assert clogging.jammed_before(runs, 100).tolist() == [True, False, False, False]


@pytest.mark.parametrize("k, n", [(0, 20), (7, 20), (20, 20), (300, 1000)])
def test_wilson_interval_covers_the_proportion(k, n):
    lo, hi = clogging.wilson_interval(k, n)
    assert 0.0 <= lo <= k / n <= hi <= 1.0
    assert hi - lo < 1.1 / np.sqrt(n)


@pytest.mark.parametrize("p", [0.1, 0.3, 0.5, 0.8])
def test_wilson_interval_covers_68_percent(p):
    """Over all outcomes of 200 runs, weighted by their binomial
    probability, the 1-sigma interval holds the true probability 68% of
    the time, within 4 points (the discreteness of the binomial)."""
    from math import comb
    n = 200
    coverage = sum(comb(n, k) * p**k * (1 - p)**(n - k) for k in range(n + 1)
                   if clogging.wilson_interval(k, n)[0] <= p <= clogging.wilson_interval(k, n)[1])
    assert coverage == pytest.approx(0.683, abs=0.04)


def test_avalanches_between_jams():
    """Jams after 5, 64 and 90 disks, then a final jam at 132: avalanches
    of 5, 59, 26 and 42; if the run emptied instead, the last stretch is
    not a complete avalanche."""
    jammed = clogging.Outcome(True, 132, 4.0, (5, 64, 90))
    assert clogging.avalanche_sizes(jammed).tolist() == [5, 59, 26, 42]
    emptied = clogging.Outcome(False, 400, 4.0, (5, 64, 90))
    assert clogging.avalanche_sizes(emptied).tolist() == [5, 59, 26]


def test_exponential_sizes_give_a_straight_survival():
    """Sizes drawn from an exponential of mean 30: the mean is recovered
    within its error bar (3 sigma), and log P(size >= s) falls as -s/30."""
    rng = np.random.default_rng(5)
    sizes = np.ceil(rng.exponential(30.0, 2000))
    mean, err = clogging.mean_size(sizes)
    assert abs(mean - 30.5) < 3 * err  # ceil adds half a disk
    s, P = clogging.survival(sizes)
    keep = P > 0.01
    slope = np.polyfit(s[keep], np.log(P[keep]), 1)[0]
    assert slope == pytest.approx(-1 / 30.5, rel=0.1)


def test_a_runs_flow_is_cut_into_first_after_taps_and_unfinished():
    """The first avalanche (from the opening), those after taps, and the
    unfinished stretch of a run that ends flowing (a lower bound): jams at
    5, 64 and 90 of a run that ran out of time at 300 out; the same ending
    jammed at 132; a jam at the opening, then 336 out without another; a
    run that never jammed."""
    ran_out = clogging.stretches(clogging.Outcome(False, 300, 6.0, (5, 64, 90)))
    assert (ran_out.first, ran_out.after_taps, ran_out.unfinished) == (5, (59, 26), 210)
    jammed = clogging.stretches(clogging.Outcome(True, 132, 4.0, (5, 64, 90)))
    assert (jammed.first, jammed.after_taps, jammed.unfinished) == (5, (59, 26, 42), None)
    at_once = clogging.stretches(clogging.Outcome(False, 336, 6.0, (0,)))
    assert (at_once.first, at_once.after_taps, at_once.unfinished) == (0, (), 336)
    never = clogging.stretches(clogging.Outcome(False, 100, 3.0, ()))
    assert (never.first, never.after_taps, never.unfinished) == (None, (), 100)


def test_the_geometric_law_of_a_mean():
    """Mean 3 disks: a jam at each disk out with chance 1/4, P(size >= s) =
    0.75^s; sizes drawn from it have that survival within 3 sigma."""
    assert clogging.geometric_survival([0, 1, 2], 3.0) == pytest.approx([1.0, 0.75, 0.5625])
    rng = np.random.default_rng(3)
    sizes = rng.geometric(0.25, 20000) - 1
    for s in (1, 4, 10):
        P = clogging.geometric_survival(s, 3.0)
        assert np.mean(sizes >= s) == pytest.approx(P, abs=3 * np.sqrt(P * (1 - P) / 20000))


def test_the_geometric_test_keeps_its_level_and_rejects_a_dearth_of_small_avalanches():
    """Its p-value is read with the mean fitted to each sample: over 300
    geometric samples of 30 sizes (mean 20) it falls below 0.05 in about 5%
    of them (within the binomial's 3 sigma; Kolmogorov's own law, for a law
    given in advance, would reject almost never). Sizes with no small
    avalanches, 20 to 50 disks, are rejected; so are equal sizes."""
    rng = np.random.default_rng(11)
    rejected = [clogging.geometric_ks(rng.geometric(1 / 21, 30) - 1, draws=199,
                                      seed=int(k))[1] < 0.05 for k in range(300)]
    assert np.mean(rejected) == pytest.approx(0.05, abs=3 * np.sqrt(0.05 * 0.95 / 300))
    assert clogging.geometric_ks(rng.integers(20, 51, 40))[1] < 0.01
    assert clogging.geometric_ks([30] * 40)[1] < 0.01
    with pytest.raises(ValueError, match="whole"):
        clogging.geometric_ks([1.5, 2.0])


def test_the_avalanche_table_keeps_first_avalanches_and_unfinished_stretches_apart():
    """Three tapped runs: first avalanches of 2, 3 and 4 disks, then
    avalanches of 30-60 after taps, each run ending flowing after 400 more
    (or ending jammed): the first differ from the rest, the mean is taken
    over those after taps only, and the unfinished stretches, far beyond
    them, rule out one chance of a jam per disk (its censored estimate:
    jams over jams, disks of the avalanches and disks of the unfinished
    stretches of the two runs that ended flowing): the chance falls in a
    run's last stretch; with short unfinished stretches it is not said."""
    runs = [clogging.Outcome(False, 492, 6.0, (2, 32, 92)),
            clogging.Outcome(False, 548, 6.0, (3, 43, 98, 148)),
            clogging.Outcome(True, 148, 6.0, (4, 39, 84))]
    table = clogging.avalanche_table(runs)
    assert table["first_avalanche_sizes"] == [2, 3, 4]
    assert table["avalanche_sizes"] == [30, 60, 40, 55, 50, 35, 45, 64]
    assert table["unfinished_stretches"] == [400, 400]
    assert table["mean_avalanche"] == pytest.approx(np.mean([30, 60, 40, 55, 50, 35, 45, 64]))
    assert table["first_differs"] and table["jam_rate_falls"]
    assert table["hazard_runs"] == 2
    assert table["hazard_constant"] == pytest.approx(5 / (5 + 30 + 60 + 40 + 55 + 50 + 800))
    short = clogging.avalanche_table([clogging.Outcome(False, 130, 6.0, (2, 32, 92)),
                                      clogging.Outcome(False, 160, 6.0, (3, 43, 98, 148))])
    assert short["unfinished_stretches"] == [38, 12] and not short["jam_rate_falls"]


def test_a_fill_threshold_is_ruled_out_by_long_stretches_in_a_full_box():
    """Boxes of 400 disks. One run jams every 5 disks up to 30 out, so the
    emptiest jam comes with 370 in the box, and then runs out of time; three
    runs jam at their opening and then flow 350 disks, passing 30 each above
    that fill without a jam: 90 disks. The law's chance per disk counts
    every disk at risk above it, 5 jams over 5 + 25 + 90, so it expects
    90 / 24 = 3.75 jams there: Poisson's chance of none e^-3.75, below the
    level. With one such run (30 disks, a chance 5 / 60) it expects 2.5:
    e^-2.5 is above it, and nothing is ruled out."""
    steady = clogging.Outcome(False, 100, 6.0, (5, 10, 15, 20, 25, 30), 300)
    opened = clogging.Outcome(False, 350, 6.0, (0,), 50)
    sizes = [5] * 5
    table = clogging.fill_test([steady] + [opened] * 3, sizes)
    assert table["emptiest_jam"] == 370
    assert table["unfinished_started_with"] == [370, 400, 400, 400]
    assert table["taps_before_unfinished"] == [6, 1, 1, 1]
    assert table["passed_above_emptiest_jam"] == 90
    assert table["hazard_above"] == pytest.approx(5 / 120)
    assert table["expected_jams_there"] == pytest.approx(3.75)
    assert table["p_no_jam_there"] == pytest.approx(np.exp(-3.75))
    assert table["fill_alone_rejected"]
    one = clogging.fill_test([steady, opened], sizes)
    assert one["expected_jams_there"] == pytest.approx(2.5)
    assert not one["fill_alone_rejected"]


def test_one_chance_of_a_jam_is_kept_at_its_level_and_rejected_when_runs_stop_jamming():
    """Runs drawn from one chance of a jam per disk (1 in 20, 100 disks out
    after the first jam, 5 runs): over 60 such sets the Monte Carlo test
    rejects at 0.05 in no more than 15% of them (5% expected; the binomial's
    3 sigma on 60). Runs whose last 300 disks never jam, after avalanches of
    about 20, are rejected."""
    rng = np.random.default_rng(23)

    def run(last_free: int = 0) -> clogging.Outcome:
        jams, out = [3], 3
        while True:
            size = int(rng.geometric(0.05)) - 1
            if out + size >= 103:
                break
            out += size
            jams.append(out)
        n_out = 103 + last_free
        return clogging.Outcome(False, n_out, 6.0, tuple(jams), 400 - n_out)
    rejected = [clogging.constant_hazard_test([run() for _ in range(5)], draws=99,
                                              seed=k)["hazard_p"] < 0.05 for k in range(60)]
    assert np.mean(rejected) <= 0.15
    stopped = clogging.constant_hazard_test([run(300) for _ in range(5)], draws=199)
    assert stopped["hazard_p"] < 0.01


def test_hole_jams_counts_per_hole_with_wilson_intervals():
    """Fig 4's table (clogging.hole_jams): per hole, k jammed of n with the
    Wilson interval, the disks out of each run and n_stop."""
    from types import SimpleNamespace
    from analysis.hopper import JAMMED, N_STOP

    def run(ended, out):
        return SimpleNamespace(result={"ended": ended}, exits=[0] * out,
                               record={"inputs": {"n_stop": "100"}})
    table = clogging.hole_jams({3.0: [run(JAMMED, 12), run(N_STOP, 100), run(JAMMED, 7)],
                                5.0: [run(N_STOP, 100)] * 4}, 1.96)
    three = table["3"]
    assert (three["jammed"], three["n_seeds"], three["disks_out"], three["n_stop"]) \
        == (2, 3, [12, 100, 7], 100)
    assert three["jam_probability"] == pytest.approx(2 / 3)
    assert tuple(three["interval_95"]) == pytest.approx(clogging.wilson_interval(2, 3, 1.96))
    assert table["5"]["jammed"] == 0 and table["5"]["interval_95"][0] == 0.0

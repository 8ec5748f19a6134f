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

"""The 2D Beverloo law (issue 9): the fits and error bars of
analysis.beverloo on synthetic data with known answers, and a small
constant-head silo (decks/silo.in) on both engines.

Small silo (the tests'): 1000 disks in a silo 25 D wide, a 10 D hole,
t_run = 0.6 T, overlaps sampled every step. What the tests state:
  - the number of disks is N at every check and in every frame, every
    exit is logged once and every row laid is overlap-free (peak disk-disk
    and disk-wall overlap within the contact model's overlap_tol * D);
  - the flow is steady over [0.2, 0.6] T: the rates of its two halves
    agree within 3 standard errors (block errors) and within 20%;
  - on 2 ranks (0.3 T) the bookkeeping holds and the rate is that of 1;
  - LIGGGHTS runs the same deck (shorter: 0.25 T) with the same bookkeeping;
  - on both engines a silo killed after a checkpoint and run again goes on
    from it, with the same bookkeeping and rate.
"""
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

from analysis import beverloo, trajectory
from conftest import REPO, runner
from workflow import checkpoint
from workflow import schema

# ---- synthetic: the fits -----------------------------------------------------
G, D = 40.0, 0.03
N_B = 0.9 / (np.pi * (0.5 * D) ** 2)
HOLES = np.array([5.0, 7.0, 10.0, 14.0, 19.0, 25.0, 30.0])


def synthetic(rng, C=0.9, k=1.3, b=1.5, rel_noise=0.02):
    W = beverloo.beverloo(HOLES, C, k, b, N_B, G, D)
    err = rel_noise * W
    return W + rng.normal(0.0, err), err


@pytest.mark.parametrize("b_true", [1.5, 1.2])
def test_free_fit_recovers_parameters(b_true):
    """Over 200 noisy realisations (2% noise) the free fit is unbiased
    (mean within 0.5 of the mean error of the truth, |bias| < 0.5 sigma)
    and its error bars are honest: the pulls (fit - truth)/error have a
    standard deviation between 0.75 and 1.3; each parameter is within
    4 sigma in every realisation."""
    rng = np.random.default_rng(7)
    truth = {"C": 0.9, "k": 1.3, "exponent": b_true}
    pulls = {p: [] for p in truth}
    for _ in range(200):
        W, err = synthetic(rng, b=b_true)
        fit = beverloo.fit_beverloo(HOLES, W, err, N_B, G, D)
        for p, true in truth.items():
            pull = (fit[p] - true) / fit[f"{p}_err"]
            assert abs(pull) < 4.0, (p, fit[p], fit[f"{p}_err"])
            pulls[p].append(pull)
    for p, values in pulls.items():
        values = np.array(values)
        assert abs(values.mean()) < 0.5, (p, values.mean())
        assert 0.75 < values.std() < 1.3, (p, values.std())


def test_fixed_exponent_fit():
    """With the exponent fixed at 3/2, C and k are recovered (pulls as
    above), the exponent is reported as 3/2 with zero error; data made
    with exponent 1 fit badly at 3/2 (chi^2/dof > 5) and well with the
    exponent free (< 4, exponent 1 within 4 sigma)."""
    rng = np.random.default_rng(11)
    pulls = {"C": [], "k": []}
    for _ in range(200):
        W, err = synthetic(rng)
        fit = beverloo.fit_beverloo(HOLES, W, err, N_B, G, D, exponent=1.5)
        assert fit["exponent"] == 1.5 and fit["exponent_err"] == 0.0
        pulls["C"].append((fit["C"] - 0.9) / fit["C_err"])
        pulls["k"].append((fit["k"] - 1.3) / fit["k_err"])
    for p, values in pulls.items():
        assert abs(np.mean(values)) < 0.5 and 0.75 < np.std(values) < 1.3, p
    for _ in range(5):
        W, err = synthetic(rng, b=1.0)
        wrong = beverloo.fit_beverloo(HOLES, W, err, N_B, G, D, exponent=1.5)
        right = beverloo.fit_beverloo(HOLES, W, err, N_B, G, D)
        assert wrong["chi2_dof"] > 5 and right["chi2_dof"] < 4
        assert right["exponent"] == pytest.approx(1.0, abs=4 * right["exponent_err"])


def test_errors_scale_with_a_scatter_beyond_the_error_bars():
    """Points scattered three times as far as their stated errors: the
    errors are scaled up by sqrt(chi^2/dof), and with them the pulls of C,
    k and the exponent over 200 realisations have a width near 1 (0.75 to
    1.3), where the stated errors alone give about 3 (above 2). The width is
    the median |pull| over its normal value 0.674: a scale read from 4
    degrees of freedom makes the pulls Student's t on 4, whose tails
    inflate a standard deviation. With the scatter as stated the scale
    stays near 1."""
    rng = np.random.default_rng(17)
    truth = {"C": 0.9, "k": 1.3, "exponent": 1.5}
    pulls = {q: [] for q in truth}
    unscaled = {q: [] for q in truth}
    for _ in range(200):
        W, err = synthetic(rng, rel_noise=0.06)
        fit = beverloo.fit_beverloo(HOLES, W, err / 3.0, N_B, G, D)
        assert fit["error_scale"] == pytest.approx(np.sqrt(max(fit["chi2_dof"], 1.0)))
        for q, true in truth.items():
            pulls[q].append((fit[q] - true) / fit[f"{q}_err"])
            unscaled[q].append(pulls[q][-1] * fit["error_scale"])
    for q in truth:
        width = np.median(np.abs(pulls[q])) / 0.674
        assert 0.75 < width < 1.3, (q, width)
        assert np.median(np.abs(unscaled[q])) / 0.674 > 2.0, q
    W, err = synthetic(rng)
    assert beverloo.fit_beverloo(HOLES, W, err, N_B, G, D)["error_scale"] < 2.0


def test_a_holes_error_is_the_larger_and_unsteady_runs_are_named():
    """rate_error takes the larger of the blocked-window error and the seeds'
    scatter; unsteady_runs names the seeds whose window halves differ beyond
    their 95% interval: 2.5 errors apart, not 1.5, on a normal error; on 8
    degrees of freedom (Student's t 2.31) 2.2 errors apart is not beyond."""
    hole = {"W_err": 3.0, "W_err_over_runs": 5.0, "seeds": [11, 13, 17],
            "halves": [{"diff": 25.0, "diff_err": 10.0}, {"diff": -15.0, "diff_err": 10.0},
                       {"diff": 22.0, "diff_err": 10.0, "diff_dof": 8.0}]}
    assert beverloo.rate_error(hole) == 5.0
    assert beverloo.rate_error({"W_err": 3.0}) == 3.0
    assert beverloo.unsteady_runs(hole) == [11]
    # each half's error from 5 blocks: Welch's count of the difference's lies
    # between one half's 4 and the two halves' 8
    exits = np.sort(np.random.default_rng(2).uniform(0.0, 1.0, 2000))
    assert 4.0 <= beverloo.halves(exits, 0.0, 1.0, 5)["diff_dof"] <= 8.0


def test_the_law_is_fitted_again_without_each_hole():
    """Six holes on the 3/2 law but the widest, whose rate is 20% low: the
    free fit's exponent falls below 3/2, and without the widest hole it is
    3/2 again within two errors; one entry per hole left out."""
    a = np.array([5.0, 7.0, 10.0, 14.0, 20.0, 30.0])
    W = beverloo.beverloo(a, 0.9, 1.0, 1.5, N_B, G, D)
    W[-1] *= 0.8
    holes = [{"a_over_D": x, "W": w, "W_err": 0.01 * w, "n_b": N_B, "v0": 1.0, "v0_err": 0.01}
             for x, w in zip(a, W)]
    law = beverloo.law(holes, G, D)
    assert law["free"]["exponent"] < 1.5 - 2 * law["free"]["exponent_err"]
    assert [w["a_left_out"] for w in law["free_without"]] == list(a)
    last = law["free_without"][-1]
    assert abs(last["exponent"] - 1.5) < 2 * last["exponent_err"]


def test_linearised_beverloo():
    """W^(2/3) is a straight line in a under the 3/2 law: its slope and
    intercept give C and k."""
    W = beverloo.beverloo(HOLES, 0.8, 2.0, 1.5, N_B, G, D)
    lin = beverloo.linearised(HOLES, W, 0.01 * W, N_B, G, D)
    assert lin["C"] == pytest.approx(0.8, rel=1e-6)
    assert lin["k"] == pytest.approx(2.0, rel=1e-6)


# ---- synthetic: the block error ---------------------------------------------
def poisson_exits(rng, rate, T):
    return np.sort(rng.uniform(0.0, T, rng.poisson(rate * T)))


def clumped_exits(rng, rate, T, mean_clump=4.0):
    """Exits in clumps (geometric sizes, mean 4) at Poisson times: counts
    fluctuate sqrt(E[s^2]/E[s]) ~ 2.6 times more than Poisson."""
    times = poisson_exits(rng, rate / mean_clump, T)
    sizes = rng.geometric(1.0 / mean_clump, len(times))
    return np.sort(np.repeat(times, sizes) + rng.uniform(0, 1e-4, sizes.sum()))


@pytest.mark.parametrize("kind", ["poisson", "clumped"])
def test_block_error_matches_scatter(kind):
    """Over 400 independent samples the mean block error is within 15% of
    the standard deviation of the flow rates, for Poisson exits and for
    clumped ones, where counting statistics (sqrt(n)/T) underestimate the
    scatter by more than 40%; the mean rate is the true one."""
    rng = np.random.default_rng(3)
    rate, T = 800.0, 0.5
    make = poisson_exits if kind == "poisson" else clumped_exits
    W, errs, naive = [], [], []
    for _ in range(400):
        t = make(rng, rate, T)
        w, e = beverloo.flow_rate(t, 0.0, T, n_blocks=10)
        W.append(w)
        errs.append(e)
        naive.append(np.sqrt(len(t)) / T)
    scatter = np.std(W, ddof=1)
    assert np.mean(errs) == pytest.approx(scatter, rel=0.15)
    assert np.mean(W) == pytest.approx(rate, rel=3 * scatter / rate / np.sqrt(400) + 1e-3)
    if kind == "clumped":
        assert np.mean(naive) < 0.6 * scatter


def test_pooled_rate_and_halves():
    """Pooled over runs, W is all exits over all time and its error
    shrinks as 1/sqrt(runs); halves of a steady flow agree, a flow that
    doubles halfway does not."""
    rng = np.random.default_rng(5)
    runs = [poisson_exits(rng, 500.0, 1.0) for _ in range(4)]
    pooled = beverloo.pooled_flow_rate(runs, [(0.0, 1.0)] * 4)
    assert pooled["W"] == pytest.approx(sum(len(t) for t in runs) / 4.0)
    one = beverloo.flow_rate(runs[0], 0.0, 1.0)[1]
    assert pooled["W_err"] == pytest.approx(one / 2.0, rel=0.5)
    steady = beverloo.halves(runs[0], 0.0, 1.0)
    assert abs(steady["diff"]) < 4 * steady["diff_err"]
    ramp = np.concatenate([poisson_exits(rng, 500.0, 0.5),
                           0.5 + poisson_exits(rng, 1000.0, 0.5)])
    change = beverloo.halves(ramp, 0.0, 1.0)
    assert change["diff"] > 4 * change["diff_err"]


# ---- synthetic: the outlet profiles -------------------------------------------
def test_a_power_law_fit_says_whether_the_points_follow_it():
    """Points on y = 2 x^0.5 with 1% errors, scattered by those errors: the
    fit recovers beta and holds the law (chi2 probability above 5%); the
    same points scattered by ten times their errors reject it."""
    rng = np.random.default_rng(11)
    x = np.linspace(1.0, 10.0, 8)
    err = 0.01 * 2 * np.sqrt(x)
    fair = beverloo.power_law_fit(x, 2 * np.sqrt(x) + err * rng.standard_normal(8), err)
    assert fair["beta"] == pytest.approx(0.5, abs=3 * fair["beta_err"])
    assert fair["dof"] == 6 and fair["consistent"] and fair["chi2_p"] > 0.05
    wild = beverloo.power_law_fit(x, 2 * np.sqrt(x) + 10 * err * rng.standard_normal(8), err)
    assert not wild["consistent"] and wild["chi2_p"] < 1e-6


def test_packing_profile_of_a_row():
    """A row of disks on y = 0, centres s apart, covers D/s of the line;
    the same row lifted by y covers 2 sqrt(R^2 - y^2)/s."""
    R, s = 0.5 * D, 1.25 * D
    x = np.arange(0.0, 200 * s, s)
    bins = np.linspace(20 * s, 180 * s, 9)
    assert np.allclose(beverloo.packing_profile(x, 0 * x, R, 1, bins), D / s, rtol=1e-9)
    y = 0.6 * R
    phi = beverloo.packing_profile(x, y + 0 * x, R, 1, bins)
    assert np.allclose(phi, 2 * np.sqrt(R ** 2 - y ** 2) / s, rtol=1e-9)


def test_velocity_profile_and_scaling():
    """v0 of v0 sqrt(1 - xi^2) is recovered from noisy disks, and the power
    law of v0 against A finds the exponent 1/2 of sqrt(g A)."""
    rng = np.random.default_rng(9)
    bins = np.linspace(-1, 1, 21)
    v0s, errs, A = [], [], np.array([5, 10, 20, 30]) * D
    for width in A:
        v0 = 1.3 * np.sqrt(G * width)
        xi = rng.uniform(-1, 1, 20000)
        vy = -(beverloo.arch_profile(xi, v0) + rng.normal(0, 0.1 * v0, xi.size))
        prof = beverloo.velocity_profile(xi, np.zeros_like(xi), vy, 0.5 * D, bins)
        got, err = beverloo.fit_centre_velocity(prof["xi"], prof["v"], prof["v_err"])
        assert got == pytest.approx(v0, abs=4 * err)
        v0s.append(got)
        errs.append(err)
    scaling = beverloo.power_law_fit(A, np.array(v0s), np.array(errs))
    assert scaling["beta"] == pytest.approx(0.5, abs=4 * scaling["beta_err"])
    assert scaling["beta_err"] < 0.02


# ---- the silo deck -------------------------------------------------------------
# the overlaps every 4 steps, 5 samples of each 20-step contact: each
# contact's peak read within 5% (cos 18 deg), at a third of the cost of
# sampling every step
SMALL = dict(N=1000, width=25, a=10, frames_per_t=20, overlap_every=4)
T_RUN, T_SKIP = 0.6, 0.2


@pytest.fixture(scope="module")
def silo(shared_scene):
    """silo(engine, t_run) -> SiloRun of the small silo, each run once."""
    cache = {}

    def _run(engine, t_run=T_RUN, np_ranks=1):
        key = (engine, t_run, np_ranks)
        if key not in cache:
            rundir = shared_scene("silo", engine, np_ranks, t_run=t_run, **SMALL)
            cache[key] = beverloo.load(rundir)
        return cache[key]
    return _run


def check_frames(run, traj):
    """Every disk of every frame is in play or parked, and the disks parked
    in a frame are the exits logged before it less the disks fed back by
    then (a frame is written at a check, before that check's exits are
    parked and fed: the counts of the check before it)."""
    assert np.all(np.isin(traj.types, (1, 2)))
    log_steps = np.rint(run.log["t"] / run.model["dt"]).astype(int)
    for k in range(traj.n_frames):
        before = np.flatnonzero(log_steps < traj.steps[k])
        fed = int(run.log["n_inserted"][before[-1]]) if before.size else 0
        exited = int(np.sum(run.exits.step < traj.steps[k]))
        assert int(np.sum(traj.types[k] == 2)) == exited - fed, traj.steps[k]


def check_bookkeeping(run):
    """Conservation and overlap checks shared by both engines."""
    N = run.N
    assert N >= SMALL["N"]
    # beverloo.load has checked N at every check; every frame too:
    traj = trajectory.read_dump(run.path / "traj.dump", same_disks=False)
    assert traj.n_atoms == N and traj.n_frames >= 5
    check_frames(run, traj)
    parked = (traj.types == 2).sum(axis=1)
    # the head is constant: fewer than one row's worth out of play at a time
    assert parked.max() < run.scene["per_row"]
    # disks were fed back: all exits but those parked now came back as rows
    out, fed = int(run.result["n_out"]), int(run.result["n_inserted"])
    assert out > 100 and fed == out - int(run.result["n_parked"])
    assert int(run.result["feed_skipped"]) == 0
    # no overlap beyond the contact model's tolerance (SMALL's sampling)
    tol = run.model["overlap_tol"] * run.model["D"]
    assert run.overlap["disk_disk"].max() < tol
    assert run.overlap["disk_wall"].max() < tol
    # the rows laid do not overlap anything: in every frame, no two disks in
    # play closer than D (1 - tol)
    from scipy.spatial import cKDTree
    for pos, ty in zip(traj.pos, traj.types):
        p = pos[ty == 1]
        d, _ = cKDTree(p).query(p, k=2)
        assert d[:, 1].min() > run.model["D"] - tol
    # every exit crossed the hole
    assert np.all((run.exits.x > run.scene["hole_lo"]) & (run.exits.x < run.scene["hole_hi"]))


def test_silo_conserves_disks_and_does_not_overlap(silo):
    check_bookkeeping(silo("lammps"))


def test_silo_flow_is_steady(silo):
    """First and second half of [T_SKIP, T_RUN]: rates within 3 standard
    errors (time blocks) and within 20%."""
    run = silo("lammps")
    half = beverloo.halves(run.exits.t, T_SKIP, run.t_end)
    assert abs(half["diff"]) < 3 * half["diff_err"], half
    assert abs(half["diff"]) < 0.2 * half["W1"], half
    row = beverloo.run_summary(run, T_SKIP)
    assert row["n_exits"] > 200
    # the outlet profiles are finite where disks pass, and the exits through
    # the outlet agree with the rate to within 25% (profiles and count)
    assert np.all(np.isfinite(row["v_profile"][2:-2])) and row["v0"] > 0
    assert row["W_from_profiles"] == pytest.approx(row["W"], rel=0.25)


def test_silo_two_ranks(silo):
    """On 2 ranks (LAMMPS: tiled, rcb) the bookkeeping holds and the flow
    rate over [0.1, 0.3] T is that of 1 rank within 15%."""
    two = silo("lammps", t_run=0.3, np_ranks=2)
    check_bookkeeping(two)
    assert two.record["np"] == 2
    one = silo("lammps")
    w1 = beverloo.flow_rate(one.exits.t, 0.1, 0.3, 5)[0]
    w2 = beverloo.flow_rate(two.exits.t, 0.1, 0.3, 5)[0]
    assert w2 == pytest.approx(w1, rel=0.15)


def test_silo_on_liggghts(silo):
    check_bookkeeping(silo("liggghts", t_run=0.25))


def test_skipped_feeds_keep_every_disk(run_scene):
    """With the lid only 4 D above the bed, the dilating bed leaves no room
    for a new row so often that more than two rows' worth of exits wait
    below the floor; they are parked in rows (before, one row of them ran
    past the box and create_atoms silently dropped the rest), and every
    check and frame still holds every disk (beverloo.load checks it)."""
    # the scenario as found at tc/20 (at the deck's tc/10 this bed skipped
    # no feed: the skips depend on how the bed dilates, not on the step)
    rundir = run_scene("silo", "lammps", N=1000, width=25, a=10, t_run=0.3, lid_gap=4,
                       steps_per_contact=20)
    run = beverloo.load(rundir)
    table = np.loadtxt(rundir / "silo.txt", ndmin=2)
    assert int(run.result["feed_skipped"]) > 0
    assert table[:, 2].max() > 2 * run.scene["per_row"]
    traj = trajectory.read_dump(rundir / "traj.dump", same_disks=False)
    assert traj.n_atoms == run.N
    check_frames(run, traj)


def test_bad_silo_input_is_refused(run_scene, raw_engine):
    """Ranges by the schema, and the geometry by the deck's own guards,
    both before any engine starts; the engine started by hand on the deck
    refuses the geometry with the same guard."""
    for variables, message in (({"a": 1}, "a = 1 is out of range"),
                               ({"feed_gap": 0.9}, "feed_gap = 0.9 is out of range"),
                               ({"a": 30, "width": 25}, "not narrower than the box"),
                               ({"a": 12, "width": 25}, "less than min_width_over_a"),
                               ({"N": 50, "width": 25}, "too short for a steady flow")):
        with pytest.raises(schema.ParameterError, match=message):
            run_scene("silo", "lammps", **variables)
    status, out = raw_engine("silo.in", "lammps", a=30, width=25)
    assert status != 0 and "GUARD FAILED: hole width a*D" in out


# ---- the spring of a silo: from its own height (issue 23) ----------------------
def spring_of(run_scene, **variables):
    """(SILO PARAMETERS, SILO BED, CONTACT SPRING, CONTACT MODEL) of a silo
    run for a few steps."""
    rundir = run_scene("silo", "lammps", t_run=0.001, checkpoint_every_t=0, **variables)
    return tuple(trajectory.read_printed(rundir, tag) for tag in
                 ("SILO PARAMETERS", "SILO BED", "CONTACT SPRING", "CONTACT MODEL"))


def test_silo_spring_comes_from_its_height(run_scene):
    """The contact model's vmax is the free fall from the lid to the exit
    plane, sqrt(2 g (lid_y - exit_y)), whatever the hole: the exit speed
    grows with the head (figures/silo_depth.json), and the former vmax,
    1.5 sqrt(2 g a D), of the hole alone, was below the measured centre exit
    velocity of the 225 D head for every hole up to 20 D. load_layers is
    twice the whole bed (the spring holds the bed's weight applied at once,
    2 N m g, within overlap_tol D): the overlaps that breached were loads
    of 0.43-1.14 N m g on one contact at the side walls (decks/silo.in's
    header), 20-90 times the one column's weight (load_layers = rows) of
    the former derivation. A deeper bed gets the faster vmax and the
    stiffer spring; two holes of one bed the same spring."""
    shallow = spring_of(run_scene, N=600, width=25, a=6)
    wide_hole = spring_of(run_scene, N=600, width=25, a=10)
    deep = spring_of(run_scene, N=1200, width=25, a=6)
    for scene, bed, spring, model in (shallow, wide_hole, deep):
        g, m, delta = model["g"], model["m"], model["overlap_tol"] * model["D"]
        assert scene["fall_height"] == pytest.approx(scene["lid_y"] - scene["exit_y"], rel=1e-9)
        assert model["vmax"] == pytest.approx(np.sqrt(2 * g * scene["fall_height"]), rel=1e-9)
        assert scene["bed_disks"] >= bed["N_disks"]
        assert scene["load_layers"] == 2 * scene["bed_disks"]
        assert spring["kn"] * delta >= 2 * bed["N_disks"] * m * g
        assert spring["kn"] >= m * (model["vmax"] / delta) ** 2 * (1 - 1e-9)
    assert wide_hole[3]["vmax"] == shallow[3]["vmax"] and wide_hole[3]["kn"] == shallow[3]["kn"]
    assert deep[3]["vmax"] > shallow[3]["vmax"] and deep[2]["kn"] > shallow[2]["kn"]


# a bed 103 rows deep over a hole it jams: its weight rests on a few contacts
JAMMED = dict(N=4000, width=40, a=3, steps_per_contact=10, t_run=0.3, overlap_every=10,
              checkpoint_every_t=0)


@pytest.mark.slow
def test_jammed_bed_stays_within_tolerance(run_scene):
    """4017 disks 40 D wide (103 rows) over a 3 D hole, which they jam
    within 0.1 T: the bed's weight rests on a few contacts by the walls.
    With the former derivation (vmax = 1.5 sqrt(2 g a D) = 4.02 L/T,
    load_layers = rows = 103, given as inputs) its largest overlap was 1.42
    overlap_tol at t = 0.20-0.25 T (sampled every 10 steps): a breach, which
    fails the run. With the spring from the silo's height the run finishes
    and its largest overlap stays within overlap_tol (0.13 measured)."""
    rundir = run_scene("silo", "lammps", **JAMMED)
    peak = trajectory.read_json(rundir / "done.json")["peak_overlap"]
    assert peak["samples"] > 1000 and not peak["breach"]
    assert max(peak["disk_disk_over_D"], peak["disk_wall_over_D"]) < peak["overlap_tol"]


# ---- a killed silo resumes from its checkpoint --------------------------------
T_KILL = 0.1    # kill once a checkpoint at or after this time exists


def kill_after_checkpoint(rundir, engine, variables, t_kill=T_KILL, timeout=600):
    """Start the runner on the small silo, SIGKILL it and its engine as soon
    as checkpoint.in holds a state at t >= t_kill, and return that
    checkpoint. Then leave behind what a run killed a little later would
    have: a row of silo.txt and a traj.dump frame past the checkpoint, the
    frame cut short."""
    args = [sys.executable, "-m", "workflow.run", str(REPO / "decks" / "silo.in"),
            str(rundir), "--quiet", "--engine", engine]
    for k, v in variables.items():
        args += ["-v", k, str(v)]
    proc = subprocess.Popen(args, start_new_session=True, stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL)
    deadline = time.time() + timeout
    try:
        while True:
            ck = checkpoint.read(rundir) if (rundir / checkpoint.CHECKPOINT).exists() else None
            if ck and ck["t"] >= t_kill:
                break
            assert proc.poll() is None, "the run ended before its checkpoint"
            assert time.time() < deadline
            time.sleep(0.05)
    finally:
        # a crash takes the engine down with its runner: the runner's group
        # and every process of the engine's session (an mpirun's ranks sit
        # in process groups of their own: LIGGGHTS's outlived a kill of
        # mpirun's group and wrote a later checkpoint)
        pidfile = rundir / runner.ENGINE_PID
        session = int(pidfile.read_text()) if pidfile.exists() else None
        try:
            os.killpg(proc.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
        proc.wait()
        if session is not None:
            assert runner.end_session(session), f"the engine's session {session} lives on"
    assert not (rundir / runner.DONE).exists()
    with open(rundir / "silo.txt", "a") as f:
        f.write(f"{ck['t'] + 0.01} 1 2 3 4 5 6\n")
    with open(rundir / "traj.dump", "a") as f:
        f.write(f"ITEM: TIMESTEP\n{ck['step'] + 1000}\nITEM: NUMBER OF ATOMS\n1008\n"
                "ITEM: BOX BOUNDS pp pp pp\n0 1\n0 1\n-0.5 0.5\nITEM: ATOMS id type x y\n1 1 0.")
    return ck


@pytest.mark.parametrize("engine", ["lammps", "liggghts"])
def test_killed_silo_resumes(silo, tmp_path, engine):
    """Killed after its checkpoint at t >= 0.1 and run again, the small silo
    goes on from that checkpoint: its outputs carry every check once and
    in order (none lost, none twice, nothing the killed run left past the
    checkpoint), every disk is kept and every exit logged once
    (check_bookkeeping), the checkpoint files are gone, and the rate over
    [0.1, 0.25] T is that of the uninterrupted run within 15%."""
    t_run = 0.25
    variables = {**SMALL, "t_run": t_run, "checkpoint_every_t": 0.05}
    rundir = tmp_path / f"silo-{engine}"
    ck = kill_after_checkpoint(rundir, engine, variables)
    runner.run(REPO / "decks" / "silo.in", rundir, engine, 1,
               {k: str(v) for k, v in variables.items()}, echo=None)
    run = beverloo.load(rundir)
    assert run.record["resumed_from"] == {"step": ck["step"], "t": ck["t"]}
    check_bookkeeping(run)
    table = np.loadtxt(rundir / "silo.txt", ndmin=2)
    steps = table[:, 0] / run.model["dt"]
    assert np.allclose(np.diff(steps), run.scene["exit_every"], rtol=1e-6)
    assert len(table) == run.scene["checks"]
    assert len(np.unique(run.exits.id)) == len(run.exits.id) == int(run.result["n_out"])
    traj = trajectory.read_dump(rundir / "traj.dump", same_disks=False)
    assert traj.n_frames >= 2 and np.all(np.diff(traj.steps) > 0)
    assert not (rundir / checkpoint.CHECKPOINT).exists()
    assert not list(rundir.glob("checkpoint_*.data"))
    whole = silo(engine, t_run=T_RUN if engine == "lammps" else t_run)
    w_whole = beverloo.flow_rate(whole.exits.t, 0.1, t_run, 5)[0]
    w_resumed = beverloo.flow_rate(run.exits.t, 0.1, t_run, 5)[0]
    assert w_resumed == pytest.approx(w_whole, rel=0.15)


def test_rate_ratios_take_the_larger_baseline_error_and_resolve_at_95_percent():
    baseline = [{"a_over_D": 7.0, "W": 100.0, "W_err": 1.0, "W_err_over_runs": 4.0},
                {"a_over_D": 14.0, "W": 200.0, "W_err": 2.0, "W_err_over_runs": 1.0}]
    control = [{"a_over_D": 7.0, "W": 104.0, "W_err": 3.0},
               {"a_over_D": 14.0, "W": 240.0, "W_err": 2.0},
               {"a_over_D": 30.0, "W": 900.0, "W_err": 9.0}]   # no baseline: left out
    r7, r14 = beverloo.rate_ratios(baseline, control)
    assert r7["W_baseline_err"] == 4.0 and r14["W_baseline_err"] == 2.0
    assert r7["ratio"] == pytest.approx(1.04)
    assert r7["ratio_err"] == pytest.approx(1.04 * np.hypot(3 / 104, 4 / 100))
    assert not r7["resolved_from_1"]          # 0.04 against 1.96 * 0.052
    assert r14["resolved_from_1"] and r14["ratio"] == pytest.approx(1.2)


def test_head_dependence_of_the_exit_velocity():
    """A fluid's v0 = sqrt(2 g h) is fitted as Torricelli's slope, and
    resolved; a v0 that scatters about a constant (a granular silo's) has
    a slope whose 95% interval holds 0, and its heads' spread is v0's
    standard deviation over its mean and over the error bars."""
    g, h = 40.0, np.array([0.5, 1.0, 2.0, 4.0])
    fluid = beverloo.head_dependence(h, np.sqrt(2 * g * h) * (1 + 1e-3 * np.array([1, -1, 1, -1])),
                                     np.full(4, 0.01), g)
    assert fluid["slope_over_torricelli"] == pytest.approx(1.0, abs=3e-3)
    assert fluid["slope_resolved"] and fluid["slope_dof"] == 2
    lo, hi = fluid["slope_interval"]
    assert lo < fluid["slope_v0_vs_sqrt_h"] < hi and lo > 0
    v0 = np.array([4.5, 4.9, 4.6, 4.8])
    flat = beverloo.head_dependence(h, v0, np.array([0.02, 0.04, 0.03, 0.04]), g)
    assert not flat["slope_resolved"]
    assert flat["slope_interval"][0] < 0 < flat["slope_interval"][1]
    sd = np.std(v0, ddof=1)
    assert flat["v0_spread"]["over_mean"] == pytest.approx(sd / v0.mean())
    assert flat["v0_spread"]["over_error_bars"] == pytest.approx([sd / 0.04, sd / 0.02])
    two = beverloo.head_dependence(h[:2], v0[:2], np.full(2, 0.02), g)
    assert np.isnan(two["slope_v0_vs_sqrt_h"]) and not two["slope_resolved"]


def test_paired_differences_judge_two_models_by_the_heads_own_scatter():
    """The control is 3% faster at every head, give or take 0.5%: resolved
    at 95% and Bonferroni's 97.5%, and not within a 1% tolerance; one equal
    to the baseline within 0.1% is within it and resolves nothing. Heads
    are matched by N (a head the control lacks is left out)."""
    base = [{"N": n, "v0": 4.0, "W": 900.0} for n in (2500, 5000, 10000, 20000, 40000)]
    faster = [{"N": n, "v0": 4.0 * (1.03 + d), "W": 900.0 * (1.03 - d)}
              for n, d in zip((2500, 5000, 10000, 20000), (0.005, -0.005, 0.004, -0.004))]
    pd = beverloo.paired_differences(base, faster, tolerance=0.01)
    assert [r["N"] for r in pd["rows"]] == [2500, 5000, 10000, 20000]
    assert pd["rows"][0]["v0"] == pytest.approx(0.035)
    assert pd["v0"]["mean"] == pytest.approx(0.03) and pd["v0"]["n"] == 4
    assert pd["resolved"] == ["v0", "W"] == pd["jointly_resolved"]
    assert pd["joint_level"] == pytest.approx(0.975) and not pd["within"]
    alike = [{"N": p["N"], "v0": p["v0"] * (1 + 1e-3 * s), "W": p["W"] * (1 - 1e-3 * s)}
             for p, s in zip(base, (1, -1, 1, -1))]
    pd = beverloo.paired_differences(base, alike, tolerance=0.01)
    assert pd["within"] and pd["resolved"] == [] == pd["jointly_resolved"]

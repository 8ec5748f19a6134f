"""The hopper: the floor's hole, exits, conservation, and the paper's fig 6
observables on both engines.

Measured, frictionless disks, e = 0.95, g = 40, the paper's 900-disk bed:
in the steady stage the exit velocity falls with the fill height at about
0.3-0.4 of Torricelli's rate (slope of v against sqrt(h) 2.6-3.5 against
sqrt(2 g) = 8.9): much weaker than a fluid, not zero as the paper says for
its hard disks. The tests bound the slope at half of Torricelli's.
"""
import numpy as np
import pytest

from analysis import hopper, trajectory
from conftest import ENGINES, SEEDS, run_notebook
from workflow import schema

T_MAX = 0.8  # long enough for the steady stage of a 10 D hole (t ~ 0.1-0.9)


@pytest.fixture(scope="module")
def discharge(shared_scene):
    """discharge(engine, a, seed, np) -> HopperRun, each run once."""
    cache = {}

    def _run(engine, a=10, seed=SEEDS[0], np=1, t_max=T_MAX):
        key = (engine, a, seed, np, t_max)
        if key not in cache:
            rundir = shared_scene("hopper", engine, np, bed={"seed": seed}, a=a,
                                  t_max=t_max)
            cache[key] = hopper.load(rundir)
        return cache[key]
    return _run


@pytest.mark.parametrize("engine", ENGINES)
def test_floor_with_hole(run_scene, engine):
    """Beside the hole a disk bounces with e; over the middle it falls
    through untouched; at the edge it rebounds from the corner, along the
    normal from the corner to its centre."""
    rundir = run_scene("floor_probe", engine, a=10, v=3.0, offset=0.3)
    record, traj = trajectory.load_run(rundir)
    model = trajectory.read_printed(rundir, "CONTACT MODEL")
    v0, v1 = traj.vel[0], traj.vel[-1]
    # 1: a floor collision; single-collision phase error < 0.5% (test_contact)
    assert v1[0, 1] / -v0[0, 1] == pytest.approx(model["e"], rel=5e-3)
    assert v1[0, 0] == pytest.approx(0.0, abs=1e-9)
    # 2: through the hole, below the exit plane, unchanged
    assert np.allclose(v1[1], v0[1])
    assert traj.pos[-1, 1, 1] < -0.5 * model["D"]
    # 3: the corner: normal at asin(offset) from the vertical
    n = np.array([0.3, np.sqrt(1 - 0.3**2)])
    expected = v0[2] - (1 + model["e"]) * (v0[2] @ n) * n
    assert v1[2, 1] > 0 and v1[2, 0] > 0  # up, and away from the edge
    assert np.allclose(v1[2], expected, atol=0.03 * np.linalg.norm(v0[2]))


@pytest.mark.parametrize("engine", ENGINES)
def test_exit_velocity_independent_of_depth(discharge, engine):
    row = hopper.steady_summary(discharge(engine))
    assert row["steady_fraction"] > 0.4  # the steady stage carries the flow
    assert abs(row["depth_slope"]) < 0.5 * row["torricelli_slope"], row


def test_exit_velocity_grows_with_the_hole(discharge):
    rows = [hopper.steady_summary(discharge("lammps", a=a)) for a in (7, 10, 12)]
    v = [r["v_mean"] for r in rows]
    sem = [r["v_sem"] for r in rows]
    assert v[0] + 2 * sem[0] < v[1] and v[1] < v[2] + 2 * sem[2], v
    # sqrt(g a) scaling: the paper's own numbers give 1.04-1.10 with g = 40
    for r in rows:
        assert 0.8 < r["v_over_sqrt_ga"] < 1.6, r


@pytest.mark.parametrize("engine", ENGINES)
def test_conservation(discharge, engine):
    """hopper.load checks every frame: in play + out = N, the parked disks
    are exactly the logged ones, none twice; here also that disks left, and
    that the last frame holds every exit logged before its step (the disks
    logged at that very step are parked just after it is written)."""
    run = discharge(engine)
    assert len(run.exits) > 200
    assert run.out[-1] == np.sum(run.exits.step < run.traj.steps[-1])
    assert np.all(np.diff(run.out) >= 0)
    assert np.all(run.exits.t > 0) and np.all(np.diff(run.exits.t) >= 0)
    # every exit crossed the hole itself
    assert np.all((run.exits.x > run.scene["hole_lo"]) &
                  (run.exits.x < run.scene["hole_hi"]))


def test_parked_disks_stay_where_they_were_parked_at_rest(discharge):
    """LAMMPS integrates the disks in play only (decks/lammps/moving_group.in):
    a parked disk sits at the deck's y_park with no velocity in every
    frame after its parking (integrated with its force zeroed, it had
    drifted by half a step of gravity at the start of every chunk)."""
    run = discharge("lammps")
    parked = run.traj.types == hopper.PARKED
    assert parked.sum() > 1000
    assert np.allclose(run.traj.pos[..., 1][parked], run.scene["y_park"], rtol=0.0, atol=1e-12)
    assert np.all(run.traj.vel[parked] == 0.0)


def test_two_ranks(discharge):
    """Under MPI each exit is logged once (load checks it) and the
    statistics are those of one rank."""
    one = hopper.steady_summary(discharge("lammps"))
    two = hopper.steady_summary(discharge("lammps", np=2))
    assert two["v_mean"] == pytest.approx(one["v_mean"], rel=0.1)
    assert two["rate"] == pytest.approx(one["rate"], rel=0.15)


def test_engines_agree(discharge):
    """Mean exit velocity within 10% and rate within 15% at a = 10 D,
    averaged over two settled beds per engine (two seeds)."""
    summary = {e: [hopper.steady_summary(discharge(e, seed=s)) for s in SEEDS]
               for e in ENGINES}
    v = {e: np.mean([r["v_mean"] for r in rows]) for e, rows in summary.items()}
    rate = {e: np.mean([r["rate"] for r in rows]) for e, rows in summary.items()}
    assert v["liggghts"] == pytest.approx(v["lammps"], rel=0.10), summary
    assert rate["liggghts"] == pytest.approx(rate["lammps"], rel=0.15), summary


def test_bad_hole_is_refused(run_scene):
    """The schema refuses a hole no wider than a disk, and the deck's guard
    one as wide as the box (it needs D and L), both before anything runs
    (the bed is not settled first)."""
    with pytest.raises(schema.ParameterError, match="no wider than one disk"):
        run_scene("hopper", "lammps", a=1)
    with pytest.raises(schema.ParameterError, match="not narrower than the box"):
        run_scene("hopper", "lammps", bed={"side": 10}, a=40)


def test_missing_or_truncated_outputs(discharge, tmp_path):
    src = discharge("lammps").path  # a finished run, to damage a copy of
    for name in ("done.json", "screen.log", "traj.dump"):
        (tmp_path / name).write_bytes((src / name).read_bytes())
    with pytest.raises(trajectory.DataError, match="exits.dump: missing exit log"):
        hopper.load(tmp_path)
    lines = (src / "exits.dump").read_text().splitlines(True)
    cut = next(k for k in range(len(lines) - 1, 0, -1)
               if lines[k - 1].startswith("ITEM: ATOMS") and lines[k][0].isdigit())
    (tmp_path / "exits.dump").write_text("".join(lines[:cut]))
    with pytest.raises(trajectory.DataError, match="exits.dump: truncated"):
        hopper.load(tmp_path)


def test_notebook_runs(discharge):
    out = run_notebook("hopper.py", HOPPER_RUN=str(discharge("lammps").path))
    assert "steady stage: v =" in out


def test_exit_crossing_extrapolation():
    """A free fall logged below the hole goes back to its crossing of y = 0
    exactly; a disk slower than any free fall from y = 0 (held back by the
    hole's edge) is taken back at its logged speed; a rising one is an
    error."""
    g, dt, v0, s_true = 40.0, 1e-5, 1.5, 0.004
    y = -(v0 * s_true + 0.5 * g * s_true**2)
    vy = -(v0 + g * s_true)
    slow_y, slow_vy = -0.02, -0.5                     # 0.25 - 1.6 < 0
    log = np.array([[1000, 7, 0.5, y, 0.1, vy],
                    [1000, 8, 0.5, slow_y, 0.0, slow_vy]])
    exits = hopper.exits_at_crossing(log, dt, g)
    t = dict(zip(exits.id, exits.t))
    assert t[7] == pytest.approx(1000 * dt - s_true, rel=1e-9)
    assert t[8] == pytest.approx(1000 * dt - slow_y / slow_vy, rel=1e-9)
    with pytest.raises(trajectory.DataError, match="not falling"):
        hopper.exits_at_crossing(np.array([[1000, 9, 0.5, -0.01, 0.0, 0.2]]), dt, g)


def test_exits_of_one_fill_height_are_binned_in_the_order_they_left():
    """The fill height is sampled frame by frame and holds still between
    some frames, so exits share heights: depth_bins (and depth_curve) put
    such ties in the order the disks left, whatever the sort's
    implementation (numpy's AVX-512 sort ordered them otherwise and moved
    fig 1's bins from one machine to another)."""
    from types import SimpleNamespace
    frames = np.arange(11.0)
    heights = np.repeat([10.0, 8.0, 6.0, 4.0, 2.0, 1.0], 2)[:11]    # plateaus
    t = np.linspace(0.0, 10.0, 2001)[:-1]
    run = SimpleNamespace(exits=SimpleNamespace(t=t, speed=np.arange(t.size, dtype=float)),
                          t=frames, fill_heights=heights)
    h = np.interp(t, frames, heights)
    assert np.unique(h).size < 0.6 * t.size          # ties, many of them
    order = sorted(range(t.size), key=lambda i: (h[i], i))
    expected = [run.exits.speed[b].mean() for b in np.array_split(np.array(order), 8)]
    got = hopper.depth_bins(run, {"t1": 0.0, "t2": 10.0}, n_bins=8)
    assert got["v"] == expected


def test_first_frame_out_and_a_run_that_never_gets_there():
    """The first frame with at least the fraction out (>=, the count
    itself), and None where no frame has that many (a jam): not frame 0."""
    out = np.array([0, 10, 30, 30, 45])
    assert hopper.first_frame_out(out, 100, 0.3) == 2
    assert hopper.first_frame_out(out, 100, 0.0) == 0
    assert hopper.first_frame_out(out, 100, 0.46) is None

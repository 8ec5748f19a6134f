"""The vibration scene: both engines move the floor as y_w = A (1 - cos
omega t) and impart its velocity to a contact, the paper's stationary floor
passes on the same momentum, and a bed on it expands only above Gamma = 1."""
import numpy as np
import pytest

from analysis import trajectory, vibration
from conftest import ENGINES, SEEDS, SETTLED_D, run_notebook
from workflow import schema


@pytest.mark.parametrize("engine", ENGINES)
@pytest.mark.parametrize("floor, v_in, phase", [
    ("moving", 0.0, 0.25), ("moving", 2.0, 0.25),
    ("stationary", 2.0, 0.25), ("stationary", 8.0, 0.25),
    ("stationary", 8.0, 0.75), ("stationary", 2.0, 0.75)])
def test_floor_imparts_its_velocity(run_scene, engine, floor, v_in, phase):
    """A disk falling at v_in meets the floor when its velocity is
    v_w = A omega sin(2 pi phase) and leaves at e v_in + (1 + e) v_w, within
    the 0.5% of a single soft collision (tests/test_contact.py; measured
    within 0.15% of the larger term): on the moving floor and on the paper's stationary one,
    which does not move but passes on the same momentum. When that would
    send the disk down (v_in = 2 against a floor receding at 3), the
    stationary floor only stops it."""
    rundir = run_scene("floor_kick", engine, A_D=0.5, omega=200.0, floor=floor,
                      v_in=v_in, phase=phase)
    _, traj = trajectory.load_run(rundir)
    kick = trajectory.read_printed(rundir, "FLOOR KICK")
    model = trajectory.read_printed(rundir, "CONTACT MODEL")
    assert kick["v_top"] == pytest.approx(0.5 * model["D"] * 200.0)
    v = traj.vel[-1, 0]
    assert v[0] == pytest.approx(0.0, abs=1e-9)
    bounce, push = model["e"] * v_in, (1 + model["e"]) * kick["v_wall"]
    # 0.5% of the two contributions' sizes (where they nearly cancel, a
    # tolerance relative to their sum would be meaningless)
    assert v[1] == pytest.approx(max(bounce + push, 0.0), abs=5e-3 * (bounce + abs(push)))


@pytest.fixture(scope="module")
def vibrated(shared_scene):
    """vibrated(engine, A_D, omega, floor, t_run, seed, **variables) ->
    (summary, trajectory, model, scene), each run once, on the settling
    deck's bed (D = SETTLED_D: Gamma = A_D D omega^2 / g below is its)."""
    cache = {}

    def _run(engine, A_D, omega=50.0, floor="moving", t_run=0.6, seed=SEEDS[0],
             **variables):
        key = (engine, A_D, omega, floor, t_run, seed, tuple(sorted(variables.items())))
        if key not in cache:
            rundir = shared_scene("vibrate", engine, bed={"seed": seed}, D=SETTLED_D,
                                  A_D=A_D, omega=omega, floor=floor, t_run=t_run,
                                  **variables)
            cache[key] = vibration.load(rundir)
        return cache[key]
    return _run


def test_below_gamma_one_the_bed_rides_the_floor(vibrated):
    """Gamma = A omega^2 / g = 0.5 (omega = 50, the paper's): no expansion
    beyond 1%, and the centre of mass keeps its height above the floor."""
    s, traj, model, scene = vibrated("lammps", 0.27)
    assert s["Gamma"] == pytest.approx(0.506, rel=0.01)
    assert abs(s["expansion"]) < 0.01
    assert abs(s["com_expansion"]) < 0.005


def test_above_gamma_one_the_bed_expands(vibrated):
    """Gamma = 3: the bed fluidizes and expands, several times the 1% of
    Gamma = 0.5 (the paper's rule: measured 3.7%, the centre of mass 17%;
    4.4% and 18% from the second seed's bed; frictionless disks, e_t = 1,
    expand more, 9.4% and 31%, as their collisions lose less); no disk
    leaves the box."""
    s, traj, model, scene = vibrated("lammps", 1.6)
    assert s["Gamma"] == pytest.approx(3.0, rel=0.01)
    assert s["expansion"] > 0.02
    assert s["com_expansion"] > 0.1
    x, y = traj.pos[:, :, 0], traj.pos[:, :, 1]
    assert x.min() > 0 and x.max() < scene["L"]
    assert y.max() < scene["H"] and np.all(y.min(axis=1) > s["floor_y"])


def test_the_stationary_floor_cannot_start_a_bed_at_rest(vibrated, settled_bed):
    """The paper's stationary floor kicks a disk only when the disk's
    contact with it ends. At Gamma = 8 (omega = 50) a settled bed at rest on
    it stays at rest (kinetic energy per disk below 1e-4 m g D all along);
    the same bed stirred to kT = 0.1 at t = 0 is kept fluid by the kicks
    (kinetic energy above 0.1 m g D in the second half, where a bed left
    alone would have cooled to rest long before) and expands. At rest means
    at rest in the run's own spring: the bed's overlaps are those of its
    settling spring, and in a stiffer one they spring open and break floor
    contacts, each of which the floor answers with a kick; so the run takes
    the settling run's spring (its vmax and overlap_tol give the same kn)."""
    bed = trajectory.read_printed(settled_bed("lammps"), "CONTACT MODEL")
    same_spring = {"vmax": bed["vmax"], "overlap_tol": bed["overlap_tol"]}
    rest, _, model, _ = vibrated("lammps", 4.267, floor="stationary", t_run=0.3,
                                 **same_spring)
    assert model["kn"] == pytest.approx(bed["kn"], rel=1e-9)
    stirred, _, _, _ = vibrated("lammps", 4.267, floor="stationary", t_run=0.3,
                               kT_start=0.1, **same_spring)
    mgD = model["m"] * model["g"] * model["D"]
    assert rest["Gamma"] == pytest.approx(8.0, rel=0.01)
    assert rest["ke_max"] < 1e-4 * mgD
    assert stirred["ke_late"] > 0.1 * mgD
    assert stirred["expansion"] > 0.05


def test_engines_agree_on_the_expansion(vibrated):
    """Gamma = 8 (omega = 50, moving floor) on both engines, each averaged
    over the beds of two settling seeds: expansions within 3 points
    (measured 34.0% on LAMMPS, 36.0% on LIGGGHTS; one bed to the next moves
    them by about 1 point). Nearer the onset, at Gamma = 3, one bed to the
    next moves the expansion by a third (10-16%), so no single pair of runs
    there can test the engines to a few points."""
    mean = {e: np.mean([vibrated(e, 4.267, seed=s)[0]["expansion"] for s in SEEDS])
            for e in ENGINES}
    assert mean["lammps"] > 0.2
    assert abs(mean["lammps"] - mean["liggghts"]) < 0.03, mean


def test_engines_agree_on_the_collision_rate(vibrated):
    """Gamma = 3: the collision rate per disk from the contacts (z / tc) on
    both engines agrees within 20% (measured 1003 and 1012 per tau; LIGGGHTS
    counts overlaps with contact/atom/gran, its plain contact/atom would
    add the skin)."""
    lmp = vibrated("lammps", 1.6)[0]["collision_rate_mean"]
    lig = vibrated("liggghts", 1.6)[0]["collision_rate_mean"]
    assert lig == pytest.approx(lmp, rel=0.2)


@pytest.mark.parametrize("engine", ENGINES)
def test_highest_omega_keeps_overlaps_and_disks(vibrated, engine):
    """The paper's fastest floor, omega = 3000 with A = 0.1 D (Gamma = 675,
    top speed 9): the stiffness derived from that speed keeps every
    overlap, sampled every step, below the deck's tolerance overlap_tol D
    (at overlap_tol 0.01 it measured 0.66% of D on LAMMPS, 0.57% on
    LIGGGHTS; 1.3-1.5% before decks/vibrate.in doubled the floor's term
    for the squeeze of the bottom disk), and every disk stays in the box."""
    s, traj, model, scene = vibrated(engine, 0.1, 3000.0, t_run=0.05, overlap_every=1)
    assert s["Gamma"] == pytest.approx(675.0, rel=0.01)
    overlap = np.loadtxt(traj.path.parent / "overlap.txt", ndmin=2)
    assert len(overlap) > 0.9 * 0.05 / model["dt"]
    tolerance = model["overlap_tol"] * model["D"]
    assert overlap[:, 1].max() < tolerance
    assert overlap[:, 2].max() < tolerance
    assert traj.pos.shape[1] == 900
    x, y = traj.pos[:, :, 0], traj.pos[:, :, 1]
    assert x.min() > 0 and x.max() < scene["L"]
    assert y.max() < scene["H"] and np.all(y.min(axis=1) > s["floor_y"] - 0.01 * model["D"])


# ---- the analysis on synthetic beds ------------------------------------------

def test_temperature_ignores_the_bed_moving_as_a_whole():
    """Disks moving together with the floor have no granular temperature;
    adding velocity fluctuations of known variance s^2 per component gives
    kT = m s^2 (two components, m/2 each), per slab."""
    rng = np.random.default_rng(1)
    y = rng.uniform(0.0, 0.4, 20000)
    edges = vibration.height_bins(0.4, 0.03)
    rigid = np.tile([0.3, -1.2], (len(y), 1))
    count, temp = vibration.granular_temperature(y, rigid, edges)
    assert count.sum() == len(y)
    assert np.allclose(temp, 0.0)
    noisy = rigid + rng.normal(0.0, 0.5, rigid.shape)
    _, temp = vibration.granular_temperature(y, noisy, edges, m=2.0)
    assert np.allclose(temp, 2.0 * 0.25, rtol=0.1)
    assert vibration.bed_temperature(y, noisy, edges, m=2.0) == pytest.approx(0.5, rel=0.03)


def test_slab_temperatures_are_each_slabs_own_spread():
    """Against a slab-by-slab loop: disks below the first edge or above
    the last are left out, a slab with one disk or none has no
    temperature (nan), the rest have (m/2) <|v - u|^2> of their own."""
    rng = np.random.default_rng(7)
    edges = np.array([0.0, 0.1, 0.2, 0.3, 0.4])
    y = np.concatenate([rng.uniform(0.0, 0.1, 50), [0.15], rng.uniform(0.3, 0.4, 30),
                        [-0.05, 0.45]])
    vel = rng.normal(0.0, 1.0, (len(y), 2)) + [0.0, 4.0]
    count, temp = vibration.granular_temperature(y, vel, edges, m=3.0)
    assert count.tolist() == [50, 1, 0, 30]
    assert np.isnan(temp[1]) and np.isnan(temp[2])
    for k, (lo, hi) in enumerate(zip(edges[:-1], edges[1:])):
        v = vel[(y >= lo) & (y < hi)]
        if len(v) >= 2:
            assert temp[k] == pytest.approx(1.5 * np.mean(np.sum((v - v.mean(axis=0)) ** 2, axis=1)),
                                            rel=1e-12)


def test_density_profile_of_a_triangular_packing():
    """A triangular packing of 10 rows fills its slabs at close packing,
    n / n_c = 1 within 5%, and the slabs above it are empty."""
    from types import SimpleNamespace
    D, width = 0.03, 0.9
    rows = [(i * D + 0.5 * D * (j % 2) + 0.25 * D, 0.5 * D + j * D * np.sqrt(3) / 2)
            for j in range(10) for i in range(30)]
    pos = np.array(rows)[None]
    traj = SimpleNamespace(pos=pos, vel=np.zeros_like(pos))
    top = 10 * D * np.sqrt(3) / 2
    prof = vibration.profiles(traj, np.zeros(1), np.array([0]), D, width, 1.5 * top,
                              bin_D=np.sqrt(3) / 2)
    inside = prof["y"] < top - D
    assert np.allclose(prof["density"][inside], 1.0, atol=0.05)
    assert np.all(prof["density"][prof["y"] > top + D] == 0.0)


def test_truncated_record_is_refused(tmp_path):
    """A vibrate.txt cut short (a line with missing columns) is refused."""
    from analysis.trajectory import DataError
    f = tmp_path / "vibrate.txt"
    f.write_text("# t floor_y floor_vy ke_per_disk y_cm contacts_per_disk\n"
                 "0 0 0 0 0.3 4\n0.01 0.001 0.1\n")
    with pytest.raises(DataError, match="truncated"):
        vibration.read_record(f)


def test_notebook_runs_on_a_fluidized_bed(vibrated):
    """notebooks/vibration.py reads the Gamma = 3 run and its profiles hold
    every disk."""
    s, traj, model, scene = vibrated("lammps", 1.6)
    out = run_notebook("vibration.py", VIBRATE_RUN=str(traj.path.parent))
    assert "disks in the averaged profile: 900.0 of 900" in out


def test_contacts_that_begin_are_counted_once():
    """Collisions counted as events: a pair seen in consecutive frames is one
    contact; seen again after a gap it is a new one; the ids' order does not
    matter."""
    frames = [np.array([[1, 2]]), np.array([[2, 1], [3, 4]]), np.array([[3, 4]]),
              np.empty((0, 2)), np.array([[1, 2], [4, 3]])]
    assert vibration.contacts_begun(frames).tolist() == [1, 0, 0, 2]
    # 3 contacts begun over 4 frame intervals of 0.5, between 4 disks: each
    # involves two disks
    assert vibration.collision_events_rate(frames, 0.5, 4) == pytest.approx(2 * 3 / (4 * 2.0))


def test_the_disks_fallen_through_the_hole_are_not_the_beds():
    """A disk R or more below the floor, in the last frame at or before the
    window's start, has left the bed: its pairs are dropped and it is not
    counted among the bed's disks; a frame after the start is not read."""
    from types import SimpleNamespace
    D = 0.02
    ids = np.array([[7, 8, 9, 10]] * 3)
    y = np.array([[0.3, 0.2, -0.5 * D, -0.1],       # 9 at -R: out; 10 below: out
                  [0.3, -0.2, -0.3, -0.1],          # 8 falls later: still the bed's
                  [0.3, 0.2, -0.3, -0.1]])
    pos = np.stack([np.zeros_like(y), y], axis=2)
    traj = SimpleNamespace(steps=np.array([100, 200, 300]), pos=pos, frame_ids=ids)
    floor_y = np.zeros(3)
    assert sorted(vibration.fallen_ids(traj, floor_y, D, 150).tolist()) == [9, 10]
    assert sorted(vibration.fallen_ids(traj, floor_y, D, 100).tolist()) == [9, 10]
    assert sorted(vibration.fallen_ids(traj, floor_y + 0.25, D, 250).tolist()) == [8, 9, 10]
    frames = [np.array([[7, 8], [9, 10]]), np.array([[8, 7], [7, 10]]), np.empty((0, 2))]
    kept = vibration.bed_pairs(frames, [9, 10])
    assert [k.tolist() for k in kept] == [[[7, 8]], [[8, 7]], []]


@pytest.mark.parametrize("engine", ENGINES)
def test_collision_events_on_both_engines(vibrated, engine):
    """A fluidized bed (Gamma = 8, stirred): the collisions counted as events
    over the last period of the floor come at a rate of the same order as
    the vibrate.txt column's over the run's second half (soft disks: z / tc,
    in a dilute gas a contact lasts tc; hard disks: the engine's own counts).
    Soft engines count the contacts that begin in pair frames sampled every
    half contact (LAMMPS property/local, LIGGGHTS pair/gran/local); edmd
    counts its collisions. The window is one whole period: a shorter one
    sees one phase of the cycle, whose rate differs several times from the
    mean (the floor's impact sets off a burst)."""
    omega = 73.0
    s, traj, model, scene = vibrated(engine, 3.0, omega=omega, t_run=0.3, kT_start=0.5,
                                     contacts_window=round(2 * np.pi / omega, 4))
    rundir = traj.path.parent
    if not model.get("hard"):
        _, frame_dt, _, _ = vibration.read_contact_pairs(rundir)
        assert frame_dt <= 0.5 * model["tc_dd"] * 1.05
    rate, n_bed = vibration.window_collision_rate(rundir, traj, s["floor_y"], model["D"])
    assert n_bed == traj.n_atoms        # no hole: every disk is the bed's
    assert 0.3 < rate / s["collision_rate_mean"] < 3.0, (rate, s["collision_rate_mean"])


@pytest.mark.parametrize("engine", ENGINES)
def test_a_floor_with_a_hole_loses_disks_into_the_catch_floor(shared_scene, engine):
    """The paper's omega = 3000 run had a 5 D hole in its stationary floor:
    disks fall through it, land on the catch floor 0.3 L below and leave the
    bed; every disk stays in the box, and the bed's observables count only
    the disks above the floor."""
    rundir = shared_scene("vibrate", engine, a=5, floor="stationary", A_D=0.1, omega=3000,
                          t_run=0.1, kT_start=1.4, H=2, contacts_window=0.02)
    s, traj, model, scene = vibration.load(rundir)
    y = traj.pos[-1][:, 1]
    assert traj.n_atoms == 900
    assert s["disks_out"] > 0 and s["disks_out"] + s["disks_in_bed"] == 900
    # the collision window's bed: the disks still above the floor at its
    # start; each one fallen by then is still below at the end
    first = vibration.read_contact_pairs(rundir)[3]
    fallen = vibration.fallen_ids(traj, s["floor_y"], model["D"], first)
    _, n_bed = vibration.window_collision_rate(rundir, traj, s["floor_y"], model["D"])
    assert 0 < len(fallen) <= s["disks_out"] and n_bed == 900 - len(fallen)
    assert np.all(y[np.isin(traj.frame_ids[-1], fallen)] < -0.5 * model["D"])
    # vibrate.txt's contacts per disk are the bed's: a whole number of
    # contacts over the disks above the floor, not over all 900
    rec = vibration.read_record(rundir / "vibrate.txt")
    bed_sum = rec["contacts"] * (900 - rec["n_below"])
    late = (rec["n_below"] > 0) & (rec["contacts"] > 0)
    assert late.sum() >= 3
    assert np.allclose(bed_sum, np.round(bed_sum), atol=1e-3)
    all_sum = rec["contacts"][late] * 900
    assert not np.allclose(all_sum, np.round(all_sum), atol=1e-3)
    assert int(np.sum(y < -0.5 * model["D"])) == s["disks_out"]
    assert np.all(y > -0.3 * scene["L"] - 0.5 * model["D"] * 1.05)   # on the catch floor
    assert np.all(np.abs(traj.pos[-1][y < 0, 0] - 0.5 * scene["L"]) < 0.5 * scene["L"])


def test_only_the_stationary_floor_has_a_hole(run_scene):
    """Refused before anything runs, the bed's settling too (the deck's
    guard, judged up front)."""
    with pytest.raises(schema.ParameterError, match="only the stationary floor has a hole"):
        run_scene("vibrate", "lammps", a=5, floor="moving", t_run=0.01)


def test_a_gas_has_no_free_surface():
    """bed_height: a packed bed's height is its top; a bed blown into a
    dilute gas (nowhere half close-packed) has no free surface, nan, and
    not height 0, which made a tenfold expanded bed read as a shrunk one;
    expansion is nan with it."""
    D, L = 0.03, 1.0
    per_row = int(L / D) - 1
    xs = D * (np.arange(per_row) + 1.0)
    packed = np.array([(x, D * (0.5 + 0.866 * j)) for j in range(10) for x in xs])
    top = packed[:, 1].max()
    assert vibration.bed_height(packed, D, L, 0.0, 1.0) == pytest.approx(top, abs=2 * D)
    rng = np.random.default_rng(1)
    gas = np.column_stack([rng.uniform(D, L - D, packed.shape[0]),
                           rng.uniform(D, 3.0, packed.shape[0])])
    assert np.isnan(vibration.bed_height(gas, D, L, 0.0, 3.0))
    t = np.array([0.0, 1.0, 2.0])
    # a surface at only some phases of the window is no surface to average
    assert np.isnan(vibration.expansion(t, np.array([top, 1.1 * top, np.nan]), 0.5))
    assert vibration.expansion(t, np.array([top, 1.1 * top, 1.3 * top]), 0.5) \
        == pytest.approx(0.2)


def test_onset_bracket_counts_the_beds_of_one_gamma_together():
    """Two beds at Gamma = 2, one fluid and one at rest: the onset is above
    2 whichever comes first (the first fluid Gamma had been 2 when the
    fluid bed sorted after the one at rest)."""
    for fluid in ([False, True, False, True], [False, False, True, True]):
        assert vibration.onset_bracket([1.0, 2.0, 2.0, 3.0], fluid) == \
            {"last_at_rest": 2.0, "first_fluid": 3.0}


def test_onset_bracket_is_the_last_bed_at_rest_and_the_first_fluid():
    """Along a path in Gamma: the onset lies between the last bed at rest and
    the first Gamma from which every bed is fluid (a fluid bed below a bed at
    rest does not count); no bracket where the grid holds none."""
    gamma = [0.8, 0.9, 1.0, 1.1, 1.2, 2.0]
    out = vibration.onset_bracket(gamma, [False, True, False, False, True, True])
    assert out == {"last_at_rest": 1.1, "first_fluid": 1.2}
    assert vibration.onset_bracket(gamma[::-1], [True, True, False, False, True, False]) \
        == {"last_at_rest": 1.1, "first_fluid": 1.2}
    none = vibration.onset_bracket(gamma, [False] * 6)
    assert np.isnan(none["first_fluid"]) and np.isnan(none["last_at_rest"])
    low = vibration.onset_bracket(gamma, [True] * 6)
    assert low["first_fluid"] == 0.8 and np.isnan(low["last_at_rest"])


def test_a_value_over_a_floor_period_is_free_of_its_phase():
    """T(t) = 3 (1 + 0.8 sin(omega t)), 40 frames a period: its value at
    one instant ranges over 0.6-5.4 with the phase; over the period centred
    on any instant it is 3 within the sampling's 2.5%; with frames further
    apart than a period it is the interpolated value; beyond the series,
    nan."""
    omega = 22.0
    period = 2 * np.pi / omega
    t = np.arange(0.0, 2.0, period / 40)
    T = 3.0 * (1.0 + 0.8 * np.sin(omega * t))
    for t0 in (0.5, 0.61, 0.77, 1.3):
        assert vibration.over_a_period(t, T, t0, omega) == pytest.approx(3.0, rel=0.025)
    coarse = t[::80]
    assert vibration.over_a_period(coarse, T[::80], 0.5, omega) \
        == pytest.approx(np.interp(0.5, coarse, T[::80]))
    assert np.isnan(vibration.over_a_period(t, T, 2.5, omega))


def test_the_papers_count_of_collisions_is_reached_at_n_rate_over_two():
    """900 disks at 500 collisions per disk per T have 225 000 pair
    collisions per T: 30 000 of them after 2/15 T, where a bed heating as
    T = 1 + 10 t reads 1 + 10 (2/15) over the period centred there; a count
    the run does not reach reads nan, and no collisions give no time."""
    omega = 3000.0
    t = np.linspace(0.0, 0.5, 5001)
    t_count, T_count = vibration.at_collision_count(t, 1.0 + 10.0 * t, omega, 30000, 900, 500.0)
    assert t_count == pytest.approx(2.0 / 15.0)
    assert T_count == pytest.approx(1.0 + 10.0 * 2.0 / 15.0, rel=1e-3)
    late, T_late = vibration.at_collision_count(t, 1.0 + 10.0 * t, omega, 150000, 900, 500.0)
    assert late == pytest.approx(2.0 / 3.0) and np.isnan(T_late)
    assert all(np.isnan(vibration.at_collision_count(t, t, omega, 30000, 900, 0.0)))


def test_a_hard_bed_dates_the_papers_count_by_its_own_collisions(tmp_path):
    """An edmd events.txt (cumulative counts per frame, its columns found by
    their header names, here in another order): 30 000 collisions are
    passed within the frame from 0.01 to 0.02 (20 000 -> 40 000: at 0.015);
    with the TC model's elastic ones taken out (15 000 of the first 20 000,
    none after) the inelastic count, 5 000 at 0.01 and rising by 20 000 a
    frame, reaches 30 000 at 0.02 + 0.25 * 0.01; over the last 0.02 the 900
    disks make 40 000 inelastic collisions, a rate that dates 30 000 at
    0.015; 100 000 is never reached (nan)."""
    rows = [(0.0, 0, 0), (0.01, 20000, 15000), (0.02, 40000, 15000), (0.03, 60000, 15000)]
    with open(tmp_path / "events.txt", "w") as f:
        f.write("# tc_elastic_disk_disk t collisions_disk_wall collisions_disk_disk "
                "tc_elastic_disk_wall collisions_floor events stale_events cell_crossings "
                "floor_clamps\n")
        for t, dd, el in rows:
            f.write(f"{el} {t} 7 {dd} 3 5 {2 * dd} 11 13 0\n")
    counts = vibration.hard_collision_counts(tmp_path, 30000, 900, 0.02)
    assert counts["t_count_all"] == pytest.approx(0.015)
    assert counts["t_count_inelastic"] == pytest.approx(0.0225)
    assert counts["t_count_inelastic_late_rate"] == pytest.approx(0.015)
    late = vibration.hard_collision_counts(tmp_path, 1e5, 900, 0.02)
    assert np.isnan(late["t_count_all"]) and np.isnan(late["t_count_inelastic"])
    (tmp_path / "events.txt").write_text("# t collisions_disk_disk\n0 0\n0.01 5\n")
    with pytest.raises(trajectory.DataError, match="tc_elastic_disk_disk"):
        vibration.hard_collision_counts(tmp_path, 1, 900, 0.02)


def test_a_count_is_reached_in_the_frame_that_first_holds_it():
    """Interpolated inside the frame; a first frame already past the count
    gives its own time; a series that never reaches it (a nan at its end, or
    falling back) gives nan."""
    assert vibration.count_reached([0.0, 1.0, 2.0], [0, 10, 30], 20) == pytest.approx(1.5)
    assert vibration.count_reached([0.5, 1.0], [40, 50], 20) == 0.5
    assert np.isnan(vibration.count_reached([0.0, 1.0, 2.0], [0, 10, np.nan], 50))
    assert np.isnan(vibration.count_reached([0.0, 1.0], [0, 10], 50))


@pytest.mark.parametrize("v_in, phase", [(8.0, 0.25), (2.0, 0.75)])
def test_a_kick_is_whole_in_a_run_cut_without_setups(run_scene, v_in, phase):
    """The stationary floor's kick is a force of one step, half of it
    spent in that step's second half-step and half in the next one's first.
    LAMMPS's vibrated bed runs its steps in parts without their setup
    (pre no, decks/lammps/wall_band_run.in, between two updates of its wall
    band), which keep it whole: parts of 1, 2 and 3 steps, so that a cut
    falls right after the kick's step, and the disk leaves as from one run,
    within 1e-9 of its speed; the kick itself (v_in = 8) and the floor that
    only stops the disk (v_in = 2 against a receding floor). (Parts that
    set up, pre yes, recompute the forces of the step they start from:
    that fails here.)"""
    def v_out(**cut):
        rundir = run_scene("floor_kick", "lammps", A_D=0.5, omega=200.0, floor="stationary",
                           v_in=v_in, phase=phase, **cut)
        _, traj = trajectory.load_run(rundir)
        return traj.steps[-1], traj.vel[-1, 0, 1]
    whole = v_out()
    for steps in (1, 2, 3):
        cut = v_out(part_steps=steps)
        assert cut[0] == whole[0] and cut[1] == pytest.approx(whole[1], abs=1e-9 * max(v_in, 1.0))


def test_the_gap_between_a_bed_and_its_lid():
    """The free surface's highest top (height above the floor plus the
    floor's position) below the lid, in D; frames without a surface (nan)
    are ignored, not read as 0 or as the lid."""
    D, H = 0.02, 1.0
    still = np.zeros(3)
    assert vibration.lid_gap([0.5, H - 1.5 * D, np.nan], still, H, D) == pytest.approx(1.5)
    # a moving floor lifts the bed's top with it
    assert vibration.lid_gap([0.5, H - 1.5 * D, 0.5], [0.0, 0.2 * D, 0.0], H, D) == \
        pytest.approx(1.3)
    assert np.isnan(vibration.lid_gap([np.nan, np.nan], [0.0, 0.0], H, D))
    assert vibration.reaches_lid(vibration.LID_REACH_D * 0.99)
    assert not vibration.reaches_lid(vibration.LID_REACH_D)
    assert not vibration.reaches_lid(float("nan"))

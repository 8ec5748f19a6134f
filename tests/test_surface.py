"""analysis.surface on beds of known geometry: a flat bed, a V, a heap, and
a bed with a dilute gas above it."""
import numpy as np
import pytest

from analysis import structure, surface
from conftest import SETTLED_D, run_notebook

D, W, H = 0.03, 1.0, 0.6


def lattice_below(surface_of_x):
    """Triangular-lattice disk centres under the line y = surface(x) - D/2."""
    pts = []
    row = 0
    while (y := (0.5 + row * structure.ROW) * D) < H:
        x = (0.5 + 0.5 * (row % 2)) * D
        while x < W - 0.5 * D:
            if y <= surface_of_x(x) - 0.5 * D:
                pts.append((x, y))
            x += D
        row += 1
    return np.array(pts)


def test_flat_bed_has_a_flat_surface():
    pos = lattice_below(lambda x: 0.4)
    x, h = surface.free_surface(pos, D, W, H)
    inner = (x > 2 * D) & (x < W - 2 * D)
    assert np.ptp(h[inner]) < 0.5 * D
    assert abs(np.median(h[inner]) - 0.4) < D
    assert surface.find_dip(x, h, margin=2 * D).depth < 0.5 * D


@pytest.mark.parametrize("angle", [25.0, 40.0, 60.0])
def test_v_of_known_angle(angle):
    slope = np.tan(np.radians(angle))
    pos = lattice_below(lambda x: 0.1 + slope * abs(x - 0.5))
    x, h = surface.free_surface(pos, D, W, H + 0.5)
    dip = surface.find_dip(x, h, margin=2 * D)
    assert dip.x == pytest.approx(0.5, abs=D)
    assert dip.left == pytest.approx(angle, abs=2.0)
    assert dip.right == pytest.approx(angle, abs=2.0)


def test_heap():
    pos = lattice_below(lambda x: 0.45 - np.tan(np.radians(30.0)) * abs(x - 0.5))
    x, h = surface.free_surface(pos, D, W, H)
    peak = surface.find_peak(x, h, margin=2 * D)
    assert peak.x == pytest.approx(0.5, abs=D)
    assert peak.left == pytest.approx(30.0, abs=2.0)
    assert peak.right == pytest.approx(30.0, abs=2.0)


def test_dilute_gas_above_is_ignored():
    bed = lattice_below(lambda x: 0.3)
    rng = np.random.default_rng(3)
    gas = np.column_stack([rng.uniform(0, W, 40), rng.uniform(0.35, H, 40)])
    x, h_bed = surface.free_surface(bed, D, W, H)
    _, h_gas = surface.free_surface(np.vstack([bed, gas]), D, W, H)
    inner = (x > 2 * D) & (x < W - 2 * D)
    assert np.max(np.abs(h_gas - h_bed)[inner]) < 0.5 * D


def test_no_disks_is_an_error():
    with pytest.raises(ValueError, match="no bed"):
        surface.free_surface(np.empty((0, 2)), D, W, H)


def wedge_bed(angle=60.0):
    """A lattice bed whose disks inside a V of `angle` above x = 0.5 move
    down at 1 L/T, the others rest; and the mask of the moving ones."""
    pos = lattice_below(lambda x: 0.5)
    inside = pos[:, 1] > np.tan(np.radians(angle)) * (np.abs(pos[:, 0] - 0.5) - 0.1)
    return pos, np.where(inside[:, None], [0.0, -1.0], [0.0, 0.0]), inside


@pytest.mark.parametrize("angle", [45.0, 60.0, 80.0, 100.0])
def test_theil_sen_angle_of_a_scattered_line_with_a_stray_row(angle):
    """A left flank read at 20 heights, its x scattered by up to a disk and
    one row's edge gone to the wall: the angle within 3 degrees, above 90
    where it leans in over the flow, and the same for the mirror image
    seen from the right. A least-squares line of height against x (the
    surface's flank fit) flattens the steep ones."""
    rng = np.random.default_rng(3)
    y = np.arange(1, 21) * structure.ROW * D
    x = 0.4 - y / np.tan(np.radians(angle)) + rng.uniform(-D, D, len(y))
    x[15] = 1.5 * D
    assert surface.theil_sen_angle(x, y, -1.0) == pytest.approx(angle, abs=3.0)
    assert surface.theil_sen_angle(1.0 - x, y, 1.0) == pytest.approx(angle, abs=3.0)
    if angle == 80.0:
        assert surface.flank_angle(x, y) < angle - 20
    assert surface.theil_sen_angle(0.3 + 0 * y, y, -1.0) == 90.0


def test_each_disk_belongs_to_one_row_at_most():
    """Rows 0.87 D apart: a disk goes to its nearest row, or to none when
    it lies D/2 or more from every row (bands of one D would overlap)."""
    rows = np.arange(1, 4) * structure.ROW * D
    y = np.array([rows[0], rows[0] + 0.44 * structure.ROW * D,
                  rows[0] + 0.56 * structure.ROW * D, rows[-1] + 0.6 * D, 0.0])
    assert surface.nearest_rows(y, rows, D).tolist() == [0, 0, 1, -1, -1]


def test_a_disk_at_the_centre_is_on_the_right():
    """A fast disk exactly at the centre bounds the right side's flow, not
    the left's, and is not lost between them."""
    pos = np.array([[0.5, 2 * structure.ROW * D], [0.5 - D, 2 * structure.ROW * D]])
    vel = np.array([[0.0, -1.0], [0.0, 0.0]])
    rows = np.array([2 * structure.ROW * D])
    left, right, _, _ = surface.active_boundary(pos, vel, D, W, 0.5, 0.1, rows, slow_run=1)
    assert right[0] == 0.5 and np.isnan(left[0])


def test_nearest_rows_without_rows_or_with_nan():
    rows = np.arange(1, 4) * structure.ROW * D
    assert surface.nearest_rows(rows[1], rows, D).tolist() == [1]
    assert surface.nearest_rows([np.nan, rows[0]], rows, D).tolist() == [-1, 0]
    assert surface.nearest_rows([rows[0]], np.array([]), D).tolist() == [-1]


def test_active_boundary_of_a_known_wedge():
    """Disks inside a 60 degree V above x = 0.5 move, the others rest."""
    pos, vel, _ = wedge_bed()
    rows = np.arange(2, 12) * structure.ROW * D
    left, right, a_left, a_right = surface.active_boundary(
        pos, vel, D, W, 0.5, 0.1, rows)
    assert a_left == pytest.approx(60.0, abs=3.0)
    assert a_right == pytest.approx(60.0, abs=3.0)


def test_active_boundary_ignores_lone_movers_and_lone_resting_disks():
    """The boundary is the edge of the flow around the hole, walked out from
    it: fast rattlers among the resting disks by the walls (a third of the
    disks within 5 D of a wall) and lone slow disks in the flow above the
    hole (a fifth) do not move it off the V's edge by more than a disk.
    The outermost fast disk of each row would put it at the walls."""
    pos, vel, inside = wedge_bed()
    rng = np.random.default_rng(7)
    by_wall = np.minimum(pos[:, 0], W - pos[:, 0]) < 5 * D
    vel[by_wall & (rng.random(len(pos)) < 1 / 3)] = [0.0, 1.0]
    core = inside & (np.abs(pos[:, 0] - 0.5) < 0.1)
    vel[core & (rng.random(len(pos)) < 1 / 5)] = [0.0, 0.0]
    rows = np.arange(2, 12) * structure.ROW * D
    edge = 0.1 + rows / np.tan(np.radians(60.0))  # the V's half width at each row
    left, right, a_left, a_right = surface.active_boundary(
        pos, vel, D, W, 0.5, 0.1, rows)
    assert np.all(np.abs(0.5 - left - edge) < D), 0.5 - left - edge
    assert np.all(np.abs(right - 0.5 - edge) < D), right - 0.5 - edge
    assert a_left == pytest.approx(60.0, abs=3.0)
    assert a_right == pytest.approx(60.0, abs=3.0)
    # if one fast disk made the flow, its edge would be at the walls
    left, right, _, _ = surface.active_boundary(pos, vel, D, W, 0.5, 0.1, rows,
                                                slow_run=len(pos))
    assert np.median(left) < 5 * D and np.median(right) > W - 5 * D


def test_real_discharge(shared_scene):
    """A 8 D hole with friction mu = 0.5 (the fig3 run, shortened): the dip's
    bottom descends, and the flowing region meets the resting lattice along
    lines near the lattice's 60 degrees (band 50-75; fig3.json has the
    angles at the hopper's own setting)."""
    from analysis import drain, hopper

    run = hopper.load(shared_scene("hopper", "lammps", D=SETTLED_D, a=8, mu=0.5,
                                   mu_wall=0.5, t_max=0.8, t_quiet=0.1))
    D, L = run.model["D"], run.scene["L"]
    bottoms = []
    for frac in (0.05, 0.15, 0.25, 0.35):
        k = int(np.argmax(run.out >= frac * run.traj.n_atoms))
        play = run.traj.types[k] == 1
        x, h = surface.free_surface(run.traj.pos[k][play], D, L, 0.9 * L)
        bottoms.append(h[(x > 0.3 * L) & (x < 0.7 * L)].min())
    assert np.all(np.diff(bottoms) < 0), bottoms
    active = drain.active_boundary_at(run, 0.3)
    a_left, a_right = active["angle_left"], active["angle_right"]
    assert 50 < a_left < 75 and 50 < a_right < 75, (a_left, a_right)
    out = run_notebook("free_surface.py", HOPPER_RUN=str(run.path))
    assert "boundary at" in out


def test_the_surface_is_that_of_the_whole_grid():
    """free_surface computes the density field only up to 6 kernel widths
    above the highest disk: the surface equals the one read off the field
    of the whole box, for a bed low in a tall box, with a disk flying high."""
    rng = np.random.default_rng(7)
    D, width, height = 0.025, 1.0, 2.0
    pos = np.vstack([rng.random((800, 2)) * [width, 0.4], [[0.5, 1.2]]])
    x_all, y_all, n = surface.density_field(pos, D, width, height)
    h_all = surface.surface_of(y_all, n)
    x, h = surface.free_surface(pos, D, width, height)
    assert np.array_equal(x, x_all) and np.array_equal(h, h_all)
    assert 0.3 < np.median(h) < 0.45


def test_the_cut_kernel_is_the_whole_gaussian_sum():
    """density_field smears each disk onto the cells within KERNEL_REACH
    kernel widths only: the field equals the sum of whole Gaussians (each
    disk and its mirror image under the floor, normalised, in n_c) to
    1e-12 n_c, for disks near the floor, the walls and outside the box."""
    rng = np.random.default_rng(11)
    D, width, height, s = 0.025, 1.0, 0.6, 0.025
    pos = np.vstack([rng.random((300, 2)) * [width, 0.5], [[0.001, -0.005], [1.01, 0.3]]])
    x, y, n = surface.density_field(pos, D, width, height)
    gauss = (np.exp(-0.5 * ((x[:, None, None] - pos[:, 0]) ** 2
                            + (y[None, :, None] - pos[:, 1]) ** 2) / s**2)
             + np.exp(-0.5 * ((x[:, None, None] - pos[:, 0]) ** 2
                              + (y[None, :, None] + pos[:, 1]) ** 2) / s**2))
    whole = gauss.sum(axis=2) / (2 * np.pi * s**2) / structure.close_packing_density(D)
    assert n.shape == (len(x), len(y)) == (160, 96)
    np.testing.assert_allclose(n, whole, rtol=0, atol=1e-12)
    assert n.max() > 0.5

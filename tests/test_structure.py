"""analysis.structure and analysis.settling on configurations of known geometry."""
import numpy as np
import pytest

from analysis import settling, structure

D = 0.03


def triangular(rows, per_row, D=D):
    """A perfect triangular lattice resting on the floor, left-aligned."""
    pts = [((i + 0.5 * (j % 2) + 0.5) * D, (0.5 + j * structure.ROW) * D)
           for j in range(rows) for i in range(per_row)]
    return np.array(pts)


def test_close_packing_density():
    # one disk per rhombic cell of area sqrt(3)/2 D^2
    assert structure.close_packing_density(D) == pytest.approx(
        1 / (np.sqrt(3) / 2 * D**2))


def test_triangular_lattice_is_ordered_and_close_packed():
    pos = triangular(20, 30)
    psi = structure.hexatic_order(pos, D)
    inner = (pos[:, 0] > 2 * D) & (pos[:, 0] < 28 * D) & (pos[:, 1] > 2 * D) \
        & (pos[:, 1] < 16 * D)
    assert np.allclose(np.abs(psi[inner]), 1.0)
    assert structure.crystalline(pos, D, psi)[inner].all()
    width = 30.5 * D
    lay = structure.layers(pos, D, width, psi)
    assert len(lay.y) == 20
    assert np.all(lay.count == 30)
    assert np.allclose(lay.density, 30 * D / width)  # full rows, one per band
    assert structure.ordered_layers(lay) == 20
    assert settling.bottom_density(pos, D, width) == pytest.approx(1.0, rel=0.03)


def test_order_from_the_floor_stops_at_the_first_disordered_layer():
    """A triangular lattice 20 rows high with rows 8-9 (from 0) shuffled:
    the 8 rows below them are ordered without a break, the 10 above them
    again, 18 in all."""
    pos = triangular(20, 30)
    rng = np.random.default_rng(3)
    row = np.rint((pos[:, 1] / D - 0.5) / structure.ROW).astype(int)
    band = (row == 8) | (row == 9)
    pos[band, 0] += rng.uniform(-0.3, 0.3, band.sum()) * D
    pos[band, 1] += rng.uniform(-0.2, 0.2, band.sum()) * D
    lay = structure.layers(pos, D, 30.5 * D, structure.hexatic_order(pos, D))
    assert structure.ordered_from_floor(lay) == 8
    assert structure.ordered_layers(lay) == 18
    whole = structure.layers(triangular(20, 30), D, 30.5 * D,
                             structure.hexatic_order(triangular(20, 30), D))
    assert structure.ordered_from_floor(whole) == structure.ordered_layers(whole) == 20


def test_square_lattice_has_no_hexatic_order():
    x, y = np.meshgrid(np.arange(20), np.arange(20))
    pos = (np.column_stack([x.ravel(), y.ravel()]) + 0.5) * D * 1.05
    psi = structure.hexatic_order(pos, D)
    inner = np.all((pos > 1.5 * D) & (pos < 19 * D), axis=1)
    assert np.abs(psi[inner]).max() < 1e-9  # bonds at 0, 90, 180, 270 deg
    assert not structure.crystalline(pos, D, psi).any()


def test_dense_liquid_is_not_crystalline():
    """Random sequential packing at area fraction ~0.5: neighbours, no order."""
    rng = np.random.default_rng(1)
    width, pos = 40 * D, []
    while len(pos) < 900:
        p = rng.uniform(0.5 * D, width - 0.5 * D, 2)
        if not pos or np.min(np.hypot(*(np.array(pos) - p).T)) > D:
            pos.append(p)
    pos = np.array(pos)
    psi = structure.hexatic_order(pos, D)
    assert structure.crystalline(pos, D, psi).mean() < 0.05
    assert structure.ordered_layers(structure.layers(pos, D, width, psi)) == 0


def test_top_height_ignores_flying_disks():
    pos = triangular(10, 20)
    top = pos[:, 1].max() + D / 2
    flying = np.vstack([pos, [[0.3, 0.9], [0.1, 0.7]]])
    radius = np.full(len(flying), D / 2)
    assert structure.top_height(flying, radius, D) == pytest.approx(top)
    with pytest.raises(ValueError, match="no bed"):
        structure.top_height(flying[-2:], radius[-2:], D)


def test_density_profile_integrates_to_n():
    pos = triangular(10, 30)
    grid, n = structure.density_profile(pos[:, 1], D, 30.5 * D, 15 * D)
    total = np.trapezoid(n * structure.close_packing_density(D) * 30.5 * D, grid)
    assert total == pytest.approx(len(pos), rel=0.01)
    middle = (grid > 3 * D) & (grid < 6 * D)  # the bulk averages to the rows
    assert n[middle].mean() == pytest.approx(30 * D / (30.5 * D), rel=0.02)


def test_settle_time():
    t = np.linspace(0, 1, 11)
    ke = np.exp(-10 * t)
    assert settling.settle_time(t, ke, 1e-3) == pytest.approx(0.7)
    assert np.isnan(settling.settle_time(t, ke, 1e-9))


def test_read_columns_refuses_bad_tables(tmp_path):
    with pytest.raises(settling.DataError, match="missing file"):
        settling.read_columns(tmp_path / "energy.txt", 3)
    (tmp_path / "energy.txt").write_text("# t ke y\n0 1 0.5\n0.1 0.5\n")
    with pytest.raises((settling.DataError, ValueError)):
        settling.read_columns(tmp_path / "energy.txt", 3)

"""analysis.arches on configurations of known geometry."""
import numpy as np
import pytest

from analysis import arches
from conftest import run_notebook

D = 0.03


def semicircle(n, D=D):
    """n touching disks on a half circle over x = 0, feet on the floor."""
    step = np.pi / (n - 1)
    ra = D / (2 * np.sin(step / 2))
    theta = np.pi - step * np.arange(n)
    return np.column_stack([ra * np.cos(theta), D / 2 + ra * np.sin(theta)]), ra


def floor_row(x0, x1, D=D):
    """Disks side by side on the floor from x0 to x1."""
    xs = np.arange(x0, x1 + 1e-12, D)
    return np.column_stack([xs, np.full(len(xs), D / 2)])


def test_finds_a_known_arch_exactly():
    arch_pos, ra = semicircle(7)
    # floor rows beside the arch's feet, touching them: other paths along
    # the floor, none of them over the hole
    pos = np.vstack([arch_pos, floor_row(-ra - 5 * D, -ra - D),
                     floor_row(ra + D, ra + 5 * D)])
    # a cap of disks on top of the arch: it touches the top of the arch only
    cap = np.array([[0.0, arch_pos[3, 1] + D], [D, arch_pos[3, 1] + 0.9 * D]])
    pos = np.vstack([pos, cap])
    radius = np.full(len(pos), D / 2)
    hole = (-ra + 0.6 * D, ra - 0.6 * D)
    found = arches.find_arch(pos, radius, D, *hole, reach=3.0)
    assert found is not None
    assert list(found.members) == list(range(7))  # the half circle, in order
    assert found.size == 7
    assert found.span_over_D == pytest.approx(2 * ra / D)
    assert found.height_over_D == pytest.approx((ra + D) / D)


def test_open_gap_has_no_arch():
    pos = np.vstack([floor_row(-0.3, -0.09), floor_row(0.09, 0.3)])
    radius = np.full(len(pos), D / 2)
    assert arches.find_arch(pos, radius, D, -0.075, 0.075) is None


def test_chain_from_one_side_is_no_arch():
    arch_pos, ra = semicircle(7)
    cantilever = arch_pos[:5]  # reaches over the hole, never lands
    pos = np.vstack([cantilever, floor_row(-ra - 5 * D, -ra - D),
                     floor_row(ra + 1.5 * D, ra + 5 * D)])
    radius = np.full(len(pos), D / 2)
    assert arches.find_arch(pos, radius, D, -ra + 0.6 * D, ra - 0.6 * D,
                            reach=3.0) is None


def test_disks_resting_on_the_corner_are_supports():
    hole_lo, hole_hi = -0.05, 0.05
    # centres D/2 from the corners, above the hole: they rest on the corners
    pos = np.array([[hole_lo + 0.3 * D / 2, np.sqrt((D / 2) ** 2 - (0.3 * D / 2) ** 2)],
                    [hole_hi - 0.3 * D / 2, np.sqrt((D / 2) ** 2 - (0.3 * D / 2) ** 2)]])
    left, right = arches.supports(pos, np.full(2, D / 2), D, hole_lo, hole_hi)
    assert left[0] and right[1] and not left[1] and not right[0]


def test_a_flat_row_over_a_hole_whose_corners_hold_its_feet_is_an_arch():
    """A triangular packing with the two disks over a 3 D hole gone (the
    Coulomb bed of fig 4 as it jammed): the bottom row's disks beside the
    gap sit on the hole's corners, centres at x = hole_lo and hole_hi
    (to round-off), and the row above bridges the gap: five disks, feet on
    the corners."""
    hole_lo, hole_hi = 0.5 - 1.5 * D, 0.5 + 1.5 * D
    bottom = floor_row(hole_lo - 3 * D, hole_hi + 3 * D)
    bottom = bottom[(bottom[:, 0] < hole_lo + 1e-9) | (bottom[:, 0] > hole_hi - 1e-9)]
    second = floor_row(hole_lo - 2.5 * D, hole_hi + 2.5 * D)
    second[:, 1] += np.sqrt(3) / 2 * D
    pos = np.vstack([bottom, second]) + [1e-12, 0]     # feet a hair inside the hole
    found = arches.find_arch(pos, np.full(len(pos), D / 2), D, hole_lo, hole_hi)
    assert found is not None
    assert found.size == 5
    assert found.span_over_D == pytest.approx(3.0)


def test_friction_jams_a_small_hole_and_the_arch_spans_it(shared_scene):
    """a = 3 D, mu = 0.5 (disks and walls): the flow stops within t = 1 with
    an arch over the hole. Frictionless, the same hole keeps flowing for as
    long (measured: no jam, ~120 disks out per tau)."""
    from analysis import hopper

    runs = {mu: hopper.load(shared_scene("hopper", "lammps", a=3, mu=mu,
                                         mu_wall=mu, t_max=1.0, t_quiet=0.1))
            for mu in (0.5, 0.0)}
    jam = runs[0.5]
    assert int(jam.result["ended"]) == 2  # jammed
    D = jam.model["D"]
    play = jam.traj.types[-1] == 1
    arch = arches.find_arch(jam.traj.pos[-1][play], jam.traj.radius[-1][play], D,
                            jam.scene["hole_lo"], jam.scene["hole_hi"])
    assert arch is not None and arch.size >= 3
    # feet on either side of the hole: each rests on the floor beside it or
    # on its corner (a foot on a corner has its centre up to D/2 inside the
    # hole's edge: a bed's row beside the gap puts it at the edge itself)
    pos, radius = jam.traj.pos[-1][play], jam.traj.radius[-1][play]
    left, right = arches.supports(pos, radius, D, jam.scene["hole_lo"], jam.scene["hole_hi"])
    assert left[arch.members[0]] and right[arch.members[-1]]
    assert arch.span_over_D >= jam.a - 1.0
    free = runs[0.0]
    assert int(free.result["ended"]) == 0  # ran to t_max without jamming
    assert len(free.exits) > 5 * len(jam.exits)
    out = run_notebook("arches.py", ARCH_RUN=str(jam.path))
    assert "disks, feet" in out

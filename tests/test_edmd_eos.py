"""edmd: elastic hard disks in a periodic box reproduce equilibrium
statistical mechanics.

Equation of state: Z = P A / (N k T) from the collision virial,
    P A = N k T + (1 / (2 t)) sum over collisions of sigma |dp|
(2D; sigma |dp| = r_ij . dp_i for a hard collision), with kT = E_kin / N,
compared with Luding's global equation of state of 2D hard disks
(S. Luding, Phys. Rev. E 63, 042201 (2001), its fluid branch P_4):
    Z = 1 + 2 eta g(eta),
    g(eta) = (1 - 7 eta / 16) / (1 - eta)^2 - eta^3 / (128 (1 - eta)^4),
Henderson's (Mol. Phys. 30, 971 (1975)) g with a fourth-order correction;
eta = N pi sigma^2 / (4 A) the packing fraction. Tolerance 1% for
0.2 <= eta <= 0.65; the statistical error of each measured Z (20 blocks in
time) is stated in the assertion and required below 0.3%. Measured on 900
disks (`python tests/test_edmd_eos.py` prints this table):

    eta    Z (this run)      Luding    dev     Henderson
    0.20   1.5719 +- 0.05%   1.5703   +0.11%   1.5703
    0.35   2.4033 +- 0.07%   2.4018   +0.06%   2.4031
    0.50   4.1129 +- 0.08%   4.1094   +0.09%   4.1250
    0.60   6.4618 +- 0.09%   6.4521   +0.15%   6.5312
    0.65   8.4145 +- 0.09%   8.4085   +0.07%   8.5944 (Henderson 2% high)

(beyond 0.65 the fluid branch ends: at 0.68 Z = 9.86, 1.6% below it, at
0.70 Z = 10.28, 9% below: the fluid-hexatic transition).
Maxwell-Boltzmann: from equal speeds in random directions the velocity
components relax to a Gaussian of variance kT/m (Kolmogorov-Smirnov test,
p > 0.001 in each of four snapshots 50 collisions per disk apart; the
start fails it with p < 1e-10). Energy: conserved to 1e-10 relative over
1e6 events.
"""
import numpy as np
import pytest
from scipy import stats

from analysis.gas import luding_Z
from edmd.bench import periodic_gas
from edmd.system import Box, Physics, System

# the event-driven engine runs in every test here (make test-fast leaves them out)
pytestmark = pytest.mark.engine

ETAS = (0.2, 0.35, 0.5, 0.6, 0.65)
TOLERANCE = 0.01
MAX_STAT_ERROR = 0.003


def measure_Z(eta: float, n_side: int = 30, events_per_disk: int = 2000, blocks: int = 20,
              seed: int = 3):
    """(mean Z, its standard error) over `blocks` consecutive blocks."""
    s = periodic_gas(n_side, eta, seed=seed)
    n = s.n
    s.run(np.inf, max_events=200 * n)          # melt the lattice
    z = []
    for _ in range(blocks):
        c0, t0 = s.counters(), s.time
        s.run(np.inf, max_events=events_per_disk * n // blocks)
        c1, t1 = s.counters(), s.time
        z.append(1 + (c1["virial"] - c0["virial"]) / (2 * (t1 - t0) * s.kinetic_energy()))
    z = np.array(z)
    return z.mean(), z.std(ddof=1) / np.sqrt(blocks)


@pytest.mark.parametrize("eta", ETAS)
def test_equation_of_state(eta):
    z, err = measure_Z(eta)
    ref = luding_Z(eta)
    assert err / z < MAX_STAT_ERROR, f"statistical error {err / z:.2%} too large"
    assert abs(z / ref - 1) < TOLERANCE, (
        f"eta {eta}: Z = {z:.4f} +- {err:.4f} ({err / z:.2%}), Luding 2001: {ref:.4f} "
        f"({z / ref - 1:+.2%})")


def test_maxwell_boltzmann():
    n_side, eta = 30, 0.35
    s = periodic_gas(n_side, eta, seed=7)
    n = s.n
    rng = np.random.default_rng(11)
    phi = rng.uniform(0, 2 * np.pi, n)
    vel = np.column_stack([np.cos(phi), np.sin(phi)]) * np.sqrt(2.0)
    vel -= vel.mean(axis=0)
    s.set_velocities(vel, 0.0)

    def p_value():
        st = s.state()
        kT = s.kinetic_energy() / n
        comps = np.concatenate([st[:, 2], st[:, 3]]) / np.sqrt(kT)
        return stats.kstest(comps, "norm").pvalue

    assert p_value() < 1e-10            # the test can tell
    for _ in range(4):
        c0 = s.counters()["disk_disk"]
        while 2 * (s.counters()["disk_disk"] - c0) < 50 * n:
            s.run(np.inf, max_events=20000)
        p = p_value()
        assert p > 1e-3, f"velocities not Gaussian: KS p = {p:.2g}"


def test_energy_is_conserved():
    s = periodic_gas(30, 0.5, seed=9)
    e0 = s.kinetic_energy()
    s.run(np.inf, max_events=1_000_000)
    assert s.counters()["events"] == 1_000_000
    assert abs(s.kinetic_energy() / e0 - 1) < 1e-10
    assert s.max_pair_overlap() < 1e-12


def test_energy_is_conserved_under_gravity_in_a_closed_box():
    """Elastic disks under gravity with walls: kinetic + potential energy."""
    side = 20
    n = side * side
    k = np.arange(n)
    pos = np.column_stack([(k % side + 0.5) / side, (k // side + 0.5) / side])
    vel = np.random.default_rng(2).normal(size=(n, 2))
    s = System(pos, vel, np.full(n, 0.01), np.ones(n), Box(width=1.0, lid=1.0, floor="fixed"),
               Physics(e=1.0, e_t=1.0, e_t_wall=1.0, g=40.0))

    def energy():
        return s.kinetic_energy() + 40.0 * s.state()[:, 1].sum()
    e0 = energy()
    s.run(np.inf, max_events=300_000)
    assert abs(energy() / e0 - 1) < 1e-10


if __name__ == "__main__":
    for eta in ETAS + (0.68, 0.7):
        z, err = measure_Z(eta)
        h = (1 + eta ** 2 / 8) / (1 - eta) ** 2
        print(f"{eta:.2f}  Z {z:.4f} +- {err / z:.2%}  Luding {luding_Z(eta):.4f} "
              f"{z / luding_Z(eta) - 1:+.2%}  Henderson {h:.4f}")

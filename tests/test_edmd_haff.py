"""edmd: the homogeneous cooling state follows Haff's law, then clusters.

An elastic hard-disk fluid at packing fraction eta (periodic box, 900
disks, equilibrated) is switched to restitution e at t = 0. While it stays
homogeneous its temperature (kT = E_kin / N, 2D) follows Haff's law
    T(t) = T0 / (1 + t / t0)^2,
    t0 = 4 / (((1 - e^2) + (1 - e_t^2) / 2) omega0)     (2D),
    omega0 = 2 sigma n g(sigma) sqrt(pi T0 / m)          (Enskog collision
                                                         frequency per disk),
g(sigma) from the same equation of state as tests/test_edmd_eos.py
(Luding 2001). (Per collision the normal motion loses (1 - e^2) T and the
tangential (1 - e_t^2) T / 2, averaged over the Maxwellian flux.) t0 is fitted
from sqrt(T0 / T) - 1 = t / t0 over 0 < t <= 2 t0 (T falls ninefold) and
compared with the Enskog value (analysis.gas.haff_t0); six seeds give the
mean and its standard error. Measured at eta = 0.1 (t0_Enskog / t0_fit):
    e 0.90 e_t 1:     0.9853 +- 0.0068     e 0.95 e_t 1:     0.9870 +- 0.0061
    e 0.90 e_t 0.90:  0.9617 +- 0.0082     e 0.95 e_t 0.95:  0.9744 +- 0.0047
(the first-Sonine correction predicts 0.5% and 0.35% slower cooling for
smooth disks; at eta = 0.25 cooling is 3-5% slower than Enskog: velocity
correlations; the tangential loss (1 - e_t^2) T / 2 assumes a Maxwellian
at every collision, which the paper's rule cools away from). Tolerance 3%
for smooth disks, 5% for the paper's e_t = e.

Long times: the state does not stay homogeneous. With 2500 disks at
e = 0.9 the clustering instability (Goldhirsch & Zanetti, PRL 70, 1619
(1993)) sets in: the temperature leaves Haff's law upwards (1.04 times
Haff's at 2 t0, 1.14 at 10 t0, 1.55 at 40 t0, 2.1 at 80 t0: the energy of
the shear and density modes decays more slowly than the heat) and the
number of disks in 8 x 8 boxes, whose variance is about its mean (0.8-1.3)
while homogeneous, has a variance 3.3 times its mean at 40 t0 and 6.8 times
at 80 t0.
"""
import numpy as np
import pytest

from analysis import gas
from edmd import kernel as K
from edmd.bench import periodic_gas

# the event-driven engine runs in every test here (make test-fast leaves them out)
pytestmark = pytest.mark.engine


def cooling(eta, e, e_t, seed, n_side=30):
    """The equilibrated fluid switched to (e, e_t): (system, t_start, T0, t0)."""
    s = periodic_gas(n_side, eta, seed=seed)
    n = s.n
    s.run(np.inf, max_events=100 * n)
    t_start = s.time
    s.P[K.P_E], s.P[K.P_ET] = e, e_t
    T0 = s.kinetic_energy() / n
    return s, t_start, T0, gas.haff_t0(eta, 2 * s.radius[0], T0, e, e_t)


def fitted_ratio(eta, e, e_t, seed):
    """t0_Enskog / t0_fit from 20 points over 0 < t <= 2 t0."""
    s, t_start, T0, t0 = cooling(eta, e, e_t, seed)
    ts = np.linspace(0.1, 2.0, 20)
    y = []
    for k in ts:
        s.run(t_start + k * t0)
        y.append(np.sqrt(T0 / (s.kinetic_energy() / s.n)) - 1)
    return float(ts @ np.array(y) / (ts @ ts))


@pytest.mark.parametrize("e,e_t,tol", [(0.9, 1.0, 0.03), (0.95, 1.0, 0.03),
                                       (0.9, 0.9, 0.05), (0.95, 0.95, 0.05)])
def test_haff_law(e, e_t, tol):
    r = np.array([fitted_ratio(0.1, e, e_t, seed) for seed in range(1, 7)])
    mean, err = r.mean(), r.std(ddof=1) / np.sqrt(len(r))
    assert err < 0.01
    assert abs(mean - 1) < tol, f"t0_Enskog / t0_fit = {mean:.4f} +- {err:.4f}"


def test_clustering_at_long_times():
    s, t_start, T0, t0 = cooling(0.1, 0.9, 1.0, seed=1, n_side=50)

    def dispersion():
        st = s.state()
        h, _, _ = np.histogram2d(st[:, 0] % 1.0, st[:, 1] % 1.0, bins=8,
                                 range=[[0, 1], [0, 1]])
        return h.var() / h.mean()

    early = []
    for k in (0.5, 1.0, 1.5, 2.0):
        s.run(t_start + k * t0)
        early.append(dispersion())
    early_T = s.kinetic_energy() / s.n / T0 * 9
    early_d = float(np.mean(early))
    s.run(t_start + 80 * t0)
    late_T = s.kinetic_energy() / s.n / T0 * 81 ** 2
    late_d = dispersion()
    assert abs(early_T - 1) < 0.05
    assert early_d < 1.5
    assert late_T > 1.5, f"T / T_Haff = {late_T:.3f} at 80 t0"
    assert late_d > 3 * early_d, f"density dispersion {late_d:.2f} at 80 t0 (early {early_d:.2f})"

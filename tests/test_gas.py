"""The granular gas (decks/gas.in) on all three engines: the equation of
state of elastic disks, hard and soft, Haff's cooling, and the inelastic
collapse of hard disks.

Every run: N = side^2 disks (400 unless said), D 0.03, periodic box at
area fraction eta, square-lattice start, Maxwellian velocities scaled to
E_kin = (N - 1) kT, an elastic warm-up of t_equil, then the run's e and
e_t. Z = P A / (N T), T = E_kin / N, from the time-averaged pressure
(LAMMPS and LIGGGHTS: compute pressure, kinetic part plus the pair
virial, which LIGGGHTS's granular pair tallies as LAMMPS's does: their
first rows agree to 1e-10; edmd: the collision virial); its window mean
and block standard error (10 blocks) from analysis.gas.

Hard disks (edmd), e = 1: Z within 1% of Luding's equation of state
(analysis.gas.luding_Z), statistical error below 0.3%. Measured over 50
time units (N 400): eta 0.3 2.0650 +- 0.08% (Luding 2.0632, +0.09%), 0.5
4.1058 +- 0.05% (4.1094, -0.09%), 0.65 8.4255 +- 0.05% (8.4085, +0.20%);
this test's 10 units: 2.0590 +- 0.11%, 4.1117 +- 0.12%, 8.4167 +- 0.09%.

Soft disks (LAMMPS, LIGGGHTS), e = 1, eta 0.5: Z falls short of the hard
value, as hard disks of the Barker-Henderson diameter
D_BH = D - sqrt(pi T / (2 kn)) would (analysis.gas.soft_Z: the deck's
spring kn = m (vmax / (overlap_tol D))^2, vmax = 6.07 sqrt(kT/m), makes
D - D_BH = 0.2065 overlap_tol D, an area fraction 0.41 overlap_tol lower,
a deficit of about 0.8 overlap_tol at eta 0.5). Deficits 1 - Z/Z_Luding
over 10 time units (steps_per_contact 10), LAMMPS / LIGGGHTS / BH:
    overlap_tol 0.1     7.76 +- 0.14%   7.67 +- 0.08%   7.7%
    overlap_tol 0.03    2.22 +- 0.13%   2.33 +- 0.16%   2.45%
    overlap_tol 0.01    0.54 +- 0.12%   0.85 +- 0.17%   0.83%
    overlap_tol 0.003   0.31 +- 0.22%   0.43 +- 0.13%   0.25%
    overlap_tol 0.001  -0.27 +- 0.12%   0.09 +- 0.12%   0.08%
(steps_per_contact 20, LAMMPS: 2.43 +- 0.06% at 0.03, 7.68 +- 0.18% at
0.1, 0.79 +- 0.07% at 0.01: the time step's own error is within about
0.2%). Below 0.01 the deficit is smaller than a test can resolve (an
error of 0.1% takes 20-40 time units, 5-10 minutes at 0.003), so the test takes
overlap_tol 0.1, 0.03, 0.01 over 4 units each: the deficits fall in that
order, each Z lies within 3 sigma + 0.3% (the time step's error and what
first-order BH leaves out) of the BH estimate, and the deficit at the
stiffest, 0.01, is below 1.5% (BH's 0.83% plus that allowance). This
test's runs: LAMMPS 7.43, 2.17, 0.78%, LIGGGHTS 7.87, 2.24, 0.71%
(errors 0.13-0.35%).

Cooling (LAMMPS, LIGGGHTS), e = 0.9, smooth disks (e_t = 1: Enskog's
energy loss holds for them up to the first Sonine correction, 0.5%),
eta 0.1, 1600 disks, t_equil 0.5 (9 collisions per disk; the collision
rate is Enskog's from t = 0.1 on): T(t) against Haff's law with Enskog's
t0 (analysis.gas.haff_t0). t0_Enskog / t0_fit over [0, t0] (T falls
fourfold), three seeds: LAMMPS 0.991, 0.999, 0.972, LIGGGHTS 0.967, 0.988,
0.968; edmd, six seeds, 0.973 +- 0.003 (tests/test_edmd_haff.py's protocol, a longer
warm-up: 0.988 +- 0.006); the largest |T / T_Haff - 1| of a row over
[0, t0/2] at most 2.8% (any engine). This test (seed 15485863): LAMMPS
0.967, LIGGGHTS 0.968, rows within 1.9%. Tolerances 5% on the ratio, 4%
on the rows.

Collapse (edmd), e = e_t = 0.3, eta 0.2, t_c = 0: the run stops with
`ERROR: inelastic collapse` at t = 0.153 (0.053 after the switch, 0.8 of
Haff's t0), exit status 1; with record_failure 1 the runner records it
in done.json (`failed`) instead of raising.
"""
import json

import numpy as np
import pytest

from analysis import gas
from analysis.trajectory import read_dump, read_printed

SOFT = ("lammps", "liggghts")


def measured_Z(rundir):
    """(Z, its block standard error, the run's GAS PARAMETERS and CONTACT MODEL)."""
    p = read_printed(rundir, "GAS PARAMETERS")
    table = gas.read_gas(rundir / "gas.txt")
    z, err = gas.window_Z(table, p["t_equil"])
    return z, err, p, read_printed(rundir, "CONTACT MODEL"), table


@pytest.mark.parametrize("engine", ("lammps", "liggghts", "edmd"))
def test_every_engine_writes_the_same_files(run_scene, engine):
    rundir = run_scene("gas", engine, side=6, eta=0.3, t_equil=0.02, t_run=0.05,
                       samples_per_t=400, frames_per_t=100)
    table = gas.read_gas(rundir / "gas.txt")
    assert tuple(table) == gas.COLUMNS
    assert np.all(np.diff(table["t"]) > 0) and len(table["t"]) >= 19
    assert np.all(np.diff(table["collisions"]) >= 0) and table["collisions"][-1] > 0
    p = read_printed(rundir, "GAS PARAMETERS")
    assert p["N"] == 36 and p["area"] == pytest.approx(36 * np.pi * 0.03 ** 2 / (4 * 0.3))
    result = read_printed(rundir, "GAS RESULT")
    # the engine's own window mean is <P> A / (N <T>) over every step (soft)
    # or every sample (edmd); the rows' Z is within a row's noise of it
    z, err = gas.window_Z(table, p["t_equil"], blocks=3)
    assert result["Z_window"] == pytest.approx(z, abs=4 * err + 0.02 * z)
    assert result["T"] == pytest.approx(table["T"][-1], rel=1e-9)
    traj = read_dump(rundir / "traj.dump")
    assert traj.n_atoms == 36 and traj.n_frames >= 5
    assert "ITEM: BOX BOUNDS pp pp pp" in (rundir / "traj.dump").read_text()[:300]
    overlaps = np.loadtxt(rundir / "overlap.txt", comments="#", ndmin=2)
    assert overlaps.shape[1] == 3
    assert np.max(overlaps[:, 1]) < 1.1 * 0.01 * 0.03     # within the spring's promise


@pytest.mark.parametrize("eta", (0.3, 0.5, 0.65))
def test_hard_disk_equation_of_state(run_scene, eta):
    rundir = run_scene("gas", "edmd", eta=eta, t_equil=0.2, t_run=10.2)
    z, err, *_ = measured_Z(rundir)
    ref = gas.luding_Z(eta)
    assert err / z < 0.003, f"statistical error {err / z:.2%} too large"
    assert abs(z / ref - 1) < 0.01, (f"eta {eta}: Z = {z:.4f} +- {err:.4f} "
                                     f"({err / z:.2%}), Luding 2001: {ref:.4f} "
                                     f"({z / ref - 1:+.2%})")


# the time step's error (steps_per_contact 10 against 20) and what the
# first-order Barker-Henderson estimate leaves out
SOFT_ALLOWANCE = 0.003
STIFFEST_BOUND = 0.015


@pytest.mark.parametrize("engine", SOFT)
def test_soft_disks_are_smaller_hard_disks(run_scene, engine):
    eta, hard = 0.5, gas.luding_Z(0.5)
    deficits, lines = [], []
    for tol in (0.1, 0.03, 0.01):
        rundir = run_scene("gas", engine, eta=eta, overlap_tol=tol, t_run=4.1)
        z, err, p, model, table = measured_Z(rundir)
        T = float(np.mean(table["T_avg"][table["t"] > p["t_equil"]]))
        estimate = gas.soft_Z(eta, p["D"], model["kn"], T)
        lines.append(f"overlap_tol {tol}: Z {z:.4f} +- {err:.4f}, deficit {1 - z / hard:.2%}, "
                     f"Barker-Henderson {estimate:.4f} ({1 - estimate / hard:.2%})")
        assert err / z < 0.006, lines[-1]
        assert abs(z - estimate) < 3 * err + SOFT_ALLOWANCE * estimate, "\n".join(lines)
        deficits.append(1 - z / hard)
    assert deficits[0] > deficits[1] > deficits[2], "\n".join(lines)
    assert deficits[2] < STIFFEST_BOUND, "\n".join(lines)


@pytest.mark.parametrize("engine", SOFT)
def test_cooling_follows_haff(run_scene, engine):
    eta, e, t_equil = 0.1, 0.9, 0.5
    t0 = gas.haff_t0(eta, 0.03, 1.0, e, 1.0)            # about 1.19 at T0 = 1
    rundir = run_scene("gas", engine, side=40, eta=eta, e=e, e_t=1, t_equil=t_equil,
                       t_run=round(t_equil + 1.05 * t0, 2))
    p = read_printed(rundir, "GAS PARAMETERS")
    table = gas.read_gas(rundir / "gas.txt")
    start = int(np.argmin(abs(table["t"] - p["t_equil"])))
    T0 = table["T"][start]
    t0 = gas.haff_t0(eta, p["D"], T0, e, 1.0)
    t = table["t"][start + 1:] - table["t"][start]
    T = table["T"][start + 1:]
    early = t <= t0
    ratio = t0 / gas.fit_haff_t0(t[early], T[early], T0)
    first = t <= 0.5 * t0
    worst = float(np.max(np.abs(T[first] / gas.haff_T(t[first], T0, t0) - 1)))
    assert T[early][-1] < 0.3 * T0                       # it did cool
    assert abs(ratio - 1) < 0.05, f"t0_Enskog / t0_fit = {ratio:.4f}"
    assert worst < 0.04, f"T / T_Haff off by {worst:.2%} within t0/2 = {t0 / 2:.3f}"


def test_hard_disks_collapse_and_the_runner_records_it(run_scene):
    rundir = run_scene("gas", "edmd", e=0.3, eta=0.2, t_c=0, t_equil=0.1, t_run=1,
                       samples_per_t=20, frames_per_t=2, record_failure=1)
    done = json.loads((rundir / "done.json").read_text())
    assert "inelastic collapse" in done["failed"] and "exit status 1" in done["failed"]
    errors = [ln for ln in (rundir / "screen.log").read_text().splitlines() if "ERROR" in ln]
    assert len(errors) == 1 and errors[0].startswith("ERROR: inelastic collapse at t = ")
    t_collapse = float(errors[0].split("t = ")[1].split(":")[0])
    assert 0.1 < t_collapse < 1

"""Side by side with ROSS (issue 15): a linear run-up of the ROSS peer rotor. Run by hand:

    PYTHONPATH=. python benchmarks/bench_peers.py

The rotor: m 200 kg, J_D 16 kg m^2, J_A 4 kg m^2, supports at -0.3 and +0.5 m, cage k 4e6 N/m and
a linear damper c 500 N s/m at each, imbalance 50 um; speed linear from 50 to 400 rad/s over 2 s
from t = 0.2 s, 3 s in all. Prints, in one run:
- mrcal's wall time of the run-up in a fresh process (with the first call, which loads the cached
  compiled kernel) and again (warm), its peak orbit radius of the rotor centre and the speed there;
- the closed-form steady unbalance response of the linear 4-DOF rotor, (K - w^2 M + i w (C + w G))
  Q = m e w^2 (1, -i, 0, 0): its maximum over speed, and its value at the speed of the run-up peak;
- the check against that closed form that a run-up cannot give (a fast sweep passes the resonance
  before the steady amplitude builds up, so its peak is well below the steady maximum): mrcal at
  a constant speed near the resonance, integrated until the free transient has decayed, against
  the steady amplitude there (target: within 0.5 %);
- ROSS on the same rotor if it is importable (the optional ``bench`` extra; ROSS 2.3 needs
  plotly < 6 to import): a disk (m, J_D, J_A) on a massless, practically rigid two-element shaft
  (E 2.1e16 Pa) on two bearings, its Newmark time response on a 0.1 ms grid with the speed as an
  array; its wall time of the first run (numba warm-up included) and of a second run, and its
  peak orbit radius at the disk; otherwise a message.
"""

import importlib.util
import sys
import time

from pathlib import Path

import numpy as np

from dynamics import LinearDamper, RigidRotor
from dynamics.rotor.integrate import IntegratorSettings, integrate
from dynamics.rotor.profiles import ConstantCurrent, ConstantSpeed, SpeedTable
from dynamics.rotor.rigid import gyroscopic_matrix, mass_matrix, stiffness_matrix, support_map
from dynamics.rotor.runup import RunUp

ROTOR = RigidRotor(mass=200.0, diametral_inertia=16.0, axial_inertia=4.0, eccentricity=50e-6,
                   support_positions=(-0.3, 0.5), cage_stiffness=(4e6, 4e6))
DAMPING = 500.0                                    # N s/m at each support
SPEED = SpeedTable(times=(0.2, 2.2), omegas=(50.0, 400.0))
END = 3.0                                          # s
SETTINGS = IntegratorSettings(method="LSODA", rtol=1e-7, atol=1e-9, record_interval=5e-4)
ROSS_ISSUE = "ROSS 2.3 (issue 15's figures): 0.8 s after a 4.5 s numba warm-up, peak 679-683 um " \
             "at 224 rad/s"


def system(speed):
    damper = LinearDamper(DAMPING)
    return RunUp(ROTOR, (damper, damper), speed, ConstantCurrent(0.0))


def centre_radius(result):
    """Orbit radius of the rotor centre, m, per sample."""
    return np.hypot(result.state[0], result.state[1])


def steady_amplitude(omega):
    """Closed-form steady orbit radius (m) of the rotor centre at constant speed omega (rad/s)."""
    damping = sum(DAMPING * support_map(x).T @ support_map(x) for x in ROTOR.support_positions)
    matrix = (stiffness_matrix(ROTOR) - omega ** 2 * mass_matrix(ROTOR)
              + 1j * omega * (damping + omega * gyroscopic_matrix(ROTOR)))
    force = ROTOR.mass * ROTOR.eccentricity * omega ** 2 * np.array([1.0, -1.0j, 0.0, 0.0])
    q = np.linalg.solve(matrix, force)
    # y = Re(Q_y e^{iwt}), z = Re(Q_z e^{iwt}): a circular forward orbit of radius |Q_y|
    return float(np.hypot(abs(q[0]), abs(q[1])) / np.sqrt(2))


def mrcal_runup():
    start = time.perf_counter()
    run = system(SPEED)
    result = integrate(run, END, SETTINGS)
    first = time.perf_counter() - start
    start = time.perf_counter()
    result = integrate(system(SPEED), END, SETTINGS)
    warm = time.perf_counter() - start
    radius = centre_radius(result)
    i = int(radius.argmax())
    return first, warm, float(radius[i]), float(SPEED.omega_at(result.time[i])), result


def steady_check(omega, settle=6.0, window=0.5):
    """mrcal's orbit radius at constant speed (max over the last ``window`` s after ``settle`` s)
    against the closed form; the free transient decays like exp(-zeta w t), zeta ~ 0.0125."""
    result = integrate(system(ConstantSpeed(omega)), settle, SETTINGS)
    late = result.time > settle - window
    return float(centre_radius(result)[late].max()), steady_amplitude(omega)


def main():
    rotor_comparison()
    fem_comparison()


def fem_comparison():
    """The FEM side by side: NGSolve on mrcal's own mesh (benchmarks/peers_ngsolve.py)."""
    sys.path.insert(0, str(Path(__file__).parent))
    from peers_ngsolve import run_ngsolve_comparison

    run_ngsolve_comparison()


def rotor_comparison():
    """The ROSS peer rotor: mrcal and, if importable, ROSS on the same linear run-up."""
    first, warm, peak, peak_speed, result = mrcal_runup()
    print(f"mrcal: run-up {first:.2f} s with the first call (cached kernel), {warm:.3f} s warm; "
          f"{result.n_rhs} RHS, {result.n_jac} Jacobians")
    print(f"mrcal: peak orbit radius of the rotor centre {peak * 1e6:.1f} um at "
          f"{peak_speed:.1f} rad/s")
    speeds = np.linspace(50.0, 400.0, 35001)
    steady = np.array([steady_amplitude(w) for w in speeds])
    k = int(steady.argmax())
    print(f"closed form, steady response: max {steady[k] * 1e6:.1f} um at {speeds[k]:.2f} rad/s; "
          f"{steady_amplitude(peak_speed) * 1e6:.1f} um at the run-up peak's speed: the 2 s sweep "
          f"peaks at {peak / steady[k]:.3f} of the steady maximum (it passes the resonance "
          f"faster than the amplitude builds up), so the run-up peak is NOT compared with it")
    for omega in (speeds[k], 224.0):
        got, reference = steady_check(float(omega))
        print(f"steady check at {omega:.2f} rad/s: mrcal {got * 1e6:.3f} um, closed form "
              f"{reference * 1e6:.3f} um, relative difference {got / reference - 1:+.2e} "
              f"(target within 0.5 %)")
    if importlib.util.find_spec("ross") is None:
        print("ROSS is not importable (pip install 'mrcal-sfd[bench]' or ross-rotordynamics): "
              "its run is skipped.")
        print(f"for reference only, not measured here: {ROSS_ISSUE}")
        return None
    ross_first, ross_warm, ross_peak, ross_speed, ross_import = ross_runup()
    print(f"ROSS: import {ross_import:.2f} s; run-up {ross_first:.2f} s the first time (numba "
          f"warm-up), {ross_warm:.3f} s the second; peak orbit radius at the disk "
          f"{ross_peak * 1e6:.1f} um at {ross_speed:.1f} rad/s")
    print(f"mrcal / ROSS: wall time {first / ross_first:.3f} (first runs), {warm / ross_warm:.3f} "
          f"(warm); peak {peak / ross_peak - 1:+.2e} relative")


def ross_runup(step=1e-4):
    """ROSS's run-up of the same rotor: (first s, second s, peak m, speed rad/s, import s)."""
    start = time.perf_counter()
    import ross  # noqa: F401  (its import alone is timed)
    imported = time.perf_counter() - start
    from mrcal.ross_export import bearing_element, rigid_rotor_model

    rotor = rigid_rotor_model(ROTOR, [lambda n, k=k: bearing_element(n, k, DAMPING)
                                      for k in ROTOR.cage_stiffness])
    t = np.arange(0.0, END + step / 2, step)
    omega = np.interp(t, SPEED.times, SPEED.omegas)
    force = rotor.unbalance_force_over_time([1], [ROTOR.mass * ROTOR.eccentricity], [0.0],
                                            omega, t)
    walls = []
    for _ in range(2):
        start = time.perf_counter()
        response = rotor.run_time_response(omega, force.T, t)
        walls.append(time.perf_counter() - start)
    disk_dof = rotor.number_dof * 1
    radius = np.hypot(response.yout[:, disk_dof], response.yout[:, disk_dof + 1])
    i = int(radius.argmax())
    return walls[0], walls[1], float(radius[i]), float(omega[i]), imported


if __name__ == "__main__":
    main()

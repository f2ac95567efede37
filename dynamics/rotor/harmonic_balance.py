"""Steady synchronous orbits of the rigid rotor on linear supports, and on MR films by harmonic
balance with the films' orbit coefficients (docs/theory.md §12).

The rotor is axisymmetric and so are its supports, so under the static imbalance at constant
speed w the forward circular orbits y + i z = Q e^{i w t} are an exact periodic solution of
equations 15-18 with any film whose force on a circular centred orbit is steady in the turning
frame (the MR film is). With support stiffness k_i + K_i and damping C_i the complex amplitudes
solve (K - w^2 M + i w (C + w G)) Q = m e_T w^2 (1, -i, 0, 0) (y = Re Q_y e^{i w t}, as in
benchmarks/bench_peers.py); harmonic balance closes the loop: K_i, C_i are the
orbit coefficients at the journal orbit radii |Q_i| that they produce.
"""

import numpy as np
from scipy import optimize

from dynamics.film.coefficients import orbit_coefficients
from dynamics.rotor.rigid import gyroscopic_matrix, mass_matrix, stiffness_matrix, support_map


def steady_orbit(rotor, omega, stiffness, damping):
    """Steady forward orbit radii (m) of the journals on linear supports at speed ``omega``.

    Parameters
    ----------
    rotor : RigidRotor
        With its cage springs (``cage_stiffness``, N/m).
    omega : float
        Constant speed, rad/s; the imbalance whirls synchronously.
    stiffness, damping : sequence of float, one per support
        Isotropic support stiffness added to the cage spring, N/m, and damping, N s/m.

    Returns
    -------
    ndarray, shape (n_supports,)
        Orbit radius of each journal, m.
    """
    maps = [support_map(x) for x in rotor.support_positions]
    k = stiffness_matrix(rotor) + sum(ki * t.T @ t for ki, t in zip(stiffness, maps))
    c = sum(ci * t.T @ t for ci, t in zip(damping, maps))
    matrix = k - omega ** 2 * mass_matrix(rotor) + 1j * omega * (c + omega *
                                                                 gyroscopic_matrix(rotor))
    force = rotor.mass * rotor.eccentricity * omega ** 2 * np.array([1.0, -1.0j, 0.0, 0.0])
    q = np.linalg.solve(matrix, force)
    # y = Re(Q_y e^{iwt}), z = Re(Q_z e^{iwt}) with Q_z = -i Q_y: a circle of radius |Q_y|
    return np.array([abs((t @ q)[0]) for t in maps])


def balanced_orbit(rotor, damper, omega, current, start=None):
    """Harmonic balance: the journal orbit radii (m) at which the film's orbit coefficients,
    as linear supports beside the cage springs, reproduce those radii.

    Parameters
    ----------
    rotor : RigidRotor
    damper : ShortMRDamper
        The same film at every support.
    omega : float
        Constant speed = whirl frequency, rad/s.
    current : float
        Coil current, A.
    start : sequence of float, optional
        First guess of the radii, m (default: the orbit on the cage springs with the film's
        coefficients at 0.3 clearance).

    Returns
    -------
    ndarray, shape (n_supports,)
        m; raises RuntimeError when the balance does not converge.
    """
    c = damper.clearance

    def coefficients(radii):
        oc = orbit_coefficients(damper, np.clip(radii, 1e-6 * c, 0.999 * c), omega, current)
        return oc.stiffness, oc.damping

    def residual(log_radii):
        radii = np.exp(log_radii)
        return np.log(steady_orbit(rotor, omega, *coefficients(radii))) - log_radii

    if start is None:
        guess = np.full(rotor.n_supports, 0.3 * c)
        start = steady_orbit(rotor, omega, *coefficients(guess))
    solution = optimize.root(residual, np.log(np.clip(start, 1e-6 * c, 0.999 * c)), tol=1e-12)
    if not solution.success:
        raise RuntimeError(f"harmonic balance did not converge: {solution.message}")
    return np.exp(solution.x)


def damped_whirl(rotor, omega, stiffness, damping):
    """Damped whirl frequencies and logarithmic decrements on isotropic linear supports.

    With r = y + i z and theta = phi_z - i phi_y (as in
    :func:`dynamics.rotor.campbell.complex_whirl_matrix`) and supports of stiffness
    k_i + K_i, damping C_i, equations 15-18 read m r'' + D0 r' + S0 r + D1 theta' + S1 theta = 0,
    J_D theta'' - i omega J_A theta' + D1 r' + S1 r + D2 theta' + S2 theta = 0 (S_n = sum
    (k_i + K_i) x_i^n, D_n = sum C_i x_i^n). Its roots s = -sigma + i lambda: lambda > 0
    whirls forward, lambda < 0 backward; log decrement 2 pi sigma / |lambda|.

    Returns
    -------
    forward, backward : list of (frequency rad/s, log decrement), ascending frequency
    """
    x = np.asarray(rotor.support_positions)
    k = np.asarray(rotor.cage_stiffness) + np.asarray(stiffness, dtype=float)
    c = np.asarray(damping, dtype=float) * np.ones_like(x)
    s_mat = np.array([[k.sum(), (k * x).sum()], [(k * x).sum(), (k * x ** 2).sum()]])
    d_mat = np.array([[c.sum(), (c * x).sum()], [(c * x).sum(), (c * x ** 2).sum()]])
    d_mat = d_mat + np.diag([0.0, -1j * omega * rotor.axial_inertia])
    m_inv = np.diag([1.0 / rotor.mass, 1.0 / rotor.diametral_inertia])
    roots = np.linalg.eigvals(np.block([[np.zeros((2, 2)), np.eye(2)],
                                        [-m_inv @ s_mat, -m_inv @ d_mat]]))
    def modes(sign):    # overdamped roots (lambda = 0) do not whirl
        return sorted((abs(s.imag), 2 * np.pi * -s.real / abs(s.imag))
                      for s in roots if sign * s.imag > 0)

    return modes(1), modes(-1)

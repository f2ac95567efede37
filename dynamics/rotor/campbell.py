"""Campbell diagram of the linearised, undamped rigid rotor; critical speeds.

At constant speed omega and without dampers, equations 15-18 are M q'' + omega G q' + K q = 0.
Its eigenvalues are +-i lambda_j(omega); each mode whirls forward (in the sense of the spin, +y
towards +z) or backward. A critical speed is where a whirl frequency meets the synchronous line,
lambda_j(omega) = omega; only forward whirl is excited by the imbalance (paper: "the
counter-rotating critical speed has no influence").

Two bounds are given for the MR-damped rotor:

- free dampers: the film carries no load, the rotor rests on its cage springs alone (the
  Newtonian or yielded film adds damping, not stiffness);
- locked dampers: a Bingham film below its yield load does not move, so the journal is held by
  the housing and the cage spring, short-circuited by the plug, carries no dynamic load; what is
  left between rotor and foundation is the rolling-element bearing, of stiffness
  ``bearing_stiffness``. With perfectly rigid bearings a rigid rotor has no critical speed at all.
"""

from __future__ import annotations

import dataclasses

import numpy as np
from numpy.typing import ArrayLike
from scipy import linalg, optimize

from dynamics.errors import DynamicsError
from dynamics.rotor.rigid import RigidRotor, gyroscopic_matrix, mass_matrix, stiffness_matrix


def state_matrix(rotor, omega):
    """First-order matrix A(omega), x' = A x, of the undamped rotor on its cage springs, (8, 8)."""
    m_inv = np.linalg.inv(mass_matrix(rotor))
    zero, eye = np.zeros((4, 4)), np.eye(4)
    return np.block([[zero, eye],
                     [-m_inv @ stiffness_matrix(rotor), -omega * m_inv @ gyroscopic_matrix(rotor)]])


def complex_whirl_matrix(rotor, omega):
    """Matrix whose real eigenvalues are the signed whirl frequencies at speed ``omega``, (4, 4).

    The supports are isotropic, so the motion is written with the complex coordinates
    r = y + i z (centre) and theta = phi_z - i phi_y (direction of the axis): equations 15-18
    without damping become m r'' + K0 r + K1 theta = 0 and J_D theta'' - i omega J_A theta' +
    K1 r + K2 theta = 0, with K0 = sum k_i, K1 = sum k_i x_i, K2 = sum k_i x_i^2. For
    (r, theta) = v e^{i lambda t}: (K - lambda^2 M + lambda omega J_A E) v = 0, E = diag(0, 1),
    solved as lambda (v, u) = [[0, I], [M^-1 K, omega M^-1 J_A E]] (v, u) with u = lambda v.
    lambda > 0 is forward whirl (in the sense of the spin), lambda < 0 backward.
    """
    x, k = np.asarray(rotor.support_positions), np.asarray(rotor.cage_stiffness)
    stiffness = np.array([[k.sum(), (k * x).sum()], [(k * x).sum(), (k * x**2).sum()]])
    m_inv = np.diag([1.0 / rotor.mass, 1.0 / rotor.diametral_inertia])
    gyro = np.diag([0.0, omega * rotor.axial_inertia])
    return np.block([[np.zeros((2, 2)), np.eye(2)], [m_inv @ stiffness, m_inv @ gyro]])


def whirl_frequencies(rotor, omega):
    """Forward and backward whirl frequencies (rad/s) at speed ``omega`` (rad/s).

    Returns
    -------
    forward, backward : ndarray
        Ascending natural frequencies of forward and of backward whirl, rad/s (> 0).
    """
    lam = linalg.eigvals(complex_whirl_matrix(rotor, omega)).real
    return np.sort(lam[lam > 0]), np.sort(-lam[lam < 0])


@dataclasses.dataclass(frozen=True)
class Campbell:
    """Whirl frequencies on a speed grid and the critical speeds.

    Attributes
    ----------
    speeds : ndarray, shape (n,)
        Rotor speeds, rad/s.
    forward, backward : ndarray, shape (n, modes)
        Whirl frequencies, rad/s (ascending per speed; NaN where a branch is absent).
    forward_critical, backward_critical : tuple of float
        Speeds where a forward / backward branch meets omega, rad/s, ascending.
    """

    speeds: np.ndarray
    forward: np.ndarray
    backward: np.ndarray
    forward_critical: tuple
    backward_critical: tuple


def _branches(rotor, speeds):
    rows = [whirl_frequencies(rotor, w) for w in speeds]
    width = max(max(len(f), len(b)) for f, b in rows)
    pad = lambda a: np.pad(a, (0, width - len(a)), constant_values=np.nan)  # noqa: E731
    return np.array([pad(f) for f, _ in rows]), np.array([pad(b) for _, b in rows])


def _crossings(rotor, speeds, branches, direction):
    """Speeds where each branch crosses the synchronous line, refined by Brent's method."""
    found = []
    for j in range(branches.shape[1]):
        gap = branches[:, j] - speeds
        change = ((gap[:-1] > 0) & (gap[1:] <= 0)) | ((gap[:-1] < 0) & (gap[1:] >= 0))
        for i in np.flatnonzero(change):
            def residual(w, j=j):
                f, b = whirl_frequencies(rotor, w)
                values = f if direction > 0 else b
                return values[j] - w
            found.append(optimize.brentq(residual, speeds[i], speeds[i + 1], xtol=1e-10))
    return tuple(sorted(found))


def campbell(rotor: RigidRotor, speeds: ArrayLike) -> Campbell:
    """The Campbell diagram of ``rotor`` on its cage springs over ``speeds`` (rad/s, ascending).

    Critical speeds are searched within the grid; refine the grid if two crossings may lie
    between neighbouring speeds.
    """
    speeds = np.asarray(speeds, dtype=float)
    if speeds.ndim != 1 or speeds.size < 2 or np.any(np.diff(speeds) <= 0) or speeds[0] < 0:
        raise DynamicsError("speeds", "needs at least 2 ascending speeds >= 0 rad/s")
    if not all(k > 0 for k in rotor.cage_stiffness):
        raise DynamicsError("cage_stiffness", "the Campbell diagram needs positive support "
                                              "stiffness")
    forward, backward = _branches(rotor, speeds)
    return Campbell(speeds, forward, backward, _crossings(rotor, speeds, forward, +1),
                    _crossings(rotor, speeds, backward, -1))


def locked_campbell(rotor: RigidRotor, bearing_stiffness: float, speeds: ArrayLike | None = None,
                    points: int = 401) -> Campbell:
    """The Campbell diagram with the dampers locked: the rotor on its rolling bearings alone.

    Parameters
    ----------
    bearing_stiffness : float or sequence of float
        Radial stiffness of each rolling-element bearing, N/m.
    speeds : array-like, optional
        Speeds, rad/s; default ``points`` speeds up to 1.5 times the highest natural frequency
        at rest, which brackets every critical speed of the stiff rotor.
    """
    locked = rotor.with_stiffness(bearing_stiffness)
    if speeds is None:
        forward, _ = whirl_frequencies(locked, 0.0)
        speeds = np.linspace(0.0, 1.5 * forward.max(), points)
    return campbell(locked, speeds)

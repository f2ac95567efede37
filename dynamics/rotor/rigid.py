"""Rigid, statically unbalanced rotor with 4 degrees of freedom (paper section 3, eqs. 15-18).

Coordinates q = (y, z, phi_y, phi_z): horizontal and vertical displacement of the rotor centre
(m) and small tilts about the y and z axes (rad); the spin is about +x, so positive rotation
carries +y towards +z. The state is x = (q, dq/dt), shape (8,) or (8, n) for n states at once.

Supports B_i at axial positions x_i (m, from the centre of gravity) move with the rotor:

    y_i = y + x_i phi_z,      z_i = z - x_i phi_y,

and a support force (F_y, F_z) at x_i gives the moments M_y = -x_i F_z, M_z = x_i F_y. Each
support force is the cage spring (-k_i y_i, -k_i z_i; prestressed, so the weight is balanced at
the centred position and neither the weight nor the prestress appears) plus the damper force.
In matrix form, with T_i = [[1, 0, 0, x_i], [0, 1, -x_i, 0]] mapping q to (y_i, z_i):

    M q'' + omega G q' + epsilon G q + K q = sum_i T_i^T F_damper,i + f_imbalance

    M = diag(m, m, J_D, J_D),   K = sum_i k_i T_i^T T_i,   G[2, 3] = J_A,  G[3, 2] = -J_A,
    f_imbalance = m e_T (epsilon sin phi_T + omega^2 cos phi_T,
                         -epsilon cos phi_T + omega^2 sin phi_T, 0, 0),

which is equations 15-18 term by term (the epsilon G q term is the epsilon J_A phi terms of 17-18).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
from numpy.typing import ArrayLike

from dynamics.errors import DynamicsError
from dynamics.summary import Summarised


@dataclasses.dataclass(frozen=True)
class RigidRotor(Summarised):
    """Mass, inertia, imbalance and supports of the rigid rotor.

    Parameters
    ----------
    mass : float
        Rotor mass m, kg.
    diametral_inertia : float
        Moment of inertia J_D about a diameter through the centre of gravity, kg m^2.
    axial_inertia : float
        Polar moment of inertia J_A about the spin axis, kg m^2.
    eccentricity : float
        Imbalance eccentricity e_T of the centre of gravity from the axis, m (>= 0).
    support_positions : tuple of float, length 2
        Axial positions x_1, x_2 of the supports B1, B2 from the centre of gravity, m.
    cage_stiffness : tuple of float
        Radial stiffness k_i of each support's cage spring, N/m (one per support).
    """

    SUMMARY = {"mass": "kg", "diametral_inertia": "kg_m2", "axial_inertia": "kg_m2",
               "eccentricity": "m", "support_positions": "m", "cage_stiffness": "N_per_m"}

    mass: float
    diametral_inertia: float
    axial_inertia: float
    eccentricity: float
    support_positions: tuple
    cage_stiffness: tuple

    def __post_init__(self):
        for name in ("mass", "diametral_inertia", "axial_inertia"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0):
                raise DynamicsError(name, f"must be positive, got {value!r}")
        if not (math.isfinite(self.eccentricity) and self.eccentricity >= 0):
            raise DynamicsError("eccentricity", f"must be >= 0 m, got {self.eccentricity!r}")
        positions = tuple(float(x) for x in self.support_positions)
        stiffness = tuple(float(k) for k in self.cage_stiffness)
        if len(positions) != 2:  # the paper's rotor: B1 and B2 (one alone cannot hold a tilt)
            raise DynamicsError("support_positions", f"needs the two supports B1, B2, got "
                                f"{len(positions)} positions {positions} m")
        if len(stiffness) != len(positions):
            raise DynamicsError("cage_stiffness", f"needs one value per support "
                                f"({len(positions)} positions), got {len(stiffness)}")
        if any(not (math.isfinite(k) and k >= 0) for k in stiffness):
            raise DynamicsError("cage_stiffness", f"must be >= 0 N/m, got {stiffness}")
        if len(set(positions)) != len(positions):
            raise DynamicsError("support_positions", f"must be distinct, got {positions}")
        object.__setattr__(self, "support_positions", positions)
        object.__setattr__(self, "cage_stiffness", stiffness)

    @property
    def n_supports(self) -> int:
        """Number of supports."""
        return len(self.support_positions)

    def with_stiffness(self, stiffness: ArrayLike) -> "RigidRotor":
        """The same rotor on supports of another stiffness (N/m, scalar or one per support)."""
        values = np.broadcast_to(np.asarray(stiffness, dtype=float), (self.n_supports,))
        return dataclasses.replace(self, cage_stiffness=tuple(values))


# --------------------------------------------------------------------------- linear matrices


def mass_matrix(rotor):
    """M = diag(m, m, J_D, J_D), shape (4, 4), SI."""
    return np.diag([rotor.mass, rotor.mass, rotor.diametral_inertia, rotor.diametral_inertia])


def gyroscopic_matrix(rotor):
    """G, G[2, 3] = J_A, G[3, 2] = -J_A (kg m^2): equations 17-18 read J_D phi'' + omega G phi'."""
    g = np.zeros((4, 4))
    g[2, 3] = rotor.axial_inertia
    g[3, 2] = -rotor.axial_inertia
    return g


def support_map(x_i):
    """T_i, shape (2, 4): (y_i, z_i) = T_i q for a support at axial position x_i (m)."""
    return np.array([[1.0, 0.0, 0.0, x_i], [0.0, 1.0, -x_i, 0.0]])


def stiffness_matrix(rotor):
    """K = sum_i k_i T_i^T T_i of the cage springs, shape (4, 4), N/m, N, N m."""
    return sum(k * support_map(x).T @ support_map(x)
               for x, k in zip(rotor.support_positions, rotor.cage_stiffness))


# --------------------------------------------------------------------------- kinematics


def journal_motion(rotor, state):
    """Displacement and velocity of every support journal.

    Parameters
    ----------
    rotor : RigidRotor
    state : ndarray, shape (8,) or (8, n)
        (y, z, phi_y, phi_z) in m, m, rad, rad, then their rates in m/s and rad/s.

    Returns
    -------
    y, z, vy, vz : ndarray, shape (n_supports,) or (n_supports, n)
        Journal displacements (m) and velocities (m/s) at each support.
    """
    x = np.asarray(rotor.support_positions).reshape((-1,) + (1,) * (np.ndim(state) - 1))
    y, z, phi_y, phi_z, vy, vz, wy, wz = state
    return y + x * phi_z, z - x * phi_y, vy + x * wz, vz - x * wy


def generalized_support_force(rotor, fy, fz):
    """sum_i T_i^T (F_y,i, F_z,i): forces (N) and moments (N m) on q from the support forces.

    Parameters
    ----------
    fy, fz : ndarray, shape (n_supports,) or (n_supports, n)
        Support force components acting on the rotor, N.

    Returns
    -------
    ndarray, shape (4,) or (4, n): F_y, F_z (N), M_y = -sum x_i F_z,i, M_z = sum x_i F_y,i (N m).
    """
    x = np.asarray(rotor.support_positions).reshape((-1,) + (1,) * (np.ndim(fy) - 1))
    return np.stack([fy.sum(axis=0), fz.sum(axis=0), -(x * fz).sum(axis=0), (x * fy).sum(axis=0)])


def imbalance_force(rotor, omega, epsilon, angle):
    """Imbalance terms of equations 15-16 (N), shape (4,) or (4, n) following the inputs.

    m e_T (epsilon sin phi_T + omega^2 cos phi_T) in y and m e_T (-epsilon cos phi_T +
    omega^2 sin phi_T) in z: the inertia of the centre of gravity at (e_T cos phi_T, e_T sin phi_T)
    relative to the rotor centre; nothing in the tilt equations (static imbalance).
    """
    me = rotor.mass * rotor.eccentricity
    c, s = np.cos(angle), np.sin(angle)
    zero = np.zeros_like(c)
    return np.stack([me * (epsilon * s + omega**2 * c), me * (-epsilon * c + omega**2 * s),
                     zero, zero])


def acceleration(rotor, state, omega, epsilon, generalized_force):
    """q'' from equations 15-18 given the total external generalized force (N, N m).

    Parameters
    ----------
    state : ndarray, shape (8,) or (8, n)
    omega, epsilon : float
        Angular speed (rad/s) and acceleration (rad/s^2).
    generalized_force : ndarray, shape (4,) or (4, n)
        Support forces mapped onto q plus the imbalance terms.

    Returns
    -------
    ndarray, shape (4,) or (4, n): y'', z'' (m/s^2), phi_y'', phi_z'' (rad/s^2).
    """
    y, z, phi_y, phi_z, vy, vz, wy, wz = state
    ja, jd = rotor.axial_inertia, rotor.diametral_inertia
    f = generalized_force
    return np.stack([
        f[0] / rotor.mass,
        f[1] / rotor.mass,
        (f[2] - omega * ja * wz - epsilon * ja * phi_z) / jd,   # eq. 17
        (f[3] + omega * ja * wy + epsilon * ja * phi_y) / jd,   # eq. 18
    ])


def kinetic_energy(rotor, state):
    """Kinetic energy of the lateral motion (J): translation of the centre plus tilt rates.

    The gyroscopic terms do no work, so with no damping, no imbalance and constant speed this
    plus :func:`spring_energy` is conserved.
    """
    vy, vz, wy, wz = state[4:8]
    return 0.5 * rotor.mass * (vy**2 + vz**2) + 0.5 * rotor.diametral_inertia * (wy**2 + wz**2)


def spring_energy(rotor, state):
    """Elastic energy of the cage springs about the centred (prestressed) position, J."""
    y, z, _, _ = journal_motion(rotor, state)
    k = np.asarray(rotor.cage_stiffness).reshape((-1,) + (1,) * (np.ndim(state) - 1))
    return 0.5 * (k * (y**2 + z**2)).sum(axis=0)

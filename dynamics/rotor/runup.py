"""A run-up: the rotor, its dampers, the speed and the current profile; the right-hand side.

The right-hand side evaluates equations 15-18 for many states at once (shape (8, n)). When every
support damper has a compiled kernel (its ``compiled_support()``: a ShortMRDamper whose
rheology and laws compile, or a LinearDamper) the right-hand side and its Jacobian are each ONE compiled call for both
supports (:func:`dynamics.film.kernel.rotor_rhs`, :func:`dynamics.film.kernel.rotor_jacobian`);
only the speed and current profiles are evaluated in Python. Any other damper (e.g. a wrapper
that times the calls, a Python rheology) takes the generic path through its ``force``.
"""

import dataclasses

import numpy as np

from dynamics.errors import DynamicsError, FilmContactError
from dynamics.film import kernel
from dynamics.rotor.rigid import (RigidRotor, acceleration, generalized_support_force,
                                  imbalance_force, journal_motion)


@dataclasses.dataclass(frozen=True)
class RunUp:
    """Everything that defines one simulated case.

    Parameters
    ----------
    rotor : RigidRotor
    dampers : tuple
        One damper per support, each with ``force(y, z, vy, vz, current) -> (Fy, Fz)`` in SI
        (N from m, m/s and A). Pass the same object twice to evaluate both in one call.
    speed : profile
        ``omega_at(t)``, ``epsilon_at(t)``, ``angle_at(t)`` (rad/s, rad/s^2, rad), see
        :mod:`dynamics.rotor.profiles`.
    current : callable
        ``current(t, omega) -> I`` in A.
    min_film : float
        Smallest film thickness, m, below which the run counts as contact and stops: the
        squeeze-film force grows like 1/h^3 and never lets h reach 0, but a film thinner than
        the MR particles (1-10 um) no longer is a fluid film. 0 stops only at h <= 0.
    """

    rotor: RigidRotor
    dampers: tuple
    speed: object
    current: object
    min_film: float = 0.0
    _compiled: tuple = dataclasses.field(init=False, repr=False, compare=False, default=None)
    _last_profiles: list = dataclasses.field(init=False, repr=False, compare=False,
                                             default=None)

    def __post_init__(self):
        if not self.min_film >= 0:
            raise DynamicsError("min_film", f"must be >= 0 m, got {self.min_film!r}")
        dampers = tuple(self.dampers)
        if len(dampers) != self.rotor.n_supports:
            raise DynamicsError("dampers", f"needs one damper per support "
                                f"({self.rotor.n_supports}), got {len(dampers)}")
        object.__setattr__(self, "dampers", dampers)
        object.__setattr__(self, "_compiled", _compiled_arguments(self.rotor, dampers))
        object.__setattr__(self, "_last_profiles", [None, None])

    @property
    def shared_damper(self) -> bool:
        """True when every support uses the same damper object (one vectorised call)."""
        return all(d is self.dampers[0] for d in self.dampers)


def _compiled_damper(damper):
    """(kind, parameters, rule) of a damper for :func:`kernel.rotor_rhs` (its
    ``compiled_support()``), or None."""
    method = getattr(damper, "compiled_support", None)
    return method() if callable(method) else None


def _compiled_arguments(rotor, dampers):
    """The rotor and damper arguments of the compiled right-hand side, or None when a damper
    has no compiled kernel (or the rotor has not two supports)."""
    parts = [_compiled_damper(d) for d in dampers]
    if len(parts) != 2 or any(p is None for p in parts):
        return None
    r = np.empty(kernel.R_SIZE)
    r[[kernel.R_MASS, kernel.R_DIAMETRAL, kernel.R_AXIAL, kernel.R_IMBALANCE]] = (
        rotor.mass, rotor.diametral_inertia, rotor.axial_inertia,
        rotor.mass * rotor.eccentricity)
    r[[kernel.R_X1, kernel.R_X2]] = rotor.support_positions
    r[[kernel.R_K1, kernel.R_K2]] = rotor.cage_stiffness
    kinds = np.array([parts[0][0], parts[1][0]], dtype=np.int64)
    return (r, kinds, parts[0][1], parts[0][2], parts[1][1], parts[1][2])


def _profiles(system, t):
    """omega (rad/s), epsilon (rad/s^2), angle (rad) and current (A) at time t (s).

    The last time's values are kept: the solver's corrector iterations and the Jacobian call
    the right-hand side several times at one t, and the profiles (pure functions of t) cost a
    third of a compiled right-hand side.
    """
    last = system._last_profiles
    if last[0] == t:
        return last[1]
    scalar = getattr(system.speed, "state_at", None)      # a profile's scalar path, if any
    if scalar is not None:
        omega, epsilon, angle = scalar(t)
    else:
        omega, epsilon, angle = (float(f(t)) for f in (system.speed.omega_at,
                                                        system.speed.epsilon_at,
                                                        system.speed.angle_at))
    values = (omega, epsilon, angle, float(system.current(t, omega)))
    last[0], last[1] = t, values
    return values


def damper_forces(system, y, z, vy, vz, current):
    """Damper force on every journal, N; arrays of shape (n_supports,) or (n_supports, n)."""
    if system.shared_damper:
        return system.dampers[0].force(y, z, vy, vz, current)
    pairs = [d.force(y[i], z[i], vy[i], vz[i], current) for i, d in enumerate(system.dampers)]
    return np.stack([p[0] for p in pairs]), np.stack([p[1] for p in pairs])


def support_forces(system, t, state):
    """Cage-spring and damper forces on the rotor at every support at time ``t`` (s).

    Returns
    -------
    dict of ndarray, shape (n_supports,) or (n_supports, n)
        ``y, z`` journal displacement (m), ``spring_y, spring_z, damper_y, damper_z`` (N) and
        the scalar ``omega`` (rad/s) and ``current`` (A).
    """
    y, z, vy, vz = journal_motion(system.rotor, state)
    omega = float(system.speed.omega_at(t))
    current = float(system.current(t, omega))
    k = np.asarray(system.rotor.cage_stiffness).reshape((-1,) + (1,) * (np.ndim(state) - 1))
    dy, dz = damper_forces(system, y, z, vy, vz, current)
    return {"y": y, "z": z, "spring_y": -k * y, "spring_z": -k * z, "damper_y": dy,
            "damper_z": dz, "omega": omega, "current": current}


def rhs(system, t, state):
    """dx/dt of the state x = (q, q'), shape (8,) or (8, n), from equations 15-18.

    Raises
    ------
    FilmContactError
        From the damper, when a journal state closes the film.
    """
    if system._compiled is not None:
        states = np.asarray(state, dtype=float)
        columns = np.ascontiguousarray(states.reshape(8, -1))
        out = np.empty_like(columns)
        if kernel.rotor_rhs(*system._compiled, *_profiles(system, t), columns,
                            out) == kernel.OK:
            return out.reshape(states.shape)
        # a bad state: the generic path raises with the message
    return _generic_rhs(system, t, state)


def _generic_rhs(system, t, state):
    """``rhs`` through the dampers' ``force`` (any damper object)."""
    f = support_forces(system, t, state)
    generalized = generalized_support_force(
        system.rotor, f["spring_y"] + f["damper_y"], f["spring_z"] + f["damper_z"])
    omega, epsilon = f["omega"], float(system.speed.epsilon_at(t))
    imbalance = imbalance_force(system.rotor, omega, epsilon, float(system.speed.angle_at(t)))
    if np.ndim(state) == 2:
        imbalance = imbalance[:, None]
    acc = acceleration(system.rotor, state, omega, epsilon, generalized + imbalance)
    return np.concatenate([state[4:8], acc])


def jacobian(system, t, state, relative_step=1e-7):
    """Finite-difference d(rhs)/dx, shape (8, 8), compiled (or one vectorised rhs call).

    The kinematic rows (dq/dt = q') are exact; only the acceleration rows are differenced, with
    a forward step of ``relative_step`` times max(|x_i|, a floor per component). On the example
    the entries agree to ~1e-5 between steps 1e-8 and 1e-5: truncation and round-off are both
    small for the smooth (regularised) damper force, and Newton iterations need no more. With
    compiled dampers the nine right-hand sides are evaluated inside one compiled call.
    """
    state = np.asarray(state, dtype=float)
    step = relative_step * np.maximum(np.abs(state), _STATE_FLOOR)
    if system._compiled is not None:
        jac = np.empty((8, 8))
        if kernel.rotor_jacobian(*system._compiled, *_profiles(system, t),
                                 np.ascontiguousarray(state), step, jac) == kernel.OK:
            return jac
    columns = state[:, None] + np.diag(step)
    values = _generic_rhs(system, t, np.column_stack([state, columns]))
    base = values[:, 0]
    jac = (values[:, 1:] - base[:, None]) / step[None, :]
    jac[:4] = np.hstack([np.zeros((4, 4)), np.eye(4)])
    return jac


# displacement (m), tilt (rad), velocity (m/s), tilt rate (rad/s) below which steps stay fixed
_STATE_FLOOR = np.array([1e-6, 1e-6, 1e-5, 1e-5, 1e-4, 1e-4, 1e-3, 1e-3])


def check_film(system, t, state):
    """Raise FilmContactError when the thinnest film at a support is below ``system.min_film``.

    Dampers without a ``clearance`` attribute (linear dampers) are never in contact.
    """
    y, z, _, _ = journal_motion(system.rotor, state)
    for i, damper in enumerate(system.dampers):
        clearance = getattr(damper, "clearance", None)
        if clearance is None:
            continue
        thinnest = clearance - float(np.hypot(y[i], z[i]))
        if thinnest <= system.min_film:
            raise FilmContactError(
                f"film contact at support B{i + 1} at t = {t:.6g} s: thinnest film "
                f"{thinnest * 1e6:.4g} um <= {system.min_film * 1e6:.4g} um "
                f"(clearance {clearance * 1e3:.4g} mm)")

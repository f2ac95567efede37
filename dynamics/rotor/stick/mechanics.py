"""Mechanical systems with journals that stick, and the constraint of a stuck journal.

A system for :class:`dynamics.rotor.stick.StickSlipIntegration` has ``n_dof`` coordinates q, state
x = (q, q') (shape (2 n_dof,) or (2 n_dof, m)), and contacts i (journals in films) whose velocity
is v_i = T_i q' with constant maps T_i (2 x n_dof). It provides

- ``maps``: the T_i, shape (n_contacts, 2, n_dof);
- ``inverse_mass``: M^-1, shape (n_dof, n_dof);
- ``acceleration(t, x, slipping)``: q'' with the film forces of the slipping contacts only (a
  stuck contact's film force is the constraint force, found by :func:`hold_forces`);
- ``film_force(i, t, x)``: the film force of a slipping contact, N;
- ``friction_set(i, t, x)``: the :class:`FrictionSet` of contact i at rest at x;
- ``check(t, x)``: raises when the state is not admissible (film contact).

A system may also provide ``mode(stuck)``, the :class:`Mode` of a stuck set (the integrator
asks for one per set and keeps it); without it the integrator builds the generic :class:`Mode`.

:class:`RotorOnFilms` is the rigid rotor of a :class:`dynamics.rotor.runup.RunUp` on its films;
its modes (:class:`CompiledMode`) are one compiled call per right-hand side.
"""

import numpy as np

from dynamics.film import kernel
from dynamics.rotor.rigid import (acceleration, generalized_support_force, imbalance_force,
                                  journal_motion, mass_matrix, support_map)
from dynamics.rotor.runup import _profiles, check_film
from dynamics.rotor.stick.friction_set import DIRECTIONS, FrictionSet


def constraint_map(maps, stuck):
    """A, shape (2 len(stuck), n_dof): the rows T_i of the stuck contacts."""
    return np.concatenate([maps[i] for i in sorted(stuck)], axis=0)


def _constraint(system, stuck):
    """(A, (A M^-1 A^T)^-1, M^-1 A^T) of the stuck set, kept on the system: A and M are
    constant, and the integrator asks for the same few sets at every step."""
    cache = system.__dict__.setdefault("_constraints", {})
    key = frozenset(stuck)
    found = cache.get(key)
    if found is None:
        a = constraint_map(system.maps, stuck)
        m_inv_at = system.inverse_mass @ a.T
        found = cache[key] = (a, np.linalg.inv(a @ m_inv_at), m_inv_at)
    return found


def hold_forces(system, stuck, free_acceleration):
    """Film forces that keep the stuck journals at rest, N, shape (len(stuck), 2[, m]).

    With A the stuck rows and a_free the acceleration without them, the constraint force lam
    on the journals gives q'' = a_free + M^-1 A^T lam with A q'' = 0 (A is constant):
    lam = -(A M^-1 A^T)^-1 A a_free.
    """
    a, inverse, _ = _constraint(system, stuck)
    lam = -(inverse @ (a @ free_acceleration))
    return lam.reshape((len(stuck), 2) + lam.shape[1:])


def constrained_acceleration(system, stuck, free_acceleration):
    """q'' with the stuck journals held at rest, shape of ``free_acceleration``."""
    if not stuck:
        return free_acceleration
    a, inverse, m_inv_at = _constraint(system, stuck)
    if a.shape[0] >= system.n_dof:      # every coordinate locked: at rest exactly (no round-off
        return np.zeros_like(free_acceleration)   # drift, whose phase would be noise)
    return free_acceleration - m_inv_at @ (inverse @ (a @ free_acceleration))


def velocity_change(system, stuck, contact_velocity):
    """The smallest change of q' in the kinetic-energy norm that sets the velocities of the
    contacts ``stuck`` (sorted) to ``contact_velocity`` (shape (2 len(stuck),), m/s) minus
    their present ones: dq' = M^-1 A^T (A M^-1 A^T)^-1 dv (an inelastic, frictional impulse
    when it brings journals to rest)."""
    a = constraint_map(system.maps, stuck)
    return system.inverse_mass @ a.T @ np.linalg.solve(a @ system.inverse_mass @ a.T,
                                                        contact_velocity)


class Mode:
    """The motion of a system with the journals of one stuck set held at rest.

    Parameters
    ----------
    system : object
        The system (the interface of this module).
    stuck : frozenset of int
        The contacts held at rest.
    """

    def __init__(self, system, stuck):
        self.system, self.stuck = system, frozenset(stuck)
        self.order = sorted(self.stuck)
        self.slipping = np.array([i not in self.stuck for i in range(system.n_contacts)])

    def free(self, t, x):
        """q'' without the stuck journals' films (their hold forces not yet applied), shape
        (n_dof,) or (n_dof, m); ``t`` a float or an array of m times (s)."""
        return self.system.acceleration(t, x, self.slipping)

    def rhs(self, t, x):
        """dx/dt with the stuck journals held at rest, x of shape (2 n_dof,) or (2 n_dof, m)."""
        n = self.system.n_dof
        free = self.free(t, x)
        return np.concatenate([x[n:], constrained_acceleration(self.system, self.stuck, free)])

    def hold_forces(self, t, x):
        """Film forces holding the stuck journals at rest, N, shape (len(stuck), 2[, m])."""
        return hold_forces(self.system, self.stuck, self.free(t, x))


class CompiledMode(Mode):
    """:class:`Mode` of a :class:`RotorOnFilms` on compiled dampers: at one time the right-hand
    side is one call of :func:`dynamics.film.kernel.rotor_rhs` with the stuck supports as
    NO_DAMPER, then the constraint's projection; the numpy equations of the generic mode to
    rounding (tests/test_nonsmooth.py), without their Python layers. A state the kernel refuses
    takes the generic path, which raises with its message."""

    def __init__(self, system, stuck):
        super().__init__(system, stuck)
        rotor, kinds, p1, rule1, p2, rule2 = system.runup._compiled
        self._arguments = (rotor, np.where(self.slipping, kinds, kernel.NO_DAMPER), p1, rule1,
                           p2, rule2)
        self._constraint = _constraint(system, self.stuck) if self.stuck else None
        self._locked = bool(self.stuck) and 2 * len(self.stuck) >= system.n_dof

    def _derivative(self, t, x):
        """The kernel's dx/dt of x, shape (2 n_dof, m), or None on a state it refuses."""
        states = np.ascontiguousarray(x.reshape(2 * self.system.n_dof, -1))
        out = np.empty_like(states)
        if kernel.rotor_rhs(*self._arguments, *_profiles(self.system.runup, t), states,
                            out) != kernel.OK:
            return None
        return out

    def free(self, t, x):
        if np.ndim(t) == 0:
            out = self._derivative(float(t), x)
            if out is not None:
                n = self.system.n_dof
                return out[n:].reshape((n,) + np.shape(x)[1:])
        return super().free(t, x)

    def rhs(self, t, x):
        out = self._derivative(t, x)
        if out is None:
            return super().rhs(t, x)
        n = self.system.n_dof
        if self._locked:                # every coordinate locked: at rest exactly
            out[n:] = 0.0
        elif self._constraint is not None:
            a, inverse, m_inv_at = self._constraint
            free = out[n:].reshape((n,) + np.shape(x)[1:])
            out[n:] = (free - m_inv_at @ (inverse @ (a @ free))).reshape(n, -1)
        return out.reshape(np.shape(x))


class RotorOnFilms:
    """The rigid rotor of a run-up on its films, as a system with sticking journals.

    Parameters
    ----------
    runup : dynamics.rotor.runup.RunUp
        Its dampers need ``plug_limit_forces`` (a Bingham film).
    directions : int
        Velocity directions sampled for each friction set.
    """

    n_dof = 4

    def __init__(self, runup, directions=DIRECTIONS):
        self.runup, self.directions = runup, directions
        rotor = runup.rotor
        self.maps = np.array([support_map(x) for x in rotor.support_positions])
        self.inverse_mass = np.linalg.inv(mass_matrix(rotor))
        self.n_contacts = rotor.n_supports
        self._stiffness = np.asarray(rotor.cage_stiffness)

    def speed(self, t):
        """omega (rad/s), epsilon (rad/s^2), rotation angle (rad) and current (A) at ``t``."""
        if np.ndim(t) == 0:
            return _profiles(self.runup, float(t))      # floats, kept for the last time
        s = self.runup.speed
        omega = np.asarray(s.omega_at(t), dtype=float)
        current = np.asarray(self.runup.current(t, omega), dtype=float)
        return omega, np.asarray(s.epsilon_at(t), dtype=float), np.asarray(s.angle_at(t)), \
            current

    def film_forces(self, t, x, slipping):
        """Film forces of the slipping contacts (0 at the others), N, two arrays of shape
        (n_contacts,) or (n_contacts, m)."""
        y, z, vy, vz = journal_motion(self.runup.rotor, x)
        current = np.broadcast_to(self.speed(t)[3], y.shape[1:])
        fy, fz = np.zeros_like(y), np.zeros_like(y)
        for i in np.flatnonzero(slipping):
            fy[i], fz[i] = self.runup.dampers[i].force(y[i], z[i], vy[i], vz[i], current)
        return fy, fz

    def acceleration(self, t, x, slipping):
        """q'' (shape (4,) or (4, m)) with the film forces of the ``slipping`` contacts (bool
        per contact); ``t`` a float or, for m states, an array of shape (m,): the numpy
        equations of :mod:`dynamics.rotor.rigid` (the compiled path is :class:`CompiledMode`)."""
        rotor = self.runup.rotor
        y, z, _, _ = journal_motion(rotor, x)
        k = self._stiffness.reshape((-1,) + (1,) * (np.ndim(x) - 1))
        fy, fz = self.film_forces(t, x, slipping)
        generalized = generalized_support_force(rotor, fy - k * y, fz - k * z)
        omega, epsilon, angle, _ = self.speed(t)
        imbalance = imbalance_force(rotor, omega, epsilon, angle)
        if np.ndim(x) == 2 and imbalance.ndim == 1:
            imbalance = imbalance[:, None]
        return acceleration(rotor, x, omega, epsilon, generalized + imbalance)

    def mode(self, stuck):
        """The :class:`Mode` of the stuck set ``stuck``: compiled when the dampers are."""
        return (CompiledMode if self.runup._compiled is not None else Mode)(self, stuck)

    def friction_set(self, i, t, x):
        """The friction set of support i with its journal at rest at state ``x``, time ``t``:
        one compiled call for every direction when the damper compiles
        (:meth:`FrictionSet.of_kernel`), else the damper's ``plug_limit_forces``."""
        y, z, _, _ = journal_motion(self.runup.rotor, x)
        y, z, current = float(y[i]), float(z[i]), float(self.speed(t)[3])
        compiled = self.runup._compiled
        if compiled is not None and compiled[1][i] == kernel.MR_DAMPER:
            found = FrictionSet.of_kernel(compiled[2 + 2 * i], y, z, current, self.directions)
            if found is not None:
                return found
        return FrictionSet.of_film(self.runup.dampers[i], y, z, current, self.directions)

    def set_key(self, i, t, x):
        """What the friction set of contact i depends on: its journal position (m) and the
        current (A); a set is reused while these stay the same to ``SET_TOLERANCE``."""
        y, z = self.maps[i] @ x[:self.n_dof]          # (y_i, z_i) = T_i q
        return np.array([y, z, float(self.speed(t)[3])])

    def key_scale(self, i):
        """Scale of ``set_key`` (m, m, A) for its tolerance."""
        clearance = getattr(self.runup.dampers[i], "clearance", 1.0)
        return np.array([clearance, clearance, 1.0])

    def check(self, t, x):
        """Film contact (``RunUp.min_film``) raises :class:`FilmContactError`."""
        check_film(self.runup, t, x)

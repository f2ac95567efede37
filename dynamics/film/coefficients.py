"""Equivalent linear coefficients of the MR squeeze film, for linear rotordynamics (theory §12).

Two linearisations, both computed from the damper's own force (:meth:`ShortMRDamper.force`, the
compiled kernel), never from a second film model:

- **Orbit coefficients** (describing function, :func:`orbit_coefficients`). The journal whirls on
  a circular centred orbit of radius r at whirl frequency w, y + i z = r e^{i w t}. The film
  depends on phi - w t only, so in the frame that turns with the journal the force is steady;
  its first harmonic over one orbit, radial F_r and tangential F_t, defines
  K_eq = -F_r / r (N/m) and C_eq = -F_t / (r w) (N s/m): the isotropic spring and dashpot that
  transmit the same first-harmonic force on that orbit. They depend on r, w and the current I
  (through B(h, I) and tau_y(B)); they exist for the Bingham and the bilinear film alike, for any
  r in (0, c) and w > 0.
- **Small-perturbation coefficients** (:func:`perturbation_coefficients`) about a static
  eccentricity: K = -dF/d(y, z), C = -dF/d(vy, vz) at v = 0. They exist only where F is
  differentiable at rest: the bilinear film (at rest its whole gap is unyielded, a Newtonian
  fluid of viscosity kappa eta) whose pressure stays above p_cavitation under the perturbation.
  At rest no film moves, so K = 0; C is the uncavitated (2 pi) film's damping matrix with the
  plug viscosity. The Bingham film at rest is a rigid plug: its force is set-valued (any load
  inside the yield envelope, docs/theory.md §8), so it has no derivative there; its linear
  meaning is a locked film (the rotor on its rolling bearings) for loads below the envelope,
  or the orbit coefficients of the orbit it is driven into (which grow like 1/r as r -> 0, the
  describing function of dry friction).
"""

import dataclasses

import numpy as np

from dynamics.errors import DynamicsError

ORBIT_PHASES = 8   # samples of one orbit for its first harmonic: the rotating-frame force is
                   # constant on a circular centred orbit, so 8 phases are exact and their
                   # spread (``OrbitCoefficients.spread``) measures the quadrature's rotation error
PERTURBATION_FRACTION = 0.1   # velocity step / the smallest velocity at which the film yields
                              # or cavitates: the force is linear below it, so central
                              # differences are exact there, and 10 x keeps the step inside
DISPLACEMENT_STEP = 1e-4      # clearances: small against the distance to contact (1e-3 c at
                              # e/c = 0.999); at rest F = 0 at every position anyway


@dataclasses.dataclass(frozen=True)
class OrbitCoefficients:
    """K_eq (N/m), C_eq (N s/m) of circular centred orbits, and the forces they come from.

    Attributes
    ----------
    stiffness, damping : ndarray
        K_eq = -F_r / r, N/m, and C_eq = -F_t / (r w), N s/m, broadcast shape of the inputs.
    radial_force, tangential_force : ndarray
        First harmonic of the film force along the journal's radius and its velocity, N.
    spread : ndarray
        Largest relative departure of one phase's rotating-frame force from their mean: 0 for
        an exact circular orbit, the quadrature's rotation error in practice.
    """

    stiffness: np.ndarray
    damping: np.ndarray
    radial_force: np.ndarray
    tangential_force: np.ndarray
    spread: np.ndarray


def orbit_coefficients(damper, radius, whirl, current, phases=ORBIT_PHASES):
    """Equivalent coefficients of ``damper`` on circular centred orbits.

    Parameters
    ----------
    damper : ShortMRDamper
        Any film with ``force(y, z, vy, vz, current)`` and a ``clearance``.
    radius : float or ndarray
        Orbit radius r, m, 0 < r < clearance.
    whirl : float or ndarray
        Whirl frequency w, rad/s (> 0; forward whirl, +y towards +z).
    current : float or ndarray
        Coil current, A.
    phases : int
        Samples of the orbit for its first harmonic.

    Returns
    -------
    OrbitCoefficients
        Of the broadcast shape of ``radius``, ``whirl``, ``current``.

    Raises
    ------
    DynamicsError
        A radius outside (0, clearance) or a whirl frequency <= 0 (``field`` names it).
    """
    r, w, i = np.broadcast_arrays(*(np.asarray(x, dtype=float) for x in (radius, whirl, current)))
    if not np.all((r > 0) & (r < damper.clearance)):
        raise DynamicsError("radius", f"orbit radii must lie in (0, {damper.clearance:g}) m, "
                            f"got {r.min():g} ... {r.max():g} m")
    if not np.all(w > 0):
        raise DynamicsError("whirl", f"whirl frequencies must be > 0 rad/s, got {w.min():g}")
    angle = 2 * np.pi * np.arange(phases) / phases              # journal phase w t, (phases,)
    cos, sin = np.cos(angle), np.sin(angle)
    rr, ww = r[..., None], w[..., None]
    fy, fz = damper.force(rr * cos, rr * sin, -rr * ww * sin, rr * ww * cos, i[..., None])
    radial = fy * cos + fz * sin                              # along (cos, sin): outwards
    tangential = -fy * sin + fz * cos                         # along the journal's velocity
    mean_r, mean_t = radial.mean(axis=-1), tangential.mean(axis=-1)
    size = np.maximum(np.hypot(mean_r, mean_t), np.finfo(float).tiny)
    spread = np.hypot(radial - mean_r[..., None], tangential - mean_t[..., None]).max(axis=-1)
    return OrbitCoefficients(-mean_r / r, -mean_t / (r * w), mean_r, mean_t, spread / size)


def perturbation_coefficients(damper, y, z, current, samples=256):
    """Small-perturbation stiffness and damping of the film at rest at (y, z).

    Central differences of the damper's force with a velocity step of PERTURBATION_FRACTION
    times the smallest velocity at which part of the film yields or cavitates (below it the
    force is linear in the velocity, so the differences are exact) and a displacement step of
    DISPLACEMENT_STEP clearances (immaterial: at rest the force is 0 at every position, so K is
    0; the difference checks that the film says so).

    Parameters
    ----------
    damper : ShortMRDamper
        With a regularised (bilinear) film, or a Newtonian one (tau_y = 0), and p_cavitation
        below p_ambient.
    y, z : float
        Static journal position, m, inside the clearance.
    current : float
        Coil current, A.
    samples : int
        Angles at which the thresholds are evaluated.

    Returns
    -------
    K, C : ndarray, shape (2, 2)
        N/m and N s/m, rows (Fy, Fz), columns (y, z) resp. (vy, vz).

    Raises
    ------
    DynamicsError
        Where the coefficients do not exist: a Bingham film (a rigid plug at rest: its force is
        set-valued) or a film that cavitates at any velocity (p_cavitation = p_ambient, the
        pi-film: its force is positively homogeneous in v, not linear).
    """
    if getattr(damper.rheology, "sticks", False):
        raise DynamicsError("rheology", "the Bingham film at rest is a rigid plug with a "
                            "set-valued force: it has no small-perturbation coefficients (use "
                            "the bilinear film, or orbit coefficients)")
    dv = PERTURBATION_FRACTION * _linear_speed(damper, y, z, current, samples)
    dx = DISPLACEMENT_STEP * damper.clearance
    steps = np.array([dx, dx, dv, dv])
    base = np.array([y, z, 0.0, 0.0])
    states = np.concatenate([base + np.diag(steps), base - np.diag(steps)]).T   # (4, 8)
    f = np.array(damper.force(*states, current))                                # (2, 8)
    jacobian = -(f[:, :4] - f[:, 4:]) / (2 * steps)
    return jacobian[:, :2], jacobian[:, 2:]


def _linear_speed(damper, y, z, current, samples):
    """Largest journal speed (m/s) at rest below which no part of the film yields or cavitates.

    Short film of viscosity mu: p - p_A = -6 mu hdot (L^2/4 - Z^2) / h^3 and |hdot| <= |v|;
    cavitation needs |p - p_A| = 3 mu |hdot| L^2 / (2 h^3) >= p_A - p_cav at Z = 0, yield (of
    the bilinear core, mu = kappa eta) 6 mu |hdot| L / h^3 >= 2 tau_y / h at Z = L/2.
    """
    phi = np.linspace(0.0, 2 * np.pi, samples, endpoint=False)
    h, tau_y, _ = damper.film_state(np.cos(phi)[None], np.sin(phi)[None], np.array([y]),
                                    np.array([z]), np.zeros(1), np.zeros(1), np.array([current]))
    h, tau_y = h[0], tau_y[0]
    yielding = np.all(tau_y > 0)
    mu = damper.viscosity * (getattr(damper.rheology, "kappa", 1.0) if yielding else 1.0)
    length = damper.length
    drop = damper.p_ambient - damper.p_cavitation
    if drop <= 0:
        raise DynamicsError("p_cavitation", "equals p_ambient: the film cavitates at any "
                            "velocity (pi-film), its force is not differentiable at rest")
    speeds = [np.min(2 * drop * h ** 3 / (3 * mu * length ** 2))]
    if yielding:
        speeds.append(np.min(tau_y * h ** 2 / (3 * mu * length)))
    return float(min(speeds))

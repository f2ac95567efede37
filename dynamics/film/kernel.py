"""The compiled (numba) kernel of the short MR damper force and of the rigid-rotor right-hand side.

This is THE implementation of the film force for the built-in rheologies (the Bingham family of
:mod:`dynamics.film.rheology`) with any induction and yield-stress law that has a compiled form
(:mod:`dynamics.film.compiled_laws`: the paper's and the tabulated ones): per state it samples
the film to place the panels (:mod:`dynamics.film.quadrature`: graded ladders, or for a film with
a yield layer below NEAR_CONTACT at the default nodes the onset-mapped rule, whose roots it
refines with the compiled node functions), then sums the closed-form axial load
(:mod:`dynamics.film.bingham`) over the nodes, all in one compiled loop with no temporaries beyond
a few small arrays. The same per-state function serves one state, many states, and both
supports of the rotor inside ``rotor_rhs``, so a rotor right-hand side is one compiled call.

A damper is described to the kernel by a parameter vector (``MR_*`` indices below) and its four
rule arrays (Gauss nodes and weights of one panel, uniform samples away from and near contact),
made by :meth:`dynamics.ShortMRDamper._kernel_arguments`. Every function is compiled on first use
and cached on disk (``cache=True``): later processes load it in well under a second.

The exact (stick-slip) Bingham run-up of dynamics/rotor/stick calls ``rotor_rhs`` too, with a
stuck support as NO_DAMPER.

Status codes returned to Python: 0 fine, 1 a non-finite input, 2 the film closed (h <= 0); Python
then re-checks the state to raise the error with its message.
"""

import numba
import numpy as np

from dynamics.film import compiled_laws
from dynamics.film.bingham import centre_drop_node, film_load_node
from dynamics.film.quadrature import (B_SIZE, B_X, BRACKETS, MAX_EDGES, ONSET_ITERATIONS,
                                      ONSET_MAX_NODES, illinois_step, needs_value,
                                      onset_brackets, onset_nodes, panel_edges)

GRADED_PANELS = 3     # geometric panels per side of each zero of hdot for the bilinear model
NEAR_CONTACT = 0.9    # eccentricity ratio above which panels are graded into the thinnest film
THIN_PANELS = 3       # geometric panels per side of the thinnest film
NEAR_SAMPLES = 4      # times more samples for the edges near contact: 2.3e-4 -> 6.5e-6 (bilinear)

# indices of the damper parameter vector
(MR_RADIUS, MR_LENGTH, MR_CLEARANCE, MR_VISCOSITY, MR_LAW_KIND, MR_LAW_AT, MR_STRESS_KIND,
 MR_STRESS_AT, MR_P_AMBIENT, MR_P_CAVITATION, MR_NU, MR_YIELD_LAYER, MR_ONSET_RULE,
 MR_SIZE) = range(14)
# the law's and the yield stress's vectors (dynamics.film.compiled_laws) follow MR_SIZE, at
# p[MR_LAW_AT] and p[MR_STRESS_AT]

# kinds of support damper in the rotor kernel
NO_DAMPER, MR_DAMPER, LINEAR_DAMPER = 0, 1, 2

OK, NOT_FINITE, CLOSED = 0, 1, 2

_jit = numba.njit(cache=True, nogil=True, error_model="numpy")   # IEEE division, as numpy


@_jit
def law_curve(p, current):
    """The induction law's interpolant at ``current`` (A), once per state
    (:func:`compiled_laws.law_curve`; empty for the paper law)."""
    return compiled_laws.law_curve(p, int(p[MR_LAW_AT]), int(p[MR_LAW_KIND]), current)


@_jit
def film_node(p, curve, cos, sin, y, z, vy, vz, current):
    """Plug gradient a = 2 tau_y / h (Pa/m), k = 12 eta |hdot| / h^3 (Pa/m^2) and hdot (m/s) at
    the angle of (cos, sin): h = c - y cos - z sin, hdot = -vy cos - vz sin, tau_y(B(h, I)) by
    the damper's laws (``curve``: :func:`law_curve` at this current)."""
    h = p[MR_CLEARANCE] - y * cos - z * sin
    hdot = -vy * cos - vz * sin
    b = compiled_laws.induction(p, int(p[MR_LAW_AT]), int(p[MR_LAW_KIND]), curve, h, current)
    tau_y = compiled_laws.yield_stress(p, int(p[MR_STRESS_AT]), int(p[MR_STRESS_KIND]), b)
    return 2 * tau_y / h, (12 * p[MR_VISCOSITY]) * abs(hdot) / (h * h * h), hdot


@_jit
def check_state(p, y, z, vy, vz, current):
    """Status of one damper state: OK, NOT_FINITE or CLOSED."""
    if not (np.isfinite(y) and np.isfinite(z) and np.isfinite(vy) and np.isfinite(vz)
            and np.isfinite(current)):
        return NOT_FINITE
    if np.hypot(y, z) >= p[MR_CLEARANCE]:
        return CLOSED
    return OK


@_jit
def mr_force(p, t, wt, samples_far, samples_near, y, z, vy, vz, current):
    """Film force (Fy, Fz) in N of one valid state (docs/theory.md §3, §4; eq. 10 of the paper).

    Parameters
    ----------
    p : ndarray, shape (MR_SIZE,)
        Damper parameters (SI).
    t, wt : ndarray, shape (n,)
        Smoothstep Gauss rule on [0, 1] (``quadrature.smoothstep_rule``).
    samples_far, samples_near : ndarray
        Uniform sample angles (rad) from the start of the suction arc, below and above
        NEAR_CONTACT: [0, pi], or [0, 2 pi] for a rheology with a yield layer.
    y, z, vy, vz, current : float
        Journal displacement (m), velocity (m/s) and coil current (A).
    """
    half, drop_cav, nu = p[MR_LENGTH] / 2, p[MR_P_AMBIENT] - p[MR_P_CAVITATION], p[MR_NU]
    layer = p[MR_YIELD_LAYER] != 0
    eccentricity = np.hypot(y, z)
    thin_film = eccentricity > NEAR_CONTACT * p[MR_CLEARANCE]
    if layer and p[MR_ONSET_RULE] != 0 and not thin_film:
        return mr_force_onset(p, samples_far, y, z, vy, vz, current)
    curve = law_curve(p, current)
    samples = samples_near if thin_film else samples_far
    psi = np.arctan2(vz, vy) + np.pi / 2          # start of the suction arc
    n_samples = samples.size
    n_suction = (n_samples - 1) // 2 + 1 if layer else n_samples
    excess = np.empty(n_suction)
    unyielded = np.empty(n_samples if layer else 0)
    for j in range(n_samples):
        phi = psi + samples[j]
        a, k, _ = film_node(p, curve, np.cos(phi), np.sin(phi), y, z, vy, vz, current)
        if j < n_suction:
            excess[j] = centre_drop_node(a, k, half, nu)[0] - drop_cav
        if layer:
            unyielded[j] = nu * a - k * half
    edges = np.empty(MAX_EDGES)
    count = panel_edges(samples, excess, unyielded, GRADED_PANELS, thin_film,
                        np.arctan2(z, y) - psi, eccentricity / p[MR_CLEARANCE], THIN_PANELS,
                        edges)
    sum_cos, sum_sin = 0.0, 0.0
    for j in range(count - 1):
        width = edges[j + 1] - edges[j]
        for i in range(t.size):
            fc, fs = _node_load(p, curve, (edges[j] + width * t[i]) + psi, width * wt[i], y,
                                z, vy, vz, current)
            sum_cos += fc
            sum_sin += fs
    return -p[MR_RADIUS] * sum_cos, -p[MR_RADIUS] * sum_sin


@_jit
def _node_load(p, curve, theta, weight, y, z, vy, vz, current):
    """One quadrature node's share of the film load at angle theta (rad) with its weight (rad):
    (load cos theta, load sin theta), N/m before the factor -R."""
    half, drop_cav, nu = p[MR_LENGTH] / 2, p[MR_P_AMBIENT] - p[MR_P_CAVITATION], p[MR_NU]
    cos, sin = np.cos(theta), np.sin(theta)
    a, k, hdot = film_node(p, curve, cos, sin, y, z, vy, vz, current)
    load = weight * film_load_node(a, k, np.sign(hdot), half, drop_cav, nu)
    return load * cos, load * sin


@_jit
def _signed_root_function(p, curve, row, theta, y, z, vy, vz, current):
    """The function whose sign change ``row`` of the onset brackets is, at angle theta (rad):
    centre suction minus (p_A - p_cav) (cavitation edges, rows 0, 1), Pa, or minus the yield
    margin nu a - k L/2 (yield onsets), Pa/m."""
    half, nu = p[MR_LENGTH] / 2, p[MR_NU]
    a, k, _ = film_node(p, curve, np.cos(theta), np.sin(theta), y, z, vy, vz, current)
    if row < 2:
        return centre_drop_node(a, k, half, nu)[0] - (p[MR_P_AMBIENT] - p[MR_P_CAVITATION])
    return -(nu * a - k * half)


@_jit
def mr_force_onset(p, samples, y, z, vy, vz, current):
    """``mr_force`` of a film with a yield layer below NEAR_CONTACT by the onset-mapped rule
    (:mod:`dynamics.film.quadrature`): roots bracketed on ``samples`` ([0, 2 pi]) and refined,
    then one sum over the rule's nodes."""
    half, drop_cav, nu = p[MR_LENGTH] / 2, p[MR_P_AMBIENT] - p[MR_P_CAVITATION], p[MR_NU]
    psi = np.arctan2(vz, vy) + np.pi / 2          # start of the suction arc
    curve = law_curve(p, current)
    n_samples = samples.size
    n_suction = n_samples // 2 + 1
    excess = np.empty(n_suction)
    unyielded = np.empty(n_samples)
    for j in range(n_samples):
        phi = psi + samples[j]
        a, k, _ = film_node(p, curve, np.cos(phi), np.sin(phi), y, z, vy, vz, current)
        if j < n_suction:
            excess[j] = centre_drop_node(a, k, half, nu)[0] - drop_cav
        unyielded[j] = nu * a - k * half
    brackets = np.empty((BRACKETS, B_SIZE))
    onset_brackets(samples, excess, unyielded, brackets)
    for _ in range(ONSET_ITERATIONS):
        for row in range(BRACKETS):
            if needs_value(brackets, row):
                fx = _signed_root_function(p, curve, row, psi + brackets[row, B_X], y, z, vy,
                                           vz, current)
                illinois_step(brackets, row, fx)
    nodes, weights = np.empty(ONSET_MAX_NODES), np.empty(ONSET_MAX_NODES)
    count = onset_nodes(brackets, np.arctan2(z, y) - psi, eccentricity_ratio(p, y, z), nodes,
                        weights)
    sum_cos, sum_sin = 0.0, 0.0
    for i in range(count):
        fc, fs = _node_load(p, curve, nodes[i] + psi, weights[i], y, z, vy, vz, current)
        sum_cos += fc
        sum_sin += fs
    return -p[MR_RADIUS] * sum_cos, -p[MR_RADIUS] * sum_sin


@_jit
def eccentricity_ratio(p, y, z):
    """e / c of a journal at (y, z) m."""
    return np.hypot(y, z) / p[MR_CLEARANCE]


@_jit
def mr_forces(p, t, wt, samples_far, samples_near, y, z, vy, vz, current, fy, fz):
    """``mr_force`` of many states (flat arrays) into fy, fz (N); returns the first bad status
    (the outputs are then incomplete)."""
    for m in range(y.size):
        status = check_state(p, y[m], z[m], vy[m], vz[m], current[m])
        if status != OK:
            return status
        fy[m], fz[m] = mr_force(p, t, wt, samples_far, samples_near, y[m], z[m], vy[m], vz[m],
                                current[m])
    return OK


@_jit
def mr_force_checked(p, t, wt, samples_far, samples_near, y, z, vy, vz, current):
    """``mr_force`` of one state with its status (forces 0 unless OK)."""
    status = check_state(p, y, z, vy, vz, current)
    if status != OK:
        return 0.0, 0.0, status
    fy, fz = mr_force(p, t, wt, samples_far, samples_near, y, z, vy, vz, current)
    return fy, fz, OK


# --------------------------------------------------------------------------- the rigid rotor

# indices of the rotor parameter vector
(R_MASS, R_DIAMETRAL, R_AXIAL, R_IMBALANCE, R_X1, R_X2, R_K1, R_K2, R_SIZE) = range(9)


@_jit
def _support_damper(kind, p, rule, y, z, vy, vz, current):
    """Damper force (N) of one support and the status of its state."""
    if kind == MR_DAMPER:
        status = check_state(p, y, z, vy, vz, current)
        if status != OK:
            return 0.0, 0.0, status
        fy, fz = mr_force(p, rule[0], rule[1], rule[2], rule[3], y, z, vy, vz, current)
        return fy, fz, OK
    if kind == LINEAR_DAMPER:     # p = (damping N s/m, stiffness N/m)
        return -p[0] * vy - p[1] * y, -p[0] * vz - p[1] * z, OK
    return 0.0, 0.0, OK


@_jit
def _rhs_column(rotor, kinds, p1, rule1, p2, rule2, omega, epsilon, cos_angle, sin_angle,
                current, x, out):
    """dx/dt of one state x (8,) into out (8,), equations 15-18 (see dynamics/rotor/rigid.py:
    support i at x_i carries (y + x_i phi_z, z - x_i phi_y); force = cage spring + damper)."""
    y, z, phi_y, phi_z, vy, vz, wy, wz = x[0], x[1], x[2], x[3], x[4], x[5], x[6], x[7]
    g0, g1, g2, g3 = 0.0, 0.0, 0.0, 0.0
    for i in range(2):
        xi = rotor[R_X1 + i]
        ki = rotor[R_K1 + i]
        yi, zi, vyi, vzi = y + xi * phi_z, z - xi * phi_y, vy + xi * wz, vz - xi * wy
        if i == 0:
            dy, dz, status = _support_damper(kinds[0], p1, rule1, yi, zi, vyi, vzi, current)
        else:
            dy, dz, status = _support_damper(kinds[1], p2, rule2, yi, zi, vyi, vzi, current)
        if status != OK:
            return status
        fy, fz = -ki * yi + dy, -ki * zi + dz
        g0 += fy
        g1 += fz
        g2 += -(xi * fz)
        g3 += xi * fy
    me = rotor[R_IMBALANCE]
    ja, jd = rotor[R_AXIAL], rotor[R_DIAMETRAL]
    square = omega * omega
    out[0], out[1], out[2], out[3] = vy, vz, wy, wz
    out[4] = (g0 + me * (epsilon * sin_angle + square * cos_angle)) / rotor[R_MASS]
    out[5] = (g1 + me * (-epsilon * cos_angle + square * sin_angle)) / rotor[R_MASS]
    out[6] = (g2 - omega * ja * wz - epsilon * ja * phi_z) / jd      # eq. 17
    out[7] = (g3 + omega * ja * wy + epsilon * ja * phi_y) / jd      # eq. 18
    return OK


@_jit
def rotor_rhs(rotor, kinds, p1, rule1, p2, rule2, omega, epsilon, angle, current, states, out):
    """dx/dt of states (8, n) into out (8, n); returns the first bad status."""
    column, derivative = np.empty(8), np.empty(8)
    cos_angle, sin_angle = np.cos(angle), np.sin(angle)
    for m in range(states.shape[1]):
        for r in range(8):
            column[r] = states[r, m]
        status = _rhs_column(rotor, kinds, p1, rule1, p2, rule2, omega, epsilon, cos_angle,
                             sin_angle, current, column, derivative)
        if status != OK:
            return status
        for r in range(8):
            out[r, m] = derivative[r]
    return OK


@_jit
def rotor_jacobian(rotor, kinds, p1, rule1, p2, rule2, omega, epsilon, angle, current, state,
                   step, jac):
    """Forward-difference d(rhs)/dx (8, 8) into jac, the steps ``step`` (8,) given; the
    kinematic rows (dq/dt = q') are set exactly. Returns the first bad status."""
    base, shifted, column = np.empty(8), np.empty(8), np.empty(8)
    cos_angle, sin_angle = np.cos(angle), np.sin(angle)
    status = _rhs_column(rotor, kinds, p1, rule1, p2, rule2, omega, epsilon, cos_angle,
                         sin_angle, current, state, base)
    if status != OK:
        return status
    for c in range(8):
        for r in range(8):
            column[r] = state[r]
        column[c] = state[c] + step[c]
        status = _rhs_column(rotor, kinds, p1, rule1, p2, rule2, omega, epsilon, cos_angle,
                             sin_angle, current, column, shifted)
        if status != OK:
            return status
        for r in range(4, 8):
            jac[r, c] = (shifted[r] - base[r]) / step[c]
        for r in range(4):
            jac[r, c] = 1.0 if c == r + 4 else 0.0
    return OK


# --------------------------------------------------------------------------- the film at rest

PLUG_CELLS = 4        # cells of the film's circle per friction-set direction (plug_limits)


@_jit
def _plug_loads(p, curve, theta, y, z, current):
    """Plug-limit film loads (Pa m) at angle theta (rad) of a journal at rest at (y, z): on
    the squeeze side (hdot < 0) and on the suction side (hdot > 0), ``film_load_node`` as the
    Newtonian gradient vanishes (rho = 1, the plug: I(L/2) = a (L/2)^2 / 2, the centre drop
    a L/2 and, cavitated, the edge gradient a)."""
    half, drop_cav = p[MR_LENGTH] / 2, p[MR_P_AMBIENT] - p[MR_P_CAVITATION]
    a, _, _ = film_node(p, curve, np.cos(theta), np.sin(theta), y, z, 0.0, 0.0, current)
    squeeze = a * half * half
    excess = a * half - drop_cav
    suction = excess * excess / a - squeeze if excess > 0 and a > 0 else -squeeze
    return squeeze, suction


@_jit
def plug_limits(p, y, z, current, t, wt, fy, fz):
    """Plug-limit forces F_0(e_j) (N) into fy, fz (shape (n,)) for the n velocity directions
    e_j at 2 pi j / n of a journal at rest at (y, z) (m), coil at ``current`` (A): the
    boundary of its film's friction set (docs/theory.md §8), ``ShortMRDamper.
    plug_limit_forces`` of every direction at once.

    At rest the film's plug gradient a(theta) does not depend on the direction, only which
    half of the film squeezes: theta within pi/2 of e_j. So the loads of both sides are
    integrated once per cell of a uniform grid of PLUG_CELLS n cells (Gauss rule t, wt on
    [0, 1]), whose edges hold every half's ends, and each F_0(e_j) is a sum of cells (running
    sums): PLUG_CELLS n t.size node evaluations in all instead of a film force per direction."""
    n = fy.size
    cells = PLUG_CELLS * n
    quarter = cells // 4
    width = 2 * np.pi / cells
    curve = law_curve(p, current)
    # running sums over the cells of (squeeze, suction) load times (cos, sin)
    sums = np.zeros((4, cells + 1))
    for c in range(cells):
        sq_c, sq_s, su_c, su_s = 0.0, 0.0, 0.0, 0.0
        for g in range(t.size):
            theta = (c + t[g]) * width
            weight = wt[g] * width
            squeeze, suction = _plug_loads(p, curve, theta, y, z, current)
            cos, sin = np.cos(theta), np.sin(theta)
            sq_c += weight * squeeze * cos
            sq_s += weight * squeeze * sin
            su_c += weight * suction * cos
            su_s += weight * suction * sin
        sums[0, c + 1] = sums[0, c] + sq_c
        sums[1, c + 1] = sums[1, c] + sq_s
        sums[2, c + 1] = sums[2, c] + su_c
        sums[3, c + 1] = sums[3, c] + su_s
    for j in range(n):
        start = (PLUG_CELLS * j - quarter) % cells      # the squeeze half: 2 quarter cells
        end = start + 2 * quarter
        half_sums = np.empty(4)
        for r in range(4):
            if end <= cells:
                half_sums[r] = sums[r, end] - sums[r, start]
            else:
                half_sums[r] = sums[r, cells] - sums[r, start] + sums[r, end - cells]
        # squeeze loads over the squeeze half, suction loads over the rest of the circle
        fy[j] = -p[MR_RADIUS] * (half_sums[0] + sums[2, cells] - half_sums[2])
        fz[j] = -p[MR_RADIUS] * (half_sums[1] + sums[3, cells] - half_sums[3])


_GAUSS = np.polynomial.legendre.leggauss(4)
_PLUG_RULE = ((_GAUSS[0] + 1) / 2, _GAUSS[1] / 2)
"""4-point Gauss rule on [0, 1] of each cell of :func:`plug_limits`: the loads are smooth in a
cell but for the kinks of the tabulated laws; measured on the realistic rig (tabulated law and
yield stress, 1 mm film) against a grid 8 times finer: 4.5e-8 at e = 0.9 c, 5e-11 at 0.3 c."""


def plug_limit_forces(p, y, z, current, directions):
    """Plug-limit forces (Fy, Fz), N, shape (directions,), of the directions 2 pi j /
    directions of a journal at rest at (y, z) m, coil at ``current`` A (:func:`plug_limits`);
    None for a state the kernel refuses (the caller's generic path then raises)."""
    if check_state(p, y, z, 0.0, 0.0, current) != OK:
        return None
    fy, fz = np.empty(directions), np.empty(directions)
    plug_limits(p, y, z, current, *_PLUG_RULE, fy, fz)
    return fy, fz

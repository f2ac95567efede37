"""Brute-force reference of the short-damper force: a phi x Z grid, the cubic solved at every node.

Independent of the closed forms of ``dynamics.film.bingham``: the gradient at each node is the largest
eigenvalue of the companion matrix of the slit cubic written in physical variables, the pressure
is the trapezoidal integral of the gradient from the end, and the force the trapezoidal rule in Z
and the periodic trapezoidal rule in phi. Errors: O(1/n_phi) from the jumps at the sign changes
of hdot, O(n_z^-1.5) from the sqrt(Z) start of the gradient at the plug. Slow; for tests and the
benchmark only.
"""

import numpy as np


def slit_gradient(h, tau_y, eta, hdot_abs, z, nu=0.0):
    """|p'| (Pa/m): largest root of h^3 G^3 - 3 (lam h^2 tau_y + 4 eta |hdot| Z) G^2 + 4 lam tau_y^3

    For the bilinear fluid (nu = 1 / kappa > 0) the film is a Newtonian fluid of viscosity
    kappa * eta while the wall stress G h / 2 stays below tau_y.
    """
    lam = 1.0 - nu
    h, tau_y, hdot_abs, z = np.broadcast_arrays(h, tau_y, hdot_abs, z)
    c2 = -3 * (lam * h * h * tau_y + 4 * eta * hdot_abs * z) / h ** 3
    c0 = 4 * lam * tau_y ** 3 / h ** 3
    companion = np.zeros(h.shape + (3, 3))
    companion[..., 0, 0] = -c2
    companion[..., 0, 2] = -c0
    companion[..., 1, 0] = 1.0
    companion[..., 2, 1] = 1.0
    g = np.max(np.linalg.eigvals(companion).real, axis=-1)
    if nu == 0:
        return g
    newtonian = 12 * eta * hdot_abs * z / (nu * h ** 3)
    return np.where(newtonian * h / 2 <= tau_y, newtonian, g)


def axial_pressure(h, tau_y, eta, hdot, z, p_ambient, p_cavitation, nu=0.0):
    """p_d on the grid z (ascending, 0 ... L/2) for nodes h, tau_y, hdot of shape (n,): (n, nz)."""
    g = slit_gradient(h[:, None], tau_y[:, None], eta, np.abs(hdot)[:, None], z[None, :], nu)
    steps = 0.5 * (g[:, 1:] + g[:, :-1]) * np.diff(z)
    drop_from_end = np.concatenate([np.cumsum(steps[:, ::-1], axis=1)[:, ::-1],
                                    np.zeros((len(h), 1))], axis=1)
    p = p_ambient - np.sign(hdot)[:, None] * drop_from_end
    return np.maximum(p, p_cavitation)


def force(damper, y, z, vy, vz, current, n_phi=2000, n_z=401, chunk=200_000):
    """(Fy, Fz) in N of one state on an n_phi x n_z grid (Z symmetric: half length, doubled).

    For a damper whose rheology is of the Bingham family (``Bingham`` or ``BilinearBingham``: it
    reads ``damper.rheology.nu``).

    The grid is processed in blocks of about ``chunk`` nodes to bound the memory.
    """
    phi = 2 * np.pi * np.arange(n_phi) / n_phi
    zz = np.linspace(0.0, damper.length / 2, n_z)
    load = np.empty(n_phi)
    for block in np.array_split(np.arange(n_phi), max(1, n_phi * n_z // chunk)):
        h = damper.clearance - y * np.cos(phi[block]) - z * np.sin(phi[block])
        hdot = -vy * np.cos(phi[block]) - vz * np.sin(phi[block])
        tau_y = damper.yield_stress.tau_y(damper.law.B(h, current))
        p = axial_pressure(h, tau_y, damper.viscosity, hdot, zz, damper.p_ambient,
                           damper.p_cavitation, damper.rheology.nu)
        load[block] = 2 * np.trapezoid(p - damper.p_ambient, zz, axis=1)
    step = 2 * np.pi / n_phi
    return (-damper.radius * step * np.sum(load * np.cos(phi)),
            -damper.radius * step * np.sum(load * np.sin(phi)))

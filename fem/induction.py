"""Post-processing of A_z: flux density B = curl A and the mean induction in each film."""

import numpy as np

from geometry.regions import FILM_OUTWARD


def flux_density(basis, a):
    """B = curl A_z at the quadrature points.

    Parameters
    ----------
    basis : skfem.CellBasis
    a : ndarray, shape (n_dofs,)
        A_z, Wb/m.

    Returns
    -------
    bx, by : ndarray, shape (n_elements, n_quadrature_points)
        Flux density components, T.
    """
    grad_a = basis.interpolate(a).grad
    return grad_a[1], -grad_a[0]


def element_mean_induction(basis, a):
    """Mean |B| per element, T, shape (n_elements,)."""
    bx, by = flux_density(basis, a)
    dx = basis.dx
    return np.sum(np.hypot(bx, by) * dx, axis=1) / np.sum(dx, axis=1)


def film_means(basis, a, tags, films=FILM_OUTWARD):
    """Mean induction over each whole film region (its full thickness and damper length).

    The mean over the film area equals the mean along the damper length of the through-thickness
    average, i.e. the paper's "slight variations along the length ... averaged".

    Parameters
    ----------
    basis : skfem.CellBasis
    a : ndarray, shape (n_dofs,)
        A_z, Wb/m.
    tags : ndarray of int, shape (n_elements,)
    films : mapping of int to float
        Film tag -> y component of its outward (radial) normal.

    Returns
    -------
    dict
        tag -> (mean |B| in T, mean outward normal B in T).
    """
    bx, by = flux_density(basis, a)
    dx = basis.dx
    means = {}
    for tag, outward in films.items():
        cells = tags == tag
        area = dx[cells].sum()
        means[tag] = (float(np.sum(np.hypot(bx, by)[cells] * dx[cells]) / area),
                      float(np.sum(outward * by[cells] * dx[cells]) / area))
    return means

"""Post-processing of B at the quadrature points: element means, film means, peaks per region.

Functions take plain arrays (see fem.magnetostatic.FieldSolution): bx, by and the quadrature
measure, shape (n_elements, n_quadrature_points), and the region tag of each element.
"""

import numpy as np

from geometry.regions import FILM_OUTWARD


def element_mean_induction(bx, by, measure):
    """Mean |B| per element, T, shape (n_elements,)."""
    return np.sum(np.hypot(bx, by) * measure, axis=1) / np.sum(measure, axis=1)


def film_means(bx, by, measure, tags, films=FILM_OUTWARD):
    """Mean induction over each whole film region (its full thickness and damper length).

    The mean over the film area equals the mean along the damper length of the through-thickness
    average, i.e. the paper's "slight variations along the length ... averaged".

    Parameters
    ----------
    bx, by : ndarray, shape (n_elements, n_quadrature_points)
        Flux density, T.
    measure : ndarray, shape (n_elements, n_quadrature_points)
        Quadrature weights times the Jacobian, m^2.
    tags : ndarray of int, shape (n_elements,)
    films : mapping of int to float or to (float, float)
        Film tag -> its outward unit normal (n_x, n_y), or the y component alone (n_x = 0).

    Returns
    -------
    dict
        tag -> (mean |B| in T, mean outward normal B in T).
    """
    means = {}
    for tag, outward in films.items():
        nx, ny = (0.0, outward) if np.isscalar(outward) else outward
        cells = tags == tag
        area = measure[cells].sum()
        normal = by[cells] * ny if nx == 0 else bx[cells] * nx + by[cells] * ny
        means[tag] = (float(np.sum(np.hypot(bx, by)[cells] * measure[cells]) / area),
                      float(np.sum(normal * measure[cells]) / area))
    return means


def peak_induction(bx, by, tags):
    """Largest |B| at the quadrature points of each region tag present, T (tag -> float)."""
    b = np.hypot(bx, by).max(axis=1)
    return {int(tag): float(b[tags == tag].max()) for tag in np.unique(tags)}

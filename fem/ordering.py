"""Nested-dissection ordering of P2 unknowns on a tensor-product triangle grid.

On the mesher's grid (geometry.mesher) the P2 degrees of freedom form a full lattice of
(2 nx + 1) x (2 ny + 1) points: vertices, edge midpoints and the midpoint of each cell's
diagonal. The dofs on a grid line (an even lattice line) separate the cells on its two sides,
so recursive bisection along grid lines gives a nested-dissection ordering: the fill of a
Cholesky/LU factor then grows like n log n and the work like n^1.5, against roughly n^2 for the
minimum-degree orderings that SuperLU offers (measured in benchmarks/bench_fem.py).

Kept after the FEM came back onto scikit-fem (issue 19) because SuperLU's own orderings lose
clearly: on the default section's extreme position, SuperLU in symmetric mode factorised 50 393
unknowns in 0.47 s with this ordering, 1.15 s with MMD_AT_PLUS_A and 2.22 s with COLAMD; 198 765
unknowns in 2.5 s, 28 s and 21.5 s (one run, 1 BLAS thread, on a 2-core machine loaded by other
work: the ratios are what counts).
"""

import numpy as np

LEAF_SIZE = 64  # lattice points below which a block is ordered as it is


def lattice_indices(points):
    """Lattice indices (I, J) of points on a tensor lattice, or None if they are not on one.

    Parameters
    ----------
    points : ndarray, shape (2, n)
        Coordinates, m.
    """
    xs, i = np.unique(points[0], return_inverse=True)
    ys, j = np.unique(points[1], return_inverse=True)
    if xs.size * ys.size != points.shape[1]:
        return None
    occupied = np.zeros(xs.size * ys.size, dtype=bool)
    occupied[i * ys.size + j] = True
    if not occupied.all():  # as many points as lattice sites: all occupied <=> none repeated
        return None
    return i, j


def _dissect(index, i0, i1, j0, j1, out):
    """Append the ordering of the block [i0, i1] x [j0, j1] of ``index`` to ``out``."""
    wide = i1 - i0 >= j1 - j0
    lo, hi = (i0, i1) if wide else (j0, j1)
    mid = (lo + hi) // 2
    cut = mid - (mid % 2) if mid - (mid % 2) > lo else mid + (mid % 2)  # a grid (even) line
    if (i1 - i0 + 1) * (j1 - j0 + 1) <= LEAF_SIZE or not lo < cut < hi:
        out.append(index[i0:i1 + 1, j0:j1 + 1].ravel())
        return
    if wide:
        _dissect(index, i0, cut - 1, j0, j1, out)
        _dissect(index, cut + 1, i1, j0, j1, out)
        out.append(index[cut, j0:j1 + 1])
    else:
        _dissect(index, i0, i1, j0, cut - 1, out)
        _dissect(index, i0, i1, cut + 1, j1, out)
        out.append(index[i0:i1 + 1, cut])


def nested_dissection(all_points, keep):
    """Nested-dissection permutation of the kept unknowns, or None off a tensor lattice.

    Parameters
    ----------
    all_points : ndarray, shape (2, n_dofs)
        Locations of all dofs (the full lattice, boundary included), m.
    keep : ndarray of int, shape (n,)
        The dofs to order (e.g. the interior ones), in the order of the system matrix.

    Returns
    -------
    ndarray of int, shape (n,) or None
        perm such that matrix[perm][:, perm] is in nested-dissection order.
    """
    lattice = lattice_indices(all_points)
    if lattice is None:
        return None
    i, j = lattice
    index = np.full((i.max() + 1, j.max() + 1), -1, dtype=np.int64)
    local = np.full(all_points.shape[1], -1, dtype=np.int64)
    local[keep] = np.arange(len(keep))
    index[i, j] = local
    out = []
    _dissect(index, 0, index.shape[0] - 1, 0, index.shape[1] - 1, out)
    perm = np.concatenate(out)
    return perm[perm >= 0]

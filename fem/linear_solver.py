"""Sparse direct solver for the symmetric positive definite magnetostatic system.

SuperLU in symmetric mode (no pivoting: the matrix is SPD) on the matrix permuted to the
nested-dissection order of fem.ordering. Off a tensor grid it falls back to SuperLU's own
minimum-degree ordering of A^T + A. benchmarks/bench_fem.py measures both against scipy's
default spsolve.
"""

import numpy as np
from scipy.sparse.linalg import splu, spsolve

_SPD = {"options": {"SymmetricMode": True}, "diag_pivot_thresh": 0.0}


def factorized_solve(matrix, perm=None):
    """Factorise once; return a function b -> x solving matrix x = b.

    Parameters
    ----------
    matrix : scipy.sparse matrix, shape (n, n)
        Symmetric positive definite system matrix.
    perm : ndarray of int, shape (n,), optional
        Fill-reducing symmetric permutation (e.g. fem.ordering.nested_dissection); None lets
        SuperLU order by minimum degree on A^T + A.
    """
    if perm is None:
        return splu(matrix.tocsc(), permc_spec="MMD_AT_PLUS_A", **_SPD).solve
    lu = splu(matrix.tocsr()[perm][:, perm].tocsc(), permc_spec="NATURAL", **_SPD)

    def solve(b):
        x = np.empty_like(b)
        x[perm] = lu.solve(b[perm])
        return x

    return solve


def default_spsolve(matrix, perm=None):
    """scipy's default spsolve as a solver factory (the benchmark baseline; ``perm`` ignored)."""
    csr = matrix.tocsr()
    return lambda b: spsolve(csr, b)

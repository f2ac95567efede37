"""Sparse direct solvers for the symmetric positive definite magnetostatic systems.

SuperLU in symmetric mode (no pivoting: the matrix is SPD, and so is Newton's tangent on the
convex energy). fem.system.InteriorSystem hands over a matrix already permuted to the
nested-dissection order of fem.ordering (``ordered=True``); off a tensor grid SuperLU orders it
itself by minimum degree on A^T + A. benchmarks/bench_fem.py measures both against scipy's
default spsolve.

No Cholesky package is used: with the nested-dissection order SuperLU already factorises faster
than NGSolve's sparse Cholesky on the same mesh (benchmarks/peers_ngsolve.py); scikit-sparse's
CHOLMOD has no wheel (it needs SuiteSparse from the system), and the CHOLMOD inside cvxopt's
wheels was measured only about 1.3x faster at 800k unknowns, too little for a second solver path.

A solver factory is any callable ``(matrix, ordered) -> (b -> x)``: the :class:`SolverFactory`
Protocol; pass one as ``solver=`` to fem.MagnetostaticProblem or the sweep
(mrcal.calibration.sweep), docs/extending.md.
"""

from collections.abc import Callable
from typing import Protocol, runtime_checkable

import numpy as np
from scipy.sparse.linalg import splu, spsolve

_SPD = {"options": {"SymmetricMode": True}, "diag_pivot_thresh": 0.0}


@runtime_checkable
class SolverFactory(Protocol):
    """Factorises an SPD matrix once and returns its solve: ``factory(matrix, ordered)(b) -> x``."""

    def __call__(self, matrix, ordered: bool = False) -> Callable[[np.ndarray], np.ndarray]:
        """A function b -> x solving ``matrix x = b`` (``matrix``: scipy.sparse, (n, n))."""


def factorized_solve(matrix, ordered: bool = False) -> Callable[[np.ndarray], np.ndarray]:
    """Factorise once; return a function b -> x solving matrix x = b.

    Parameters
    ----------
    matrix : scipy.sparse matrix, shape (n, n)
        Symmetric positive definite system matrix.
    ordered : bool
        True when the rows and columns are already in a fill-reducing order (SuperLU then keeps
        it); False lets SuperLU order by minimum degree on A^T + A.
    """
    spec = "NATURAL" if ordered else "MMD_AT_PLUS_A"
    return splu(matrix.tocsc(), permc_spec=spec, **_SPD).solve


def default_spsolve(matrix, ordered: bool = False) -> Callable[[np.ndarray], np.ndarray]:
    """scipy's default spsolve as a solver factory (the benchmark baseline; ``ordered`` ignored)."""
    csr = matrix.tocsr()
    return lambda b: spsolve(csr, b)

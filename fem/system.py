"""The interior system of A = 0 on the Dirichlet dofs, with its summation pattern kept.

scikit-fem's ``BilinearForm.elemental`` gives the element matrices as COO data; every eccentric
mesh of one section has the same topology (geometry.mesher) and every Newton step the same
matrix structure, so the row and column of each entry in the condensed system (in the
fill-reducing order of fem.ordering) are computed once here, and each matrix is the same COO
data re-summed by scipy's compiled COO -> CSC conversion.

This does what ``skfem.condense`` does (drop the rows and columns of the Dirichlet dofs, whose
value is 0), in the summation itself: ``condense`` after ``COOData.tocsr`` costs 0.05 s more per
matrix at 200k unknowns, and the nested-dissection permutation another 0.05 s, a third of the
assembly (measured by benchmarks/bench_fem.py, part 1). scipy's L + L^T drops the entries that
cancel exactly, as scikit-fem's assembly does, so the factorisation sees the same structure. tests/test_fem_assembly.py
checks the matrix against scikit-fem's ``assemble`` + ``condense``.
"""

import numpy as np
from scipy.sparse import csc_matrix

from fem.mesh import FAR
from fem.ordering import nested_dissection


class InteriorSystem:
    """Pattern of the system restricted to the interior dofs, in fill-reducing order.

    Parameters
    ----------
    basis : skfem.CellBasis
        The P2 basis of one mesh of the topology.
    dirichlet : ndarray of int
        Dofs where A = 0 (the far boundary, and the axis of an axisymmetric model).
    formulation : str
        Name of the formulation whose conditions these are (a system serves that one only).

    Attributes
    ----------
    dofs : skfem.Dofs
        The dof numbering, lent to the bases of later meshes of the topology.
    triangles : ndarray of int, shape (3, n_elements)
        The topology (scikit-fem's sorted mesh.t).
    dirichlet : ndarray of int
    far : ndarray of int
        Facets of the far boundary (fem.mesh.FAR), lent to the meshes of the topology.
    unknowns : ndarray of int
        Dof of each unknown of the system, in the system's order.
    ordered : bool
        True when the unknowns are in nested-dissection order (SuperLU then keeps it).
    """

    def __init__(self, basis, dirichlet, formulation="planar"):
        self.formulation = formulation
        self.n_dofs = basis.N
        self.dofs = basis.dofs
        self.triangles = basis.mesh.t.copy()
        self.dirichlet = np.unique(dirichlet)
        self.far = basis.mesh.boundaries[FAR]
        free = np.ones(self.n_dofs, dtype=bool)  # Basis.complement_dofs: a setdiff1d, 0.25 s
        free[self.dirichlet] = False
        interior = np.flatnonzero(free)
        perm = nested_dissection(basis.doflocs, interior)
        self.ordered = perm is not None
        self.unknowns = interior[perm] if self.ordered else interior
        n = self.unknowns.size
        # the Dirichlet dofs all become one extra unknown n, dropped from the summed matrix:
        # cheaper than masking out every entry that touches them
        local = np.full(self.n_dofs, n, dtype=np.int32)
        local[self.unknowns] = np.arange(n, dtype=np.int32)
        dofs = local[basis.element_dofs]  # (i, element): unknown of each local dof
        # the element matrices are symmetric: only their 21 entries i <= j are summed, into
        # the lower triangle (row >= col), diagonal halved, and the matrix is L + L^T
        i, j = np.triu_indices(dofs.shape[0])
        self._pairs = (i, j)
        self._weights = np.where(i == j, 0.5, 1.0)[:, None]  # halving is exact in binary
        a, b = dofs[i], dofs[j]
        self._rows, self._cols = np.maximum(a, b).ravel(), np.minimum(a, b).ravel()

    @property
    def size(self):
        """Number of unknowns (interior dofs)."""
        return self.unknowns.size

    def fits(self, triangles):
        """True when ``triangles`` (a scikit-fem mesh.t) is this topology."""
        return np.array_equal(triangles, self.triangles)

    def matrix(self, elemental):
        """Interior matrix (CSC, the system's order) of element matrices.

        Parameters
        ----------
        elemental : ndarray, shape (n_local, n_local, n_elements)
            Entry [j, i, e] is row i, column j of element e (skfem ``COOData.data`` reshaped).
        """
        n = self.size
        values = (elemental[self._pairs[1], self._pairs[0]] * self._weights).ravel()
        lower = csc_matrix((values, (self._rows, self._cols)), shape=(n + 1, n + 1))
        lower.sum_duplicates()  # canonical: each column's rows sorted, so row n comes last
        ends = lower.indptr[1:n + 1]
        dropped = np.concatenate(([0], np.cumsum(lower.indices[ends - 1] == n)))
        inside = lower.indices[:ends[-1]] < n  # every column holds its diagonal: none is empty
        lower = csc_matrix((lower.data[:ends[-1]][inside], lower.indices[:ends[-1]][inside],
                            lower.indptr[:n + 1] - dropped), shape=(n, n))
        return (lower + lower.T).tocsc()

    def restrict(self, vector):
        """Interior part of a full dof vector, in the system's order."""
        return vector[self.unknowns]

    def expand(self, x):
        """Full dof vector with x on the unknowns and 0 on the Dirichlet dofs."""
        full = np.zeros(self.n_dofs)
        full[self.unknowns] = x
        return full

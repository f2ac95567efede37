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
from scipy.sparse import coo_matrix, csc_matrix

from fem.mesh import FAR
from fem.ordering import nested_dissection


def summation_map(unknowns, n_dofs, element_dofs):
    """Where each entry of the element matrices is summed in the interior CSC matrix.

    Parameters
    ----------
    unknowns : ndarray of int, shape (n,)
        Dof of each unknown, in the system's order; the other dofs are dropped.
    n_dofs : int
    element_dofs : ndarray of int, shape (n_local, n_elements)

    Returns
    -------
    position : ndarray of intp, shape (n_local * n_local * n_elements,)
        Index in the CSC data of each entry of scikit-fem's COO data (entry [j, i, e] is row i,
        column j of element e), or nnz for an entry on a dropped dof.
    indices, indptr : ndarray of int32
        The CSC pattern of the interior matrix (rows sorted in each column).

    scipy's COO -> CSC conversion is a counting sort by column that keeps the entries of each
    column in input order; told that the COO data has no duplicates, it keeps them, so with the
    entry numbers as data (exact in float64) and each column's rows sorted, the duplicates of a
    (row, column) sit side by side and the first of each run is its place in the summed pattern.
    """
    n, n_local = unknowns.size, element_dofs.shape[0]
    local = np.full(n_dofs, -1, dtype=np.int32)  # scipy's index type: no conversion copies
    local[unknowns] = np.arange(n, dtype=np.int32)
    dofs = local[element_dofs]
    rows = np.broadcast_to(dofs[None], (n_local,) + dofs.shape).ravel()
    cols = np.broadcast_to(dofs[:, None], (n_local,) + dofs.shape).ravel()
    entries = np.flatnonzero((rows >= 0) & (cols >= 0))
    coo = coo_matrix((entries.astype(float), (rows[entries], cols[entries])), shape=(n, n))
    coo.has_canonical_format = True  # keep the duplicates: their entry numbers are the map
    grouped = coo.tocsc()
    grouped.has_sorted_indices = False
    grouped.sort_indices()
    first = np.empty(grouped.indices.size, dtype=bool)
    np.not_equal(grouped.indices[1:], grouped.indices[:-1], out=first[1:])
    first[grouped.indptr[:-1]] = True  # every column holds its diagonal: none is empty
    place = np.cumsum(first, dtype=np.intp)
    nnz = int(place[-1])
    place -= 1
    position = np.full(rows.size, nnz, dtype=np.intp)
    position[grouped.data.astype(np.intp)] = place
    indptr = np.append(place[grouped.indptr[:-1]], nnz).astype(np.int32)
    return position, grouped.indices[first], indptr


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
        self._position, self._indices, self._indptr = summation_map(
            self.unknowns, self.n_dofs, basis.element_dofs)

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
        n, nnz = self.size, self._indices.size
        values = np.bincount(self._position, weights=elemental.ravel(), minlength=nnz + 1)
        matrix = csc_matrix((values[:nnz], self._indices.copy(), self._indptr.copy()),
                            shape=(n, n))
        if not values[:nnz].all():  # exact cancellations leave the structure, as in skfem
            matrix.eliminate_zeros()
        return matrix

    def restrict(self, vector):
        """Interior part of a full dof vector, in the system's order."""
        return vector[self.unknowns]

    def expand(self, x):
        """Full dof vector with x on the unknowns and 0 on the Dirichlet dofs."""
        full = np.zeros(self.n_dofs)
        full[self.unknowns] = x
        return full

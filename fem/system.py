"""The interior system of A = 0 on the Dirichlet dofs, with its summation map kept.

scikit-fem's ``BilinearForm.elemental`` gives the element matrices as COO data (all 36 entries
of each P2 element). Every eccentric mesh of one section has the same topology
(geometry.mesher) and every Newton step the same matrix structure, so:

* the unknown of each local dof (in the fill-reducing order of fem.ordering, the Dirichlet dofs
  all sent to one extra row and column n that is dropped) is computed once, and the first
  matrix is summed by scipy's compiled COO -> CSC conversion;
* from the second matrix of the topology on, the order in which scipy adds the COO entries,
  and where, is kept (``summation_map``, scipy's conversion run once on the entry numbers),
  and each matrix is one gather and one ``np.bincount`` of the element data: no sort, no
  duplicate summation, no transpose, and the same bits as the first matrix.

Measured at a load of 2.6 on the 2-core machine (benchmarks/peers_ngsolve.py --stages): at
200k unknowns the first matrix 0.083 s (the former 21-entry summation plus L + L^T: 0.34 s in
a louder hour), the second with the map 0.22 s, each later one 0.025 s; at 800k 0.37 s, 0.77 s
and 0.11 s. The map therefore waits for the second matrix: a single linear solve never
builds it. At 800k the first matrix is 0.39 s of CPU time: scipy's counting sort by column
0.19 s (with the COO entries in ``element_major`` order), its sort of each column by row 0.1 s,
the summation, the dropped row and column and ``eliminate_zeros`` the rest.

This does what ``skfem.condense`` does (drop the rows and columns of the Dirichlet dofs, whose
value is 0) in the summation itself: ``condense`` after ``COOData.tocsr`` costs 0.05 s more per
matrix at 200k unknowns, and the nested-dissection permutation another 0.05 s. Entries that
cancel exactly are dropped (``eliminate_zeros``), as scikit-fem's assembly does, so the
factorisation sees the same structure. tests/test_fem_assembly.py checks the matrix against
scikit-fem's ``assemble`` + ``condense``.
"""

import numpy as np
from scipy.sparse import coo_matrix, csc_matrix

from fem.mesh import FAR
from fem.ordering import nested_dissection


def entry_indices(element_unknowns):
    """Row and column of each COO entry, in the order of ``element_major`` (the entries of one
    column of one element together: entry [j, i, e] is row i, column j of element e).

    Parameters
    ----------
    element_unknowns : ndarray of int32, shape (n_local, n_elements)
        Unknown of each local dof of each element.
    """
    shape = element_unknowns.shape + element_unknowns.shape[:1]  # (j, e, i)
    return (np.broadcast_to(element_unknowns.T[None], shape).ravel(),
            np.broadcast_to(element_unknowns[:, :, None], shape).ravel())


def element_major(elemental):
    """The COO data [j, i, e] (n_local, n_local, n_elements) in the order [j, e, i], flat.

    scipy's COO -> CSC conversion is a counting sort by column: in scikit-fem's order [j, i, e]
    each of the 36 passes over the elements writes one entry into every column, each into
    another cache line; with the 6 entries of a column of an element together they fill one.
    Measured at 800k unknowns (CPU time, the machine loaded): the conversion alone 0.26 s ->
    0.19 s for a 0.015 s copy; the whole first matrix, sorted and summed, 0.39 s -> 0.365 s.
    """
    return np.ascontiguousarray(elemental.transpose(0, 2, 1)).ravel()


def drop_last(matrix):
    """The canonical CSC ``matrix`` (n + 1, n + 1) without its last row and column (each of
    its first n columns holding its diagonal)."""
    n = matrix.shape[0] - 1
    ends = matrix.indptr[1:n + 1]
    dropped = np.concatenate(([0], np.cumsum(matrix.indices[ends - 1] == n)))  # rows sorted
    inner = matrix.indices[:ends[-1]] < n
    return csc_matrix((matrix.data[:ends[-1]][inner], matrix.indices[:ends[-1]][inner],
                       matrix.indptr[:n + 1] - dropped), shape=(n, n))


def summation_map(element_unknowns, n):
    """The order in which scipy sums the element matrices into the interior CSC matrix.

    Parameters
    ----------
    element_unknowns : ndarray of int32, shape (n_local, n_elements)
        Unknown of each local dof, n for a dropped (Dirichlet) dof.
    n : int
        Number of unknowns.

    Returns
    -------
    order : ndarray of intp
        The COO entries (their index in the flat data [j, i, e], entry [j, i, e] being row i,
        column j of element e) off the dropped dofs, in scipy's order: by column, by row,
        duplicates as its sort leaves them (from the data in ``element_major`` order).
    slot : ndarray of intp, same shape, non-decreasing
        Index in the CSC data where each of them is summed.
    indices, indptr : ndarray of int32
        The CSC pattern of the interior matrix (rows sorted in each column).

    scipy's COO -> CSC conversion is a counting sort by column that keeps each column's entries
    in input order, then sorts each column by row; told that the COO data has no duplicates,
    it keeps them, so with the entry numbers as (integer) data it hands back the order in
    which its own summation of the same COO (``csc_matrix((data, (rows, cols)))``) adds them.
    ``np.bincount(slot, data[order])`` adds in that order from 0: the same matrix to the bit.
    """
    rows, cols = entry_indices(element_unknowns)
    n_local = element_unknowns.shape[0]
    entries = element_major(np.arange(rows.size).reshape(n_local, n_local, -1))
    coo = coo_matrix((entries, (rows, cols)), shape=(n + 1, n + 1))
    coo.has_canonical_format = True  # keep the duplicates: their entry numbers are the map
    grouped = coo.tocsc()
    grouped.has_sorted_indices = False
    grouped.sort_indices()
    end = grouped.indptr[n]  # column n (a dropped dof) is last
    indices, numbers = grouped.indices[:end], grouped.data[:end]
    first = np.empty(end, dtype=bool)
    np.not_equal(indices[1:], indices[:-1], out=first[1:])
    first[grouped.indptr[:n]] = True  # every column holds its diagonal: none is empty
    inner = indices < n  # row n (a dropped dof) is last in its column
    first &= inner
    slot = np.cumsum(first, dtype=np.intp)
    slot -= 1
    indptr = np.append(slot[grouped.indptr[:n]], slot[-1] + 1).astype(np.int32)
    return numbers[inner], slot[inner], indices[first], indptr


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
        local = np.full(self.n_dofs, self.size, dtype=np.int32)  # scipy's index type
        local[self.unknowns] = np.arange(self.size, dtype=np.int32)
        self._element_unknowns = local[basis.element_dofs]
        self._map = None  # summation_map, from the second matrix on
        self._summed = 0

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
        self._summed += 1
        if self._summed == 1:  # a single matrix: scipy's summation is cheaper than the map
            summed = csc_matrix((element_major(elemental), entry_indices(self._element_unknowns)),
                                shape=(n + 1, n + 1))
            matrix = drop_last(summed)
        else:
            if self._map is None:
                self._map = summation_map(self._element_unknowns, n)
            order, slot, indices, indptr = self._map
            values = np.bincount(slot, weights=elemental.ravel()[order], minlength=indices.size)
            matrix = csc_matrix((values, indices.copy(), indptr.copy()), shape=(n, n))
        matrix.eliminate_zeros()  # exact cancellations leave the structure, as in skfem
        return matrix

    def restrict(self, vector):
        """Interior part of a full dof vector, in the system's order."""
        return vector[self.unknowns]

    def expand(self, x):
        """Full dof vector with x on the unknowns and 0 on the Dirichlet dofs."""
        full = np.zeros(self.n_dofs)
        full[self.unknowns] = x
        return full

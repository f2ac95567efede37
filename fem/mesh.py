"""The scikit-fem mesh and P2 basis of a geometry.TaggedMesh.

The mesh is a ``skfem.MeshTri`` (each triangle's vertices sorted, scikit-fem's convention) with
every region of the mesh's region table as a named subdomain (its name) and the far boundary as
the named boundary ``FAR``: the edges of ``TaggedMesh.far_boundary``, or every boundary edge.
The space is ``Basis(mesh, ElementTriP2(), intorder=2)``: the 3-point rule integrates the P2
stiffness with a reluctivity constant per element exactly, and saturating reluctivities are
sampled at the same points (docs/theory.md §1.5).
"""

from dataclasses import dataclass

import numpy as np
from skfem import Basis, CellBasis, DiscreteField, Dofs, ElementTriP2, MeshTri
from skfem.mapping import MappingAffine

from geometry.errors import GeometryError

FAR = "far"
"""Name of the far boundary (A = 0) on the scikit-fem mesh."""

QUADRATURE_ORDER = 2


def region_subdomains(tagged_mesh):
    """Region name -> element indices of the regions of the mesh's table present on it.

    Two tags of one name (allowed in a table) form one subdomain.
    """
    names = tagged_mesh.regions.names()
    order = np.argsort(tagged_mesh.tags, kind="stable")  # each region's cells stay sorted
    tags, starts = np.unique(tagged_mesh.tags[order], return_index=True)
    subdomains = {}
    for tag, cells in zip(tags, np.split(order, starts[1:])):
        name = names.get(int(tag), f"tag {int(tag)}")
        subdomains[name] = np.union1d(subdomains[name], cells) if name in subdomains else cells
    return subdomains


def far_facets(mesh, far_boundary):
    """Facet indices of the far boundary: the vertex pairs ``far_boundary`` (2, n_edges), or
    every boundary facet when None; GeometryError naming ``far_boundary`` if a pair is no edge.
    """
    if far_boundary is None:
        # the facets of one triangle only; Mesh.boundary_facets builds the facet-to-triangle
        # map first, 0.2 s at 200k unknowns against a few ms for this count
        counts = np.bincount(mesh.t2f.ravel(), minlength=mesh.facets.shape[1])
        return np.flatnonzero(counts == 1)
    n = mesh.nvertices
    pairs = np.sort(np.asarray(far_boundary, dtype=np.int64), axis=0)
    wanted = pairs[0] * n + pairs[1]
    keys = mesh.facets[0].astype(np.int64) * n + mesh.facets[1]  # facets are sorted pairs
    found = np.flatnonzero(np.isin(keys, wanted))
    if found.size != np.unique(wanted).size:
        raise GeometryError("far_boundary", "lists vertex pairs that are not edges of the mesh")
    return found


def topology(tagged_mesh):
    """The plain MeshTri of a tagged mesh (vertices of each triangle sorted).

    The triangles are sorted here, once, what ``sort_t=True`` would do: the mesh keeps that
    flag, and ``with_subdomains`` and ``with_boundaries`` (``named``) would sort them again
    (12 ms each at 800k unknowns).
    """
    return MeshTri(np.ascontiguousarray(tagged_mesh.points, dtype=float),
                   np.sort(tagged_mesh.triangles, axis=0), sort_t=False)


class KeptInverseMapping(MappingAffine):
    """scikit-fem's affine mapping, its inverse Jacobian at the basis' quadrature points
    computed once.

    A ``Basis`` asks for ``invDF`` once per shape function, and each call broadcasts the
    (2, 2, n_elements) inverses to every quadrature point anew: 6 arrays of 38 MB at 800k
    unknowns for P2; kept, the basis takes 0.143 s of CPU instead of 0.170 s for scikit-fem's
    plain ``Basis`` (which has no layout copy, fem.mesh.element_fastest). The array returned
    is the same object for the same points: the basis only reads it.
    """

    def invDF(self, X, tind=None):
        if tind is not None:  # a subset of the elements (a restricted basis): not kept
            return super().invDF(X, tind)
        kept = getattr(self, "_kept_invDF", None)
        if kept is None or kept[0] is not X:
            kept = self._kept_invDF = (X, super().invDF(X, tind))
        return kept[1]


def p2_numbering(mesh):
    """The P2 dofs of a MeshTri (builds and keeps its facets)."""
    return Dofs(mesh, ElementTriP2())


def named(mesh, tagged_mesh, far):
    """``mesh`` with the regions of ``tagged_mesh`` as subdomains and the facets ``far`` as the
    boundary FAR. (A copy: the facets built on ``mesh`` stay there, with its Dofs.)"""
    return mesh.with_subdomains(region_subdomains(tagged_mesh)).with_boundaries({FAR: far})


def skfem_mesh(tagged_mesh):
    """The MeshTri of a tagged mesh with its named subdomains and far boundary."""
    mesh = topology(tagged_mesh)
    return named(mesh, tagged_mesh, far_facets(mesh, tagged_mesh.far_boundary))


def element_fastest(basis):
    """``basis`` with its shape-function gradients stored element-fastest (returned).

    scikit-fem integrates each pair of shape functions as ``np.sum(form * basis.dx, axis=1)``
    over arrays of shape (n_elements, n_points). Its ``dx`` is stored element-fastest (each
    quadrature point's values over all elements contiguous), its gradients point-fastest (the
    einsum of ``gbasis``): the product then mixes layouts, and the sum reduces n_elements rows
    of 3 points, 20x slower than adding 3 contiguous rows. With the gradients in ``dx``'s layout
    (same shapes, same values, one copy per basis) every form and field computed from them is
    element-fastest too, and the 36 P2 element-matrix entries take a quarter of the time
    (0.17 s -> 0.04 s of arithmetic at 200k unknowns, measured in isolation).
    """
    basis.basis = [tuple(DiscreteField(np.asarray(f), _element_fastest(f.grad)) for f in fields)
                   for fields in basis.basis]
    return basis


def _element_fastest(array):
    """The same array (..., n_elements, n_points) stored with the element index fastest."""
    return np.ascontiguousarray(array.swapaxes(-1, -2)).swapaxes(-1, -2)


def basis_of(mesh, dofs=None, intorder=QUADRATURE_ORDER):
    """The P2 basis of a scikit-fem mesh; ``dofs`` (a Dofs of the same topology) is reused.

    Its gradients are stored element-fastest (``element_fastest``)."""
    return element_fastest(Basis(mesh, ElementTriP2(), mapping=KeptInverseMapping(mesh),
                                 intorder=intorder, dofs=dofs))


def restricted(basis, elements):
    """The basis on ``elements`` only (indices, or a subdomain name of the mesh), sharing the
    dofs, mapping and quadrature of ``basis`` (CellBasis.with_elements would renumber the dofs
    of a mesh whose facets are not yet built)."""
    return element_fastest(CellBasis(basis.mesh, basis.elem, mapping=basis.mapping,
                                     quadrature=(basis.X, basis.W), elements=elements,
                                     dofs=basis.dofs))


def interpolate(basis, a):
    """A dof vector at the quadrature points: the DiscreteField (value, grad) of
    ``basis.interpolate(a)``, summed from the same shape functions (``basis.basis``).

    scikit-fem's interpolate first splits the vector into its components with a ``np.unique``
    of all element dofs, 17 of its 25 ms on the default mesh; a P2 potential has one component,
    and Newton's line search interpolates a few times per step.
    """
    dofs = basis.element_dofs
    value, gradient = 0.0, 0.0
    for j, (phi,) in enumerate(basis.basis):
        coefficient = a[dofs[j]][:, None]
        value = value + coefficient * np.asarray(phi)
        gradient = gradient + coefficient * phi.grad
    return DiscreteField(value, gradient)


def p2_basis(tagged_mesh):
    """The P2 basis of a geometry.TaggedMesh."""
    return basis_of(skfem_mesh(tagged_mesh))


@dataclass(frozen=True)
class P2Dofs:
    """The P2 dof numbering of a mesh as plain arrays (scikit-fem's; fem.export).

    Attributes
    ----------
    doflocs : ndarray, shape (2, n_dofs)
        Dof locations (vertices, then edge midpoints), m.
    element_dofs : ndarray of int, shape (6, n_elements)
    n_dofs : int
    """

    doflocs: np.ndarray
    element_dofs: np.ndarray
    n_dofs: int


def p2_dofs(tagged_mesh):
    """The P2 dof numbering of a geometry.TaggedMesh (from its scikit-fem basis)."""
    basis = p2_basis(tagged_mesh)
    return P2Dofs(basis.doflocs, basis.element_dofs, basis.N)


def p2_dof_count(tagged_mesh):
    """Number of P2 degrees of freedom of a mesh: vertices plus edges (no basis is built)."""
    mesh = topology(tagged_mesh)
    return mesh.nvertices + mesh.facets.shape[1]

"""Planar magnetostatics: -div(nu grad A_z) = J_z, A_z = 0 on the far boundary.

P2 Lagrange elements; the reluctivity nu and the current density J are P0 fields. The flux
density is B = curl A = (dA/dy, -dA/dx); contours of A_z are flux lines.
"""

from dataclasses import dataclass

import numpy as np
from skfem import Basis, BilinearForm, ElementTriP0, ElementTriP2, LinearForm, MeshTri, condense
from skfem.helpers import dot, grad

from fem.linear_solver import factorized_solve
from fem.materials import current_density, reluctivity
from fem.ordering import nested_dissection


@BilinearForm
def reluctivity_laplacian(u, v, w):
    """nu grad u . grad v: the magnetostatic energy form, nu in m/H."""
    return w["nu"] * dot(grad(u), grad(v))


@LinearForm
def current_source(v, w):
    """J v: the load of the axial current density J in A/m^2."""
    return w["J"] * v


def p2_basis(tagged_mesh):
    """Quadratic Lagrange basis on a geometry.TaggedMesh (quadrature exact for P0 data)."""
    mesh = MeshTri(np.ascontiguousarray(tagged_mesh.points),
                   np.ascontiguousarray(tagged_mesh.triangles))
    return Basis(mesh, ElementTriP2(), intorder=2)


def p0_field(basis, values):
    """Interpolate one value per element as a field for the forms."""
    return basis.with_element(ElementTriP0()).interpolate(values)


def assemble(basis, nu, j):
    """Stiffness matrix and load vector.

    Parameters
    ----------
    basis : skfem.CellBasis
        P2 basis.
    nu, j : ndarray, shape (n_elements,)
        Reluctivity (m/H) and current density (A/m^2) per element.

    Returns
    -------
    K : scipy.sparse.csr_matrix, shape (n_dofs, n_dofs), units 1/H
    f : ndarray, shape (n_dofs,), units A
    """
    K = reluctivity_laplacian.assemble(basis, nu=p0_field(basis, nu))
    f = current_source.assemble(basis, J=p0_field(basis, j))
    return K, f


def solve_insulated(basis, K, f, solver=factorized_solve):
    """Solve with A_z = 0 on the whole outer boundary (magnetic insulation).

    ``solver(matrix, perm)`` returns a function b -> x; the unknowns are ordered by nested
    dissection when the dofs lie on a tensor lattice.

    Returns
    -------
    ndarray, shape (n_dofs,)
        A_z in Wb/m (T m).
    """
    K_ii, f_i, a, interior = condense(K, f, D=basis.get_dofs())
    a = a.copy()
    a[interior] = solver(K_ii, nested_dissection(basis.doflocs, interior))(f_i)
    return a


@dataclass(frozen=True)
class FieldSolution:
    """A_z of one geometry at a reference current (the problem is linear in the current).

    Attributes
    ----------
    basis : skfem.CellBasis
        P2 basis of the mesh.
    a : ndarray, shape (n_dofs,)
        A_z at the reference current, Wb/m.
    tags : ndarray of int, shape (n_elements,)
        Region tags.
    current : float
        Reference current, A.
    """

    basis: object
    a: np.ndarray
    tags: np.ndarray
    current: float

    def scaled(self, current):
        """A_z at another current, Wb/m (linear materials: exact scaling)."""
        return self.a * (current / self.current)


def solve_section(tagged_mesh, materials, density_per_ampere, current=1.0,
                  solver=factorized_solve):
    """Assemble and solve the damper section at one current.

    Parameters
    ----------
    tagged_mesh : geometry.TaggedMesh
    materials : fem.materials.Materials
    density_per_ampere : float
        Coil current density at 1 A, A/m^2.
    current : float
        Coil current, A.
    solver : callable
        Factory (matrix, perm) -> solve function, see fem.linear_solver.

    Returns
    -------
    FieldSolution
    """
    basis = p2_basis(tagged_mesh)
    K, f = assemble(basis, reluctivity(tagged_mesh.tags, materials),
                    current_density(tagged_mesh.tags, density_per_ampere, current))
    return FieldSolution(basis, solve_insulated(basis, K, f, solver), tagged_mesh.tags, current)

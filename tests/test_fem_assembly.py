"""The scikit-fem discretisation of the solver against scikit-fem used plainly in the test.

The solver builds its MeshTri, basis and forms through fem.mesh and fem.forms, and sums the
interior system with its kept pattern (fem.system); each piece is checked here against a plain
``BilinearForm`` / ``assemble`` / ``condense`` written in the test, with the reluctivity of
each region taken from the paper's mu_r here, not from fem.materials. Tolerances: 1e-12
relative, i.e. summation-order round-off only.
"""

import dataclasses

import numpy as np
import pytest
from skfem import Basis, BilinearForm, ElementTriP2, LinearForm, MeshTri, condense
from skfem.helpers import dot, grad

from fem import MU0, MagnetostaticProblem, Materials
from fem.mesh import FAR, basis_of, interpolate, p2_dof_count, restricted, skfem_mesh
from fem.ordering import lattice_indices, nested_dissection
from fem.system import InteriorSystem
from geometry import MeshSpacing, mesh_section, section_example
from geometry import regions as R
from geometry.errors import GeometryError
from geometry.mesher import TaggedMesh

EXTREME = 2.25e-3
MU_R = {"air": 1.0, "steel": 2000.0, "mr_fluid": 5.0, "aluminium": 1.0, "copper": 1.0}
DENSITY = 1.76e6  # A/m^2 at 1 A


@pytest.fixture(scope="module")
def section_mesh():
    return mesh_section(section_example(EXTREME), MeshSpacing(resolution=0.4))


@BilinearForm
def weighted_laplacian(u, v, w):
    return w["nu"] * dot(grad(u), grad(v))


@LinearForm
def coil_load(v, w):
    return w["J"] * v


def plain_reference(tagged_mesh):
    """scikit-fem used plainly: basis, stiffness and load at 1 A with the regions' nu and J."""
    basis = Basis(MeshTri(tagged_mesh.points, tagged_mesh.triangles), ElementTriP2(),
                  intorder=2)
    nu = np.array([1.0 / (MU0 * MU_R[R.MATERIAL[t]]) for t in tagged_mesh.tags])
    j = np.array([DENSITY * R.COIL_CURRENT_SIGN.get(t, 0) for t in tagged_mesh.tags])
    points = basis.dx.shape[1]
    K = weighted_laplacian.assemble(basis, nu=np.repeat(nu[:, None], points, axis=1))
    f = coil_load.assemble(basis, J=np.repeat(j[:, None], points, axis=1))
    return basis, K, f


def test_the_solver_stiffness_equals_a_plain_scikit_fem_bilinear_form(section_mesh):
    # the interior matrix and load the solver factorises, against BilinearForm.assemble +
    # condense written here, in the solver's (nested-dissection) order of the unknowns
    problem = MagnetostaticProblem(section_mesh, Materials(), DENSITY)
    matrix = problem.system.matrix(problem._linear_stiffness)
    basis, K, f = plain_reference(section_mesh)
    K_ii, f_i, _, interior = condense(K, f, D=basis.get_dofs())
    perm = nested_dissection(basis.doflocs, interior)
    ref = K_ii[perm][:, perm].tocsc()
    assert matrix.has_canonical_format and matrix.shape == ref.shape
    assert np.array_equal(problem.system.unknowns, interior[perm])
    assert abs(matrix - ref).max() < 1e-12 * abs(ref).max()
    load = problem.system.restrict(problem.load(1.0))
    assert np.allclose(load, f_i[perm], rtol=0, atol=1e-12 * abs(f_i).max())
    # every entry of scikit-fem's matrix is stored in ours (ours keeps the element pattern,
    # also where contributions cancel; scikit-fem drops exact zeros)
    assert (ref.astype(bool) > matrix.astype(bool)).nnz == 0


def test_the_mesh_names_every_region_and_the_far_boundary(section_mesh):
    mesh = MagnetostaticProblem(section_mesh, Materials(), DENSITY).basis.mesh
    for tag, region in R.BUILT_IN.regions.items():
        assert np.array_equal(mesh.subdomains[region.name],
                              np.flatnonzero(section_mesh.tags == tag))
    assert np.array_equal(mesh.boundaries[FAR], mesh.boundary_facets())
    assert p2_dof_count(section_mesh) == mesh.nvertices + mesh.facets.shape[1]


def unit_square(n=6):
    """A structured unit square of one region (air), as a TaggedMesh."""
    mesh = MeshTri.init_tensor(np.linspace(0, 1, n + 1), np.linspace(0, 1, n + 1))
    return TaggedMesh(mesh.p, mesh.t, np.zeros(mesh.nelements, dtype=int))


def test_a_far_boundary_of_some_edges_leaves_the_other_edges_free():
    # A = 0 on the left side only: the other boundary dofs are unknowns (natural condition
    # dA/dn = 0 there), and a far boundary of every boundary edge equals the default
    square = unit_square()
    mesh = skfem_mesh(square)
    left = mesh.facets[:, np.flatnonzero(np.all(mesh.p[0, mesh.facets] == 0.0, axis=0))]
    problem = MagnetostaticProblem(dataclasses.replace(square, far_boundary=left[::-1]),
                                   Materials(), 1.0)
    on_left = problem.basis.doflocs[0, problem.system.dirichlet] == 0.0
    assert on_left.all() and problem.system.dirichlet.size == 2 * left.shape[1] + 1
    every = mesh.facets[:, mesh.boundary_facets()]
    whole = MagnetostaticProblem(dataclasses.replace(square, far_boundary=every), Materials(),
                                 1.0)
    default = MagnetostaticProblem(square, Materials(), 1.0)
    assert np.array_equal(whole.system.dirichlet, default.system.dirichlet)


def test_a_far_boundary_pair_that_is_no_edge_is_refused():
    square = unit_square()  # vertices 0 and 48 are opposite corners
    with pytest.raises(GeometryError, match="far_boundary"):
        MagnetostaticProblem(dataclasses.replace(square, far_boundary=np.array([[0], [48]])),
                             Materials(), 1.0)


def test_a_kept_system_serves_a_moved_mesh_and_declines_another_topology(section_mesh):
    first = MagnetostaticProblem(section_mesh, Materials(), DENSITY)
    moved = mesh_section(section_example(EXTREME - 0.5e-3), MeshSpacing(resolution=0.4))
    reused = MagnetostaticProblem(moved, Materials(), DENSITY, system=first.system)
    assert reused.system is first.system and reused.basis.dofs is first.basis.dofs
    assert np.allclose(reused.basis.doflocs[:, :moved.n_nodes], moved.points)
    other = mesh_section(section_example(EXTREME), MeshSpacing(resolution=0.3))
    assert MagnetostaticProblem(other, Materials(), DENSITY,
                                system=first.system).system is not first.system


def unstructured_mesh():
    """A refined disc with jittered nodes: triangles of both orientations, off any lattice."""
    mesh = MeshTri.init_circle(3)
    rng = np.random.default_rng(3)
    p = mesh.p + 0.01 * rng.standard_normal(mesh.p.shape)
    t = mesh.t.copy()
    t[[1, 2], ::2] = t[[2, 1], ::2]  # every other triangle clockwise
    return p, t


def test_interior_system_off_a_lattice_keeps_the_natural_order():
    points, triangles = unstructured_mesh()
    mesh = MeshTri(points, triangles)
    basis = Basis(mesh.with_boundaries({FAR: mesh.boundary_facets()}), ElementTriP2(),
                  intorder=2)
    boundary = basis.get_dofs().flatten()
    system = InteriorSystem(basis, boundary)
    assert not system.ordered
    assert np.array_equal(system.unknowns, np.setdiff1d(np.arange(basis.N), boundary))
    elemental = weighted_laplacian.elemental(basis, nu=1.0).data.reshape(6, 6, -1)
    matrix = system.matrix(elemental)
    K_ii, *_ = condense(weighted_laplacian.assemble(basis, nu=1.0), D=boundary)
    assert abs(matrix - K_ii).max() < 1e-12 * abs(K_ii).max()


def test_every_matrix_of_a_topology_is_scipys_summation_to_the_bit(section_mesh):
    # the first matrix of a system is scipy's COO -> CSC summation, the later ones np.bincount
    # through the kept map (fem.system.summation_map) in scipy's own order: the same bits, on
    # the lattice (nested-dissection order) and off it (natural order). Any other order of
    # the additions would differ at round-off, ~1e-16, which array_equal sees.
    off_lattice = MeshTri(*unstructured_mesh())
    for basis in (MagnetostaticProblem(section_mesh, Materials(), DENSITY).basis,
                  Basis(off_lattice.with_boundaries({FAR: off_lattice.boundary_facets()}),
                        ElementTriP2(), intorder=2)):
        boundary = basis.get_dofs().flatten()
        system = InteriorSystem(basis, boundary)
        rng = np.random.default_rng(5)
        nu = rng.uniform(1.0, 2.0, basis.nelems)[:, None] * np.ones(basis.dx.shape)
        elemental = weighted_laplacian.elemental(basis, nu=nu).data.reshape(6, 6, -1)
        first, second, third = (system.matrix(elemental) for _ in range(3))
        for later in (second, third):
            assert np.array_equal(later.indptr, first.indptr)
            assert np.array_equal(later.indices, first.indices)
            assert np.array_equal(later.data, first.data)
        K_ii, *_ = condense(weighted_laplacian.assemble(basis, nu=nu), D=boundary)
        interior = np.setdiff1d(np.arange(basis.N), boundary)
        local = np.searchsorted(interior, system.unknowns)  # K_ii in the system's order
        reference = K_ii[local][:, local]
        assert abs(second - reference).max() < 1e-12 * abs(reference).max()  # summation order


def test_the_element_fastest_basis_keeps_scikit_fems_element_matrices(section_mesh):
    # fem.mesh.element_fastest changes the layout of the gradients only: the solver's element
    # matrices equal those of a plain scikit-fem Basis of the same mesh, to round-off of the
    # forms' two ways of writing the dot product (einsum here)
    problem = MagnetostaticProblem(section_mesh, Materials(), DENSITY)
    gradient = problem.basis.basis[0][0].grad[0]
    assert gradient.strides[0] == gradient.itemsize  # consecutive elements side by side
    nu = problem.reluctivity()[0]
    ours = problem.element_matrices(problem.formulation.stiffness, problem.basis, nu=nu)
    plain = Basis(problem.basis.mesh, ElementTriP2(), intorder=2)
    ref = weighted_laplacian.elemental(plain, nu=np.ascontiguousarray(nu)).data
    assert np.allclose(ours.ravel(), ref, rtol=0, atol=1e-14 * abs(ref).max())


def test_the_kept_inverse_jacobian_gives_scikit_fems_basis_to_the_bit(section_mesh):
    # fem.mesh.KeptInverseMapping computes invDF once for all shape functions: the gradients
    # of the full basis and of one restricted to some elements (which recomputes it) are
    # those of plain scikit-fem bases, bit for bit (the same arithmetic, no round-off)
    mesh = skfem_mesh(section_mesh)
    ours, plain = basis_of(mesh), Basis(mesh, ElementTriP2(), intorder=2)
    some = np.arange(0, mesh.nelements, 3)
    part, plain_part = restricted(ours, some), Basis(mesh, ElementTriP2(), intorder=2,
                                                      elements=some)
    for a, b in ((ours, plain), (part, plain_part)):
        assert np.array_equal(a.dx, b.dx)
        for (phi,), (ref,) in zip(a.basis, b.basis):
            assert np.array_equal(phi.grad, ref.grad)
            assert np.array_equal(np.asarray(phi), np.asarray(ref))


def test_lattice_check_declines_a_repeated_point():
    # as many points as lattice sites, but (1, 0) missing and (0, 0) twice
    points = np.array([[0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 1.0, 1.0]])
    assert lattice_indices(points) is None
    assert lattice_indices(np.array([[0.0, 1.0, 0.0, 1.0], [0.0, 0.0, 1.0, 1.0]])) is not None


def test_the_interpolation_of_the_solver_is_scikit_fems(section_mesh):
    # fem.mesh.interpolate (no component split) against Basis.interpolate: value and gradient
    basis = MagnetostaticProblem(section_mesh, Materials(), DENSITY).basis
    a = np.random.default_rng(4).standard_normal(basis.N)
    ours, ref = interpolate(basis, a), basis.interpolate(a)
    assert np.allclose(np.asarray(ours), np.asarray(ref), rtol=0, atol=1e-12 * abs(a).max())
    assert np.allclose(ours.grad, ref.grad, rtol=0, atol=1e-12 * abs(ref.grad).max())

"""The damper FEM: linearity, symmetry, mesh convergence, far boundary, a known-answer rate."""

import dataclasses

import meshio
import numpy as np
import pytest
from skfem import BilinearForm, LinearForm, condense
from skfem.helpers import dot, grad

from fem import MagnetostaticProblem, Materials, Planar, current_density, solve_section
from fem.export import write_field_vtu
from fem.linear_solver import default_spsolve, factorized_solve
from fem.magnetostatic import p2_basis
from fem.materials import material_groups, region_materials, reluctivity
from fem.ordering import nested_dissection
from geometry import MeshSpacing, Rect, mesh_rectangles, mesh_section, section_example
from geometry import regions as R

EXTREME = 2.25e-3  # the (0.25-4.75) mm position


def film_induction(section, spacing=None, current=1.0, materials=Materials()):
    mesh = mesh_section(section, spacing)
    return solve_section(mesh, materials, section.current_density_per_ampere, current).film_means()


@pytest.fixture(scope="module")
def reference():
    """Film means of the default mesh, concentric and extreme."""
    return {e: film_induction(section_example(e)) for e in (0.0, EXTREME)}


def test_induction_is_linear_in_the_current():
    # linear materials: B(1.7 A) = 1.7 B(1 A) to round-off (separate assembly and solve)
    s = section_example(EXTREME)
    one, other = film_induction(s, current=1.0), film_induction(s, current=1.7)
    for tag in one:
        assert np.allclose(np.array(other[tag]) / 1.7, one[tag], rtol=1e-9, atol=0)


def test_superposition_of_the_two_coils():
    # A of both coils = A of the left coils + A of the right coils (relative 1e-9)
    s = section_example(EXTREME)
    mesh = mesh_section(s)
    left = {R.COIL_LEFT_TOP: 1, R.COIL_LEFT_BOTTOM: -1}
    right = {R.COIL_RIGHT_TOP: -1, R.COIL_RIGHT_BOTTOM: 1}
    solves = [MagnetostaticProblem(mesh, Materials(), 1.76e6, signs=signs).solve(1.0).a
              for signs in (left, right, {**left, **right})]
    assert np.linalg.norm(solves[0] + solves[1] - solves[2]) < 1e-9 * np.linalg.norm(solves[2])


def test_linear_sweep_scales_one_solve_exactly():
    # solve_currents scales the 1 A field; a separate solve at 1.5 A agrees to round-off, and
    # the scaled field reports no Newton iterations
    mesh = mesh_section(section_example(EXTREME), MeshSpacing(resolution=0.5))
    problem = MagnetostaticProblem(mesh, Materials(), 1.76e6)
    scaled = problem.solve_currents([0.5, 1.5])[1.5]
    direct = problem.solve(1.5)
    assert np.linalg.norm(scaled.a - direct.a) < 1e-12 * np.linalg.norm(direct.a)
    assert scaled.current == 1.5 and scaled.iterations == 0


def test_a_reused_pattern_gives_the_same_field_at_another_eccentricity():
    # the interior-system pattern and ordering of the concentric mesh serve the eccentric one
    spacing = MeshSpacing(resolution=0.5)
    first = MagnetostaticProblem(mesh_section(section_example(), spacing), Materials(), 1.76e6)
    moved = mesh_section(section_example(EXTREME), spacing)
    reused = MagnetostaticProblem(moved, Materials(), 1.76e6, system=first.system)
    fresh = MagnetostaticProblem(moved, Materials(), 1.76e6)
    assert reused.system is first.system and fresh.system is not first.system
    a, b = reused.solve(1.0).a, fresh.solve(1.0).a
    assert np.linalg.norm(a - b) < 1e-12 * np.linalg.norm(b)


def test_peak_induction_is_the_largest_quadrature_value_of_each_region(reference):
    field = solve_section(mesh_section(section_example(EXTREME)), Materials(), 1.76e6)
    peaks = field.peak_induction()
    b = field.b_abs
    for tag in (R.FILM_TOP, R.SPRING):
        assert peaks[tag] == b[field.tags == tag].max()
    assert field.peak_by_material()["steel"] >= peaks[R.SPRING]


def test_concentric_films_see_equal_induction(reference):
    # the concentric mesh is mirror-symmetric about y = 0 (see geometry.mesher), so top and
    # bottom agree to the solver's round-off
    means = reference[0.0]
    assert means[R.FILM_TOP][0] == pytest.approx(means[R.FILM_BOTTOM][0], rel=1e-9)
    assert means[R.FILM_TOP][1] == pytest.approx(means[R.FILM_BOTTOM][1], rel=1e-9)


def test_thin_film_carries_more_induction(reference):
    means = reference[EXTREME]
    assert means[R.FILM_TOP][0] > 3 * means[R.FILM_BOTTOM][0]


def test_mean_normal_component_is_nearly_the_mean_magnitude(reference):
    # the film field is almost homogeneous and radial (paper fig. 7)
    for means in reference.values():
        for b_abs, b_normal in means.values():
            assert 0.995 * b_abs < b_normal <= b_abs


def test_doubling_the_air_box_changes_the_film_induction_by_less_than_half_a_percent(reference):
    for e, means in reference.items():
        far = film_induction(dataclasses.replace(section_example(e), air_margin=120e-3))
        for tag in means:
            assert abs(far[tag][0] / means[tag][0] - 1) < 5e-3


def test_spsolve_baseline_gives_the_same_field():
    s = section_example(EXTREME)
    mesh = mesh_section(s, MeshSpacing(resolution=0.5))
    ours = solve_section(mesh, Materials(), 1.76e6)
    base = solve_section(mesh, Materials(), 1.76e6, solver=default_spsolve)
    assert ours.n_dofs == base.n_dofs == p2_basis(mesh).N
    assert np.linalg.norm(ours.a - base.a) < 1e-9 * np.linalg.norm(base.a)


# A known answer: A = sin(pi x) sin(pi y) on the unit square, -lap A = 2 pi^2 A (nu = 1)
@LinearForm
def manufactured_source(v, w):
    x, y = w.x
    return 2 * np.pi ** 2 * np.sin(np.pi * x) * np.sin(np.pi * y) * v


@BilinearForm
def laplacian(u, v, w):
    return w["nu"] * dot(grad(u), grad(v))


def induction_error(size):
    """L2 error of B = curl A on a graded tensor grid of the unit square."""
    rects = [Rect(R.INNER_RING, 0.3, 0.55, 0.2, 0.7)]  # extra grid lines: non-uniform cells
    mesh = mesh_rectangles(rects, rects, (0, 1, 0, 1), MeshSpacing(size=size), ((0, 1), (0, 1)))
    basis = p2_basis(mesh)
    K = laplacian.assemble(basis, nu=1.0)
    K_ii, f_i, a, interior = condense(K, manufactured_source.assemble(basis), D=basis.get_dofs())
    a = a.copy()
    a[interior] = factorized_solve(K_ii)(f_i)
    bx, by = Planar().flux_density(basis.interpolate(a))
    x, y = basis.mapping.F(basis.X)  # quadrature points, shape (2, n_elements, n_points)
    ex = bx - np.pi * np.sin(np.pi * x) * np.cos(np.pi * y)
    ey = by + np.pi * np.cos(np.pi * x) * np.sin(np.pi * y)
    return np.sqrt(np.sum((ex ** 2 + ey ** 2) * basis.dx))


@BilinearForm
def skfem_tangent(u, v, w):
    """The Newton tangent written in the test (the reference for the solver's fem.forms)."""
    return (w["nu"] * dot(grad(u), grad(v))
            + 2 * w["dnu"] * dot(w["ga"], grad(u)) * dot(w["ga"], grad(v)))


@LinearForm
def skfem_load(v, w):
    return w["J"] * v


def test_the_solver_forms_equal_forms_written_here():
    # the tangent, the internal vector and the load the solver assembles (fem.forms through the
    # problem) against the same forms written here, with random nu, dnu, A and J at the
    # quadrature points (relative 1e-12: summation order only)
    mesh = mesh_section(section_example(EXTREME), MeshSpacing(resolution=0.4))
    problem = MagnetostaticProblem(mesh, Materials(), 1.0)
    basis, forms = problem.basis, problem.formulation
    rng = np.random.default_rng(1)
    nu, dnu = rng.random(basis.dx.shape), rng.random(basis.dx.shape)
    a = rng.standard_normal(basis.N)
    field = basis.interpolate(a)
    ref = skfem_tangent.assemble(basis, nu=nu, dnu=dnu, ga=field.grad)
    ours = forms.tangent.assemble(basis, **forms.tangent_fields(nu, dnu, field))
    assert abs(ours - ref).max() < 1e-12 * abs(ref).max()
    internal = forms.internal.assemble(basis, nu=nu, a=field)
    assert np.allclose(internal, skfem_tangent.assemble(basis, nu=nu, dnu=0 * dnu,
                                                        ga=field.grad) @ a,
                       rtol=0, atol=1e-12 * abs(ref @ a).max())
    j = current_density(mesh.tags, 1.0)
    f = skfem_load.assemble(basis, J=np.repeat(j[:, None], basis.dx.shape[1], axis=1))
    assert np.allclose(problem.load(1.0), f, rtol=0, atol=1e-12 * abs(f).max())


def test_induction_error_falls_at_the_p2_rate():
    # P2: the gradient error is O(h^2); an observed order within 0.2 of 2 on halving h
    errors = [induction_error(h) for h in (0.1, 0.05, 0.025)]
    rates = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    assert np.all(np.abs(rates - 2.0) < 0.2), rates


def test_nested_dissection_is_a_permutation_and_solves_like_minimum_degree():
    mesh = mesh_section(section_example(EXTREME), MeshSpacing(resolution=0.5))
    basis = p2_basis(mesh)
    groups = material_groups(mesh.tags, region_materials(Materials()))
    nu, _ = reluctivity(groups, np.zeros(basis.dx.shape))
    K = laplacian.assemble(basis, nu=nu)
    j = current_density(mesh.tags, 1.76e6)
    f = skfem_load.assemble(basis, J=np.repeat(j[:, None], basis.dx.shape[1], axis=1))
    K_ii, f_i, _, interior = condense(K, f, D=basis.get_dofs())
    perm = nested_dissection(basis.doflocs, interior)
    assert np.array_equal(np.sort(perm), np.arange(len(interior)))
    x_nd = np.empty_like(f_i)
    x_nd[perm] = factorized_solve(K_ii[perm][:, perm], ordered=True)(f_i[perm])
    x_md = factorized_solve(K_ii)(f_i)
    assert np.linalg.norm(x_nd - x_md) < 1e-9 * np.linalg.norm(x_md)


def test_nested_dissection_declines_points_off_a_lattice():
    points = np.array([[0.0, 1.0, 0.5], [0.0, 0.0, 0.7]])
    assert nested_dissection(points, np.arange(3)) is None


def test_field_export_carries_potential_and_induction(tmp_path):
    s = section_example()
    mesh = mesh_section(s, MeshSpacing(resolution=0.4))
    field = MagnetostaticProblem(mesh, Materials(), s.current_density_per_ampere).solve_currents(
        [2.0])[2.0]
    read = meshio.read(write_field_vtu(tmp_path / "field.vtu", mesh, field))
    assert read.point_data["A_z_Wb_per_m"].shape == (field.n_dofs,)  # P2 dofs (fem/export.py)
    b = read.cell_data["B_abs_T"][0]
    films = np.isin(mesh.tags, [R.FILM_TOP, R.FILM_BOTTOM])
    means = field.film_means()
    # the film cells all have one size, so their plain mean is the area mean
    assert b[films].mean() == pytest.approx(means[R.FILM_TOP][0], rel=1e-9)


def test_one_refinement_changes_the_thin_film_induction_by_less_than_half_a_percent(reference):
    # the cheap default-run variant of the slow test below: halving h at the extreme position
    # (the 0.25 mm film is the least resolved, 4 layers) moves each film mean by < 0.5 %
    means = reference[EXTREME]
    fine = film_induction(section_example(EXTREME), MeshSpacing(resolution=2.0))
    for tag in means:
        assert abs(fine[tag][0] / means[tag][0] - 1) < 5e-3


@pytest.mark.slow
def test_refined_meshes_change_the_film_induction_by_less_than_half_a_percent(reference):
    # resolutions 1, 2, 4 (h, h/2, h/4; ~250 000 triangles at 4, about 15 s): changes below
    # 0.5 %, and the observed order of the film mean (Richardson, three meshes) is positive and
    # finite; it is below the P2 rate of the smooth case because of the steel corners at the
    # film ends (re-entrant corners with a 2000:5 contrast)
    for e, means in reference.items():
        values = [means] + [film_induction(section_example(e), MeshSpacing(resolution=r))
                            for r in (2.0, 4.0)]
        for tag in means:
            b = np.array([v[tag][0] for v in values])
            assert np.all(np.abs(b[1:] / b[0] - 1) < 5e-3)
            order = np.log2(abs(b[1] - b[0]) / abs(b[2] - b[1]))
            assert 0.5 < order < 4.0, order


def test_a_region_table_with_turns_and_tilted_normals_gives_the_built_in_field():
    """The region-table seam of user drawings: coils given by their turns (J = N I / area of
    the region on the mesh) and films by a normal vector give the built-in section's film means.
    The rectangles' mesh areas equal turns / density to rounding, so 1e-12 relative holds."""
    section = section_example(0.5e-3)
    mesh = mesh_section(section, MeshSpacing(resolution=0.5))
    base = solve_section(mesh, Materials(), section.current_density_per_ampere).film_means()
    table = R.RegionTable({tag: dataclasses.replace(
        region, turns=section.turns if region.is_coil else None)
        for tag, region in R.BUILT_IN.regions.items()})
    drawn = dataclasses.replace(mesh, regions=table)
    # the density argument is ignored for coils with their own turns: a wrong one must not matter
    field = solve_section(drawn, Materials(), 123.0)
    for tag, (b, bn) in field.film_means().items():
        assert b == pytest.approx(base[tag][0], rel=1e-12)
        assert bn == pytest.approx(base[tag][1], rel=1e-12)
    # a normal at 90 degrees to the radial one sees the axial component instead
    axial = field.film_means({R.FILM_TOP: (1.0, 0.0)})[R.FILM_TOP][1]
    top = mesh.tags == R.FILM_TOP
    expected = np.sum(field.bx[top] * field.measure[top]) / field.measure[top].sum()
    assert axial == pytest.approx(expected, rel=1e-12)

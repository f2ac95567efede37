"""Newton's method for saturating materials: a 1D circuit, quadratic convergence, linear limits."""

import numpy as np
import pytest
from scipy.optimize import brentq

from fem import MU0, LinearMaterial, MagnetostaticProblem, Materials
from fem.bh_curves import BH_CURVES, BHCurve
from fem.newton import NewtonConvergenceError, NewtonSettings, TangentFactors
from geometry import MeshSpacing, Rect, mesh_rectangles, mesh_section, section_example
from geometry import regions as R

EXTREME = 2.25e-3  # m: the (0.25-4.75) mm position
COARSE = MeshSpacing(resolution=0.5)
SATURATING = Materials(steel=BH_CURVES["aisi_1010"], mr_fluid=BH_CURVES["lord_mrf_132dg"])
TIGHT = NewtonSettings(residual_tol=3e-10, update_tol=1e-10)  # near the round-off floor (~5e-11)
STEEL, GAP, WINDOW, OUTSIDE = R.INNER_RING, R.FILM_TOP, R.COIL_LEFT_TOP, R.COIL_RIGHT_TOP


def damper(eccentricity=EXTREME, materials=SATURATING, spacing=COARSE, **options):
    mesh = mesh_section(section_example(eccentricity), spacing)
    return MagnetostaticProblem(mesh, materials, 1.76e6, **options)


def film_abs(field):
    return np.array([m[0] for m in field.film_means().values()])


# The C-core: a closed square steel core with one thin gap, wound uniformly: a thin coil layer
# lines the whole window (+N I) and another the whole outside (-N I), so every leg carries its
# share of the MMF and little flux leaks past the gap even in saturation.
def frame(tag, x0, x1, y0, y1, t):
    return [Rect(tag, x0, x1, y0, y0 + t), Rect(tag, x0, x1, y1 - t, y1),
            Rect(tag, x0, x0 + t, y0 + t, y1 - t), Rect(tag, x1 - t, x1, y0 + t, y1 - t)]


def wound_ring(gap=0.25e-3, side=0.2, leg=0.01, coil=0.002, margin=0.08, size=5e-3):
    s, t, mid = side, leg, side / 2
    rects = [Rect(STEEL, 0, s, 0, t), Rect(STEEL, 0, s, s - t, s), Rect(STEEL, 0, t, t, s - t),
             Rect(STEEL, s - t, s, t, mid - gap / 2), Rect(STEEL, s - t, s, mid + gap / 2, s - t),
             Rect(GAP, s - t, s, mid - gap / 2, mid + gap / 2)]
    rects += frame(WINDOW, t, s - t, t, s - t, coil) + frame(OUTSIDE, -coil, s + coil, -coil,
                                                             s + coil, coil)
    inner, outer = 4 * coil * (s - 2 * t - coil), 4 * coil * (s + coil)
    mesh = mesh_rectangles(rects, rects, (-margin, s + margin, -margin, s + margin),
                           MeshSpacing(size=size), ((-coil, s + coil), (-coil, s + coil)),
                           fine_y=[mid - gap / 2])
    materials = Materials(mu_r_mr_fluid=1.0, steel=BH_CURVES["aisi_1010"])  # the gap is air
    problem = MagnetostaticProblem(mesh, materials, 1.0 / inner,  # "1 A" = 1 ampere-turn
                                   signs={WINDOW: 1.0, OUTSIDE: -inner / outer})
    return problem, 4 * (s - t) - gap


def circuit_induction(curve, n_i, steel_path, gap):
    """Root of N I = H(B) l_steel + B g / mu0 on the same curve, T."""
    return brentq(lambda b: curve.h_of_b(b) * steel_path + b * gap / MU0 - n_i, 0.0, 10.0,
                  xtol=1e-14)


def test_saturating_gapped_core_follows_its_magnetic_circuit_from_linear_to_deep_saturation():
    # N I from 30 (steel at 0.07 T, mu_r 668) to 30 000 ampere-turns (steel 2.2 T, beyond the
    # knee, where the linear law would give 26 T). Tolerances: the circuit takes the centre
    # line of the legs (780 mm) while the flux crowds to the shorter inner perimeter (720 mm),
    # and B varies across each leg: that geometric factor puts the FEM 5.4 % below the circuit
    # already at low field. Normalised by that low-field ratio, the nonlinear FEM follows the
    # circuit within 3 % (what is left: the leakage and the non-uniform saturation of the legs,
    # 2.5 % at most; 2.5 mm cells instead of 5 mm move the ratios by < 0.6 %). The linear law
    # misses by a factor of 13 at the top current: the check sees saturation.
    problem, path = wound_ring()
    curve, gap, previous, ratios = BH_CURVES["aisi_1010"], 0.25e-3, None, []
    for n_i in (30.0, 1000.0, 3000.0, 30000.0):
        previous = problem.solve(n_i, previous)
        b_fem = previous.film_means({GAP: 1.0})[GAP][1]
        ratios.append(b_fem / circuit_induction(curve, n_i, path, gap))
    ratios = np.array(ratios)
    assert np.all(np.abs(ratios - 1) < 0.10), ratios
    assert np.all(np.abs(ratios / ratios[0] - 1) < 0.03), ratios
    linear = MU0 * 30000.0 / (gap + path / curve.mu_r_initial)
    assert b_fem < linear / 10


def test_newton_converges_quadratically_near_the_solution():
    # from A = 0 at 2 A on the extreme position (the spring web and corners saturate): once
    # the residual is below 1e-2, each step squares it up to a constant (r_next <= 100 r^2;
    # r_next / r^2 is 8 and 24 here) until the round-off floor ~1e-11; a linearly converging
    # iteration (fixed point, chord) gives r_next ~ rho r and fails the bound
    field = damper(newton=TIGHT).solve(2.0)
    r = np.array(field.residuals)
    tail = [(a, b) for a, b in zip(r[:-1], r[1:]) if a < 1e-2 and b > 1e-10]
    assert len(tail) >= 2, r
    for before, after in tail:
        assert after <= 100 * before ** 2, r
    orders = [np.log(b / a) / np.log(a / p) for p, a, b in zip(r[:-2], r[1:-1], r[2:])
              if a < 1e-2 and b > 1e-10]
    assert max(orders) > 1.6, (orders, r)


def test_default_stopping_rule_converges_the_film_induction_to_1e_8():
    # the default criterion against a solve to the round-off floor, started from A = 0 and
    # from the field of the neighbouring eccentricity (same topology), as the sweep does
    problem = damper()
    tight = film_abs(damper(newton=TIGHT).solve(2.0))
    cold = problem.solve(2.0)
    warm = problem.solve(2.0, damper(EXTREME - 0.25e-3).solve(2.0))
    for field in (cold, warm):
        assert np.all(np.abs(film_abs(field) / tight - 1) < 1e-8)
    assert warm.iterations < cold.iterations


def test_kept_factorisations_give_the_exact_newton_field_with_fewer_factorisations():
    # the sweep's inexact Newton (CG preconditioned by the neighbouring position's tangent at
    # the same current) against exact Newton steps (every tangent factorised): the same film
    # induction to the stopping rule's 1e-8, its residual still falling quadratically at the
    # end (r_next <= 100 r^2, as above), and at most one factorisation at the second position
    kept = TangentFactors()
    neighbour = damper(EXTREME - 0.25e-3, tangents=kept).solve(2.0)
    first = kept.factorisations
    inexact = damper(tangents=kept).solve(2.0, neighbour)
    exact = damper().solve(2.0, neighbour)
    assert kept.factorisations - first <= 1 < exact.iterations
    assert kept.cg_iterations > 0
    assert np.all(np.abs(film_abs(inexact) / film_abs(exact) - 1) < 1e-8)
    r = inexact.residuals
    assert r[-1] <= 100 * r[-2] ** 2 and r[-1] < 1e-7, r


def test_the_kept_linear_entries_give_the_whole_tangent():
    # the tangent with the linear elements' matrices kept from the first call and the
    # saturating ones assembled on a basis restricted to them equals the tangent form assembled
    # on every element, at two different fields (the second call reuses the kept part)
    problem = damper(spacing=MeshSpacing(resolution=0.3))
    for current in (0.5, 2.0):
        a = problem.basis.interpolate(problem.solve(current).a)
        nu, dnu = problem.reluctivity(problem.formulation.b_squared(a))
        fields = problem.formulation.tangent_fields(nu, dnu, a, problem.points)
        whole = problem.element_matrices(problem.formulation.tangent, problem.basis, **fields)
        np.testing.assert_allclose(problem.tangent_matrices(nu, dnu, a), whole,
                                   rtol=1e-12, atol=1e-12 * np.abs(whole).max())


def test_an_exactly_linear_curve_reproduces_the_linear_solver():
    # B = mu0 2000 H tabulated up to 1e3 T (never reached): nu is constant, Newton converges in
    # one step and equals the direct linear solve of mu_r 2000 to round-off (1e-9)
    h = np.geomspace(1.0, 4e8, 40)
    linear_steel = BHCurve(h, MU0 * 2000.0 * h, "linear steel")
    newton = damper(materials=Materials(steel=linear_steel), newton=TIGHT).solve(1.0)
    direct = damper(materials=Materials()).solve(1.0)
    assert newton.iterations >= 1
    assert np.linalg.norm(newton.a - direct.a) < 1e-9 * np.linalg.norm(direct.a)
    assert np.all(np.abs(film_abs(newton) / film_abs(direct) - 1) < 1e-9)


@pytest.mark.parametrize("eccentricity", [0.0, EXTREME])
def test_at_a_low_current_the_curves_act_with_their_initial_permeability(eccentricity):
    # 0.01 A: the peak |B| stays below 20 % of each material's knee (steel 2.0 T, fluid 0.5 T
    # polarisation), so the nonlinear film induction equals, within 1 %, a linear solve with
    # each curve's mu_r_initial (Materials.linearised); the AISI 1010 table is straight up to
    # its first point 0.2 T, so only the fluid's gentle curvature is left
    field = damper(eccentricity).solve(0.01)
    peaks = field.peak_by_material()
    assert peaks["steel"] < 0.2 * 2.0 and peaks["mr_fluid"] < 0.2 * 0.53
    linear = damper(eccentricity, materials=SATURATING.linearised()).solve(0.01)
    assert np.all(np.abs(film_abs(field) / film_abs(linear) - 1) < 0.01)
    assert SATURATING.linearised().mu_r_steel == BH_CURVES["aisi_1010"].mu_r_initial


def test_saturation_caps_the_steel_and_the_thin_film_at_two_amperes():
    # the judged figures of issue 11 on the coarse mesh: steel peak <= 2.5 T at 2 A, and the
    # 0.25 mm film far below its linear value (4 T with mu_r 2000 and 5)
    field = damper().solve(2.0)
    linear = damper(materials=Materials()).solve(2.0)
    assert field.peak_by_material()["steel"] <= 2.5
    thin = field.film_means()[R.FILM_TOP][0]
    assert thin < 0.3 * linear.film_means()[R.FILM_TOP][0]


def test_failure_to_converge_names_the_current_the_position_and_the_residual():
    problem = damper(newton=NewtonSettings(max_iterations=2), position="eccentricity 2.25 mm")
    with pytest.raises(NewtonConvergenceError) as caught:
        problem.solve(2.0)
    error = caught.value
    assert error.current == 2.0 and error.position == "eccentricity 2.25 mm"
    assert "2 A" in str(error) and "eccentricity 2.25 mm" in str(error)
    assert f"{error.residual:.3e}" in str(error) and error.iterations == 2


def test_saturating_materials_are_solved_at_every_current_not_scaled():
    problem = damper()
    assert not problem.is_linear and SATURATING.linearised().is_linear
    fields = problem.solve_currents([1.0, 2.0])
    ratio = film_abs(fields[2.0]) / film_abs(fields[1.0])
    assert np.all(ratio < 1.9) and all(f.iterations > 0 for f in fields.values())
    assert MagnetostaticProblem(mesh_section(section_example(), COARSE),
                                Materials(mr_fluid=LinearMaterial(5.0)), 1.76e6).is_linear
    assert np.all(problem.solve(0.0).a == 0)


@pytest.mark.slow
def test_refinement_changes_the_saturated_film_induction_by_less_than_half_a_percent():
    # 2 A at the extreme position, saturating curves: resolution 1 against 2 (h/2, ~90 000
    # triangles); the spring web and the ring corners saturate, so this checks that the
    # quadrature-point reluctivity resolves them
    coarse = film_abs(damper(spacing=MeshSpacing()).solve(2.0))
    fine = film_abs(damper(spacing=MeshSpacing(resolution=2.0)).solve(2.0))
    assert np.all(np.abs(fine / coarse - 1) < 5e-3), (coarse, fine)

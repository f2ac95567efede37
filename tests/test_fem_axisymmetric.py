"""The axisymmetric A_phi formulation: a long solenoid, a gapped pot core, the P2 rate, Newton.

Drawings are (z, r) = (x, y) with the axis at y = 0, meshed by geometry.mesh_rectangles (no
gmsh); regions carry their own table (coil turns), as a user's drawing would.
"""

import dataclasses

import numpy as np
import pytest
from skfem import MeshTri

from fem import MU0, BH_CURVES, MagnetostaticProblem, Materials
from fem.axisymmetric import Axisymmetric, flux_function
from fem.bh_curves import BHCurve
from fem.newton import NewtonSettings
from geometry import MeshSpacing, Rect, mesh_rectangles
from geometry.errors import GeometryError
from geometry.mesher import TaggedMesh
from geometry.regions import Region, RegionTable

AIR, COIL, PROBE, STEEL, GAP = 0, 1, 2, 3, 4


def table(turns, tags):
    """The regions of ``tags``: the winding of ``turns`` turns, the probes as "films" whose
    normal (1, 0) is the axial direction."""
    regions = {AIR: Region("air", "air"), COIL: Region("winding", "copper", 1.0, turns),
               PROBE: Region("probe", "air", film_normal=(1.0, 0.0)),
               STEEL: Region("core", "steel"),
               GAP: Region("gap", "mr_fluid", film_normal=(1.0, 0.0))}
    return RegionTable({int(t): regions[int(t)] for t in np.unique(tags)})


def drawing(rects, box, inner, size, turns):
    mesh = mesh_rectangles(rects, rects, box, MeshSpacing(size=size), inner)
    return dataclasses.replace(mesh, regions=table(turns, mesh.tags))


# A thick solenoid: winding a < r < a + t over |z| < l/2, air everywhere, far box 1 m away.
RADIUS, THICKNESS, LENGTH, TURNS = 0.01, 0.002, 0.2, 500


def solenoid(size=1e-3):
    rects = [Rect(COIL, -LENGTH / 2, LENGTH / 2, RADIUS, RADIUS + THICKNESS),
             Rect(PROBE, -0.005, 0.005, 0.0, 0.004)]
    # uniform cells over the winding's extent, growing by 1.3 beyond it (geometry.mesher)
    return drawing(rects, (-1.0, 1.0, 0.0, 1.0),
                   ((-LENGTH / 2, LENGTH / 2), (0.0, RADIUS + THICKNESS)), size, TURNS)


@pytest.fixture(scope="module")
def solenoid_field():
    mesh = solenoid()
    return mesh, MagnetostaticProblem(mesh, Materials(), 0.0,
                                      formulation=Axisymmetric()).solve(1.0)


def test_a_long_solenoid_has_mu0_n_i_over_l_inside(solenoid_field):
    # the mean axial B over a small probe at the centre, against the exact centre field of a
    # finite thick solenoid, mu0 J l/2 [asinh(2 r / l)] from a to a + t (0.1 %: the P2 error
    # on 1 mm cells and the probe's extent, r < 0.4 a, where B_z varies by < 0.1 %; measured
    # 2.5e-5), and against the long-solenoid limit mu0 N I / l, which it approaches to 0.6 %
    # at l / a = 20 (2 %: the finite-length factor); B_r vanishes there (mirror symmetry). The
    # planar model of the same drawing (two straight sheets) gives 6.5 % less
    mesh, field = solenoid_field
    b_axial = field.film_means()[PROBE][1]
    j = TURNS / (LENGTH * THICKNESS)
    exact = MU0 * j * LENGTH / 2 * (np.arcsinh(2 * (RADIUS + THICKNESS) / LENGTH)
                                    - np.arcsinh(2 * RADIUS / LENGTH))
    assert b_axial == pytest.approx(exact, rel=1e-3)
    assert b_axial == pytest.approx(MU0 * TURNS / LENGTH, rel=2e-2)
    probe = field.tags == PROBE
    assert np.abs(field.by[probe]).max() < 1e-3 * b_axial
    # the planar model of the same drawing is a pair of straight sheets: another field
    planar = MagnetostaticProblem(mesh, Materials(), 0.0).solve(1.0)
    assert abs(planar.film_means()[PROBE][1] / b_axial - 1) > 0.05


# A pot core: post r < 10 mm with a 1 mm air gap at mid-height, outer wall 25-30 mm, plates
# 5 mm thick, the winding in the window; steel linear mu_r 1e4 (the gap dominates).
POST, WALL_IN, WALL_OUT, HEIGHT, PLATE, GAP_LENGTH = 0.01, 0.025, 0.03, 0.02, 0.005, 1e-3


def pot_core(size=1e-3):
    mid = HEIGHT / 2
    g = GAP_LENGTH / 2
    rects = [Rect(STEEL, 0.0, mid - g, 0.0, POST), Rect(GAP, mid - g, mid + g, 0.0, POST),
             Rect(STEEL, mid + g, HEIGHT, 0.0, POST), Rect(STEEL, 0.0, HEIGHT, WALL_IN, WALL_OUT),
             Rect(STEEL, -PLATE, 0.0, 0.0, WALL_OUT), Rect(STEEL, HEIGHT, HEIGHT + PLATE, 0.0,
                                                          WALL_OUT),
             Rect(COIL, 0.002, HEIGHT - 0.002, POST + 0.002, WALL_IN - 0.002)]
    return drawing(rects, (-0.1, 0.125, 0.0, 0.12),
                   ((-PLATE, HEIGHT + PLATE), (0.0, WALL_OUT)), size, 100)


def pot_core_circuit_induction(n_i, mu_r):
    """B in the gap from N I = Phi (R_gap + R_post + R_wall + 2 R_plate), Phi = B pi r_p^2.

    Each reluctance along the mean path: the post and wall axially (their areas pi r_p^2 and
    pi (r_o^2 - r_i^2)), each plate radially from r_p / 2 to the wall's mean radius,
    int dr / (mu 2 pi r t)."""
    mu = MU0 * mu_r
    post_area, wall_area = np.pi * POST ** 2, np.pi * (WALL_OUT ** 2 - WALL_IN ** 2)
    reluctance = (GAP_LENGTH / (MU0 * post_area) + (HEIGHT - GAP_LENGTH) / (mu * post_area)
                  + HEIGHT / (mu * wall_area)
                  + 2 * np.log((WALL_IN + WALL_OUT) / POST) / (mu * 2 * np.pi * PLATE))
    return n_i / reluctance / post_area


def test_a_gapped_pot_core_follows_its_magnetic_circuit():
    # the mean axial B across the gap against the circuit formula, within 2 %: the circuit
    # neglects the fringing around the gap (g / r_p = 0.1: more flux) and the leakage across the
    # window (less flux through the gap), each of order g / r_p, which nearly cancel here
    # (measured -0.05 %). The gap dominates the circuit, B ~ mu0 N I / g whatever the
    # weighting; the solenoid above is the check that tells the two formulations apart
    materials = Materials(mu_r_steel=1e4, mu_r_mr_fluid=1.0)
    problem = MagnetostaticProblem(pot_core(), materials, 0.0, formulation=Axisymmetric())
    b_gap = problem.solve(1.0).film_means()[GAP][1]
    expected = pot_core_circuit_induction(100.0, 1e4)
    assert b_gap == pytest.approx(expected, rel=0.02)


def manufactured_error(n):
    """L2 error (weighted 2 pi r) of B for A_phi = r (1 - r) sin(pi z) on the unit square.

    -div(curl(A e_phi)) = J e_phi with J = (3 + pi^2 r (1 - r)) sin(pi z) for nu = 1 (here
    nu = 1 / mu0 and J / mu0); A_phi = 0 on the axis r = 0 and on the far sides.
    """
    mesh = MeshTri.init_tensor(np.linspace(0, 1, n + 1), np.linspace(0, 1, n + 1))
    tags = np.zeros(mesh.nelements, dtype=int)
    tagged = TaggedMesh(mesh.p, mesh.t, tags, table(1.0, tags))
    problem = MagnetostaticProblem(tagged, Materials(), 0.0, formulation=Axisymmetric())
    z, r = problem.points
    j = (3 + np.pi ** 2 * r * (1 - r)) * np.sin(np.pi * z) / MU0
    f = problem.formulation.source.assemble(problem.basis, j=j)
    system = problem.system
    a = system.expand(problem.solver(system.matrix(problem._linear_stiffness), system.ordered)(
        system.restrict(f)))
    field = problem.field(a, 1.0)
    bz_exact = (2 - 3 * r) * np.sin(np.pi * z)
    br_exact = -np.pi * r * (1 - r) * np.cos(np.pi * z)
    return np.sqrt(np.sum(((field.bx - bz_exact) ** 2 + (field.by - br_exact) ** 2)
                          * field.measure))


def test_the_induction_error_falls_at_the_p2_rate():
    # P2: the L2 error of B is O(h^2); the observed order within 0.2 of 2 on halving h (the
    # 1/r of B_z is resolved by the 6-point rule: a 3-point one gives the same order here)
    errors = [manufactured_error(n) for n in (4, 8, 16)]
    rates = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    assert np.all(np.abs(rates - 2.0) < 0.2), (errors, rates)


def test_newton_on_the_saturating_pot_core():
    # AISI 1010: at 10 ampere-turns the steel is linear (its table is straight up to 0.2 T) and
    # Newton equals the linear solve at mu_r_initial (1e-6: the stopping rule); at 3000
    # ampere-turns the post saturates (B above the 1.5 T knee), the gap induction falls below
    # the linear value and the residual falls quadratically at the end
    steel = BH_CURVES["aisi_1010"]
    materials = Materials(mu_r_mr_fluid=1.0, steel=steel)
    linear = Materials(mu_r_steel=steel.mu_r_initial, mu_r_mr_fluid=1.0)
    tight = NewtonSettings(residual_tol=1e-10, update_tol=1e-9)
    problem = MagnetostaticProblem(pot_core(2e-3), materials, 0.0, formulation=Axisymmetric(),
                                   newton=tight)
    reference = MagnetostaticProblem(pot_core(2e-3), linear, 0.0, formulation=Axisymmetric())
    low, ref_low = problem.solve(0.1), reference.solve(0.1)
    assert low.film_means()[GAP][1] == pytest.approx(ref_low.film_means()[GAP][1], rel=1e-6)
    high = problem.solve(30.0, low)
    b_high = high.film_means()[GAP][1]
    assert high.peak_by_material()["steel"] > 1.5
    assert b_high < 0.9 * ref_low.film_means()[GAP][1] * 300
    r = np.array(high.residuals)  # quadratic above the round-off floor (~1e-12)
    tail = [(a, b) for a, b in zip(r[:-1], r[1:]) if a < 1e-2 and b > 1e-11]
    assert r[-1] < 1e-10 and len(tail) >= 2, r
    assert all(after <= 100 * before ** 2 for before, after in tail), r


def test_an_exactly_linear_curve_reproduces_the_axisymmetric_linear_solve():
    h = np.geomspace(1.0, 4e8, 40)
    curve = BHCurve(h, MU0 * 2000.0 * h, "linear steel")
    newton = MagnetostaticProblem(pot_core(2e-3), Materials(mu_r_mr_fluid=1.0, steel=curve),
                                  0.0, formulation=Axisymmetric()).solve(1.0)
    direct = MagnetostaticProblem(pot_core(2e-3), Materials(mu_r_mr_fluid=1.0), 0.0,
                                  formulation=Axisymmetric()).solve(1.0)
    assert newton.iterations >= 1
    assert np.linalg.norm(newton.a - direct.a) < 1e-9 * np.linalg.norm(direct.a)


def test_flux_lines_are_contours_of_r_a_phi(solenoid_field):
    # the flux through the circle of radius r at height z is 2 pi r A_phi (Stokes): at the
    # solenoid's mid-plane it equals int B_z 2 pi r dr out to r, here to the probe's radius
    # (B_z uniform there to 0.1 %; 0.5 %)
    mesh, field = solenoid_field
    psi = flux_function(mesh.points, field.a_vertices)
    at = np.flatnonzero((mesh.points[0] == 0.0) & np.isclose(mesh.points[1], 0.004))
    b_axial = field.film_means()[PROBE][1]
    assert 2 * np.pi * psi[at[0]] == pytest.approx(b_axial * np.pi * 0.004 ** 2, rel=5e-3)


def test_an_axisymmetric_drawing_below_the_axis_is_refused():
    mesh = solenoid(4e-3)
    moved = dataclasses.replace(mesh, points=mesh.points - np.array([[0.0], [1e-3]]))
    with pytest.raises(GeometryError, match="formulation"):
        MagnetostaticProblem(moved, Materials(), 0.0, formulation=Axisymmetric())

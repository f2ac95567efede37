"""The coil's flux linkage and inductances: the energy, a long solenoid, saturation."""

import numpy as np
import pytest
from scipy.integrate import quad

from fem import MU0, BH_CURVES, MagnetostaticProblem, Materials
from fem.axisymmetric import Axisymmetric
from fem.inductance import coil_inductance, differential_inductance, flux_linkage
from fem.newton import NewtonSettings
from geometry import MeshSpacing, mesh_section, section_example

from test_fem_axisymmetric import LENGTH, RADIUS, THICKNESS, TURNS, pot_core, solenoid

EXTREME = 2.25e-3


def test_the_flux_linkage_of_linear_materials_is_twice_the_energy_over_i_squared():
    # Psi / I = 2 W / I^2 (W from the energy functional, Psi from the coil regions' linkage
    # functional: two different integrals of the same field) and dPsi/dI = Psi / I, for the
    # planar section (per metre of depth) and the axisymmetric solenoid; 1e-9: the solver's
    # round-off on the steel/air contrast
    section = section_example(EXTREME)
    planar = MagnetostaticProblem(mesh_section(section, MeshSpacing(resolution=0.3)),
                                  Materials(), section.current_density_per_ampere)
    ring = MagnetostaticProblem(solenoid(2e-3), Materials(), 0.0, formulation=Axisymmetric())
    for problem in (planar, ring):
        result = coil_inductance(problem, [0.5, 2.0])
        field = problem.solve(2.0)
        energy = problem.energy(field)
        assert result.apparent_H == pytest.approx(2 * energy / 2.0 ** 2, rel=1e-9)
        assert result.differential_H == pytest.approx(result.apparent_H, rel=1e-9)
        assert flux_linkage(problem, field) == pytest.approx(
            field.a @ problem.load(1.0), rel=1e-12)  # the same integral as the load's
    assert coil_inductance(planar, [1.0]).per_unit_length
    assert not coil_inductance(ring, [1.0]).per_unit_length


def long_solenoid_inductance():
    """L of an infinitely long thick solenoid of the same winding, H (per its length l).

    B = mu0 J t inside r < a and mu0 J (a + t - r) in the winding; a turn at radius rho links
    Phi(rho) = mu0 J t pi a^2 + int_a^rho mu0 J (a + t - s) 2 pi s ds; Psi = N mean Phi over
    the winding's cross-section (uniform in rho), per ampere.
    """
    j = TURNS / (LENGTH * THICKNESS)  # A/m^2 at 1 A
    b_core = MU0 * j * THICKNESS

    def phi(rho):
        return b_core * np.pi * RADIUS ** 2 + quad(
            lambda s: MU0 * j * (RADIUS + THICKNESS - s) * 2 * np.pi * s, RADIUS, rho)[0]

    return TURNS * quad(phi, RADIUS, RADIUS + THICKNESS)[0] / THICKNESS


def test_the_solenoid_inductance_is_the_long_solenoid_one_less_its_end_correction():
    # L / L_long against Wheeler's end correction 1 / (1 + 0.9 a / l) of a single-layer coil of
    # mean radius a (0.953 here); measured 0.952. 1 %: Wheeler's formula is good to about 1 %
    # for l > 0.8 a, and the winding is 2 mm thick, not a sheet
    ring = MagnetostaticProblem(solenoid(2e-3), Materials(), 0.0, formulation=Axisymmetric())
    inductance = coil_inductance(ring, [1.0]).apparent_H[0]
    wheeler = 1.0 / (1.0 + 0.9 * (RADIUS + THICKNESS / 2) / LENGTH)
    assert inductance / long_solenoid_inductance() == pytest.approx(wheeler, rel=0.01)


def test_the_differential_inductance_in_saturation_is_the_derivative_of_the_flux_linkage():
    # the saturating pot core at 3000 ampere-turns (the post beyond its knee): dPsi/dI from the
    # tangent solve against the central difference of Psi at 30 +- 0.1 A (1e-4: O(delta^2)
    # truncation and the Newton tolerance, both below 1e-6 here); saturation makes it smaller
    # than the apparent inductance Psi / I
    materials = Materials(mu_r_mr_fluid=1.0, steel=BH_CURVES["aisi_1010"])
    tight = NewtonSettings(residual_tol=1e-10, update_tol=1e-9)
    problem = MagnetostaticProblem(pot_core(2e-3), materials, 0.0, formulation=Axisymmetric(),
                                   newton=tight)
    fields = problem.solve_currents([29.9, 30.0, 30.1])
    psi = {i: flux_linkage(problem, f) for i, f in fields.items()}
    central = (psi[30.1] - psi[29.9]) / 0.2
    exact = differential_inductance(problem, fields[30.0])
    assert exact == pytest.approx(central, rel=1e-4)
    assert exact < 0.9 * psi[30.0] / 30.0
    result = coil_inductance(problem, [30.0], fields)
    assert result.differential_H[0] == exact and result.apparent_H[0] == psi[30.0] / 30.0

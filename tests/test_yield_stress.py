"""Yield-stress laws tau_y(B) (dynamics.film.yield_stress) and their use by the damper."""

import dataclasses

import numpy as np
import pytest

from dynamics import example
from dynamics.errors import DynamicsError
from dynamics.film.yield_stress import (MRF_132DG_VISCOSITY, QuadraticYieldStress,
                                        TabulatedYieldStress, mrf_132dg)


def test_the_example_law_is_k_tau_b_squared_and_an_equal_law_changes_nothing():
    damper = example.damper_example(model="bingham")
    k_tau = example.FLUID["k_tau"].value
    assert damper.yield_stress == QuadraticYieldStress(k_tau)
    explicit = dataclasses.replace(damper, yield_stress=QuadraticYieldStress(k_tau))
    state = (3e-4, -2e-4, 0.01, 0.02, 1.5)
    assert explicit.force(*state) == damper.force(*state)          # bitwise
    b = np.array([-1.0, 0.0, 0.5, 2.0])
    np.testing.assert_array_equal(damper.yield_stress.tau_y(b), 150.0 * b * b)


def test_a_table_interpolates_linearly_saturates_and_ignores_the_sign_of_b():
    law = TabulatedYieldStress((0.0, 0.5, 1.0), (0.0, 20e3, 30e3))
    np.testing.assert_allclose(law.tau_y(np.array([0.25, -0.25, 0.75, 1.0, 3.0, 0.0])),
                               [10e3, 10e3, 25e3, 30e3, 30e3, 0.0])


@pytest.mark.parametrize("inductions, stresses", [
    ((0.0, 1.0), (0.0,)), ((0.1, 1.0), (0.0, 1.0)), ((0.0, 1.0), (5.0, 10.0)),
    ((0.0, 1.0, 0.5), (0.0, 1.0, 2.0)), ((0.0, 1.0), (0.0, -1.0)), ((0.0, np.nan), (0.0, 1.0))])
def test_a_bad_table_is_refused(inductions, stresses):
    with pytest.raises(DynamicsError) as error:
        TabulatedYieldStress(inductions, stresses)
    assert error.value.field == "yield_stress_table"


def test_mrf_132dg_follows_its_published_fit_and_saturates():
    law = mrf_132dg()
    b = np.linspace(0.0, 1.2, 121)
    tau = law.tau_y(b)
    fit = 1e3 * (52.962 * b**4 - 176.51 * b**3 + 158.79 * b**2 + 13.708 * b + 0.1442)
    # between the 0.1 T rows the linear table departs from the curved fit by at most
    # |tau''| (0.1 T)^2 / 8 ~ 0.3 kPa at 0 T (tau'' ~ 300 kPa/T^2 there); the 0.14 kPa offset of
    # the fit at 0 T is dropped (no field, no yield stress)
    assert np.max(np.abs(tau - fit)[b >= 0.1]) < 0.4e3
    assert tau[0] == 0.0 and np.all(np.diff(law.stresses)[:-1] > 0)
    # saturated: about 50 kPa from 1.2 T on, as the datasheet's plateau
    assert law.tau_y(np.array([1.2, 2.0, 5.0])) == pytest.approx([50.06e3] * 3, rel=1e-3)
    assert MRF_132DG_VISCOSITY == pytest.approx(0.112)


@dataclasses.dataclass(frozen=True)
class SaturatingLaw:
    """An induction law with only B(h, current) (the interface of a tabulated law):
    B = Bs tanh(I / ((X1 + X2 h) Bs)), saturating at Bs."""

    X1: float = 0.3431
    X2: float = 668.1
    Bs: float = 1.0

    def B(self, h, current):
        return self.Bs * np.tanh(np.asarray(current) / ((self.X1 + self.X2 * h) * self.Bs))


def test_a_saturating_fluid_on_a_saturating_law_gives_the_analytic_plug_limit():
    # centred journal, uniform film h = c: a = 2 tau_y / c. Squeeze side: the plug pressure
    # a (L/2 - |Z|) integrates to a L^2 / 4; suction side, clipped at p_cav (drop d):
    # d L - d^2 / a. Over the half circles, sum |cos| = 2: F = -R (a L^2 / 2 + 2 d L - 2 d^2 / a)
    law = SaturatingLaw()
    damper = dataclasses.replace(example.damper_example(model="bingham"), law=law,
                                 yield_stress=mrf_132dg(), viscosity=MRF_132DG_VISCOSITY)
    for current in (0.2, 1.0, 2.0):
        tau = float(mrf_132dg().tau_y(law.B(damper.clearance, current)))
        a = 2 * tau / damper.clearance
        d = damper.p_ambient - damper.p_cavitation
        length = damper.length
        assert a * length / 2 > d                      # the suction side cavitates
        expected = -damper.radius * (a * length**2 / 2 + 2 * d * length - 2 * d * d / a)
        fy, fz = damper.plug_limit_forces(0.0, 0.0, np.array([0.0, np.pi / 2]), current)
        # the damper's quadrature is good to 1e-5 (dynamics/film/damper.py)
        assert fy[0] == pytest.approx(expected, rel=1e-5) and abs(fy[1]) < 1e-9 * abs(expected)
        assert fz[1] == pytest.approx(expected, rel=1e-5)
    # both saturate: from 1 A to 2 A the induction grows 27 %, the yield stress 15 % (the
    # paper's linear law and k_tau B^2 would give 2 and 4 times)
    b1, b2 = law.B(damper.clearance, 1.0), law.B(damper.clearance, 2.0)
    assert b2 / b1 < 1.3 and mrf_132dg().tau_y(b2) / mrf_132dg().tau_y(b1) < 1.2


def test_the_configuration_selects_the_fluid(tmp_path):
    from mrcal.config.schema.dynamics import build_damper, build_law
    from mrcal.config.study import Study
    from mrcal.errors import ConfigError

    named = Study.resolve(overrides=["fluid.yield_stress=MRF-132DG"])
    damper = build_damper(named, build_law(named))
    assert damper.yield_stress.name == "MRF-132DG" and damper.viscosity == MRF_132DG_VISCOSITY
    own = Study.resolve(overrides=["fluid.yield_stress=MRF-132DG", "fluid.viscosity_Pa_s=0.2"])
    assert build_damper(own, build_law(own)).viscosity == pytest.approx(0.2)
    table = Study.resolve(overrides=["fluid.yield_stress=table",
                                     "fluid.yield_table_B_T=[0, 1]",
                                     "fluid.yield_table_stress_kPa=[0, 30]"])
    law = build_damper(table, build_law(table)).yield_stress
    assert law.tau_y(np.array([0.5, 2.0])) == pytest.approx([15e3, 30e3])
    bad = Study.resolve(overrides=["fluid.yield_stress=table", "fluid.yield_table_B_T=[0, 1]",
                                   "fluid.yield_table_stress_kPa=[5, 30]"])
    with pytest.raises(ConfigError, match="fluid.yield_table_stress_kPa"):
        build_damper(bad, build_law(bad))

"""Regularised (bilinear) damper: convergence to the Bingham force as kappa grows, smoothness."""

import numpy as np
import pytest

from dynamics.film.yield_stress import QuadraticYieldStress
from dynamics import InductionLaw, ShortMRDamper
from dynamics.film.rheology import BilinearBingham, Bingham

STATES = [(1e-3, 0.5e-3, 0.02, -0.05, 1.0),       # eccentric whirl with cavitation, 1 A
          (-0.4e-3, 1.2e-3, -0.08, 0.01, 2.0),    # 2 A, another direction
          (0.0, 0.0, 0.05, 0.0, 1.5)]              # centred squeeze


def damper(**changes):
    parameters = dict(radius=0.035, length=0.03, clearance=2.5e-3, viscosity=0.3,
                      yield_stress=QuadraticYieldStress(2e4), law=InductionLaw.paper(),
                      p_ambient=1e5, p_cavitation=0.0,
                      rheology=Bingham())
    parameters.update(changes)
    return ShortMRDamper(**parameters)


@pytest.mark.parametrize("state", STATES)
def test_bilinear_converges_to_bingham_at_first_order_in_one_over_kappa(state):
    # the default rule grades panels into the yield-onset layers at the zeros of hdot (width
    # ~ 1/kappa); its own error there (~1e-8 relative, checked against nodes = 256) is far below
    # the model differences. Measured: difference ~ C / kappa, C = 4 ... 30; the rate reaches 1
    # from above (1.2 ... 1.5 in the first decade on the centred squeeze).
    bingham = np.array(damper().force(*state))
    kappas = np.array([1e3, 1e4, 1e5, 1e6])
    errors = np.array([np.linalg.norm(np.array(damper(rheology=BilinearBingham(k)).force(*state))
                                      - bingham) for k in kappas]) / np.linalg.norm(bingham)
    rates = -np.diff(np.log10(errors))               # observed order per decade of kappa
    assert np.all(rates > 0.9) and np.all(rates < 1.3)
    assert 0.95 < rates[-1] < 1.05
    assert errors[-1] < 1e-4


def test_bilinear_force_is_smooth_through_zero_velocity():
    d = damper(rheology=BilinearBingham(1e3))
    speeds = np.arange(-20, 21) * 5e-7
    fy, fz = d.force(1e-3, 0.0, speeds, 0.3 * speeds, 1.0)
    # linear in v near v = 0 (Newtonian core of viscosity kappa eta), no jump at v = 0
    slope = np.polyfit(speeds, fy, 1)
    assert np.max(np.abs(np.polyval(slope, speeds) - fy)) < 1e-6 * np.max(np.abs(fy))
    assert fy[20] == 0.0 and fz[20] == 0.0


@pytest.mark.parametrize("kappa", [1e3, 1e4])
def test_bilinear_default_rule_is_converged(kappa):
    rng = np.random.default_rng(4)
    n = 40
    e, angle = rng.uniform(0, 0.9 * 2.5e-3, n), rng.uniform(0, 2 * np.pi, n)
    speed, heading = 10 ** rng.uniform(-3, 0, n), rng.uniform(0, 2 * np.pi, n)
    states = (e * np.cos(angle), e * np.sin(angle), speed * np.cos(heading),
              speed * np.sin(heading), rng.uniform(0, 2, n))
    got = np.array(damper(rheology=BilinearBingham(kappa)).force(*states))
    ref = np.array(damper(rheology=BilinearBingham(kappa), nodes=128).force(*states))
    # measured worst 4e-6 on 100 such states for kappa = 1e2 ... 1e4 (yield-onset panels placed
    # from samples; without them 1e-3)
    assert np.max(np.hypot(*(got - ref)) / np.hypot(*ref)) < 1e-4

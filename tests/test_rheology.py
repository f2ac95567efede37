"""The rheology interface: a new fluid model is one small class; the built-in ones and their names.

A Newtonian film defined here in a few lines (nothing shared with dynamics.film.bingham) must give
the closed-form short-bearing forces through the unchanged damper, and agree with the Bingham
rheology at zero yield stress.
"""

import dataclasses

import numpy as np
import pytest
from scipy import integrate

from dynamics.film.yield_stress import QuadraticYieldStress
from dynamics import DynamicsError, InductionLaw, ShortMRDamper, defaults
from dynamics.film.rheology import DEFAULT_KAPPA, RHEOLOGIES, BilinearBingham, Bingham, rheology

R, L, C, ETA = 0.035, 0.03, 2.5e-3, 0.3      # m, m, m, Pa s
OMEGA = 100.0                                 # rad/s, whirl speed of the circular orbits


class Newtonian:
    """Short Newtonian film: p' = 12 eta hdot Z / h^3, so p - p_A = -hdot 6 eta (L^2/4 - Z^2) / h^3."""

    name = "newtonian"

    def gradient(self, h, tau_y, eta, hdot, Z):
        return 12 * eta * hdot * Z / h ** 3

    def centre_drop(self, h, tau_y, eta, hdot, Z):
        return 6 * eta * np.abs(hdot) * Z ** 2 / h ** 3

    def film_load(self, h, tau_y, eta, hdot, half_length, drop_to_cavitation):
        k = 12 * eta * np.abs(hdot) / h ** 3
        full = -np.sign(hdot) * 2 * k * half_length ** 3 / 3          # no cavitation
        cavitated = (hdot > 0) & (k * half_length ** 2 / 2 > drop_to_cavitation)
        # the zone |Z| < Z_c sits at p_cav: k (L^2/4 - Z_c^2) / 2 = p_A - p_cav
        zc = np.sqrt(np.maximum(half_length ** 2 - 2 * drop_to_cavitation / np.where(
            cavitated, k, 1.0), 0.0))
        tail = k / 2 * (half_length ** 2 * (half_length - zc) - (half_length ** 3 - zc ** 3) / 3)
        return np.where(cavitated, -2 * (drop_to_cavitation * zc + tail), full)


def damper(rheology_, **changes):
    parameters = dict(radius=R, length=L, clearance=C, viscosity=ETA,
                      yield_stress=QuadraticYieldStress(2e4), law=InductionLaw.paper(),
                      p_ambient=1e5, p_cavitation=0.0,
                      rheology=rheology_)
    parameters.update(changes)
    return ShortMRDamper(**parameters)


@pytest.mark.parametrize("eps", [0.1, 0.5, 0.9, 0.99])
def test_a_newtonian_class_gives_the_short_bearing_pi_film_forces(eps):
    d = damper(Newtonian(), p_ambient=0.0)
    fr, ft = d.force(eps * C, 0.0, 0.0, eps * C * OMEGA, 1.0)
    radial = -2 * ETA * R * L ** 3 * eps ** 2 * OMEGA / (C ** 2 * (1 - eps ** 2) ** 2)
    tangential = -np.pi * ETA * R * L ** 3 * eps * OMEGA / (2 * C ** 2 * (1 - eps ** 2) ** 1.5)
    # the zeros of hdot are panel ends, so the rule converges spectrally: measured 2e-16, 2.5e-12,
    # 1.4e-7 (0.9: the 1/h^3 peak on the plain panels) and 2.6e-11 at 0.99 (graded into the thin
    # film); 1e-6 is the Bingham accuracy stated in dynamics/film/damper.py with margin
    assert fr == pytest.approx(radial, rel=1e-6)
    assert ft == pytest.approx(tangential, rel=1e-6)


@pytest.mark.parametrize("eps", [0.1, 0.5, 0.9, 0.99])
def test_a_newtonian_class_gives_the_short_bearing_full_film_forces(eps):
    d = damper(Newtonian(), p_cavitation=-1e12)
    fy, fz = d.force(0.0, eps * C, -eps * C * OMEGA, 0.0, 1.0)
    tangential = -np.pi * ETA * R * L ** 3 * eps * OMEGA / (C ** 2 * (1 - eps ** 2) ** 1.5)
    assert -fy == pytest.approx(tangential, rel=1e-6)      # measured as in the pi film
    assert abs(fz) <= 1e-9 * abs(tangential)


def test_the_newtonian_class_equals_bingham_without_yield_stress():
    rng = np.random.default_rng(2)
    n = 30
    e, angle = rng.uniform(0, 0.97 * C, n), rng.uniform(0, 2 * np.pi, n)
    speed, heading = 10 ** rng.uniform(-3, 0, n), rng.uniform(0, 2 * np.pi, n)
    states = (e * np.cos(angle), e * np.sin(angle), speed * np.cos(heading),
              speed * np.sin(heading), np.ones(n))
    newtonian = np.array(damper(Newtonian(), yield_stress=QuadraticYieldStress(0.0)).force(*states))
    bingham = np.array(damper(Bingham(), yield_stress=QuadraticYieldStress(0.0)).force(*states))
    # the same film by two closed forms (the Bingham one reduces exactly at tau_y = 0)
    np.testing.assert_allclose(newtonian, bingham, rtol=1e-10, atol=1e-12 * np.abs(bingham).max())


@pytest.mark.parametrize("law", [Newtonian(), Bingham(), BilinearBingham(30.0),
                                 BilinearBingham(1e3)], ids=lambda x: x.name)
def test_centre_drop_is_the_integral_of_the_gradient(law):
    h, tau_y, hdot = 1.2e-3, 150.0, np.array([0.02, -0.004])
    for i, v in enumerate(hdot):
        reference = integrate.quad(lambda z: abs(float(law.gradient(h, tau_y, ETA, v, z))),
                                   0.0, L / 2, epsabs=0, epsrel=1e-12, limit=200)[0]
        assert law.centre_drop(h, tau_y, ETA, v, L / 2) == pytest.approx(reference, rel=1e-9)
        assert np.sign(law.gradient(h, tau_y, ETA, v, L / 4)) == np.sign(v)


def test_names_build_the_builtin_rheologies():
    assert set(RHEOLOGIES) == {"bingham", "bilinear"}
    assert rheology("bingham") == Bingham() and rheology("bilinear", 250.0) == BilinearBingham(250.0)
    assert all(cls().name == name for name, cls in RHEOLOGIES.items())
    with pytest.raises(DynamicsError) as error:
        rheology("casson")
    assert error.value.field == "model"


def test_the_default_damper_is_the_command_lines_bilinear_film():
    d = ShortMRDamper(radius=R, length=L, clearance=C, viscosity=ETA,
                      yield_stress=QuadraticYieldStress(2e4), law=InductionLaw.paper(),
                      p_ambient=1e5, p_cavitation=0.0)
    assert d.rheology == BilinearBingham(DEFAULT_KAPPA) and d.model == "bilinear"
    assert DEFAULT_KAPPA == defaults.KAPPA.value == 1e3


def test_an_object_without_the_interface_is_refused():
    @dataclasses.dataclass(frozen=True)
    class HalfDone:
        name = "half"

        def centre_drop(self, h, tau_y, eta, hdot, Z):
            return 0 * h

    with pytest.raises(DynamicsError) as error:
        damper(HalfDone())
    assert error.value.field == "rheology" and "film_load" in str(error.value)

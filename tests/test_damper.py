"""Short MR damper force: Newtonian closed forms, brute force, root choice, monotonicity, errors."""

import numpy as np
import pytest
from scipy import integrate

from dynamics.film.yield_stress import QuadraticYieldStress
from dynamics import DynamicsError, FilmContactError, InductionLaw, ShortMRDamper
from dynamics.film import bingham, brute_force
from dynamics.film.rheology import BilinearBingham, Bingham

R, L, C, ETA = 0.035, 0.03, 2.5e-3, 0.3      # m, m, m, Pa s (a small test-rig damper)
OMEGA = 100.0                                 # rad/s


def damper(**changes):
    parameters = dict(radius=R, length=L, clearance=C, viscosity=ETA,
                      yield_stress=QuadraticYieldStress(2e4),
                      law=InductionLaw.paper(), p_ambient=1e5, p_cavitation=0.0,
                      rheology=Bingham())
    parameters.update(changes)
    return ShortMRDamper(**parameters)


def random_states(n, seed):
    """Eccentric whirling states: eccentricity up to 0.8 c, speeds 3 mm/s ... 0.3 m/s, 0.2-2 A."""
    rng = np.random.default_rng(seed)
    e, angle = rng.uniform(0, 0.8 * C, n), rng.uniform(0, 2 * np.pi, n)
    speed, heading = 10 ** rng.uniform(-2.5, -0.5, n), rng.uniform(0, 2 * np.pi, n)
    return (e * np.cos(angle), e * np.sin(angle), speed * np.cos(heading),
            speed * np.sin(heading), rng.uniform(0.2, 2.0, n))


@pytest.mark.parametrize("eps", [0.1, 0.3, 0.5, 0.7, 0.9])
def test_newtonian_pi_film_circular_centred_orbit(eps):
    d = damper(yield_stress=QuadraticYieldStress(0.0), p_ambient=0.0, p_cavitation=0.0)
    fr, ft = d.force(eps * C, 0.0, 0.0, eps * C * OMEGA, 1.0)
    radial = -2 * ETA * R * L ** 3 * eps ** 2 * OMEGA / (C ** 2 * (1 - eps ** 2) ** 2)
    tangential = -np.pi * ETA * R * L ** 3 * eps * OMEGA / (2 * C ** 2 * (1 - eps ** 2) ** 1.5)
    assert fr == pytest.approx(radial, rel=1e-4)
    assert ft == pytest.approx(tangential, rel=1e-4)


@pytest.mark.parametrize("eps", [0.1, 0.3, 0.5, 0.7, 0.9])
def test_newtonian_full_film_circular_centred_orbit(eps):
    d = damper(yield_stress=QuadraticYieldStress(0.0), p_cavitation=-1e12)
    fy, fz = d.force(0.0, eps * C, -eps * C * OMEGA, 0.0, 1.0)      # the orbit seen at 90 deg
    tangential = -np.pi * ETA * R * L ** 3 * eps * OMEGA / (C ** 2 * (1 - eps ** 2) ** 1.5)
    assert -fy == pytest.approx(tangential, rel=1e-4)           # along the velocity (-1, 0)
    assert abs(fz) <= 1e-10 * abs(tangential)                   # radial


def test_matches_brute_force_grid_with_yield_and_cavitation():
    d = damper()
    for state in zip(*random_states(3, seed=5)):
        fy, fz = d.force(*state)
        by, bz = brute_force.force(d, *state, n_phi=4000, n_z=201)
        # the grid errs by O(1/n_phi) from the jumps at the sign changes of hdot: measured
        # 2e-4 ... 1.4e-3 at n_phi = 2000 and 4x less at 8000, so 2e-3 at 4000 is a safe bound
        assert np.hypot(fy - by, fz - bz) <= 2e-3 * np.hypot(by, bz)


def adaptive_force(d, state):
    """Circumferential integral of the closed-form load by adaptive quadrature (scipy quad) on the
    two arcs of one sign of hdot, cavitation kinks left to the adaptivity."""
    y, z, vy, vz, current = (np.atleast_1d(x) for x in state)
    start = np.arctan2(vz[0], vy[0]) + np.pi / 2

    def load(phi, trig):
        cos, sin = np.cos(np.array([[phi]])), np.sin(np.array([[phi]]))
        h, tau_y, hdot = d.film_state(cos, sin, y, z, vy, vz, current)
        w = d.rheology.film_load(h, tau_y, d.viscosity, hdot, d.length / 2,
                                 d.p_ambient - d.p_cavitation)
        return -d.radius * float(w[0, 0] * (cos if trig == 0 else sin)[0, 0])

    return [sum(integrate.quad(load, lo, lo + np.pi, args=(trig,), epsabs=0, epsrel=1e-11,
                               limit=400)[0] for lo in (start, start + np.pi)) for trig in (0, 1)]


def test_default_accuracy_against_adaptive_circumferential_quadrature():
    d = damper()
    worst = 0.0
    for state in zip(*random_states(6, seed=9)):
        ref = adaptive_force(d, state)
        got = d.force(*state)
        worst = max(worst, np.hypot(got[0] - ref[0], got[1] - ref[1]) / np.hypot(*ref))
    assert worst < 1e-4           # the requirement; measured below 1e-6


def test_pressure_gradient_has_the_sign_of_the_squeeze_velocity():
    d = damper(p_cavitation=-1e12)
    state = (0.8e-3, -0.4e-3, 0.03, 0.01, 1.5)
    phi = np.linspace(0, 2 * np.pi, 73)
    z = np.linspace(0, L / 2, 31)
    p = d.pressure(phi, z, *state)
    hdot = -state[2] * np.cos(phi) - state[3] * np.sin(phi)
    slope = np.sign(np.diff(p, axis=1))
    opening, closing = hdot > 1e-6, hdot < -1e-6
    assert np.all(slope[opening] > 0) and np.all(slope[closing] < 0)
    np.testing.assert_allclose(p[:, -1], d.p_ambient, rtol=1e-12)
    # the paper's eq. (2), printed "for hdot < 0", holds for the root p' = +G at hdot = dh/dt > 0:
    h, tau_y, hd, zz = 2e-3, 200.0, 0.02, 0.01
    g = float(bingham.gradient(np.array(2 * tau_y / h), np.array(12 * ETA * hd * zz / h ** 3),
                               0.0)[0])
    eq2 = h ** 3 * g ** 3 - 3 * (h * h * tau_y + 4 * ETA * hd * zz) * g * g + 4 * tau_y ** 3
    eq1 = -h ** 3 * g ** 3 + 3 * (h * h * tau_y - 4 * ETA * -hd * zz) * g * g - 4 * tau_y ** 3
    assert abs(eq2) <= 1e-12 * h ** 3 * g ** 3       # eq. (2) with our hdot > 0, p' = +G
    assert abs(eq1) <= 1e-12 * h ** 3 * g ** 3       # eq. (1) with hdot -> -hdot, p' = -G


def test_tiny_yield_stress_is_continuous_with_newtonian():
    states = random_states(20, seed=3)
    newtonian = damper(yield_stress=QuadraticYieldStress(0.0)).force(*states)
    # k_tau B^2 ~ 1e-12 Pa: the force may differ only by O(tau_y) relative terms
    tiny = damper(yield_stress=QuadraticYieldStress(1e-12)).force(*states)
    np.testing.assert_allclose(tiny, newtonian, rtol=1e-9, atol=0)


def test_force_magnitude_grows_with_current_on_squeeze_dominated_states():
    d = damper(p_cavitation=-1e12)
    currents = np.linspace(0.0, 2.0, 11)
    for e, speed in ((0.0, 0.05), (1e-3, 0.02), (1.5e-3, 0.1)):
        # the journal moves along its eccentricity (pure squeeze of the thin side)
        fy, fz = d.force(e, 0.0, speed, 0.0, currents)
        assert np.all(np.diff(np.hypot(fy, fz)) > 0)


def test_array_form_equals_scalar_calls_and_keeps_the_shape():
    d = damper()
    states = [x.reshape(3, 4) for x in random_states(12, seed=1)]
    fy, fz = d.force(*states)
    assert fy.shape == fz.shape == (3, 4)
    for i in np.ndindex(3, 4):
        assert (fy[i], fz[i]) == pytest.approx(d.force(*(x[i] for x in states)), rel=1e-12)


def test_zero_velocity_gives_zero_force_and_the_bingham_limit_is_a_jump():
    d = damper()
    assert d.force(1e-3, 0.0, 0.0, 0.0, 2.0) == (0.0, 0.0)
    # the plug force as |v| -> 0+ depends on the direction of v (dry-friction like)
    plus = np.array(d.force(1e-3, 0.0, 1e-9, 0.0, 2.0))
    minus = np.array(d.force(1e-3, 0.0, -1e-9, 0.0, 2.0))
    assert np.hypot(*plus) > 1.0 and plus[0] * minus[0] < 0
    # the bilinear film is continuous: F ~ v
    soft = damper(rheology=BilinearBingham(kappa=100.0))
    f1, f2 = (np.array(soft.force(1e-3, 0.0, v, 0.0, 2.0)) for v in (1e-9, 2e-9))
    np.testing.assert_allclose(f2, 2 * f1, rtol=1e-6)


def test_negative_current_gives_the_same_force():
    d = damper()
    state = (1e-3, 0.3e-3, 0.01, -0.02)
    assert d.force(*state, -1.3) == d.force(*state, 1.3)


def test_linearised_damping_of_the_centred_full_film():
    d = damper(yield_stress=QuadraticYieldStress(0.0), p_cavitation=-1e12)
    stiffness, damping = d.linearised(0.0, 0.0, 1e-4, 0.0, 0.0)
    # short full film at the centre: F = -pi eta R L^3 / c^3 v
    np.testing.assert_allclose(damping, np.pi * ETA * R * L ** 3 / C ** 3 * np.eye(2), rtol=1e-6,
                               atol=1e-9 * np.pi * ETA * R * L ** 3 / C ** 3)
    assert np.abs(stiffness).max() < 1e-6 * np.pi * ETA * R * L ** 3 / C ** 3 * OMEGA


def test_contact_raises_and_names_the_state():
    d = damper()
    with pytest.raises(FilmContactError, match=r"y = 0\.0025.*state 1") as error:
        d.force(np.array([0.0, C]), 0.0, 0.01, 0.0, 1.0)
    assert isinstance(error.value, DynamicsError)


@pytest.mark.parametrize("name", ["y", "z", "vy", "vz", "current"])
def test_nan_input_raises_naming_it(name):
    state = dict(y=1e-4, z=0.0, vy=0.01, vz=0.0, current=1.0)
    state[name] = np.array([0.0, np.nan])
    with pytest.raises(DynamicsError) as error:
        damper().force(**state)
    assert error.value.field == name


@pytest.mark.parametrize("field, value", [
    ("radius", 0.0), ("length", -1.0), ("clearance", 0.0), ("viscosity", 0.0),
    ("yield_stress", 150.0), ("p_cavitation", 2e5), ("rheology", "casson"),
    ("nodes", 1), ("radius", float("nan")), ("law", None)])
def test_bad_parameters_raise_naming_the_field(field, value):
    with pytest.raises(DynamicsError) as error:
        damper(**{field: value})
    assert error.value.field == field


@pytest.mark.parametrize("kappa", [1.0, 0.5, float("inf"), "1000"])
def test_bad_kappa_raises_naming_it(kappa):
    with pytest.raises(DynamicsError) as error:
        BilinearBingham(kappa=kappa)
    assert error.value.field == "kappa"


def test_pressure_field_integrates_to_the_film_load():
    d = damper()
    state = (1e-3, 0.5e-3, 0.02, -0.05, 1.0)
    phi = np.linspace(0, 2 * np.pi, 25)
    z = np.linspace(-L / 2, L / 2, 4001)
    p = d.pressure(phi, z, *state)
    assert np.all(p >= d.p_cavitation) and np.any(p == d.p_cavitation)    # cavitated somewhere
    y, zz, vy, vz, current = (np.atleast_1d(x) for x in state)
    h, tau_y, hdot = d.film_state(np.cos(phi)[None, :], np.sin(phi)[None, :], y, zz, vy, vz,
                                  current)
    # the closed form of the bingham module directly, not through the rheology
    load = bingham.film_load(2 * tau_y / h, 12 * ETA * np.abs(hdot) / h ** 3, np.sign(hdot),
                             L / 2, d.p_ambient - d.p_cavitation, 0.0)[0]
    # trapezoid over a kinked (cavitation) and sqrt-started profile: O(dz^1.5), measured < 1e-6
    np.testing.assert_allclose(np.trapezoid(p - d.p_ambient, z, axis=1), load, rtol=1e-5,
                               atol=1e-5 * np.abs(load).max())

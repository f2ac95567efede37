"""The MR damper as a linear bearing (docs/theory.md §12): closed forms of the short squeeze film,
harmonic balance against time integration, ROSS against mrcal, the command line."""

import dataclasses
import importlib
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import mrcal
from dynamics.film.yield_stress import QuadraticYieldStress
from dynamics.errors import DynamicsError
from dynamics.film import coefficients
from dynamics.film.coefficients import orbit_coefficients, perturbation_coefficients
from dynamics.film.rheology import BilinearBingham, Bingham
from dynamics.rotor.harmonic_balance import balanced_orbit, damped_whirl, steady_orbit
from dynamics.rotor.integrate import IntegratorSettings, integrate
from dynamics.rotor.profiles import ConstantCurrent, ConstantSpeed
from dynamics.rotor.rigid import RigidRotor, journal_motion
from dynamics.rotor.runup import RunUp
from mrcal.config import Study
from mrcal.ross_export import EXTRA_HINT, require_ross, rigid_rotor_model
from mrcal.config.schema.dynamics import resolved_scenario

STUDY = Study.default()
DAMPER = resolved_scenario(STUDY).damper
ROTOR = STUDY.build("rotor", RigidRotor)
# the damper's stated accuracy is 1e-5 (Bingham) and 5e-5 (bilinear) relative at every
# eccentricity (dynamics/film/damper.py); 1e-4 leaves twice that
FILM_RTOL = 1e-4


def newtonian(p_cavitation, rheology=BilinearBingham()):
    """The study's film without yield stress; p_cavitation = p_ambient is the pi-film."""
    return dataclasses.replace(DAMPER, yield_stress=QuadraticYieldStress(0.0),
                               p_cavitation=p_cavitation,
                               rheology=rheology)


def scale(damper):
    mu, radius, length, c = damper.viscosity, damper.radius, damper.length, damper.clearance
    return mu * radius * length ** 3 / c ** 3


# --------------------------------------------------------------------------- closed forms


@pytest.mark.parametrize("rheology", [BilinearBingham(), Bingham()], ids=lambda r: r.name)
def test_pi_film_matches_the_short_damper_closed_form(rheology):
    # theory §12: K = 2 mu R L^3 w eps / (c^3 (1 - eps^2)^2), C = pi mu R L^3 / (2 c^3 (1 -
    # eps^2)^(3/2)) for the film cavitated at p_ambient over the half where it opens
    damper = newtonian(DAMPER.p_ambient, rheology)
    eps, w = np.array([0.05, 0.3, 0.6, 0.9])[:, None], np.array([30.0, 400.0])
    oc = orbit_coefficients(damper, eps * damper.clearance, w, 1.0)
    np.testing.assert_allclose(oc.stiffness, 2 * scale(damper) * w * eps / (1 - eps ** 2) ** 2,
                               rtol=FILM_RTOL)
    np.testing.assert_allclose(oc.damping, np.pi * scale(damper) / (2 * (1 - eps ** 2) ** 1.5)
                               * np.ones_like(w), rtol=FILM_RTOL)


def test_2pi_film_has_twice_the_damping_and_no_stiffness():
    # an uncavitated film (p_cavitation far below any pressure of the orbit): the pressure is
    # odd about the line of centres, so F_r = 0, and C = pi mu R L^3 / (c^3 (1 - eps^2)^(3/2))
    damper = newtonian(-1e9)
    eps, w = np.array([0.05, 0.3, 0.6, 0.9]), 250.0
    oc = orbit_coefficients(damper, eps * damper.clearance, w, 0.0)
    closed = np.pi * scale(damper) / (1 - eps ** 2) ** 1.5
    np.testing.assert_allclose(oc.damping, closed, rtol=FILM_RTOL)
    assert np.all(np.abs(oc.stiffness) < FILM_RTOL * closed * w)   # F_r against F_t
    # the rotating-frame force is steady on the orbit up to the quadrature (measured 1e-8 at 0.9 c)
    assert np.all(oc.spread < FILM_RTOL)


def test_yield_stress_raises_the_damping_and_the_bingham_film_is_friction_like():
    r = np.array([0.01, 0.1, 0.5]) * DAMPER.clearance
    low, high = (orbit_coefficients(DAMPER, r, 200.0, i).damping for i in (0.0, 2.0))
    assert np.all(high > low)
    bingham = dataclasses.replace(DAMPER, rheology=Bingham())
    c = orbit_coefficients(bingham, r[:2], 200.0, 2.0).damping
    # the plug part of the tangential force tends to a constant as r -> 0: C_eq ~ 1 / r
    assert c[0] / c[1] > 5.0


def test_orbit_coefficients_refuse_orbits_outside_the_clearance():
    for radius, whirl, field in ((DAMPER.clearance, 100.0, "radius"), (0.0, 100.0, "radius"),
                                 (1e-4, 0.0, "whirl")):
        with pytest.raises(DynamicsError) as error:
            orbit_coefficients(DAMPER, radius, whirl, 1.0)
        assert error.value.field == field


# --------------------------------------------------------------------------- perturbation


def uncavitated_damping(mu_scale, eps):
    """Short 2 pi film about a static eccentricity eps along y: C_yy, C_zz (closed form)."""
    return (mu_scale * np.pi * (1 + 2 * eps ** 2) / (1 - eps ** 2) ** 2.5,
            mu_scale * np.pi / (1 - eps ** 2) ** 1.5)


@pytest.mark.parametrize("current, viscosity_ratio", [(0.0, 1.0), (2.0, 1000.0)])
def test_bilinear_perturbation_is_the_uncavitated_film_of_the_core_viscosity(current,
                                                                              viscosity_ratio):
    # at rest the bilinear film is unyielded: a Newtonian fluid of kappa eta (eta without
    # yield stress); no film moves, so K = 0
    for eps in (0.0, 0.4, 0.8):
        k, c = perturbation_coefficients(DAMPER, eps * DAMPER.clearance, 0.0, current)
        c_yy, c_zz = uncavitated_damping(viscosity_ratio * scale(DAMPER), eps)
        np.testing.assert_allclose(np.diag(c), [c_yy, c_zz], rtol=FILM_RTOL)
        assert abs(c[0, 1]) + abs(c[1, 0]) < FILM_RTOL * c_zz
        assert np.all(k == 0.0)


def test_perturbation_step_lies_in_the_linear_range(monkeypatch):
    # central differences of a linear function do not depend on the step: halving it changes
    # nothing beyond round-off, doubling it to the threshold (fraction 1) still does not
    reference = perturbation_coefficients(DAMPER, 0.5e-3, 0.2e-3, 1.5)[1]
    for fraction in (0.05, 0.9):
        monkeypatch.setattr(coefficients, "PERTURBATION_FRACTION", fraction)
        np.testing.assert_allclose(perturbation_coefficients(DAMPER, 0.5e-3, 0.2e-3, 1.5)[1],
                                   reference, rtol=1e-7)
    monkeypatch.setattr(coefficients, "PERTURBATION_FRACTION", 30.0)   # beyond the yield
    assert not np.allclose(perturbation_coefficients(DAMPER, 0.5e-3, 0.2e-3, 1.5)[1],
                           reference, rtol=1e-3)


def test_perturbation_coefficients_do_not_exist_for_bingham_or_the_pi_film():
    with pytest.raises(DynamicsError, match="rigid plug"):
        perturbation_coefficients(dataclasses.replace(DAMPER, rheology=Bingham()), 0.0, 0.0, 1.0)
    with pytest.raises(DynamicsError, match="pi-film"):
        perturbation_coefficients(newtonian(DAMPER.p_ambient), 0.0, 0.0, 1.0)


# --------------------------------------------------------------------------- harmonic balance

SETTINGS = IntegratorSettings(rtol=1e-8, atol=1e-10, max_rhs=10 ** 6)


def settled_orbit(damper, omega, current, duration, window=0.1):
    """Journal orbit radii (m) averaged over the last ``window`` s of a constant-speed run from
    rest, and their relative spread there (0 on a settled circular orbit)."""
    run = RunUp(ROTOR, (damper, damper), ConstantSpeed(omega), ConstantCurrent(current))
    result = integrate(run, duration, SETTINGS)
    y, z, _, _ = journal_motion(ROTOR, result.state)
    radius = np.hypot(y, z)[:, result.time > duration - window]
    mean = radius.mean(axis=1)
    return mean, (radius.max(axis=1) - radius.min(axis=1)) / mean


def linearised_orbit(damper, omega, current, radii):
    """Steady orbit of the rotor with each film replaced by its element at ``radii``."""
    oc = orbit_coefficients(damper, radii, omega, current)
    return steady_orbit(ROTOR, omega, oc.stiffness, oc.damping)


@pytest.mark.parametrize("omega", [150.0, 200.0, 300.0])
def test_linearised_element_gives_the_time_integrated_orbit_small_yield_stress(omega):
    # the study's weak fluid (tau_y <= 0.6 kPa): the transient decays within ~0.1 s (damping
    # ratio ~0.2), so 0.6 s settle; measured agreement 2e-6 ... 2e-5, the issue asks for 2 %
    radii, spread = settled_orbit(DAMPER, omega, 1.0, 0.6)
    assert np.all(spread < 1e-3)
    np.testing.assert_allclose(linearised_orbit(DAMPER, omega, 1.0, radii), radii, rtol=2e-3)
    np.testing.assert_allclose(balanced_orbit(ROTOR, DAMPER, omega, 1.0), radii, rtol=2e-3)


def strong_fluid():
    # tau_y up to 6 kPa
    return dataclasses.replace(DAMPER, yield_stress=QuadraticYieldStress(1500.0))


def test_large_yield_stress_locks_the_film_and_the_orbit_creeps():
    # where it diverges: at tau_y ~ 6 kPa the film never yields on the orbit; it acts as the
    # Newtonian core of kappa eta (C_eq ~ 1e6 N s/m), so the journals creep into their orbit
    # with the time constant C_eq / k_cage ~ 2.4 s. After 0.6 s of run the orbit is still
    # ~12 % off the balance, and its radius still swings by as much as its mean: a run-up
    # never sees the steady orbit the linear element describes
    damper = strong_fluid()
    radii, spread = settled_orbit(damper, 200.0, 2.0, 0.6)
    balanced = balanced_orbit(ROTOR, damper, 200.0, 2.0)
    c_eq = orbit_coefficients(damper, balanced, 200.0, 2.0).damping
    assert np.all(c_eq / np.array(ROTOR.cage_stiffness) > 1.0)          # creep time > 1 s
    assert np.all(spread > 0.5)
    assert np.all(np.abs(radii / balanced - 1) > 0.05)


@pytest.mark.slow
def test_large_yield_stress_orbit_agrees_once_settled():
    # ... and after 5 creep times (12 s) the circular orbit is reached and agrees again (2e-4)
    damper = strong_fluid()
    radii, spread = settled_orbit(damper, 200.0, 2.0, 12.0)
    np.testing.assert_allclose(linearised_orbit(damper, 200.0, 2.0, radii), radii, rtol=2e-2)
    np.testing.assert_allclose(balanced_orbit(ROTOR, damper, 200.0, 2.0), radii, rtol=2e-2)


# --------------------------------------------------------------------------- ROSS


def ross_or_skip():
    try:
        return require_ross()
    except ImportError as error:
        pytest.skip(f"ROSS is not importable (the optional 'ross' extra): {error}")


def test_missing_ross_names_the_extra(monkeypatch):
    real = importlib.import_module

    def missing(name, *args, **kwargs):
        if name == "ross":
            raise ModuleNotFoundError(f"No module named {name!r}")
        return real(name, *args, **kwargs)

    monkeypatch.setattr(importlib, "import_module", missing)
    with pytest.raises(ImportError, match=r"mrcal-sfd\[ross\]"):
        mrcal.ross_bearing(STUDY, orbit=1e-4, current=1.0, speeds=[100.0, 200.0])
    assert "ross" in EXTRA_HINT


SPEEDS = np.linspace(50.0, 400.0, 36)      # rad/s; K_eq is nearly linear in w between them


def ross_peer(orbit, current):
    """ROSS model of the study's rigid rotor with the exported MR elements at ``orbit``."""
    elements = [lambda n, i=i: mrcal.ross_bearing(STUDY, orbit=orbit, current=current,
                                                  speeds=SPEEDS, node=n, support=i)
                for i in range(2)]
    return rigid_rotor_model(ROTOR, elements)


@pytest.mark.slow      # importing ROSS alone takes ~6 s
def test_ross_peer_gives_mrcal_unbalance_response_and_critical_speeds():
    ross_or_skip()
    orbit, current = 0.3e-3, 1.0
    model = ross_peer(orbit, current)
    oc = orbit_coefficients(DAMPER, orbit, SPEEDS, current)
    # steady unbalance response at the supports (nodes 0, 2: x, y DOFs)
    response = model.run_unbalance_response(1, ROTOR.mass * ROTOR.eccentricity, 0.0,
                                            frequency=SPEEDS).forced_resp
    dof = model.number_dof
    for j in range(0, len(SPEEDS), 5):
        mine = steady_orbit(ROTOR, SPEEDS[j], [oc.stiffness[j]] * 2, [oc.damping[j]] * 2)
        theirs = [abs(response[dof * n, j]) for n in (0, 2)]
        np.testing.assert_allclose(theirs, mine, rtol=2e-2)     # measured: 5.5e-4
    # forward damped whirl and log decrements on the Campbell diagram, and the critical speeds
    # (forward whirl = speed) found on it
    campbell = model.run_campbell(SPEEDS, frequencies=4)
    theirs = np.array([sorted(zip(wd[whirl == 0.0], dec[whirl == 0.0])) for wd, dec, whirl in
                       zip(campbell.wd, campbell.log_dec, campbell.whirl_values)])
    mine = np.array([damped_whirl(ROTOR, w, [k] * 2, [c] * 2)[0]
                     for w, k, c in zip(SPEEDS, oc.stiffness, oc.damping)])
    np.testing.assert_allclose(theirs, mine, rtol=2e-2)      # measured: 3e-3 (5e-3 log dec)
    assert np.all(mine[:, :, 1] > 0.5)                       # well damped: log dec > 0.5
    np.testing.assert_allclose(critical_speeds(theirs[:, :, 0]),
                               mrcal_critical_speeds(orbit, current), rtol=2e-2)


def critical_speeds(forward):
    """Speeds (rad/s) where a forward branch (columns, on SPEEDS) crosses the 1x line."""
    found = []
    for branch in forward.T:
        gap = branch - SPEEDS
        for j in np.flatnonzero(np.sign(gap[:-1]) != np.sign(gap[1:])):
            found.append(SPEEDS[j] - gap[j] * (SPEEDS[j + 1] - SPEEDS[j]) / (gap[j + 1] - gap[j]))
    return sorted(found)


def mrcal_critical_speeds(orbit, current):
    """mrcal's critical speeds of the rotor on the film's elements at ``orbit``, each refined
    with the coefficients at the speed itself (ROSS interpolates them between SPEEDS)."""
    from scipy.optimize import brentq

    def gap(w, branch):
        oc = orbit_coefficients(DAMPER, orbit, w, current)
        return damped_whirl(ROTOR, w, [oc.stiffness] * 2, [oc.damping] * 2)[0][branch][0] - w

    found = []
    for branch in range(2):
        values = [gap(w, branch) for w in SPEEDS]
        for j in np.flatnonzero(np.sign(values[:-1]) != np.sign(values[1:])):
            found.append(brentq(gap, SPEEDS[j], SPEEDS[j + 1], args=(branch,), xtol=1e-9))
    assert found, "no critical speed in the range: the test would compare nothing"
    return sorted(found)


@pytest.mark.slow
def test_flexible_example_runs(tmp_path):
    ross_or_skip()
    example = Path(__file__).parents[1] / "examples" / "ross_flexible.py"
    done = subprocess.run([sys.executable, str(example), str(tmp_path / "out")],
                          capture_output=True, text=True, timeout=900)
    assert done.returncode == 0, done.stderr[-2000:]
    assert {p.name for p in (tmp_path / "out").iterdir()} >= {
        "campbell_low_current.png", "campbell_high_current.png", "unbalance_response.png"}


# --------------------------------------------------------------------------- command line


def test_bearing_command_writes_the_map(tmp_path, cli):
    out = tmp_path / "bearing"
    status, _, err = cli(["bearing", "-q", "--out", out, "--set",
                          "bearing.speeds_rad_per_s=[100.0, 300.0]", "--set",
                          "bearing.orbit_ratios=[0.2, 0.6]"])
    assert status == 0, err
    assert {"bearing.csv", "perturbation.csv", "bearing.json", "bearing.png", "config.toml",
            "version.json", "manifest.json"} <= {p.name for p in out.iterdir()}
    rows = np.genfromtxt(out / "bearing.csv", delimiter=",", names=True)
    assert len(rows) == 2 * 2 * 3
    expected = orbit_coefficients(DAMPER, rows["orbit_radius_m"], rows["speed_rad_per_s"],
                                  rows["current_A"])
    np.testing.assert_allclose(rows["film_damping_N_s_per_m"], expected.damping, rtol=1e-10)


def test_bearing_command_refuses_an_orbit_outside_the_clearance(tmp_path, cli):
    out = tmp_path / "bearing"
    status, _, err = cli(["bearing", "-q", "--out", out, "--set",
                          "bearing.orbit_ratios=[0.5, 1.0]"])
    assert status == 2
    assert err.count("\n") == 1 and "bearing.orbit_ratios" in err
    assert not out.exists() or not any(out.iterdir())


def test_bingham_map_has_no_perturbation_file_and_says_why(tmp_path):
    study = STUDY.with_values({"damper.model": "bingham", "bearing.speeds_rad_per_s": [200.0],
                               "outputs.figures": False})
    result = mrcal.bearing_coefficients(study)
    result.save(tmp_path)
    assert not (tmp_path / "perturbation.csv").exists()
    assert "rigid plug" in result.summary()["perturbation_reason"]

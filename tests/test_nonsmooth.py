"""The exact (stick-slip) Bingham run-up, dynamics.rotor.stick (docs/theory.md §8).

Verified against: the analytic stick-slip solution of a mass on Coulomb friction under a
harmonic force; a mass on a Bingham film against the bilinear film as kappa grows (a converged
reference computed another way); the energy balance of a run-up; the κ-convergence of the rotor
peaks; the friction set's gauge against a dense direction sampling and the damper's own force at
a tiny velocity.
"""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from dynamics import example
from dynamics.film.rheology import BilinearBingham, Bingham
from dynamics.rotor.integrate import Integration, IntegratorSettings
from dynamics.rotor.rigid import gyroscopic_matrix, kinetic_energy, spring_energy
from dynamics.rotor.response import peak
from dynamics.rotor.runup import RunUp
from dynamics.rotor.stick import (FrictionSet, StickSlipIntegration, StickSlipSettings,
                                  integration)

# --------------------------------------------------------------------------- a point mass


class CoulombFilm:
    """Isotropic dry friction of limit force ``limit`` (N) plus a viscous part ``c`` (N s/m):
    its friction set is the disc of radius ``limit``."""

    def __init__(self, limit, c=0.0):
        self.limit, self.c = limit, c

    def force(self, y, z, vy, vz, current):
        speed = np.hypot(vy, vz)
        unit = np.where(speed > 0, 1.0 / np.where(speed > 0, speed, 1.0), 0.0)
        return -self.limit * vy * unit - self.c * vy, -self.limit * vz * unit - self.c * vz

    def plug_limit_forces(self, y, z, angles, current):
        return -self.limit * np.cos(angles), -self.limit * np.sin(angles)


class PointMass:
    """A mass m (kg) in the plane on one film, pushed by F0 cos(w t) along y (N): the
    mechanics interface of dynamics.rotor.stick.mechanics with one contact, T = identity."""

    n_dof, n_contacts = 2, 1

    def __init__(self, mass, film, amplitude, frequency, stiffness=0.0):
        self.mass, self.film, self.f0, self.w, self.k = mass, film, amplitude, frequency, stiffness
        self.maps = np.eye(2)[None]
        self.inverse_mass = np.eye(2) / mass

    def speed(self, t):
        return (np.full(np.shape(t), self.w),)

    def film_forces(self, t, x, slipping):
        if not slipping[0]:
            return np.zeros_like(x[0]), np.zeros_like(x[0])
        return self.film.force(x[0], x[1], x[2], x[3], 1.0)

    def acceleration(self, t, x, slipping):
        fy, fz = self.film_forces(t, x, slipping)
        push = self.f0 * np.cos(self.w * np.asarray(t, dtype=float))
        return np.stack([push + fy - self.k * x[0], fz - self.k * x[1]]) / self.mass

    def friction_set(self, i, t, x):
        return FrictionSet.of_film(self.film, float(x[0]), float(x[1]), 1.0)

    def set_key(self, i, t, x):
        return np.array([x[0], x[1], 1.0])

    def key_scale(self, i):
        return np.array([1e-3, 1e-3, 1.0])

    def tolerance(self, settings):
        return settings.atol * np.array([1.0, 1.0, 1e3, 1e3])

    def check(self, t, x):
        pass


def point_mass_run(mass, film, amplitude, frequency, t_end, settings, stiffness=0.0):
    system = PointMass(mass, film, amplitude, frequency, stiffness)
    run = StickSlipIntegration(None, settings, t_end, np.zeros(4), mechanics=system)
    run.advance_to(t_end)
    return run.result()


# --------------------------------------------------------------------------- Coulomb, analytic


def coulomb_solution(m, f0, w, fc, t_end):
    """x(t) of m x'' = f0 cos(w t) - fc sgn(x'), x(0) = x'(0) = 0 (f0 > fc), piecewise in
    closed form; the switching times are roots of the closed-form velocity. Returns a function
    of t (array) and the list of (time, "stick" | "slip")."""
    pieces, events = [], []       # (t0, t1, x0, v0, sign); sign 0 = stuck
    t0, x0, v0 = 0.0, 0.0, 0.0
    sign = 1.0 if f0 > fc else 0.0

    def velocity(t, t0, v0, s):
        return v0 + (f0 / w * (math.sin(w * t) - math.sin(w * t0)) - s * fc * (t - t0)) / m

    def position(t, t0, x0, v0, s):
        drift = f0 / w * (-(np.cos(w * t) - math.cos(w * t0)) / w - math.sin(w * t0) * (t - t0))
        return x0 + v0 * (t - t0) + (drift - s * fc * (t - t0) ** 2 / 2) / m

    while t0 < t_end:
        if sign != 0:
            grid = np.linspace(t0, t0 + 2 * math.pi / w, 4001)[1:]
            v = np.array([velocity(t, t0, v0, sign) for t in grid])
            k = int(np.flatnonzero(np.sign(v) != sign)[0])
            lo = t0 if k == 0 else grid[k - 1]
            t1 = brentq(lambda t: velocity(t, t0, v0, sign), lo, grid[k], xtol=1e-14)
            pieces.append((t0, t1, x0, v0, sign))
            x0, v0, t0 = position(t1, t0, x0, v0, sign), 0.0, t1
            force = f0 * math.cos(w * t0)
            sign = 0.0 if abs(force) <= fc else math.copysign(1.0, force)
            if sign == 0.0:
                events.append((t0, "stick"))
        else:
            k = math.floor(w * t0 / math.pi)   # next time |f0 cos w t| rises back to fc
            candidates = [(j * math.pi + s * math.acos(fc / f0)) / w for j in (k, k + 1, k + 2)
                          for s in (-1, 1)]
            t1 = min(t for t in candidates if t > t0 + 1e-12)
            pieces.append((t0, t1, x0, 0.0, 0.0))
            t0, sign = t1, math.copysign(1.0, math.cos(w * t1))
            events.append((t0, "slip"))

    def x(t):
        t = np.asarray(t, dtype=float)
        out = np.empty_like(t)
        for t0, t1, x0, v0, s in pieces:
            mask = (t >= t0) & (t <= t1)
            out[mask] = position(t[mask], t0, x0, v0, s) if s != 0 else x0
        return out
    return x, events


def test_a_mass_on_dry_friction_follows_its_analytic_stick_slip_solution():
    # m = 2 kg, f0 = 10 N at 20 rad/s, fc = 6 N: slips each half period, sticks in between
    m, f0, w, fc, t_end = 2.0, 10.0, 20.0, 6.0, 1.0
    settings = IntegratorSettings(rtol=1e-9, atol=1e-12, record_interval=1e-3, max_step=1e-3,
                                  max_rhs=10**6)
    result = point_mass_run(m, CoulombFilm(fc), f0, w, t_end, settings)
    exact, events = coulomb_solution(m, f0, w, fc, t_end)
    reference = exact(result.time)
    scale = np.max(np.abs(reference))
    # the motion reaches 6.6 mm; the integrator's tolerance (rtol 1e-9), the stick speed
    # (1e-6 m/s: it stops ~ m v / fc = 3e-7 s early, 1e-13 m short) and the release speed
    # (1e-9 m/s over ~0.1 s of slip: 1e-10 m per release) bound the error; measured 2e-8 m
    # (3e-6 relative). With a release speed of 1e-6 m/s it was 1.4e-7 m and this failed
    assert np.max(np.abs(result.state[0] - reference)) < 1e-5 * scale
    # the motion stays on the y axis (the slip direction is found to ~1e-13 rad)
    assert np.max(np.abs(result.state[1])) < 1e-12 * scale
    found = [(t, kind) for t, _, kind in result.events]
    events = [e for e in events if e[0] <= t_end]
    assert len(found) == len(events) == 12
    for (t, kind), (t_ref, kind_ref) in zip(found, events):
        # sticks come 3e-7 s early (the stick speed over the deceleration, see above)
        assert kind == kind_ref and t == pytest.approx(t_ref, abs=1e-6)
    # recorded stick flags: stuck exactly between the analytic stick and slip times
    stuck_ref = np.zeros(result.time.size, dtype=bool)
    for (t0, kind), nxt in zip(events, events[1:] + [(np.inf, None)]):
        if kind == "stick":
            stuck_ref |= (result.time > t0 + 1e-6) & (result.time < nxt[0] - 1e-6)
    near = np.min(np.abs(result.time[:, None] - np.array([e[0] for e in events])[None]), axis=1)
    assert np.array_equal(result.stuck[0][near > 1e-6], stuck_ref[near > 1e-6])


def test_a_mass_that_the_friction_always_holds_never_moves():
    # f0 below fc: stuck from rest, hold force = -push exactly, no event
    settings = IntegratorSettings(record_interval=1e-2, max_rhs=10**5)
    result = point_mass_run(1.0, CoulombFilm(5.0), 4.0, 10.0, 1.0, settings)
    assert np.all(result.state == 0.0) and result.stuck.all()
    assert [kind for _, _, kind in result.events] == ["stick"]
    np.testing.assert_allclose(result.hold_force[0, 0], -4.0 * np.cos(10.0 * result.time),
                               atol=1e-12)


# --------------------------------------------------------------------------- Bingham film, 1 DOF


def bilinear_point_mass(damper, kappa, m, f0, w, t_end, times):
    """The same mass on the bilinear film (kappa), by solve_ivp with tight tolerances."""
    import dataclasses
    film = dataclasses.replace(damper, rheology=BilinearBingham(kappa))

    def rhs(t, x):
        fy, _ = film.force(x[0], 0.0, x[1], 0.0, 1.0)
        return [x[1], (f0 * math.cos(w * t) + fy) / m]
    solution = solve_ivp(rhs, (0.0, t_end), [0.0, 0.0], method="Radau", rtol=1e-9,
                         atol=[1e-13, 1e-10], t_eval=times, max_step=2e-3)
    return solution.y[0]


def test_a_stopped_run_keeps_its_samples_when_the_films_refuse_one():
    # the hold forces of the samples are found at the end (StickSlipIntegration.result); a
    # sample the films refuse (a stopped run's last, past contact) gets NaN there, the others
    # their values: the partial result is never lost
    from dynamics.errors import FilmContactError
    settings = IntegratorSettings(record_interval=1e-2, max_rhs=10**5)
    system = PointMass(1.0, CoulombFilm(5.0), 4.0, 10.0)
    run = StickSlipIntegration(None, settings, 0.2, np.zeros(4), mechanics=system)
    run.advance_to(0.2)
    refused = run.result().time[3]
    acceleration = system.acceleration

    def refusing(t, x, slipping):
        if np.any(np.asarray(t) == refused):
            raise FilmContactError("film closed")
        return acceleration(t, x, slipping)
    system.acceleration = refusing
    result = run.result()
    hold = result.hold_force[0, 0]
    assert np.isnan(hold[3]) and result.stuck[0, 3]
    keep = np.arange(hold.size) != 3
    np.testing.assert_allclose(hold[keep], -4.0 * np.cos(10.0 * result.time[keep]), atol=1e-12)


@pytest.mark.slow
def test_a_mass_on_a_bingham_film_is_the_limit_of_the_bilinear_film():
    # the journal of the example damper (1 A: a 9.2 N plug limit centred) as a 1 kg mass under
    # 14 N at 60 rad/s: it slips and sticks every half period. The bilinear film converges to
    # it at first order in 1 / kappa (docs/theory.md §4.5): the distance falls ~10x per decade
    m, f0, w, t_end = 1.0, 14.0, 60.0, 0.4
    damper = example.damper_example(model="bingham")
    settings = IntegratorSettings(rtol=1e-8, atol=1e-12, record_interval=1e-3, max_rhs=10**6)
    result = point_mass_run(m, damper, f0, w, t_end, settings)
    assert {kind for _, _, kind in result.events} == {"stick", "slip"}
    scale = np.max(np.abs(result.state[0]))
    errors = [np.max(np.abs(bilinear_point_mass(damper, kappa, m, f0, w, t_end, result.time)
                            - result.state[0])) / scale for kappa in (1e2, 1e3, 1e4)]
    assert errors[2] < 2e-3
    assert errors[1] / errors[2] > 5 and errors[0] / errors[1] > 5


# --------------------------------------------------------------------------- the friction set


def test_the_gauge_of_the_friction_set_is_that_of_a_dense_sampling():
    damper = example.damper_example(model="bingham")
    for y, z in ((0.0, 0.0), (6e-4, -3e-4), (-9.3e-4, 1e-4)):
        coarse = FrictionSet.of_film(damper, y, z, 1.5)
        dense = FrictionSet.of_film(damper, y, z, 1.5, directions=8192)
        for angle in np.linspace(0.0, 2 * np.pi, 37):
            force = 20.0 * np.array([np.cos(angle), np.sin(angle)])
            g, a = coarse.gauge(force)
            g_dense = np.max(-(force[0] * np.cos(dense.angles) + force[1]
                               * np.sin(dense.angles)) / dense.resistance)
            # measured worst 2.9e-5 at 0.93 c with 256 directions (friction_set.DIRECTIONS);
            # the dense maximum itself is within (2 pi / 8192)^2 / 2 = 3e-7
            assert g == pytest.approx(g_dense, rel=5e-5)
            if g > 0:     # the slip direction pushes: -F . e > 0
                assert -(force[0] * np.cos(a) + force[1] * np.sin(a)) > 0


def test_the_plug_limit_is_the_damper_force_as_the_velocity_vanishes():
    damper = example.damper_example(model="bingham")
    angles = np.linspace(0.0, 2 * np.pi, 13)
    fy, fz = damper.plug_limit_forces(4e-4, 2e-4, angles, 2.0)
    scale = np.max(np.hypot(fy, fz))
    distance = []
    for speed in (1e-6, 1e-8, 1e-10):
        gy, gz = damper.force(4e-4, 2e-4, speed * np.cos(angles), speed * np.sin(angles), 2.0)
        distance.append(np.max(np.hypot(gy - fy, gz - fz)) / scale)
    # near the plug the slit flow grows like (|p'| - 2 tau_y / h)^2, so the force approaches
    # its plug limit like sqrt(|v|): tenfold closer per hundredfold slower (measured 5e-3 at
    # 1e-6 m/s); the limit is that of the damper's own force
    assert distance[0] / distance[1] == pytest.approx(10.0, rel=0.2)
    assert distance[1] / distance[2] == pytest.approx(10.0, rel=0.2)
    assert distance[2] < 1e-4
    # the film resists every motion: D(e) = -F_0(e) . e > 0
    assert np.all(-(fy * np.cos(angles) + fz * np.sin(angles)) > 0)


def test_the_compiled_friction_set_is_the_converged_plug_limit():
    # FrictionSet.of_kernel (kernel.plug_limits: the plug loads of both film sides integrated
    # once per cell, each direction a sum of cells) against the damper's own plug-limit force
    # per direction with four times its quadrature nodes (a converged reference computed
    # another way) and against itself on a grid 8 times finer, for the paper's law and for a
    # tabulated law with MRF-132DG's tabulated yield stress (whose kinks neither resolves)
    import dataclasses

    from dynamics.film.yield_stress import mrf_132dg
    from test_kernel import saturating_table
    paper = example.damper_example(model="bingham")
    table = dataclasses.replace(paper, law=saturating_table(np.array([0.01, 0.03, 0.1, 0.25])),
                                yield_stress=mrf_132dg())
    for damper, current, bound in ((paper, 2.0, 1e-8), (table, 0.04, 1e-7)):
        _, parameters, _ = damper.compiled_support()
        dense = dataclasses.replace(damper, nodes=4 * damper.nodes)
        for y, z in ((0.0, 0.0), (6e-4, -3e-4), (-8.5e-4, 1e-4)):
            compiled = FrictionSet.of_kernel(parameters, y, z, current)
            finer = FrictionSet.of_kernel(parameters, y, z, current, directions=8 * 256)
            reference = FrictionSet.of_film(dense, y, z, current)
            d = compiled.resistance
            # measured: paper law 2.4e-10, tabulated 4.8e-9 (the per-direction force at the
            # default nodes is 15 times further off, 7e-8, at e = 0.85 c); the finer grid 2.4e-10
            assert np.max(np.abs(d / reference.resistance - 1)) < bound
            assert np.max(np.abs(d / finer.resistance[::8] - 1)) < 1e-8
    # a state the kernel refuses (h <= 0) is the caller's to report
    assert FrictionSet.of_kernel(paper.compiled_support()[1], 1e-3, 0.0, 1.0) is None


def test_a_compiled_mode_is_the_numpy_equations_with_the_constraint():
    # RotorOnFilms.mode: one kernel call, then the projection; against the numpy path of the
    # same equations (dynamics.rotor.rigid) and mechanics.constrained_acceleration
    from dynamics.rotor.stick.mechanics import CompiledMode, constrained_acceleration
    from dynamics.rotor.stick import RotorOnFilms
    system = RotorOnFilms(example_runup())
    rng = np.random.default_rng(3)
    x = np.concatenate([rng.uniform(-2e-4, 2e-4, 4) * [1, 1, 1e-3, 1e-3],
                        rng.uniform(-1e-2, 1e-2, 4) * [1, 1, 1e-3, 1e-3]])
    t = 0.7
    for stuck in (frozenset(), frozenset({0}), frozenset({1}), frozenset({0, 1})):
        mode = system.mode(stuck)
        assert isinstance(mode, CompiledMode)
        numpy_free = system.acceleration(np.array([t]), x[:, None], mode.slipping)[:, 0]
        expected = np.concatenate([x[4:], constrained_acceleration(system, stuck, numpy_free)])
        scale = np.max(np.abs(numpy_free))
        # the kernel and numpy may sum the same terms in another order (measured: equal here)
        np.testing.assert_allclose(mode.rhs(t, x), expected, rtol=0, atol=1e-12 * scale)
        both = mode.rhs(t, np.column_stack([x, 2 * x]))
        np.testing.assert_array_equal(both[:, 0], mode.rhs(t, x))
        if stuck:
            lam = mode.hold_forces(t, x)
            # held: the journals' accelerations vanish (T_i q'' = 0) under free + M^-1 A^T lam
            held = mode.rhs(t, x)[4:]
            for i in stuck:
                assert np.max(np.abs(system.maps[i] @ held)) < 1e-12 * scale
            assert lam.shape == (len(stuck), 2)


# --------------------------------------------------------------------------- the rotor


def example_runup(model="bingham", kappa=None, case="low", time_scale=1.0):
    damper = example.damper_example(model=model, kappa=kappa)
    return RunUp(example.rotor_example(), (damper, damper), example.speed_example(time_scale),
                 example.current_cases()[case], 1e-5)


def test_the_stage_picks_the_integration_by_the_film():
    settings = IntegratorSettings()
    assert isinstance(integration(example_runup(), settings, 0.1), StickSlipIntegration)
    assert isinstance(integration(example_runup("bilinear"), settings, 0.1), Integration)


def test_a_run_up_conserves_energy_through_stick_and_slip():
    # quick profile (0.9 s), 1 A: both supports stuck at first, then released one by one.
    # Input work of the imbalance (and of the epsilon G q term) = kinetic + spring energy +
    # work dissipated by the films (hold forces do no work: their journals are at rest)
    system = example_runup(time_scale=0.25)
    settings = IntegratorSettings(rtol=1e-8, atol=1e-11, record_interval=2e-5, max_rhs=10**6)
    run = StickSlipIntegration(system, settings, 0.9)
    run.advance_to(0.9)
    result = run.result()
    assert {kind for _, _, kind in result.events} == {"stick", "slip"}
    columns = result.outputs(system)
    t, x = result.time, result.state
    speed = system.speed
    omega, epsilon = speed.omega_at(t), speed.epsilon_at(t)
    rotor = system.rotor
    me = rotor.mass * rotor.eccentricity
    angle = speed.angle_at(t)
    imbalance = np.stack([me * (epsilon * np.sin(angle) + omega**2 * np.cos(angle)),
                          me * (-epsilon * np.cos(angle) + omega**2 * np.sin(angle))])
    gyro = gyroscopic_matrix(rotor)[2:, 2:] @ x[2:4] * epsilon
    power_in = (imbalance * x[4:6]).sum(axis=0) - (gyro * x[6:8]).sum(axis=0)
    lever = np.asarray(rotor.support_positions)
    dissipated = np.zeros_like(t)
    for i, xi in enumerate(lever):
        b = f"B{i + 1}"
        vy, vz = x[4] + xi * x[7], x[5] - xi * x[6]
        dissipated -= columns[f"damper_force_y_{b}_N"] * vy + columns[f"damper_force_z_{b}_N"] * vz
    work_in = np.trapezoid(power_in, t)
    work_lost = np.trapezoid(dissipated, t)
    energy = kinetic_energy(rotor, x[:, -1]) + spring_energy(rotor, x[:, -1])
    assert work_lost > 0.9 * work_in > 0
    # measured: 10.20 J in, 10.08 J dissipated, 0.121 J left, balance 4.9e-8 of the input.
    # Bounds: the trapezoid rule over 2e-5 s samples (whirl below 200 rad/s here) errs by
    # ~(w dt)^2 / 12 of the oscillating part, which cancels over whole periods, the power jumps
    # at each switch cost ~ one sample; the integrator's rtol is 1e-8
    assert abs(work_in - work_lost - energy) < 1e-6 * work_in


def test_stuck_columns_record_which_support_sticks_and_when():
    system = example_runup(time_scale=0.25)
    run = StickSlipIntegration(system, IntegratorSettings(max_rhs=10**6), 0.5)
    run.advance_to(0.5)
    result = run.result()
    columns = result.outputs(system)
    for i in range(2):
        stuck = columns[f"stuck_B{i + 1}"]
        assert set(np.unique(stuck)) == {0.0, 1.0}
        release = [t for t, j, kind in result.events if j == i and kind == "slip"][0]
        assert np.all(stuck[columns["time_s"] < release] == 1.0)
        assert stuck[np.searchsorted(columns["time_s"], release) + 1] == 0.0
        # a stuck journal does not move, its film holds the load
        still = stuck == 1.0
        first = min(t for t, _, kind in result.events if kind == "slip")
        # both stuck: the rotor is at rest exactly (a round-off drift would make the phase lag
        # of dynamics.rotor.response.phase_lag noise, and the resonance undetectable)
        assert np.all(result.state[:, result.time < first] == 0.0)
        assert np.ptp(columns[f"journal_y_B{i + 1}_m"][still]) < 1e-12
        assert np.all(np.isfinite(columns[f"damper_force_y_B{i + 1}_N"]))


@pytest.mark.slow
@pytest.mark.parametrize("case", ["low", "high", "controlled"])
def test_the_bilinear_run_up_converges_to_the_exact_bingham_run_up(case):
    # the paper rig: peaks of the bilinear film within 1 % of the exact run-up at kappa = 1e3
    # (the default; measured 0.01-0.03 %), and the distance does not grow at kappa = 1e4
    exact = _peaks(example_runup(case=case))
    for kappa, rel in ((1e3, 1e-2), (1e4, 1e-2)):
        bilinear = _peaks(example_runup("bilinear", kappa, case))
        for key in ("peak_amplitude_m", "peak_transmitted_force_N"):
            assert bilinear[key] == pytest.approx(exact[key], rel=rel)


def _peaks(system):
    run = integration(system, IntegratorSettings(max_rhs=10**6), 3.6)
    run.advance_to(3.6)
    return peak(run.result().outputs(system))


def test_settings_refuse_nonsense():
    from dynamics.errors import DynamicsError
    with pytest.raises(DynamicsError):
        StickSlipSettings(stick_velocity=0.0)
    with pytest.raises(DynamicsError):
        StickSlipSettings(directions=4)
    assert Bingham().sticks and not getattr(BilinearBingham(), "sticks", False)


@pytest.mark.slow
def test_mrcal_simulate_completes_with_the_bingham_film_and_reports_the_findings(tmp_path):
    import json

    from mrcal.cli import main
    from mrcal.report.findings import FINDINGS
    assert main(["simulate", "-q", "--out", str(tmp_path), "--set",
                 "damper.model=bingham"]) == 0
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert all(case["complete"] for case in summary["cases"].values())
    # the paper rig: the findings computed and reported (no margin asked); the Campbell one
    # fails by the peak there, as with the bilinear film (tests/test_example.py)
    assert set(summary["findings_verdicts"]) >= set(FINDINGS)
    assert summary["findings_verdicts"]["amplitude"] == "holds"

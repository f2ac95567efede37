"""Speed of the short MR damper force (issues 4, 15). Run by hand: python benchmarks/bench_damper.py

Prints, in one run: the first call's cost in a fresh process (loading the cached compiled kernel,
and compiling it from scratch into an empty cache); one force call at default accuracy, the
10 000-state throughput and their ratios against the numpy implementation of before the compiled
kernel (kept below, in this file only, as the baseline) with the largest difference between the
two (for the bilinear film the quadrature errors of two rules: the default's onset-mapped rule
against the baseline's graded ladders, ~1e-5); the kernel's onset-mapped rule against the
graded ladders it replaced; then, as before: the brute-force reference (phi x Z grid,
cubic solved at every node, trapezoidal rule in Z) at a grid that reaches the same 1e-4 accuracy
target, with its measured error; their ratio; the throughput of the array form for 10 000 states;
and for the bilinear model of the run-ups: one call, one call with the 2 states of both supports
(one rotor right-hand side), 10 000 states. Near contact (e/c = 0.95, 0.99, 0.999, where the
default rule grades panels into the thinnest film): the worst relative error of the default rule
against 400 nodes on 16 whirling states and the time per call of one such state.
"""

import argparse
import dataclasses
import os
import subprocess
import sys
import tempfile
import time
from fractions import Fraction
from math import comb

import numpy as np

from dynamics.film.yield_stress import QuadraticYieldStress
from dynamics import InductionLaw, ShortMRDamper
from dynamics import damper_example as dynamics_example
from dynamics.film import brute_force, kernel
from dynamics.film.kernel import GRADED_PANELS, NEAR_CONTACT, NEAR_SAMPLES, THIN_PANELS
from dynamics.film.rheology import BilinearBingham, Bingham

STATE = (1.0e-3, 0.5e-3, 0.02, -0.05, 1.0)     # eccentric whirl, tau_y > 0, cavitation


def example_damper(**changes):
    """The test-rig damper of the tests: R 35 mm, L 30 mm, c 2.5 mm, 0.3 Pa s, k_tau 2e4 Pa/T^2."""
    parameters = dict(radius=0.035, length=0.03, clearance=2.5e-3, viscosity=0.3,
                      yield_stress=QuadraticYieldStress(2e4),
                      law=InductionLaw.paper(), p_ambient=1e5, p_cavitation=0.0,
                      rheology=Bingham())
    parameters.update(changes)
    return ShortMRDamper(**parameters)


def best_time(call, number, repeat=7):
    """Best of ``repeat`` means over ``number`` calls, s of process CPU time (the least disturbed
    by other load on the machine)."""
    times = []
    for _ in range(repeat):
        start = time.process_time()
        for _ in range(number):
            call()
        times.append((time.process_time() - start) / number)
    return min(times)


def random_states(n, seed=0):
    rng = np.random.default_rng(seed)
    e, angle = rng.uniform(0, 0.8 * 2.5e-3, n), rng.uniform(0, 2 * np.pi, n)
    speed, heading = 10 ** rng.uniform(-2.5, -0.5, n), rng.uniform(0, 2 * np.pi, n)
    return (e * np.cos(angle), e * np.sin(angle), speed * np.cos(heading),
            speed * np.sin(heading), rng.uniform(0.2, 2.0, n))


def first_call(cache_dir=None):
    """Wall time (s) of importing dynamics and of the first force call in a fresh process."""
    code = ("import time; t = time.perf_counter(); from dynamics import damper_example; "
            "d = damper_example(); i = time.perf_counter(); d.force(1e-4, 5e-5, 0.02, -0.05, 1.0); "
            "print(i - t, time.perf_counter() - i)")
    env = dict(os.environ)
    if cache_dir:
        env["NUMBA_CACHE_DIR"] = cache_dir
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    out = subprocess.run([sys.executable, "-c", code], env=env, cwd=root, capture_output=True,
                         text=True, check=True).stdout.split()
    return float(out[0]), float(out[1])


def against_baseline(states):
    """Per-call time, 10 000-state throughput and largest difference, kernel vs numpy."""
    for rheology in (Bingham(), BilinearBingham(1e3)):
        d = example_damper(rheology=rheology)
        old = NumpyDamper(d)
        label = rheology.name + (f" kappa={rheology.kappa:g}" if rheology.nu else "")
        t_new = best_time(lambda: d.force(*STATE), 5000)
        t_old = best_time(lambda: old.force(*STATE), 500)
        print(f"one call, {label:17s}: {t_new * 1e6:7.1f} us (numpy baseline "
              f"{t_old * 1e6:7.1f} us, {t_old / t_new:5.1f} x faster)")
        pair = tuple(np.array([x, 0.8 * x]) for x in STATE)    # both supports of a rotor
        t_new = best_time(lambda: d.force(*pair), 5000)
        t_old = best_time(lambda: old.force(*pair), 500)
        print(f"2 states,  {label:17s}: {t_new * 1e6:7.1f} us (numpy baseline "
              f"{t_old * 1e6:7.1f} us, {t_old / t_new:5.1f} x faster)")
        t_new = best_time(lambda: d.force(*states), 1, repeat=3)
        t_old = best_time(lambda: old.force(*states), 1, repeat=3)
        got, ref = np.array(d.force(*states)), np.array(old.force(*states))
        diff = np.max(np.hypot(*(got - ref)) / np.hypot(*ref))
        print(f"10 000 states, {label:13s}: {t_new:7.3f} s, {1e4 / t_new:9,.0f} states/s (numpy "
              f"baseline {t_old:6.3f} s, {t_old / t_new:5.1f} x faster); largest relative "
              f"difference {diff:.1e}")


def onset_against_ladder():
    """One bilinear (kappa 1e3) kernel call at STATE by the onset-mapped rule of the default
    against the graded ladders it replaced (the same kernel with the rule switched off), in one
    run."""
    d = example_damper(rheology=BilinearBingham(1e3))
    p, rule = d._kernel_arguments()
    ladder = p.copy()
    ladder[kernel.MR_ONSET_RULE] = 0.0
    ladder_rule = (rule[0], rule[1], d._samples(d.nodes, True), rule[3])
    t_onset = best_time(lambda: kernel.mr_force(p, *rule, *STATE), 5000)
    t_ladder = best_time(lambda: kernel.mr_force(ladder, *ladder_rule, *STATE), 5000)
    print(f"kernel, bilinear kappa=1000: {t_onset * 1e6:6.1f} us onset-mapped rule, "
          f"{t_ladder * 1e6:6.1f} us graded ladders ({t_ladder / t_onset:4.2f} x)")


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n-phi", type=int, default=24000, help="brute-force grid around (-)")
    parser.add_argument("--n-z", type=int, default=201, help="brute-force grid along L/2 (-)")
    args = parser.parse_args(argv)

    first_call()                              # makes sure the cache holds the kernel
    load = first_call()
    with tempfile.TemporaryDirectory() as empty:
        compile_ = first_call(empty)
    print(f"first call in a fresh process: {load[1]:.2f} s loading the cached kernel, "
          f"{compile_[1]:.2f} s compiling it into an empty cache (import {load[0]:.2f} s)")
    against_baseline(random_states(10_000))
    onset_against_ladder()

    d = example_damper()
    converged = np.array(example_damper(nodes=96).force(*STATE))
    error = np.linalg.norm(np.array(d.force(*STATE)) - converged) / np.linalg.norm(converged)
    t_force = best_time(lambda: d.force(*STATE), 2000)
    print(f"force, default accuracy (nodes={d.nodes}): {t_force * 1e6:8.1f} us per call, "
          f"relative error {error:.1e} vs nodes=96")

    grid = lambda: brute_force.force(d, *STATE, n_phi=args.n_phi, n_z=args.n_z)
    error_bf = np.linalg.norm(np.array(grid()) - converged) / np.linalg.norm(converged)
    t_brute = best_time(grid, 1, repeat=2)
    print(f"brute force, {args.n_phi} x {args.n_z} grid:    {t_brute * 1e6:8.0f} us per call, "
          f"relative error {error_bf:.1e}")
    print(f"ratio brute force / force:          {t_brute / t_force:8.0f} x")

    states = random_states(10_000)
    t_array = best_time(lambda: d.force(*states), 1, repeat=3)
    print(f"array form, 10 000 states:          {t_array:8.3f} s, {1e4 / t_array:,.0f} states/s "
          f"({t_array / 1e4 * 1e6:.1f} us per state)")
    for model, kappa in (("bilinear", 1e3),):
        soft = example_damper(rheology=BilinearBingham(kappa))
        t_soft = best_time(lambda: soft.force(*STATE), 2000)
        print(f"force, {model} kappa={kappa:g}:        {t_soft * 1e6:8.1f} us per call")
        supports = tuple(np.array([x, 0.8 * x]) for x in STATE)   # one call per rotor rhs
        t_pair = best_time(lambda: soft.force(*supports), 2000)
        print(f"force, {model}, 2 states (supports): {t_pair * 1e6:7.1f} us per call")
        t_soft_array = best_time(lambda: soft.force(*states), 1, repeat=3)
        print(f"array form, {model}, 10 000 states: {t_soft_array:8.3f} s "
              f"({t_soft_array / 1e4 * 1e6:.1f} us per state)")
    near_contact()
    accuracy()


def accuracy(n=400):
    """Worst relative error of the default rule against 400 nodes on random states (the figures
    of the docstring of dynamics/film/damper.py): eccentricity bands, speeds 1 mm/s ... 1 m/s in
    any direction, currents 0 ... 2 A, both example dampers (tau_y up to 0.6 kPa and 80 kPa)."""
    rng = np.random.default_rng(7)
    for lo, hi in ((0.0, 0.9), (0.9, 0.999)):
        for rheology in (Bingham(), BilinearBingham(1e2), BilinearBingham(1e3),
                         BilinearBingham(1e4)):
            worst = 0.0
            for base in (example_damper(), dynamics_example()):
                d = dataclasses.replace(base, rheology=rheology)
                e, angle = rng.uniform(lo, hi, n) * d.clearance, rng.uniform(0, 2 * np.pi, n)
                speed, heading = 10 ** rng.uniform(-3, 0, n), rng.uniform(0, 2 * np.pi, n)
                states = (e * np.cos(angle), e * np.sin(angle), speed * np.cos(heading),
                          speed * np.sin(heading), rng.uniform(0.0, 2.0, n))
                got = np.array(d.force(*states))
                ref = np.array(dataclasses.replace(d, nodes=400).force(*states))
                worst = max(worst, np.max(np.hypot(*(got - ref)) / np.hypot(*ref)))
            label = rheology.name + (f" kappa={rheology.kappa:g}" if rheology.nu else "")
            print(f"accuracy, e/c in [{lo}, {hi}], {label:20s}: worst {worst:.1e} vs nodes=400 "
                  f"({2 * n} states)")


def near_contact(n=16):
    """Accuracy and time per call of the default rule at e/c = 0.95, 0.99, 0.999."""
    rng = np.random.default_rng(1)
    angle, heading = rng.uniform(0, 2 * np.pi, n), rng.uniform(0, 2 * np.pi, n)
    speed, current = 10 ** rng.uniform(-3, -0.5, n), rng.uniform(0.5, 2.0, n)
    for rheology in (Bingham(), BilinearBingham(1e3)):
        d = example_damper(rheology=rheology)
        for ratio in (0.95, 0.99, 0.999):
            e = ratio * d.clearance
            states = (e * np.cos(angle), e * np.sin(angle), speed * np.cos(heading),
                      speed * np.sin(heading), current)
            got = np.array(d.force(*states))
            ref = np.array(example_damper(rheology=rheology, nodes=400).force(*states))
            error = np.max(np.hypot(*(got - ref)) / np.hypot(*ref))
            one = tuple(x[0] for x in states)
            t_one = best_time(lambda: d.force(*one), 500)
            print(f"near contact, {rheology.name:8s} e/c = {ratio:5}: worst error {error:.1e} "
                  f"vs nodes=400, {t_one * 1e6:6.1f} us per call")


# ============================================================================================
# The numpy baseline: the package's implementation before the compiled kernel (issue 15), kept
# here verbatim (closed forms, quadrature, the damper's sums) so that the ratio is measured in the
# same run. It is NOT used by the package.
# ============================================================================================

TINY = 1e-300          # keeps 0/0 away where a term vanishes identically (a = 0 or k = 0)
SERIES_SIGMA = 0.05    # below this plug distance sigma = 1 - rho, Psi is summed as a series:
SERIES_TERMS = 8       # remainder ~1e-13 there; the direct form loses ~5 eps/sigma^4 ~ 2e-10 above


def _plug_series(terms):
    """Taylor coefficients, in sigma = 1 - rho, of Psi_B = 4 Phi_0 / (sigma^4 (3 - sigma)^2).

    Phi_0(rho) = (2 rho^6 - 18 rho^4 + 21 rho^3 - 9 rho + 4) / 12 + rho^3 ln(rho) / 2 vanishes like
    sigma^4 at the plug, so the direct form cancels catastrophically there; the coefficients are
    computed exactly in rational arithmetic.
    """
    order = terms + 4
    c = [Fraction(0)] * (order + 1)
    for power, coef in {6: 2, 4: -18, 3: 21, 1: -9, 0: 4}.items():
        for j in range(power + 1):
            c[j] += Fraction(coef * comb(power, j) * (-1) ** j, 12)
    for i, cube in enumerate((1, -3, 3, -1)):           # rho^3 ln rho / 2, ln rho = -sum sigma^n/n
        for n in range(1, order + 1 - i):
            c[i + n] -= Fraction(cube, 2 * n)
    assert not any(c[:4]), "Phi_0 must vanish to fourth order at the plug"
    phi4 = c[4:]
    psi = [sum(phi4[j] * Fraction(4 * (m - j + 1), 9 * 3 ** (m - j)) for j in range(m + 1))
           for m in range(terms)]
    return np.array([float(x) for x in psi[::-1]])


PLUG_SERIES = _plug_series(SERIES_TERMS)


def _psi_bingham(sigma):
    """Psi_B = I / (G Z^2) of the Bingham film at sigma = 1 - rho: 1/3 (Newtonian) ... 1/2 (plug).
    """
    near = np.minimum(sigma, SERIES_SIGMA)
    series = PLUG_SERIES[0] * near
    for coefficient in PLUG_SERIES[1:-1]:       # in place: one temporary for the whole Horner sum
        series += coefficient
        series *= near
    series += PLUG_SERIES[-1]
    s = np.maximum(sigma, SERIES_SIGMA)
    r = 1.0 - s
    r2 = r * r
    # 12 Phi_0 = r (r^2 (2 r^3 - 18 r + 21) - 9) + 4 + 6 r^3 ln r ; r >= 0 (r = 0: r^3 ln r -> 0)
    phi12 = r * (r2 * (r * (2 * r2 - 18) + 21 + 6 * np.log(np.maximum(r, TINY))) - 9) + 4
    plug = s * s * (3 - s)
    return np.where(sigma < SERIES_SIGMA, series, phi12 / (3 * plug * plug))


def _psi(rho, sigma, nu):
    """Psi(rho) = I / (G Z^2) on the yielded branch; nu = 1/kappa (0: Bingham)."""
    psi_b = _psi_bingham(sigma)
    if nu == 0:
        return psi_b
    f_b = sigma * sigma * (3 - sigma) / 2
    r_log = np.maximum(rho, TINY)
    cube, square = rho ** 3, rho * rho
    phi1 = -rho * ((4 * cube - 36 * rho) * rho * rho + 6 * rho * rho * np.log(r_log)
                   + 41 * rho * rho - 9) / 12
    phi2 = cube * (rho - 2) * (square + 2 * rho - 5) / 6
    f = f_b + nu * rho * (3 - square) / 2
    return (psi_b * f_b * f_b + nu * phi1 + nu * nu * phi2) / (f * f)


def _drop_ratio(rho, sigma, nu):
    """centre_drop / (G Z) on the yielded branch: 1/2 (Newtonian) ... 1 (Bingham plug)."""
    if nu == 0:
        return (3 - 2 * sigma) / (3 - sigma)
    s2, nu_rho = sigma * sigma, nu * rho
    return ((s2 * (3 - 2 * sigma) + nu_rho * rho * (3 - 2 * rho))
            / (s2 * (3 - sigma) + nu_rho * (3 - rho * rho)))


def _trig_angle(w, root_w, v, shift):
    """arcsin(w^1.5 / sqrt(1 - shift)) as atan2; 1 - w = v is exact, 1 - w^3 = v (1 + w + w^2)."""
    cosine2 = v * (1 + w * (1 + w))
    if shift:
        cosine2 = np.maximum(cosine2 - shift, 0.0)
    return np.arctan2(w * root_w, np.sqrt(cosine2))


def yielded_gradient(a, kz, nu):
    """Largest root G of k Z = G - 1.5 lam a + lam a^3 / (2 G^2), and rho = a / G.

    Trigonometric solution of lam rho^3 - (3 lam + 2 k Z / a) rho + 2 = 0 (the root in (0, 1]),
    written with atan2 of quantities that are exact in both limits (a -> 0 Newtonian, k Z -> 0
    plug), so rho is accurate to rounding in absolute terms everywhere; G is recovered without
    dividing by rho, and every later formula needs rho only in absolute terms.

    Parameters
    ----------
    a : ndarray
        Plug gradient 2 tau_y / h, Pa/m (>= 0).
    kz : ndarray
        Newtonian gradient k Z = 12 eta |hdot| Z / h^3, Pa/m (>= 0).
    nu : float
        1 / kappa (0 for the Bingham fluid).

    Returns
    -------
    G : ndarray
        |p'|, Pa/m.
    rho : ndarray
        a / G in [0, 1].
    """
    lam = 1.0 - nu
    plug, newtonian = 3 * lam * a, 2 * kz
    den = plug + newtonian + TINY
    w = plug / den
    root_w = np.sqrt(np.maximum(w, TINY))
    mu = _trig_angle(w, root_w, newtonian / den, nu * (2 - nu))
    rho = np.minimum(2 * np.sin(mu / 3) / root_w, 1.0)
    return kz + lam * a * (1.5 - 0.5 * rho * rho), rho


def gradient(a, kz, nu):
    """|p'| (Pa/m), rho and the yielded mask (True for Bingham) at k Z = kz; see
    ``yielded_gradient``."""
    g, rho = yielded_gradient(a, kz, nu)
    if nu == 0:
        return g, rho, True
    yielded = kz > nu * a
    return np.where(yielded, g, kz / nu), rho, yielded


def centre_drop(a, k, z, nu):
    """Pressure drop int_0^Z G dZ (Pa) from the middle plane to Z, with G, rho, yielded mask."""
    g, rho, yielded = gradient(a, k * z, nu)
    ratio = _drop_ratio(rho, 1.0 - rho, nu)
    if nu > 0:
        ratio = np.where(yielded, ratio, 0.5)
    return g * z * ratio, g, rho, yielded


def cavitation_gradient(a, k, drop, nu):
    """Gradient G_c (Pa/m) at the edge of the cavitated zone whose centre drop is ``drop`` (Pa).

    With x = G_c / a the drop condition is the cubic x^3 - (3 lam + 2 k drop / a^2) x + 2 lam = 0;
    its largest root, in the same trigonometric form as ``yielded_gradient``.
    """
    lam = 1.0 - nu
    plug, newtonian = 3 * lam * a * a, 2 * k * drop
    den = plug + newtonian + TINY
    w = plug / den
    mu = _trig_angle(w, np.sqrt(w), newtonian / den, nu)
    return 2 * np.sqrt(den / 3) * np.cos(np.pi / 6 + mu / 3)


def film_load(a, k, sign, half_length, drop_to_cavitation, nu):
    """int_{-L/2}^{L/2} (p_d - p_A) dZ per unit circumferential length, Pa m.

    The first moment I(Z) = int_0^Z Z G dZ = G Z^2 Psi(rho) gives the load
    2 (I(Z_c) - sgn(hdot) I(L/2)), with Z_c = 0 without cavitation. Z_c follows from the drop
    condition without dividing by k, so it stays exact as hdot -> 0.

    Parameters
    ----------
    a, k : ndarray
        Plug gradient 2 tau_y / h (Pa/m) and 12 eta |hdot| / h^3 (Pa/m^2).
    sign : ndarray
        sign(hdot): the film opens (+1, suction) or closes (-1); 0 gives no load.
    half_length : float
        L / 2, m.
    drop_to_cavitation : float
        p_A - p_cav, Pa (>= 0).
    nu : float
        1 / kappa (0: Bingham).

    Returns
    -------
    ndarray
        Pa m.
    """
    drop, g, rho, yielded = centre_drop(a, k, half_length, nu)
    cavitated = (sign > 0) & (drop > drop_to_cavitation)
    if not cavitated.any():
        return -2 * sign * _moment(g, rho, yielded, half_length, nu)
    # the cavitation edge only where there is one (a fraction of the nodes)
    a_c, k_c, excess = (_where_true(x, cavitated) for x in (a, k, drop - drop_to_cavitation))
    g_c = cavitation_gradient(a_c, k_c, excess, nu)
    rho_c = np.minimum(a_c / (g_c + TINY), 1.0)
    ratio_c = _drop_ratio(rho_c, 1.0 - rho_c, nu)
    both = np.concatenate([rho.ravel(), rho_c])             # one Psi evaluation for both
    psi_both = _psi(both, 1.0 - both, nu)
    moment = _moment(g, rho, yielded, half_length, nu, psi_both[:rho.size].reshape(rho.shape))
    moment_c = excess * excess * psi_both[rho.size:] / (g_c * ratio_c * ratio_c + TINY)
    if nu > 0:
        core = 2 * k_c * excess <= nu * a_c * a_c    # the cavitation edge lies in the unyielded core
        z_core = np.sqrt(2 * excess * nu / (k_c + TINY))
        moment_c = np.where(core, 2 * excess * z_core / 3, moment_c)
    load = np.asarray(-2 * sign * moment)          # an array also for 0-d input
    load[cavitated] = 2 * (moment_c - _where_true(moment, cavitated))   # sign = +1 there
    return load


def _where_true(x, mask):
    """The entries of ``x`` (broadcast to the shape of ``mask``) where ``mask`` holds."""
    return (x if np.shape(x) == mask.shape else np.broadcast_to(x, mask.shape))[mask]


def _moment(g, rho, yielded, z, nu, psi=None):
    """First moment I(Z) = G Z^2 Psi (yielded) or G Z^2 / 3 (unyielded core), Pa m."""
    if psi is None:
        psi = _psi(rho, 1.0 - rho, nu)
    moment = g * z * z * psi
    return moment if nu == 0 else np.where(yielded, moment, g * z * z / 3)


PANELS = 3   # panels per arc: the suction arc needs up to two cavitation edges inside
SQUEEZE_EDGES = np.pi + np.linspace(0.0, np.pi, PANELS + 1)[1:]
THIRDS = np.concatenate([[0.0, np.pi / 3, 2 * np.pi / 3, np.pi], SQUEEZE_EDGES])  # no edge found
ZEROS = np.array([0.0, np.pi, np.pi, 2 * np.pi])[:, None]    # the zero of hdot of each ladder
SIDES = np.array([1.0, 1.0, -1.0, -1.0])[:, None]           # each ladder runs into its arc


def smoothstep_rule(n):
    """Nodes t in (0, 1) and weights of int_0^1 f dt, Gauss-Legendre through t = x^2 (3 - 2x)."""
    x, w = np.polynomial.legendre.leggauss(n)
    x, w = (x + 1) / 2, w / 2
    return x * x * (3 - 2 * x), 6 * x * (1 - x) * w


def panel_rule(edges, rule):
    """Nodes and weights on panels [edges_j, edges_j+1] per row.

    Parameters
    ----------
    edges : ndarray, shape (M, P + 1)
        Panel ends (rad), ascending per row; equal ends give an empty panel.
    rule : tuple of ndarray
        ``smoothstep_rule(n)``.

    Returns
    -------
    nodes, weights : ndarray, shape (M, P * n)
    """
    t, wt = rule
    width = (edges[:, 1:] - edges[:, :-1])[..., None]
    nodes = edges[:, :-1, None] + width * t
    return nodes.reshape(len(edges), -1), (width * wt).reshape(len(edges), -1)



def crossings(theta, f):
    """First and last sign change of f along theta, by linear interpolation between samples.

    Parameters
    ----------
    theta : ndarray, shape (n,)
        Ascending sample angles, rad.
    f : ndarray, shape (M, n)
        Samples; a change of (f >= 0) counts.

    Returns
    -------
    lo, hi : ndarray, shape (M,)
        First and last crossing angle, rad (inf and -inf where there is none).
    found : ndarray of bool, shape (M,)
    """
    above = f >= 0
    change = above[:, :-1] != above[:, 1:]
    f0 = f[:, :-1]
    root = theta[:-1] + (theta[1:] - theta[:-1]) * f0 / (f0 - f[:, 1:] + ~change)  # where change
    lo = np.minimum.reduce(np.where(change, root, np.inf), axis=1)
    hi = np.maximum.reduce(np.where(change, root, -np.inf), axis=1)
    return lo, hi, lo <= theta[-1]


def circle_edges(theta, excess):
    """Panel ends over the circle: the suction arc [0, pi] cut at its cavitation edges, then the
    squeeze arc [pi, 2 pi] cut in thirds.

    Parameters
    ----------
    theta : ndarray, shape (n,)
        Sample angles along the suction arc (rad), ascending, including both ends 0 and pi.
    excess : ndarray, shape (M, n)
        Centre suction minus (p_A - p_cav) at the samples, Pa: >= 0 cavitates.

    Returns
    -------
    ndarray, shape (M, 2 PANELS + 1)
        The suction arc's interior ends are its first and last sign changes of ``excess``, found by
        linear interpolation between the samples (error O(dtheta^2)); the integrand is C^1 there,
        so an edge error delta costs O(delta^2.5) in the force. With one edge the larger side is
        halved; with none the arc is cut in thirds. More than two sign changes (not seen on
        physical states) lower the order of the rule, not its correctness.
    """
    lo, hi, found = crossings(theta, excess)
    single = lo == hi                      # False without a crossing (inf, -inf)
    left = lo >= np.pi / 2                 # the larger side of a single edge, to be halved
    edges = np.empty((len(excess), 2 * PANELS + 1))
    edges[:] = THIRDS
    edges[found, 1] = np.where(single & left, lo / 2, lo)[found]
    edges[found, 2] = np.where(single & ~left, (lo + np.pi) / 2, hi)[found]
    return edges


def yield_onset_edges(edges, theta, unyielded, graded, span=np.pi / 4):
    """Add geometric panels where a regularised film starts to yield near the zeros of hdot.

    The bilinear load is linear in hdot while the whole film is unyielded, for angles up to an
    onset t1 from each zero of hdot (about 1/kappa), then turns into the Bingham sqrt(|hdot|)
    shape over a few times t1: panels [0, t1], [t1, t1 q], ..., [., span] with
    q = (span / t1)^(1/graded) resolve both scales with the same rule; an onset beyond span
    (small kappa) ends the ladder instead.

    Parameters
    ----------
    edges : ndarray, shape (M, E)
        Panel ends over the circle (rad) from ``circle_edges``; the zeros of hdot are at 0, pi
        and 2 pi.
    theta : ndarray, shape (n,)
        Uniform sample angles over the whole circle, rad, from 0 to 2 pi (pi in the middle).
    unyielded : ndarray, shape (M, n)
        nu a - k L/2 at the samples, Pa/m: >= 0 where the film is unyielded up to its ends.
    graded : int
        Geometric panels per side of each zero.

    Returns
    -------
    ndarray, shape (M, E + 4 (graded + 1))
        Sorted panel ends.
    """
    m, half = len(unyielded), len(theta) // 2
    arcs = np.concatenate([unyielded[:, :half + 1], unyielded[:, half:]])   # suction; squeeze
    lo, hi, _ = crossings(theta[:half + 1], -arcs)
    # onset distances, columns: suction start (0), squeeze start (pi), suction end, squeeze end
    onset = np.concatenate([lo, np.pi - hi]).reshape(4, m).T[..., None]   # no crossing: inf
    t1 = np.minimum(np.maximum(onset, 1e-14), span)
    ladder = t1 * (span / t1) ** (np.arange(graded + 1) / graded)        # (M, 4, graded + 1)
    ladder[..., -1:] = np.minimum(np.maximum(onset, span), np.pi / 2)    # a wide unyielded zone
    positions = ZEROS + SIDES * ladder
    return np.sort(np.concatenate([edges, positions.reshape(m, -1)], axis=1), axis=1)


def thin_film_edges(edges, minimum, ratio, graded, span=np.pi / 2):
    """Add panels graded geometrically into the thinnest film, near contact.

    Near contact the film h = c (1 - e cos(theta - theta_e)) is thin over a width
    w = sqrt(2 (1 - e) / e) about its minimum theta_e, where the load peaks like 1/h^3: panels
    [0, w], [w, w q], ..., [., span] on both sides (q = (span / w)^(1 / graded)), with an edge on
    the minimum itself, resolve that peak with the same rule at every eccentricity.

    Parameters
    ----------
    edges : ndarray, shape (M, E)
        Panel ends over the circle [0, 2 pi] (rad), ascending per row.
    minimum : ndarray, shape (M,)
        Angle of the thinnest film in the same frame, rad (any branch).
    ratio : ndarray, shape (M,)
        Eccentricity ratio e / c, in (0, 1).
    graded : int
        Geometric panels per side.

    Returns
    -------
    ndarray, shape (M, E + 2 graded + 3)
        Sorted panel ends.
    """
    width = np.minimum(np.sqrt(2 * (1 - ratio) / ratio), span)[:, None]
    ladder = width * (span / width) ** (np.arange(graded + 1) / graded)     # (M, graded + 1)
    offsets = np.concatenate([np.zeros((len(edges), 1)), ladder, -ladder], axis=1)
    positions = np.mod(minimum[:, None] + offsets, 2 * np.pi)
    return np.sort(np.concatenate([edges, positions], axis=1), axis=1)



NODES_PER_BLOCK = 2 ** 16   # states in blocks of about this many nodes (cache-sized temporaries)


class NumpyDamper:
    """Today's numpy ``ShortMRDamper.force`` (before the kernel) on the parameters of ``damper``
    (a :class:`dynamics.ShortMRDamper` with a Bingham-family rheology and an InductionLaw)."""

    def __init__(self, damper):
        self.d = damper
        self.nu = float(damper.rheology.nu)
        self.layer = self.nu > 0
        n = int(damper.nodes)
        self.rule = smoothstep_rule(n)
        self.samples = {thin: self._samples(n * (NEAR_SAMPLES if thin else 1), self.layer)
                        for thin in (False, True)}
        panels = 2 * PANELS + (4 * (GRADED_PANELS + 1) if self.layer else 0)
        self.block = max(1, NODES_PER_BLOCK // (panels * n))

    @staticmethod
    def _samples(count, graded):
        return np.linspace(0.0, 2 * np.pi if graded else np.pi,
                           4 * count + 1 if graded else 2 * count + 1)

    def force(self, y, z, vy, vz, current):
        try:
            stack = np.array((y, z, vy, vz, current), dtype=float)
        except ValueError:                      # shapes differ: broadcast them first
            stack = np.array(np.broadcast_arrays(*(np.asarray(x, dtype=float)
                                                   for x in (y, z, vy, vz, current))))
        shape = stack.shape[1:]
        flat = stack.reshape(5, -1)
        if not np.isfinite(flat).all():
            raise ValueError("non-finite state")
        eccentricity = np.hypot(flat[0], flat[1])
        if np.any(eccentricity >= self.d.clearance):
            raise ValueError("film closed")
        fy, fz = -self.d.radius * self._sums(flat, eccentricity > NEAR_CONTACT * self.d.clearance)
        if shape == ():
            return float(fy[0]), float(fz[0])
        return fy.reshape(shape), fz.reshape(shape)

    def _sums(self, state, near):
        if not near.any():
            return self._group_sums(state, thin_film=False)
        sums = np.empty((2, state.shape[1]))
        for members, thin_film in ((np.flatnonzero(~near), False), (np.flatnonzero(near), True)):
            sums[:, members] = self._group_sums(state[:, members], thin_film)
        return sums

    def _group_sums(self, state, thin_film):
        sums = np.empty((2, state.shape[1]))
        for start in range(0, state.shape[1], self.block):
            block = slice(start, start + self.block)
            load, trig = self._film(*state[:, block], thin_film=thin_film)
            sums[:, block] = (load * trig).sum(axis=-1)
        return sums

    def film_state(self, cos, sin, y, z, vy, vz, current):
        d = self.d
        h = d.clearance - y[:, None] * cos - z[:, None] * sin
        hdot = -vy[:, None] * cos - vz[:, None] * sin
        b = np.asarray(current[:, None], dtype=float) / (d.law.X1 + d.law.X2 * h)
        return h, d.yield_stress.tau_y(b), hdot

    def _ak(self, h, tau_y, hdot):
        return 2 * tau_y / h, (12 * self.d.viscosity) * np.abs(hdot) / (h * h * h)

    def _film(self, y, z, vy, vz, current, thin_film=False):
        d = self.d
        psi = np.arctan2(vz, vy)[:, None] + np.pi / 2
        drop_cav = d.p_ambient - d.p_cavitation
        half = d.length / 2
        samples = self.samples[thin_film]
        phi = psi + samples
        h, tau_y, hdot = self.film_state(np.cos(phi), np.sin(phi), y, z, vy, vz, current)
        suction = slice(0, (len(samples) - 1) // 2 + 1 if self.layer else len(samples))
        a, k = self._ak(h[:, suction], tau_y[:, suction], hdot[:, suction])
        drop = centre_drop(a, k, half, self.nu)[0]
        edges = circle_edges(samples[suction], drop - drop_cav)
        if self.layer:
            a, k = self._ak(h, tau_y, hdot)
            edges = yield_onset_edges(edges, samples, self.nu * a - k * half, GRADED_PANELS)
        if thin_film:
            edges = thin_film_edges(edges, np.arctan2(z, y) - psi[:, 0],
                                    np.hypot(y, z) / d.clearance, THIN_PANELS)
        theta, weight = panel_rule(edges, self.rule)
        theta += psi
        trig = np.empty((2,) + theta.shape)
        np.cos(theta, out=trig[0])
        np.sin(theta, out=trig[1])
        h, tau_y, hdot = self.film_state(*trig, y, z, vy, vz, current)
        a, k = self._ak(h, tau_y, hdot)
        return weight * film_load(a, k, np.sign(hdot), half, drop_cav, self.nu), trig


if __name__ == "__main__":
    main()

"""Damper accuracy near contact (e/c up to 0.999) against a converged reference computed another way.

Near contact the load peaks like 1/h^3 over a width ~ sqrt(2 (1 - e/c)) about the thinnest film;
the default rule grades panels into it (``quadrature.thin_film_edges``). The reference integrates
the same closed-form axial load around the circle by adaptive quadrature (scipy ``quad``, breaks at
the zeros of hdot and at the thinnest film, cavitation kinks and yield layers left to the
adaptivity); the axial closed forms themselves are checked against brute force in test_bingham.py.
"""

import dataclasses
import warnings

import numpy as np
import pytest
from scipy import integrate

from dynamics import InductionLaw, ShortMRDamper, example
from dynamics.film.yield_stress import QuadraticYieldStress
from dynamics.film.rheology import BilinearBingham, Bingham

RIG = ShortMRDamper(radius=0.035, length=0.03, clearance=2.5e-3, viscosity=0.3,
                    yield_stress=QuadraticYieldStress(2e4),
                    law=InductionLaw.paper(), p_ambient=1e5, p_cavitation=0.0)
DAMPERS = {"example": example.damper_example(), "rig": RIG}   # tau_y ~ 0.15-0.6 kPa; 20-80 kPa


def adaptive_force(d, state):
    """(Fy, Fz) in N by adaptive quadrature of the film load over both arcs of one sign of hdot."""
    y, z, vy, vz, current = (np.atleast_1d(float(x)) for x in state)
    start = np.arctan2(vz[0], vy[0]) + np.pi / 2
    thinnest = np.arctan2(z[0], y[0])

    def load(phi, trig):
        cos, sin = np.cos(np.array([[phi]])), np.sin(np.array([[phi]]))
        h, tau_y, hdot = d.film_state(cos, sin, y, z, vy, vz, current)
        w = d.rheology.film_load(h, tau_y, d.viscosity, hdot, d.length / 2,
                                 d.p_ambient - d.p_cavitation)
        return -d.radius * float(w[0, 0] * (cos if trig == 0 else sin)[0, 0])

    force = []
    for trig in (0, 1):
        total = 0.0
        for lo in (start, start + np.pi):
            offset = np.mod(thinnest - lo, 2 * np.pi)
            with warnings.catch_warnings():      # quad may doubt itself at 1e-10; it is far below
                warnings.simplefilter("ignore")  # the tolerances checked (agrees with 800 nodes
                total += integrate.quad(         # to 1e-10 on these states)
                    load, lo, lo + np.pi, args=(trig,), epsabs=0, epsrel=1e-10, limit=400,
                    points=[lo + offset] if offset < np.pi else None)[0]
        force.append(total)
    return np.array(force)


def states(ratio, clearance, n=3, seed=1):
    """Whirling states at eccentricity ratio ``ratio``: speeds 1 mm/s ... 0.3 m/s in any direction
    (the run-ups' journal speeds reach ~0.2 m/s), currents 0.5 ... 2 A."""
    rng = np.random.default_rng(seed)
    angle, heading = rng.uniform(0, 2 * np.pi, n), rng.uniform(0, 2 * np.pi, n)
    speed, e = 10 ** rng.uniform(-3, -0.5, n), ratio * clearance
    return (e * np.cos(angle), e * np.sin(angle), speed * np.cos(heading),
            speed * np.sin(heading), rng.uniform(0.5, 2.0, n))


# worst errors of the default 16 nodes on these 16 states against 400 nodes, measured: Bingham
# <= 1.1e-8, bilinear <= 2.5e-6 at every ratio. Before the panels graded into the thin film and
# the denser edge samples near contact, 4.2e-4 at 0.95, 9.2e-2 at 0.99 and 0.87 at 0.999
# (10 of these 12 cases failed). The bounds are the damper's stated accuracy (module docstring
# of dynamics/film/damper.py): 1e-5 (Bingham) and 5e-5 (bilinear). 400 nodes are converged:
# 400 and 800 agree to 1e-10, and the adaptive reference below to 1e-10, whatever the panel ends.
@pytest.mark.parametrize("ratio", [0.95, 0.99, 0.999])
@pytest.mark.parametrize("rheology, bound", [(Bingham(), 1e-5), (BilinearBingham(1e3), 5e-5)],
                         ids=["bingham", "bilinear"])
@pytest.mark.parametrize("name", DAMPERS)
def test_default_rule_keeps_its_accuracy_up_to_contact(name, rheology, bound, ratio):
    d = dataclasses.replace(DAMPERS[name], rheology=rheology)
    s = states(ratio, d.clearance, n=16)
    got = np.array(d.force(*s))
    ref = np.array(dataclasses.replace(d, nodes=400).force(*s))
    assert np.max(np.hypot(*(got - ref)) / np.hypot(*ref)) < bound


@pytest.mark.parametrize("rheology", [Bingham(), BilinearBingham(1e3)], ids=["bingham", "bilinear"])
def test_many_nodes_agree_with_adaptive_quadrature_near_contact(rheology):
    # ties the 400-node reference to an integration that shares none of the panel choices
    d = dataclasses.replace(DAMPERS["example"], rheology=rheology, nodes=400)
    s = [np.concatenate(parts) for parts in zip(states(0.99, d.clearance, n=1, seed=1),
                                                states(0.999, d.clearance, n=1, seed=3))]
    got = np.array(d.force(*s)).T
    ref = np.array([adaptive_force(d, state) for state in zip(*s)])
    # measured <= 1e-10 (quad at epsrel 1e-10)
    assert np.max(np.hypot(*(got - ref).T) / np.hypot(*ref.T)) < 1e-8


def test_a_batch_mixing_near_and_far_states_equals_single_calls():
    # near-contact states take another panel set: the grouping must keep each state's result
    d = RIG
    s = [np.concatenate(parts) for parts in zip(states(0.3, d.clearance, seed=4),
                                                states(0.995, d.clearance, seed=5),
                                                states(0.85, d.clearance, seed=6))]
    fy, fz = d.force(*s)
    for i in range(fy.size):
        assert (fy[i], fz[i]) == d.force(*(x[i] for x in s))

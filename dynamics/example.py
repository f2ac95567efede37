"""The documented example of the paper's section 5: rotor, dampers, speed ramp and currents.

The paper gives only the speeds (50 rad/s, a sine ramp to 400 rad/s), the currents (1 A, 2 A and a
controlled current) and the magnetic data; every other number below is our assumption, stated with
its reason beside the value (``Value.reason``). The configuration schema
(mrcal/config/schema/dynamics.py) takes its defaults from here, so the example and
``mrcal simulate`` cannot drift apart.

What drives the paper's findings (mrcal.report.findings: the criteria, and their numbers measured
with dynamics.rotor.response; tests/test_example.py):

- The yield force of the films against the imbalance force at the critical speed,
  m e_T omega_c^2 = 160 N. The yield force is set by k_tau, B(c, I)^2 from the law, and the film
  size R L^2 / c. At 1 A (about a quarter of the 2 A value) the films yield from about 70 rad/s
  and the rotor resonates on its cage springs. At 2 A they stick up to about 140 rad/s and then
  damp the passage like dry friction: the hump is lower and later. The rate-independent yield
  force also adds to the force into the housing at top speed, so the 2 A peak force (at
  400 rad/s) exceeds the 1 A one (just past the critical speed).
- The Newtonian film damping, eta R L^3 / c^3 against 2 m omega_c (a damping ratio of about
  0.25). It bounds the 1 A resonance, so that its spring force stays below the 2 A force at top
  speed. It is the reason for the 1 mm clearance.
- The cage stiffness and the mass, which put the forward critical speed (198 rad/s) mid-ramp, at
  half the top speed: the imbalance force at 400 rad/s is four times that at the critical speed.
- The 2 A window of the controlled current (160-330 rad/s). It covers the critical band
  (+-15 % of 198 rad/s) in which the control findings compare the peaks.
"""

import dataclasses

from dynamics.defaults import (ATOL, KAPPA, MAX_RHS, MAX_STEP, METHOD, RECORD, RTOL,  # noqa: F401
                               Value)
from dynamics.errors import DynamicsError
from dynamics.film.yield_stress import mrf_132dg
from dynamics.rotor.profiles import ConstantCurrent, CurrentVsSpeed, SineRamp
from dynamics.rotor.rigid import RigidRotor


ROTOR = {
    "mass": Value(20.0, "a shaft with two discs of a laboratory rig, 20 kg"),
    "diametral_inertia": Value(0.4, "about a diameter through the centre of gravity: "
                               "radius of gyration 0.14 m, a rotor about 0.45 m long"),
    "axial_inertia": Value(0.2, "polar: discs of about 0.2 m radius; half of J_D, so "
                           "the forward conical critical speed (453 rad/s) lies above the ramp"),
    "eccentricity": Value(2.0e-4, "imbalance eccentricity 0.2 mm (m e_T = 4 g m, a test "
                          "imbalance mass; ISO G80 at 400 rad/s), so the imbalance force at the "
                          "critical speed (160 N) exceeds the 2 A yield force of the films"),
    "support_positions": Value((-0.20, 0.25), "B1 and B2 from the centre of gravity: the "
                               "centre of gravity is off-centre so the modes couple"),
    "cage_stiffness": Value((4.0e5, 4.0e5), "radial stiffness of each cage spring: puts "
                            "the forward critical speed at 198 rad/s, mid-ramp"),
    "bearing_stiffness": Value(5.0e7, "radial stiffness of each ball bearing with its housing "
                               "(a 6206-size bearing is ~1e8 N/m); used only for the "
                               "locked-damper bound of the Campbell diagram"),
}

DAMPER = {
    "radius": Value(0.035, "inner ring radius R: the magnetic model's ring_radius"),
    "length": Value(0.030, "film length L: the magnetic model's damper_length (L/2R = 0.43)"),
    "clearance": Value(0.0010, "radial clearance c: NOT the magnetic model's nominal 2.5 mm "
                       "but inside its calibrated range 0.25-4.75 mm; the Newtonian film damping "
                       "goes as 1/c^3, and at 2.5 mm it would be 16 times smaller (about "
                       "60 N s/m), too little to bound the 1 A resonance"),
    "p_ambient": Value(1.0e5, "pressure at both film ends: atmospheric (absolute)"),
    "min_film": Value(1.0e-5, "thinnest film before the run stops as contact: 10 um, about "
                      "the size of the largest carbonyl-iron particles of an MR fluid"),
    "p_cavitation": Value(3.0e3, "pressure in the cavitated film (absolute): gas release in "
                          "an oil-based fluid"),
}

COMPARISON_INDUCTION_T = 1.0
"""Induction at which the example fluid is compared with a commercial one, T: the paper's law
gives about 1 T per ampere in the 1 mm film, so the films see about 1 T at 1 A."""


def commercial_k_tau(b=COMPARISON_INDUCTION_T):
    """The k_tau (Pa/T^2) that gives the built-in commercial fluid's yield stress at ``b`` (T):
    tau_y(b) / b^2 of LORD MRF-132DG (dynamics.film.yield_stress, its source named there).
    The one figure every statement of how weak the example fluid is comes from."""
    return float(mrf_132dg().tau_y(b)) / b ** 2


def weaker_than_commercial(k_tau, b=COMPARISON_INDUCTION_T):
    """How many times a fluid of ``k_tau`` (Pa/T^2) falls short of the commercial one at
    ``b`` (T) in yield stress."""
    return commercial_k_tau(b) / k_tau


FLUID = {
    "viscosity": Value(0.33, "plastic viscosity of the MR fluid (MRF-140CG: 0.28 Pa s at "
                       "40 C): with c = 1 mm, about 1000 N s/m per film, a damping ratio of 0.25"),
    "k_tau": Value(150.0, "tau_y = k_tau B^2: a very weak MR fluid (tau_y = 0.15 kPa at "
                   f"1 T, {weaker_than_commercial(150.0):.0f} times less than LORD MRF-132DG's "
                   f"{commercial_k_tau() * 1e-3:.1f} kPa there). With the paper's law (B = 1 T per "
                   "ampere at 1 mm, no saturation) a commercial fluid locks the films at 1 A far "
                   "beyond this rig's imbalance forces; this value puts the 2 A yield force of "
                   "both films (about 80 N) at half the imbalance force at the critical speed, "
                   "the regime of the paper's findings"),
}

SPEED = {
    "omega_start": Value(50.0, "speed before the ramp", source="paper"),
    "omega_end": Value(400.0, "speed after the ramp", source="paper"),
    "ramp_start": Value(0.3, "time at which the ramp starts: the 50 rad/s response settles"),
    "ramp_duration": Value(3.0, "length of the sine ramp (peak acceleration 183 rad/s^2)"),
    "end_time": Value(3.6, "end of the simulation: 0.3 s at 400 rad/s after the ramp"),
}

CURRENT = {
    "low": Value(1.0, "current of the first case", source="paper"),
    "high": Value(2.0, "current of the second case (the coil's maximum)", source="paper"),
    "control_speeds": Value((0.0, 140.0, 160.0, 330.0, 370.0, 1000.0),
                            "speeds of the controlled-current table: 2 A from 160 to "
                            "330 rad/s, where the 1 A orbit exceeds its value at 400 rad/s; "
                            "ramped over 20-40 rad/s so the switch excites no transient"),
    "control_currents": Value((1.0, 1.0, 2.0, 2.0, 1.0, 1.0),
                              "currents of the controlled-current table (paper fig. 17: "
                              "raised only while passing the critical speed)"),
}


def values(table):
    """``{name: SI value}`` of one table of the example."""
    return {name: v.value for name, v in table.items()}


def rotor_example():
    """The example rotor (every value assumed, see :data:`ROTOR`)."""
    fields = {f.name for f in dataclasses.fields(RigidRotor)}
    return RigidRotor(**{k: v for k, v in values(ROTOR).items() if k in fields})


def speed_example(time_scale=1.0):
    """The paper's speed profile 50 -> 400 rad/s; ``time_scale`` < 1 shortens it (quick runs)."""
    if not time_scale > 0:
        raise DynamicsError("time_scale", f"must be positive, got {time_scale!r}")
    s = values(SPEED)
    return SineRamp(s["omega_start"], s["omega_end"], s["ramp_start"] * time_scale,
                    s["ramp_duration"] * time_scale)


def end_time_example(time_scale=1.0):
    """End time of the example simulation, s."""
    return SPEED["end_time"].value * time_scale


def current_cases():
    """The three cases of the paper: ``{"low": ..., "high": ..., "controlled": ...}`` profiles."""
    c = values(CURRENT)
    return {
        "low": ConstantCurrent(c["low"]),
        "high": ConstantCurrent(c["high"]),
        "controlled": CurrentVsSpeed(c["control_speeds"], c["control_currents"]),
    }


# numerical choices of the example run (source "choice"): KAPPA, METHOD, RTOL, ATOL, RECORD,
# MAX_RHS, MAX_STEP live in dynamics/defaults.py, shared with the library's defaults


def damper_example(law=None, model="bilinear", kappa=None):
    """The example's MR damper at both supports.

    Parameters
    ----------
    law : InductionLaw, optional
        B(h, I); default the paper's constants.
    model : str
        Rheology name, a key of :data:`dynamics.film.rheology.RHEOLOGIES` ("bilinear" or
        "bingham").
    kappa : float, optional
        Viscosity ratio of the bilinear core (-); default :data:`dynamics.defaults.KAPPA`.

    Returns
    -------
    ShortMRDamper
    """
    from dynamics.film.damper import ShortMRDamper
    from dynamics.film.law import InductionLaw
    from dynamics.film.rheology import rheology
    from dynamics.film.yield_stress import QuadraticYieldStress

    fields = {f.name for f in dataclasses.fields(ShortMRDamper)}
    geometry = {k: v for k, v in values(DAMPER).items() if k in fields}
    fluid = values(FLUID)
    return ShortMRDamper(**geometry, viscosity=fluid["viscosity"],
                         yield_stress=QuadraticYieldStress(fluid["k_tau"]),
                         law=InductionLaw.paper() if law is None else law,
                         rheology=rheology(model, KAPPA.value if kappa is None else kappa))

"""The documented example of the paper's section 5: rotor, dampers, speed ramp and currents.

The paper gives only the speeds (50 rad/s, a sine ramp to 400 rad/s), the currents (1 A, 2 A and a
controlled current) and the magnetic data; every other number below is our assumption, stated with
its reason beside the value (``Value.reason``). The configuration schema (mrcal/schema/dynamics.py)
takes its defaults from here, so the example and ``mrcal simulate`` cannot drift apart.

What drives the findings (see :func:`findings` and tests/test_example.py):

- the ratio of the film's yield force at the coil current to the imbalance force at the critical
  speed, set by k_tau, the damper size (R L^2 / c) and m e_T omega_c^2: at 1 A the film yields and
  the rotor resonates on its cage springs; at 2 A the film carries the imbalance force through the
  critical speed, so the rotor barely moves but pushes the whole imbalance force into the housing;
- the cage stiffness and mass, which place the forward critical speed inside the ramp;
- the ramp duration: a slow enough passage keeps the peak within 10 % of the Campbell speed;
- the speed window of the controlled current, which must cover the critical speed with margin.
"""

import dataclasses

import numpy as np

from dynamics.errors import DynamicsError
from dynamics.profiles import ConstantCurrent, CurrentVsSpeed, SineRamp
from dynamics.rotor import RigidRotor


@dataclasses.dataclass(frozen=True)
class Value:
    """A number of the example in SI, where it comes from and why it was chosen."""

    value: object
    reason: str
    source: str = "assumed"


ROTOR = {
    "mass": Value(30.0, "a shaft with two discs of a laboratory rig, 30 kg"),
    "diametral_inertia": Value(0.6, "about a diameter through the centre of gravity, kg m^2: "
                               "radius of gyration 0.14 m, like a 0.45 m long rotor with discs"),
    "axial_inertia": Value(0.3, "polar, kg m^2: discs of about 0.2 m radius; half of J_D, so "
                           "the forward conical critical lies above 400 rad/s"),
    "eccentricity": Value(1.0e-4, "imbalance eccentricity 0.1 mm (m e_T = 3 g m: a rig "
                          "imbalance mass, ISO G40 at 400 rad/s), large enough to load the film"),
    "support_positions": Value((-0.20, 0.25), "B1 and B2 from the centre of gravity, m: the "
                               "centre of gravity is off-centre so the modes couple"),
    "cage_stiffness": Value((6.0e5, 6.0e5), "radial stiffness of each cage spring, N/m: puts "
                            "the forward (cylindrical) critical speed near 200 rad/s, in the ramp"),
    "bearing_stiffness": Value(5.0e7, "radial stiffness of each ball bearing with its housing, "
                               "N/m (6206-size bearing ~1e8 N/m); used only for the "
                               "locked-damper bound of the Campbell diagram"),
}

DAMPER = {
    "radius": Value(0.035, "inner ring radius R, m: the magnetic model's ring_radius"),
    "length": Value(0.030, "film length L, m: the magnetic model's damper_length (L/2R = 0.43)"),
    "clearance": Value(0.0025, "nominal film c, m: the paper's magnetic analysis (2.5 mm), so the "
                       "calibrated law B(h) is used inside its swept range 0.25-4.75 mm",
                       source="paper"),
    "p_ambient": Value(1.0e5, "pressure at both film ends, Pa: atmospheric (absolute)"),
    "p_cavitation": Value(3.0e3, "pressure in the cavitated film, Pa absolute: gas release in "
                          "an oil-based fluid"),
}

FLUID = {
    "viscosity": Value(0.1, "plastic viscosity of the MR fluid, Pa s (MRF-132DG 0.11 Pa s at 40 C)"),
    "k_tau": Value(8.0e3, "tau_y = k_tau B^2, Pa/T^2: a dilute MR fluid (tau_y = 2 kPa at "
                   "0.5 T), ten times weaker than MRF-132DG, so the film's yield force at 1-2 A "
                   "is of the order of the imbalance force at the critical speed"),
}

SPEED = {
    "omega_start": Value(50.0, "speed before the ramp, rad/s", source="paper"),
    "omega_end": Value(400.0, "speed after the ramp, rad/s", source="paper"),
    "ramp_start": Value(0.3, "time at which the ramp starts, s: the 50 rad/s response settles"),
    "ramp_duration": Value(3.0, "length of the sine ramp, s: slow enough for the peak to stay "
                           "near the Campbell critical speed"),
    "end_time": Value(3.6, "end of the simulation, s: 0.3 s at 400 rad/s after the ramp"),
}

CURRENT = {
    "low": Value(1.0, "current of the first case, A", source="paper"),
    "high": Value(2.0, "current of the second case, A (the coil's maximum)", source="paper"),
    "control_speeds": Value((0.0, 150.0, 160.0, 290.0, 300.0, 1000.0),
                            "speeds of the controlled-current table, rad/s: 2 A from 160 to "
                            "290 rad/s, a window around the forward critical speed"),
    "control_currents": Value((1.0, 1.0, 2.0, 2.0, 1.0, 1.0),
                              "currents of the controlled-current table, A (paper fig. 17: "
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
    """The three cases of the paper: ``{"1A": ..., "2A": ..., "controlled": ...}`` profiles."""
    c = values(CURRENT)
    return {
        "1A": ConstantCurrent(c["low"]),
        "2A": ConstantCurrent(c["high"]),
        "controlled": CurrentVsSpeed(c["control_speeds"], c["control_currents"]),
    }


# numerical choices of the example run (source "choice")
KAPPA = Value(1.0e3, "bilinear core viscosity ratio kappa: the unyielded film flows with "
              "1000 eta; peak amplitudes change < 2 % when it grows tenfold "
              "(benchmarks/bench_rotor.py, tests/test_example.py)", source="choice")
RTOL = Value(1.0e-5, "relative tolerance of the integrator; tenfold tighter changes peak "
             "amplitudes by < 2 % (tests/test_example.py)", source="choice")
ATOL = Value(1.0e-8, "absolute tolerance on the journal displacements, m (0.01 um: 1e-4 of "
             "the peak orbit)", source="choice")
RECORD = Value(5.0e-4, "time between recorded samples, s: 31 samples per revolution at "
               "400 rad/s", source="choice")
MAX_STEP = Value(2.0e-3, "largest time step, s: an eighth of a revolution at 400 rad/s, so "
                 "the solver cannot stride over the film's changes", source="choice")


def damper_example(law=None, model="bilinear", kappa=None):
    """The example's MR damper at both supports; ``law`` defaults to the paper's constants."""
    from dynamics.damper import ShortMRDamper
    from dynamics.law import InductionLaw

    return ShortMRDamper(**values(DAMPER), **values(FLUID),
                         law=InductionLaw.paper() if law is None else law, model=model,
                         kappa=KAPPA.value if kappa is None else kappa)


# --------------------------------------------------------------------------- response measures


def orbit_radius(columns):
    """Radius of the rotor-centre orbit sqrt(y^2 + z^2) at every sample, m."""
    return np.hypot(columns["y_m"], columns["z_m"])


def transmitted_force(columns):
    """Largest magnitude over the supports of the force into the foundation, per sample, N."""
    names = sorted({k[len("transmitted_force_y_"):-2] for k in columns
                    if k.startswith("transmitted_force_y_")})
    return np.max([np.hypot(columns[f"transmitted_force_y_{b}_N"],
                            columns[f"transmitted_force_z_{b}_N"]) for b in names], axis=0)


def phase_lag(columns, speed):
    """Lag of the orbit behind the imbalance, rad, unwrapped: 0 well below a critical speed,
    pi/2 at it, pi well above (forward synchronous whirl)."""
    angle = speed.angle_at(columns["time_s"])
    relative = (columns["y_m"] + 1j * columns["z_m"]) * np.exp(-1j * angle)
    return np.unwrap(-np.angle(relative))


def resonance_speed(columns, speed, floor=0.2):
    """Speed at which the phase lag first passes pi/2 while the orbit exceeds ``floor`` times its
    peak, rad/s; NaN if it never does.

    Passing 90 degrees of lag is the usual run-up identification of a critical speed (beside
    the peak amplitude): unlike the peak, it is not pushed above the natural frequency by
    damping, and it moves little with the sweep rate.
    """
    lag = phase_lag(columns, speed)
    radius = orbit_radius(columns)
    large = radius > floor * radius.max()
    i = np.flatnonzero(large[1:] & (lag[1:] >= np.pi / 2) & (lag[:-1] < np.pi / 2))
    return float(columns["omega_rad_per_s"][i[0] + 1]) if i.size else float("nan")


def peak(columns):
    """Peak orbit radius (m), the speed there (rad/s), peak transmitted force (N) and its speed."""
    radius, force = orbit_radius(columns), transmitted_force(columns)
    i, j = int(radius.argmax()), int(force.argmax())
    omega = columns["omega_rad_per_s"]
    return {"peak_amplitude_m": float(radius[i]), "peak_amplitude_speed_rad_per_s": float(omega[i]),
            "peak_transmitted_force_N": float(force[j]),
            "peak_force_speed_rad_per_s": float(omega[j])}


def away_from_window(columns, low_current, settle_time):
    """Samples where the controlled current is ``low_current`` (A) and has been so for at
    least ``settle_time`` (s): the transients of the switch have died out there."""
    low = np.isclose(columns["current_A"], low_current)
    t = columns["time_s"]
    switches = t[1:][low[1:] & ~low[:-1]]
    settled = np.ones_like(low)
    for ts in switches:
        settled &= ~((t >= ts) & (t < ts + settle_time))
    return low & settled

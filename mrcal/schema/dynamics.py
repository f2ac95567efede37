"""Sections of the rotor run-up: [damper], [fluid], [rotor], [speed], [current], [integrator].

The defaults are the documented example of dynamics/example.py (paper section 5): the paper gives
the speeds, the currents and the magnetic law; everything else is an assumption whose reason is
the ``doc`` of the key. ``validate`` builds the rotor, the damper, the profiles and the integrator
settings, so every cross-field check runs before a run-up starts.
"""

from dynamics import example
from mrcal.config import Param
from mrcal.units import from_si


def _from(table, name, unit, check=None, extra=""):
    """A Param whose default, reason and source are those of the example's ``table[name]``."""
    entry = table[name]
    default = from_si(entry.value, unit) if unit else entry.value
    return Param(default, unit, entry.reason + extra, source=entry.source, check=check)


_R, _D, _F, _S, _C = example.ROTOR, example.DAMPER, example.FLUID, example.SPEED, example.CURRENT

SECTIONS = {
    "damper": {
        "radius": _from(_D, "radius", "mm", "positive"),
        "length": _from(_D, "length", "mm", "positive"),
        "clearance": _from(_D, "clearance", "mm", "positive"),
        "min_film": _from(_D, "min_film", "um", "nonnegative"),
        "p_ambient": _from(_D, "p_ambient", "kPa", "nonnegative"),
        "p_cavitation": _from(_D, "p_cavitation", "kPa", "nonnegative"),
        "model": Param("bilinear", None, "fluid model of the run-up: 'bilinear' (regularised "
                       "Bingham: the unyielded core flows with viscosity kappa * eta, an ODE "
                       "the integrator can follow through stick) or 'bingham' (the paper's)",
                       source="choice", choices=("bilinear", "bingham")),
        "kappa": Param(example.KAPPA.value, None, example.KAPPA.reason, source="choice",
                       check="positive"),
        "X1": Param(0.3431, "A_per_T", "induction law B = I / (X1 + X2 h): steel-path constant "
                    "(paper's fit); replaced by --calibration FILE", source="paper",
                    check="positive"),
        "X2": Param(0.6681, "A_per_T_mm", "induction law: film constant, the paper's 0.6681 read "
                    "per millimetre (DESIGN.md); replaced by --calibration FILE", source="paper",
                    check="nonnegative"),
    },
    "fluid": {
        "viscosity": _from(_F, "viscosity", "Pa_s", "positive"),
        "k_tau": _from(_F, "k_tau", "Pa_per_T2", "nonnegative"),
    },
    "rotor": {
        "mass": _from(_R, "mass", "kg", "positive"),
        "diametral_inertia": _from(_R, "diametral_inertia", "kg_m2", "positive"),
        "axial_inertia": _from(_R, "axial_inertia", "kg_m2", "positive"),
        "eccentricity": _from(_R, "eccentricity", "um", "nonnegative"),
        "support_positions": _from(_R, "support_positions", "mm"),
        "cage_stiffness": _from(_R, "cage_stiffness", "N_per_m", "nonnegative"),
        "bearing_stiffness": _from(_R, "bearing_stiffness", "N_per_m", "positive"),
    },
    "speed": {
        "profile": Param("ramp", None, "speed profile: 'ramp' (the paper's: omega_start, a sine "
                         "ramp to omega_end, then constant), 'constant' (omega_start) or 'table' "
                         "(table_times / table_speeds, linear between rows)", source="choice",
                         choices=("ramp", "constant", "table")),
        "omega_start": _from(_S, "omega_start", "rad_per_s", "nonnegative"),
        "omega_end": _from(_S, "omega_end", "rad_per_s", "nonnegative"),
        "ramp_start": _from(_S, "ramp_start", "s", "nonnegative"),
        "ramp_duration": _from(_S, "ramp_duration", "s", "positive"),
        "end_time": _from(_S, "end_time", "s", "positive"),
        "table_times": Param([0.0, 3.0], "s", "times of a speed table (profile = 'table')",
                             source="choice", check="nonnegative"),
        "table_speeds": Param([50.0, 400.0], "rad_per_s", "speeds of a speed table",
                              source="choice", check="nonnegative"),
        "campbell_max_speed": Param(600.0, "rad_per_s", "top of the Campbell diagram's speed "
                                    "axis (1.5 x the top speed)", source="choice",
                                    check="positive"),
        "campbell_points": Param(601, None, "speeds of the Campbell diagram (critical speeds "
                                 "are refined between them)", source="choice", check="positive"),
    },
    "current": {
        "cases": Param("paper", None, "which cases to simulate: 'paper' (low, high and "
                       "controlled), or one of 'low', 'high', 'controlled', 'time_table'",
                       source="choice",
                       choices=("paper", "low", "high", "controlled", "time_table")),
        "low": _from(_C, "low", "A", "nonnegative"),
        "high": _from(_C, "high", "A", "nonnegative"),
        "control_speeds": _from(_C, "control_speeds", "rad_per_s", "nonnegative"),
        "control_currents": _from(_C, "control_currents", "A", "nonnegative"),
        "table_times": Param([0.0, 3.6], "s", "times of a current-vs-time table "
                             "(cases = 'time_table')", source="choice", check="nonnegative"),
        "table_currents": Param([1.0, 2.0], "A", "currents of the current-vs-time table",
                                source="choice", check="nonnegative"),
    },
    "integrator": {
        "method": Param("LSODA", None, "scipy integrator: LSODA (switches between Adams and "
                        "BDF when the film stiffens), Radau, BDF, or the explicit RK45, DOP853",
                        source="choice", choices=("LSODA", "Radau", "BDF", "RK45", "DOP853")),
        "rtol": Param(example.RTOL.value, None, example.RTOL.reason, source="choice",
                      check="positive"),
        "atol": Param(from_si(example.ATOL.value, "um"), "um", example.ATOL.reason,
                      source="choice", check="positive"),
        "record_interval": Param(from_si(example.RECORD.value, "ms"), "ms",
                                 example.RECORD.reason, source="choice", check="positive"),
        "max_step": Param(from_si(example.MAX_STEP.value, "ms"), "ms", example.MAX_STEP.reason,
                          source="choice", check="positive"),
        "max_rhs": Param(example.MAX_RHS.value, None, example.MAX_RHS.reason, source="choice",
                         check="positive"),
    },
}


def validate(study):
    """Build the rotor, damper, profiles and integrator settings (raises ConfigError)."""
    from mrcal.simulate import build_cases, build_law

    build_cases(study, build_law(study, None))

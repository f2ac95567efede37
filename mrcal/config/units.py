"""Unit tokens of configuration keys.

A configuration key states its unit as a suffix (``clearance_mm``). Each token maps to a
physical dimension and the factor that converts a value in that unit to SI, so a user may write
any unit of the right dimension (``clearance_um = 2500``) and the code sees SI floats only.
"""

import math

# token -> (dimension, factor to SI, human-readable symbol)
UNITS = {
    "m": ("length", 1.0, "m"),
    "cm": ("length", 1e-2, "cm"),
    "mm": ("length", 1e-3, "mm"),
    "um": ("length", 1e-6, "µm"),
    "A": ("current", 1.0, "A"),
    "mA": ("current", 1e-3, "mA"),
    "T": ("induction", 1.0, "T"),
    "mT": ("induction", 1e-3, "mT"),
    "Pa": ("pressure", 1.0, "Pa"),
    "kPa": ("pressure", 1e3, "kPa"),
    "MPa": ("pressure", 1e6, "MPa"),
    "bar": ("pressure", 1e5, "bar"),
    "Pa_s": ("viscosity", 1.0, "Pa s"),
    "mPa_s": ("viscosity", 1e-3, "mPa s"),
    "kg": ("mass", 1.0, "kg"),
    "g": ("mass", 1e-3, "g"),
    "kg_m2": ("inertia", 1.0, "kg m²"),
    "N": ("force", 1.0, "N"),
    "N_per_m": ("stiffness", 1.0, "N/m"),
    "N_per_mm": ("stiffness", 1e3, "N/mm"),
    "MN_per_m": ("stiffness", 1e6, "MN/m"),
    "N_s_per_m": ("damping", 1.0, "N s/m"),
    "rad_per_s": ("angular_speed", 1.0, "rad/s"),
    "rpm": ("angular_speed", 2.0 * math.pi / 60.0, "rpm"),
    "Hz": ("angular_speed", 2.0 * math.pi, "Hz"),
    "rad_per_s2": ("angular_acceleration", 1.0, "rad/s²"),
    "s": ("time", 1.0, "s"),
    "ms": ("time", 1e-3, "ms"),
    "A_per_T": ("reluctance_offset", 1.0, "A/T"),
    "A_per_T_m": ("reluctance_slope", 1.0, "A/(T m)"),
    "A_per_T_mm": ("reluctance_slope", 1e3, "A/(T mm)"),
    "Pa_per_T2": ("yield_coefficient", 1.0, "Pa/T²"),
    "kPa_per_T2": ("yield_coefficient", 1e3, "kPa/T²"),
    "A_per_m": ("field_strength", 1.0, "A/m"),
    "kA_per_m": ("field_strength", 1e3, "kA/m"),
    "A_per_m2": ("current_density", 1.0, "A/m²"),
    "A_per_mm2": ("current_density", 1e6, "A/mm²"),
    "rad": ("angle", 1.0, "rad"),
    "deg": ("angle", math.pi / 180.0, "°"),
    "m_per_s2": ("acceleration", 1.0, "m/s²"),
    "kg_m": ("imbalance", 1.0, "kg m"),
    "g_mm": ("imbalance", 1e-6, "g mm"),
    "H": ("inductance", 1.0, "H"),
    "mH": ("inductance", 1e-3, "mH"),
    "ohm": ("resistance", 1.0, "Ω"),
    "V": ("voltage", 1.0, "V"),
    "Wb": ("flux", 1.0, "Wb"),
    "mWb": ("flux", 1e-3, "mWb"),
    # a Celsius temperature stays in degC (an offset, not a factor, separates it from K)
    "degC": ("temperature_celsius", 1.0, "°C"),
}


# Largest magnitude, in SI, that a configuration value of each dimension may take. These are
# sanity bounds, not physics: each lies orders of magnitude beyond any squeeze-film damper rig
# (a 100 m rotor, 10^5 rad/s = 955 000 rpm, a 1000 t mass), so a valid study never meets them,
# while a typo or a hostile 1e308 is refused before it reaches a mesh, a Campbell diagram or
# an integrator (where it would become an overflow, an allocation or an internal error).
SANE_MAGNITUDE = {
    "length": 100.0, "current": 1e4, "induction": 100.0, "pressure": 1e10, "viscosity": 1e6,
    "mass": 1e6, "inertia": 1e6, "force": 1e9, "stiffness": 1e13, "damping": 1e10,
    "angular_speed": 1e5, "angular_acceleration": 1e9, "time": 1e6,
    "reluctance_offset": 1e9, "reluctance_slope": 1e13, "yield_coefficient": 1e10,
    "field_strength": 1e9, "current_density": 1e12, "angle": 1e3, "acceleration": 1e5,
    "imbalance": 1e3, "inductance": 1e4, "resistance": 1e6, "voltage": 1e6, "flux": 1e3,
    "temperature_celsius": 1e4,
}


def sane_limit(token):
    """The largest magnitude a value in the unit ``token`` may take, in that unit."""
    return SANE_MAGNITUDE[dimension(token)] / UNITS[token][1]


def dimension(token):
    """Physical dimension of a unit token, e.g. ``"length"`` for ``"mm"``."""
    return UNITS[token][0]


def to_si(value, token):
    """Convert ``value`` (a number, or a list of numbers) given in ``token`` to SI floats."""
    factor = UNITS[token][1]
    if isinstance(value, (list, tuple)):
        return tuple(float(v) * factor for v in value)
    return float(value) * factor


def from_si(value, token):
    """Convert an SI value (number or sequence) into the unit ``token``."""
    factor = UNITS[token][1]
    if isinstance(value, (list, tuple)):
        return [float(v) / factor for v in value]
    return float(value) / factor


def symbol(token):
    """Readable unit symbol for documentation, e.g. ``"A/(T mm)"``."""
    return UNITS[token][2]


def same_dimension(token):
    """Unit tokens a user may write instead of ``token``."""
    dim = dimension(token)
    return [t for t, (d, _, _) in UNITS.items() if d == dim]

"""Reading a calibration.json given by the user (``--calibration FILE``), strictly.

The file is checked before anything is computed or written: a regular file of bounded size (a
FIFO or a device is never opened), UTF-8 JSON, an object whose X1, X2 the run-up loader accepts
(dynamics.InductionLaw.from_json), and whose optional tables have the types mrcal writes.
"""

import json
import math
from pathlib import Path

from mrcal.config.study import read_small_text
from mrcal.errors import ConfigError

OPTION = "--calibration"
MAX_BYTES = 16 << 20  # a calibration.json is a few kB

# optional tables: key -> {entry: expected type}; numbers are int or float, never bool
OPTIONAL = {
    "fit": {"primary": str, "linear": dict, "nonlinear": dict},
    "sweep": {"clearance_m": float, "film_thickness_range_m": list, "currents_A": list},
    "mesh": {"elements": float, "nodes": float, "dofs": float},
    "inductance": {"per_unit_length": bool, "current_A": list, "flux_linkage_Wb": list,
                   "apparent_H": list, "differential_H": list},
    "coil_flux": {"source": str, "turns": float, "clearances_m": list, "current_A": list,
                  "flux_linkage_Wb": list},
}


def _is_number(value):
    return isinstance(value, (int, float)) and not isinstance(value, bool) and \
        math.isfinite(value)


def _check_optional(record):
    for key, entries in OPTIONAL.items():
        if key not in record:
            continue
        table = record[key]
        if not isinstance(table, dict):
            raise ConfigError(f"{OPTION}: '{key}' must be a JSON object, got {type(table).__name__}")
        for name, kind in entries.items():
            if name not in table:
                continue
            ok = _is_number(table[name]) if kind is float else isinstance(table[name], kind)
            if not ok:
                raise ConfigError(f"{OPTION}: '{key}.{name}' has the wrong type "
                                  f"({type(table[name]).__name__})")
    for fit in ("linear", "nonlinear"):
        entry = record.get("fit", {}).get(fit)
        if entry is not None and not all(_is_number(entry.get(k)) for k in
                                         ("X1_A_per_T", "X2_A_per_T_m")):
            raise ConfigError(f"{OPTION}: 'fit.{fit}' needs numeric X1_A_per_T and X2_A_per_T_m")


def load_calibration(path):
    """The checked content of the calibration.json at ``path`` (a dict), else ConfigError."""
    from dynamics import DynamicsError, InductionLaw

    path = Path(path)
    text = read_small_text(path, OPTION, MAX_BYTES)
    try:
        record = json.loads(text)
    except ValueError as error:
        raise ConfigError(f"{OPTION}: {path} is not JSON: {error}") from None
    if not isinstance(record, dict):
        raise ConfigError(f"{OPTION}: {path} must hold a JSON object with X1 and X2")
    try:
        InductionLaw.from_json(path)
    except DynamicsError as error:
        raise ConfigError(f"{OPTION}: {error.message}") from None
    _check_optional(record)
    return record


def load_law(path):
    """The induction law of a checked calibration.json, carrying its ``coil_flux`` (if any)
    for coil.inductance_model = "calibration"."""
    from dynamics import InductionLaw

    from mrcal.calibration.inductance import carrying_coil_flux

    record = load_calibration(path)
    return carrying_coil_flux(InductionLaw.from_json(path), record.get("coil_flux"))

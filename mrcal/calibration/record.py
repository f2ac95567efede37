"""Reading a calibration.json given by the user (``--calibration FILE``), strictly.

The file is checked before anything is computed or written: a regular file of bounded size (a
FIFO or a device is never opened), UTF-8 JSON, an object whose X1, X2 the run-up loader accepts
(dynamics.InductionLaw.from_json), whose optional tables have the types mrcal writes, and whose
tabulated law (a nonlinear calibration) is checked field by field: JSON numbers only (no text,
booleans or null), the shapes of the table, finite values within physical ranges, and the
monotonicity the law needs. X1, X2 are checked beside a table too. The interpolant itself is
dynamics.film.law's; this module only refuses what it should never be given.
"""

import json
import logging
import math
from pathlib import Path

from mrcal.errors import ConfigError
from mrcal.io.user_file import read_small_text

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


# a tabulated law (the FEM table of a nonlinear calibration): entry -> (dimensions, unit,
# physical range (low, high], what it is). The ranges are sanity bounds far beyond any damper
# (a 100 mm film, 10^4 A, 10 T where steels saturate near 2 T): a table outside them was
# tampered with or scaled by mistake
TABLE_ENTRIES = {
    "film_thickness_m": (1, "m", (0.0, 0.1), "film thickness"),
    "current_A": (1, "A", (0.0, 1e4), "current"),
    "B_T": (2, "T", (0.0, 10.0), "mean film induction"),
    "B_per_A_at_zero_current_T_per_A": (1, "T/A", (0.0, 1e3), "permeance B / I at I -> 0"),
}


def _numbers(where, value, dimensions):
    """``value`` as a float array of ``dimensions`` dimensions of JSON numbers (no text, no
    booleans, no null), else ConfigError."""
    import numpy as np

    def flat(v, depth):
        if depth == 0:
            if not _is_number(v):
                raise ConfigError(f"{OPTION}: '{where}' must hold finite numbers, got {v!r}")
            return float(v)
        if not isinstance(v, list) or not v:
            raise ConfigError(f"{OPTION}: '{where}' must be a non-empty "
                              f"{'list' if dimensions == 1 else 'list of lists'} of numbers")
        return [flat(item, depth - 1) for item in v]

    rows = flat(value, dimensions)
    if dimensions == 2 and len({len(row) for row in rows}) != 1:
        raise ConfigError(f"{OPTION}: '{where}' rows must all have the same length")
    return np.array(rows, dtype=float)


def _check_tabulated(table):
    """Every field of a ``tabulated_law``: types, shapes, finite, physical ranges and the
    monotonicity of the table (films and currents increasing, B increasing with the current
    and B / I decreasing as the film thickens)."""
    import numpy as np

    if not isinstance(table, dict):
        raise ConfigError(f"{OPTION}: 'tabulated_law' must be a JSON object")
    arrays = {}
    for name, (dimensions, unit, (low, high), what) in TABLE_ENTRIES.items():
        where = f"tabulated_law.{name}"
        if name not in table:
            raise ConfigError(f"{OPTION}: '{where}' is missing")
        values = arrays[name] = _numbers(where, table[name], dimensions)
        if not (np.all(values > low) and np.all(values <= high)):
            raise ConfigError(f"{OPTION}: '{where}': every {what} must lie in ({low:g}, "
                              f"{high:g}] {unit}, got {values.min():g} to {values.max():g}")
    h, i = arrays["film_thickness_m"], arrays["current_A"]
    b, p0 = arrays["B_T"], arrays["B_per_A_at_zero_current_T_per_A"]
    for name, values in (("film_thickness_m", h), ("current_A", i)):
        if not np.all(np.diff(values) > 0):
            raise ConfigError(f"{OPTION}: 'tabulated_law.{name}' must be strictly increasing")
    if b.shape != (i.size, h.size) or p0.shape != h.shape:
        raise ConfigError(f"{OPTION}: 'tabulated_law.B_T' has shape {b.shape} and "
                          f"'B_per_A_at_zero_current_T_per_A' {p0.shape}; expected "
                          f"({i.size}, {h.size}) and ({h.size},) for {i.size} currents x "
                          f"{h.size} films")
    if np.any(np.diff(b, axis=0) <= 0):
        raise ConfigError(f"{OPTION}: 'tabulated_law.B_T' must increase with the current at "
                          "every film")
    if np.any(np.diff(np.vstack((p0, b / i[:, None])), axis=1) >= 0):
        raise ConfigError(f"{OPTION}: 'tabulated_law.B_T' / current must decrease as the film "
                          "thickens")


def _check_film_range(record):
    span = record.get("sweep", {}).get("film_thickness_range_m")
    if span is None:
        return
    if not (len(span) == 2 and all(_is_number(v) for v in span) and 0 < span[0] < span[1]):
        raise ConfigError(f"{OPTION}: 'sweep.film_thickness_range_m' must be [thinnest, "
                          f"thickest] with 0 < thinnest < thickest, got {span!r}")


def film_range(record):
    """The calibrated films ``(thinnest, thickest)`` of a checked record, m, or None."""
    span = record.get("sweep", {}).get("film_thickness_range_m")
    if span is None and "tabulated_law" in record:
        films = record["tabulated_law"]["film_thickness_m"]
        span = (films[0], films[-1])
    return None if span is None else (float(span[0]), float(span[1]))


def warn_outside_film_range(record, clearance, key="damper.clearance"):
    """A one-line warning when the damper clearance ``clearance`` (m) lies outside the films
    the calibration was computed for (the law is then extrapolated)."""
    span = film_range(record)
    if span is not None and not span[0] <= clearance <= span[1]:
        logging.getLogger("mrcal").warning(
            "%s = %g mm lies outside the films of the calibration file [%g, %g] mm: its "
            "induction law is extrapolated", key, clearance * 1e3, span[0] * 1e3,
            span[1] * 1e3)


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
    check_record(record)
    try:
        InductionLaw.from_json(path)
    except DynamicsError as error:
        raise ConfigError(f"{OPTION}: {error.message}") from None
    return record


def check_record(record, option=OPTION):
    """Every field of a calibration record (the content of a calibration.json) that mrcal
    reads: X1, X2 (beside a table too: its linear fit), the optional tables and the tabulated
    law; ConfigError naming ``option`` and the field."""
    from dynamics import DynamicsError
    from dynamics.film.law import PaperLaw

    if not isinstance(record, dict):
        raise ConfigError(f"{option}: a calibration record is a JSON object with X1 and X2, "
                          f"got {type(record).__name__}")
    for name in ("X1", "X2"):
        if name not in record:
            raise ConfigError(f"{option}: '{name}' is missing")
        if not _is_number(record[name]):
            raise ConfigError(f"{option}: '{name}' must be a finite number, got "
                              f"{record[name]!r}")
    try:
        PaperLaw(X1=float(record["X1"]), X2=float(record["X2"]))
    except DynamicsError as error:
        raise ConfigError(f"{option}: '{error.field}' {error.message}") from None
    _check_optional(record)
    _check_film_range(record)
    if "tabulated_law" in record:
        _check_tabulated(record["tabulated_law"])


def load_law(path):
    """The induction law of a checked calibration.json, carrying its ``coil_flux`` (if any)
    for coil.inductance_model = "calibration"."""
    from dynamics import InductionLaw

    from mrcal.calibration.inductance import carrying_coil_flux

    record = load_calibration(path)
    return carrying_coil_flux(InductionLaw.from_json(path), record.get("coil_flux"))

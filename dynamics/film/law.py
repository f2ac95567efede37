"""Induction laws of the damper coil: the mean film induction B(h, I), T.

Two members of one family (:class:`InductionLaw`), both vectorised over h and I with a method
``B(h, current)`` (and its alias ``induction``):

* :class:`PaperLaw` ``B = I / (X1 + X2 h)``, the paper's form (docs/theory.md §2). The fit of the
  paper (section 4) prints X1 = 0.3431 A/T and X2 = 0.6681 "A/(T m)"; with h in metres that X2
  would make B independent of h, so the project reads it per millimetre:
  X2 = 0.6681 A/(T mm) = 668.1 A/(T m). ``InductionLaw(X1=..., X2=...)`` builds one.
* :class:`TabulatedLaw`, the FEM table B(h, I) of a nonlinear (saturating) calibration,
  interpolated smoothly and monotonically (see its docstring).

``InductionLaw.from_json(path)`` returns whichever the calibration.json holds: the tabulated
law when the file has a ``tabulated_law`` (mrcal writes one only for ``materials.model =
"nonlinear"``, where the paper's form is only valid at low field), else the paper form from the
top-level X1, X2.
"""

from __future__ import annotations

import json
import math
import pathlib
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from dynamics.errors import DynamicsError
from dynamics.film.compiled_laws import LAW_PAPER, LAW_TABLE, CompiledForm

PAPER_X1 = 0.3431
"""The paper's X1, A/T (its fit after eq. 19): the one source of this constant in mrcal."""

PAPER_X2_PRINTED = 0.6681
"""The paper's X2 as printed, "A T^-1 m^-1"; read per millimetre (docs/theory.md §2)."""

PAPER_X2 = PAPER_X2_PRINTED * 1e3
"""The paper's X2 read per millimetre, in SI: 0.6681 A/(T mm) = 668.1 A/(T m)."""


def _read_record(path):
    """The JSON object of a calibration.json, else DynamicsError("calibration")."""
    path = pathlib.Path(path)
    try:
        data = json.loads(path.read_text())
    except (OSError, ValueError) as error:  # missing, a directory, not UTF-8, malformed
        raise DynamicsError("calibration", f"cannot read {path}: {error}") from None
    if not isinstance(data, dict):
        raise DynamicsError("calibration", f"{path}: expected a JSON object with X1 and X2, "
                            f"got {type(data).__name__}")
    return data


class InductionLaw:
    """The family of induction laws B(h, I); ``InductionLaw(X1=..., X2=...)`` is a PaperLaw.

    Members give ``B(h, current)`` (T; h in m, current in A, broadcast, vectorised),
    ``induction`` (the same), and ``summary()`` (a JSON-ready description).
    """

    def __new__(cls, *args, **kwargs):
        if cls is InductionLaw:  # the historical constructor: the paper's form
            return PaperLaw(*args, **kwargs)
        return super().__new__(cls)

    @classmethod
    def from_json(cls, path: str | pathlib.Path) -> "InductionLaw":
        """The law a calibration.json holds: its ``tabulated_law`` if present, else X1, X2.

        Raises
        ------
        DynamicsError
            ``field`` "calibration", naming ``path``, when the file cannot be read or the law in
            it is incomplete or out of range.
        """
        if "tabulated_law" in _read_record(path):
            return TabulatedLaw.from_json(path)
        return PaperLaw.from_json(path)

    def induction(self, h: ArrayLike, current: ArrayLike) -> np.ndarray:
        """Alias of ``B(h, current)``: mean film induction, T."""
        return self.B(h, current)

    def compiled(self) -> CompiledForm | None:
        """How the damper kernel evaluates this law (a
        :class:`~dynamics.film.compiled_laws.CompiledForm`), or None: a law without a compiled
        form runs on the damper's generic path. A subclass that changes ``B`` must return None
        or its own form (the built-in ones do so when ``B`` is overridden)."""
        return None

    @staticmethod
    def paper() -> "PaperLaw":
        """The paper's fit as a PaperLaw: X1 = 0.3431 A/T, X2 = 668.1 A/(T m)."""
        return PaperLaw(X1=PAPER_X1, X2=PAPER_X2)


@dataclass(frozen=True)
class PaperLaw(InductionLaw):
    """B = I / (X1 + X2 h): the magnetic circuit as a steel part X1 and a film part X2 h.

    Parameters
    ----------
    X1 : float
        Reluctance-like constant of the steel path and leakage, A/T (> 0).
    X2 : float
        Film term per metre of film thickness, A/(T m) (>= 0).
    """

    X1: float
    X2: float

    def __post_init__(self):
        for name in ("X1", "X2"):
            value = getattr(self, name)
            if not isinstance(value, (int, float)) or not math.isfinite(value):
                raise DynamicsError(name, f"must be a finite number, got {value!r}")
        if self.X1 <= 0:
            raise DynamicsError("X1", f"must be positive (A/T), got {self.X1}")
        if self.X2 < 0:
            raise DynamicsError("X2", f"must be non-negative (A/(T m)), got {self.X2}")

    @classmethod
    def paper(cls) -> "PaperLaw":
        """The paper's fit, X2 read per millimetre: X1 = 0.3431 A/T, X2 = 668.1 A/(T m)."""
        return PaperLaw(X1=PAPER_X1, X2=PAPER_X2)

    @classmethod
    def from_json(cls, path: str | pathlib.Path) -> "PaperLaw":
        """Read the top-level "X1" (A/T) and "X2" (A/(T m)) of a calibration.json.

        Always the paper form (a tabulated law in the file is ignored; see
        InductionLaw.from_json for whichever the file holds).

        Raises
        ------
        DynamicsError
            ``field`` "calibration", naming ``path``, when the file cannot be read, is not a JSON
            object, or X1 or X2 is missing, not a number or out of range (X1 > 0, X2 >= 0,
            finite).
        """
        data = _read_record(path)
        for name in ("X1", "X2"):
            if name not in data:
                raise DynamicsError("calibration", f"{path}: {name} missing")
            if isinstance(data[name], bool) or not isinstance(data[name], (int, float)):
                raise DynamicsError("calibration", f"{path}: {name} must be a number, "
                                    f"got {data[name]!r}")
        try:
            return PaperLaw(X1=float(data["X1"]), X2=float(data["X2"]))
        except DynamicsError as error:
            raise DynamicsError("calibration", f"{path}: {error}") from None

    def B(self, h: ArrayLike, current: ArrayLike) -> np.ndarray:
        """Mean induction in the film, T.

        Parameters
        ----------
        h : float or ndarray
            Film thickness, m (>= 0).
        current : float or ndarray
            Coil current, A; broadcast against ``h``. Its sign is the sign of B.

        Returns
        -------
        float or ndarray
            Induction, T, of the broadcast shape.
        """
        return np.asarray(current, dtype=float) / (self.X1 + self.X2 * np.asarray(h, dtype=float))

    def compiled(self) -> CompiledForm | None:
        """The kernel's form (LAW_PAPER: X1, X2), or None for a subclass that changes ``B``."""
        if type(self).B is not PaperLaw.B:
            return None
        return CompiledForm(LAW_PAPER, np.array([self.X1, self.X2], dtype=float))

    def summary(self) -> dict:
        """JSON-ready description: the constants (SI, units in the keys); no ``kind`` key,
        so the summaries written before the tabulated law existed read the same."""
        return {"X1_A_per_T": self.X1, "X2_A_per_T_m": self.X2}


def _pchip_slopes(x, y):
    """Fritsch-Carlson (PCHIP) node slopes of y(x) along axis 0, for any trailing shape.

    x : ndarray, shape (K,), increasing; y : ndarray, shape (K, ...). The same slopes as
    scipy.interpolate.PchipInterpolator, computed for many curves at once.
    """
    dx = np.diff(x).reshape((-1,) + (1,) * (y.ndim - 1))
    delta = np.diff(y, axis=0) / dx
    d = np.zeros_like(y)
    if len(x) == 2:
        d[:] = delta[0]
        return d
    w1, w2 = 2 * dx[1:] + dx[:-1], dx[1:] + 2 * dx[:-1]
    same = (delta[:-1] * delta[1:]) > 0
    with np.errstate(divide="ignore", invalid="ignore"):
        harmonic = (w1 + w2) / (w1 / delta[:-1] + w2 / delta[1:])
    d[1:-1] = np.where(same, harmonic, 0.0)
    for end, (h0, h1, d0, d1) in ((0, (dx[0], dx[1], delta[0], delta[1])),
                                  (-1, (dx[-1], dx[-2], delta[-1], delta[-2]))):
        edge = ((2 * h0 + h1) * d0 - h0 * d1) / (h0 + h1)
        edge = np.where(np.sign(edge) != np.sign(d0), 0.0, edge)
        edge = np.where((np.sign(d0) != np.sign(d1)) & (np.abs(edge) > 3 * np.abs(d0)),
                        3 * d0, edge)
        d[end] = edge
    return d


def _hermite(x, y, d, t, cols=None):
    """Cubic Hermite interpolant of node values y and slopes d (axis 0) at t, shape (N,).

    y, d : shape (K, m), m curves. ``cols`` None: every curve at every t -> (N, m); else the
    curve ``cols[n]`` at ``t[n]`` -> (N,).
    """
    k = np.clip(np.searchsorted(x, t, side="right") - 1, 0, len(x) - 2)
    dx = x[k + 1] - x[k]
    s = (t - x[k]) / dx
    if cols is None:
        y0, y1, d0, d1 = y[k], y[k + 1], d[k], d[k + 1]
        s, dx = s[:, None], dx[:, None]
    else:
        y0, y1, d0, d1 = y[k, cols], y[k + 1, cols], d[k, cols], d[k + 1, cols]
    h00, h10 = (1 + 2 * s) * (1 - s) ** 2, s * (1 - s) ** 2
    h01, h11 = s * s * (3 - 2 * s), s * s * (s - 1)
    return h00 * y0 + h10 * dx * d0 + h01 * y1 + h11 * dx * d1


MONOTONE_CHECK_POINTS = 16  # per current interval: the check that the films stay ordered


class TabulatedLaw(InductionLaw):
    """B(h, I) interpolated in a FEM table: the induction law of a saturating circuit.

    In I, at each film node, a monotone cubic (PCHIP) of B through the nodes 0 and the swept
    currents. The table has a row at I -> 0, the linear solve with the initial permeabilities
    (B / I there, T/A), which sets the slope at I = 0, so the linear model's B = I / (X1 + X2 h)
    is exact at low current. Beyond the largest swept current B continues along its tangent
    there (the differential permeance of the saturated circuit), every film by the same
    relative slope, the least of theirs at that current, so that they stay ordered. B is odd in
    I (the sign of I is the sign of B).

    Then in h, at that current, the reluctance-like R = I / B (A/T), linear between the film
    nodes (exactly linear in h in the paper's form). Outside the swept films R continues along
    its end segment: the paper's form B = I / (X1' + X2' h) through the two edge films (a run-up
    film can leave the swept range near contact); R must stay positive down to h = 0, which the
    constructor checks.

    Why this scheme: it keeps a monotone table monotone without a check on a grid. B(h, I) is
    1 / ((1 - s) / B_j(I) + s / B_j+1(I)) between the films j, j+1, so it rises with I wherever
    every film's PCHIP does, which PCHIP guarantees for rising data; it falls with h wherever the
    films' curves B_j(I) stay ordered, which the constructor checks between the currents (a
    cubic in h, as before, could overshoot between films, and the mixed product had to be
    checked on a fine grid, which refused valid coarse tables). The kernel evaluates the same
    interpolant (:mod:`dynamics.film.compiled_laws`).

    Parameters
    ----------
    film_thickness : sequence of float, shape (n_h,)
        Film thicknesses, m, strictly increasing, > 0.
    current : sequence of float, shape (n_i,)
        Swept coil currents, A, strictly increasing, > 0.
    induction : array, shape (n_i, n_h)
        Mean film induction |B|, T, at ``current[i]`` and ``film_thickness[j]``.
    linear_permeance : sequence of float, shape (n_h,)
        B / I at I -> 0 (the linear solve with the initial permeabilities), T/A.
    """

    def __init__(self, film_thickness, current, induction, linear_permeance):
        h = np.asarray(film_thickness, dtype=float)
        i = np.asarray(current, dtype=float)
        b = np.asarray(induction, dtype=float)
        p0 = np.asarray(linear_permeance, dtype=float)
        self._check_table(h, i, b, p0)
        self.film_thickness, self.current, self.induction = h, i, b
        self.linear_permeance = p0
        self._i_nodes = np.concatenate(([0.0], i))
        self._b = np.vstack((np.zeros_like(h), b))                   # (n_i + 1, n_h), T
        self._db = _pchip_slopes(self._i_nodes, self._b)            # dB/dI, T/A
        # at I = 0 the slope is the linear limit (initial permeabilities), kept within
        # PCHIP's monotone bound of 3 x the first secant
        self._db[0] = np.minimum(p0, 3.0 * b[0] / i[0])
        # beyond the largest current every film's B grows by one relative slope, the least of
        # the films' there: the films stay ordered (their own end tangents would cross)
        top = self._i_nodes[-1]
        growth = max(float(np.min(self._db[-1] * top / self._b[-1])), 0.0)
        self._beyond = growth * self._b[-1] / top                    # dB/dI beyond, T/A
        self._check_extrapolation()
        self._check_ordered()

    # -- checks

    @staticmethod
    def _check_table(h, i, b, p0):
        def fail(message):
            raise DynamicsError("tabulated_law", message)
        if h.ndim != 1 or i.ndim != 1 or h.size < 2 or i.size < 1:
            fail("needs at least 2 film thicknesses and 1 current")
        if b.shape != (i.size, h.size) or p0.shape != h.shape:
            fail(f"B table of shape {b.shape} and linear row of shape {p0.shape} do not match "
                 f"{i.size} currents x {h.size} films")
        for name, v in (("film thickness", h), ("current", i)):
            if not (np.all(np.isfinite(v)) and v[0] > 0 and np.all(np.diff(v) > 0)):
                fail(f"{name}s must be positive, finite and strictly increasing")
        if not (np.all(np.isfinite(b)) and np.all(b > 0) and np.all(np.isfinite(p0))
                and np.all(p0 > 0)):
            fail("the inductions must be positive and finite")
        permeance = np.vstack((p0, b / i[:, None]))
        if np.any(np.diff(permeance, axis=1) >= 0):
            fail("B must decrease as the film thickens at every current")
        if np.any(np.diff(b, axis=0) <= 0):
            fail("B must increase with the current at every film")

    def _check_extrapolation(self):
        i = np.concatenate((self._i_nodes, [1.5 * self._i_nodes[-1]]))
        r = self._reluctance_curves(i)
        h = self.film_thickness
        if np.any(r[:, 0] - (r[:, 1] - r[:, 0]) / (h[1] - h[0]) * h[0] <= 0):
            raise DynamicsError("tabulated_law", "the edge segment of I/B reaches zero before "
                                "h = 0: the table cannot be extended to thin films")

    def _check_ordered(self):
        """B_j(I) > B_j+1(I) between the currents too: then B falls with h everywhere (the
        table's own rows are checked by _check_table)."""
        s = np.linspace(0.0, 1.0, MONOTONE_CHECK_POINTS + 1)[1:-1]
        nodes = self._i_nodes
        inner = (nodes[:-1, None] + np.diff(nodes)[:, None] * s).ravel()
        beyond = nodes[-1] * np.array([1.5, 2.0])
        if np.any(np.diff(self._films_at(np.concatenate((inner, beyond))), axis=1) >= 0):
            raise DynamicsError("tabulated_law", "the interpolated B(h, I) is not monotone: "
                                "the curves B(I) of two neighbouring films cross between the "
                                "swept currents")

    # -- evaluation

    def _films_at(self, magnitude):
        """B at every film node for the currents ``magnitude`` >= 0, shape (U,): (U, n_h), T."""
        top = self._i_nodes[-1]
        inside = _hermite(self._i_nodes, self._b, self._db, np.minimum(magnitude, top))
        beyond = self._b[-1] + self._beyond * (magnitude - top)[:, None]
        return np.where((magnitude > top)[:, None], beyond, inside)

    def _reluctance_curves(self, magnitude):
        """I / B at the film nodes for each current, (U, n_h), A/T; at I = 0 the limit
        1 / (dB/dI at 0)."""
        b = self._films_at(magnitude)
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.where(magnitude[:, None] > 0, magnitude[:, None] / b, 1.0 / self._db[0])

    def B(self, h: ArrayLike, current: ArrayLike) -> np.ndarray:
        """Mean induction in the film, T.

        Parameters
        ----------
        h : float or ndarray
            Film thickness, m.
        current : float or ndarray
            Coil current, A; broadcast against ``h``. Its sign is the sign of B.

        Returns
        -------
        float or ndarray
            Induction, T, of the broadcast shape.
        """
        h, current = np.broadcast_arrays(np.asarray(h, dtype=float),
                                         np.asarray(current, dtype=float))
        shape, h, current = h.shape, h.ravel(), current.ravel()
        # the run-up asks for a few currents at many films: interpolate in I once per current
        magnitude, which = np.unique(np.abs(current), return_inverse=True)
        r = self._reluctance_curves(magnitude)
        x = self.film_thickness
        j = np.clip(np.searchsorted(x, h, side="right") - 1, 0, x.size - 2)
        r0, r1 = r[which, j], r[which, j + 1]
        reluctance = r0 + (r1 - r0) * ((h - x[j]) / (x[j + 1] - x[j]))
        result = (current / reluctance).reshape(shape)
        return result[()] if result.ndim == 0 else result

    def compiled(self) -> CompiledForm | None:
        """The kernel's form of this law (:mod:`dynamics.film.compiled_laws`, LAW_TABLE), or
        None for a subclass that changes ``B``."""
        if type(self).B is not TabulatedLaw.B:
            return None
        n_h, n_i = self.film_thickness.size, self._i_nodes.size
        data = np.concatenate(([n_h, n_i], self.film_thickness, self._i_nodes,
                               self._b.ravel(), self._db.ravel(), self._beyond))
        return CompiledForm(LAW_TABLE, data)

    # -- records

    def table(self) -> dict:
        """The table as calibration.json's ``tabulated_law`` (SI, units in the keys)."""
        return {"film_thickness_m": self.film_thickness.tolist(),
                "current_A": self.current.tolist(),
                "B_T": self.induction.tolist(),
                "B_per_A_at_zero_current_T_per_A": self.linear_permeance.tolist(),
                "layout": "B_T[i][j] at current_A[i] and film_thickness_m[j]",
                "interpolation": "PCHIP of B in I per film from B = 0 with the I -> 0 row's "
                                 "slope, then I/B linear in h between the films; outside the "
                                 "films: the end segment of I/B; above the largest current: "
                                 "B grows by the films' least relative slope there "
                                 "(dynamics/film/law.py)"}

    @classmethod
    def from_table(cls, table: dict) -> "TabulatedLaw":
        """From a ``tabulated_law`` mapping (see table()); DynamicsError if incomplete."""
        keys = ("film_thickness_m", "current_A", "B_T", "B_per_A_at_zero_current_T_per_A")
        if not isinstance(table, dict) or any(k not in table for k in keys):
            raise DynamicsError("tabulated_law", f"needs the entries {', '.join(keys)}")
        try:
            arrays = [np.asarray(table[k], dtype=float) for k in keys]
        except (TypeError, ValueError):
            raise DynamicsError("tabulated_law", "its entries must be numbers") from None
        return cls(*arrays)

    @classmethod
    def from_json(cls, path: str | pathlib.Path) -> "TabulatedLaw":
        """The ``tabulated_law`` of a calibration.json (DynamicsError "calibration" if none)."""
        data = _read_record(path)
        if "tabulated_law" not in data:
            raise DynamicsError("calibration", f"{path}: no tabulated_law (a linear calibration)")
        try:
            return cls.from_table(data["tabulated_law"])
        except DynamicsError as error:
            raise DynamicsError("calibration", f"{path}: {error}") from None

    def summary(self) -> dict:
        """JSON-ready description: the kind, the ranges and the table itself."""
        return {"kind": "tabulated",
                "film_thickness_range_m": [float(self.film_thickness[0]),
                                           float(self.film_thickness[-1])],
                "current_range_A": [0.0, float(self.current[-1])], "table": self.table()}

    def __repr__(self):
        return (f"TabulatedLaw({self.film_thickness.size} films "
                f"{self.film_thickness[0] * 1e3:g}-{self.film_thickness[-1] * 1e3:g} mm x "
                f"{self.current.size} currents up to {self.current[-1]:g} A)")

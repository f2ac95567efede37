"""The coil's flux linkage and inductance at every position and current of a sweep.

Each sweep position asks fem for the coil's Psi(I), Psi / I and dPsi / dI at each current it
solved (fem.coil_inductance, docs/theory.md §11.3), inside the worker that solved it, so that
the problem (its large arrays) never crosses a process boundary. With linear materials the
differential inductance equals the apparent one exactly (dPsi/dI = f1 . K^-1 f1 = Psi(1 A)),
so no second factorisation is made, and Psi is integrated once and scaled (its fields are).
A planar model gives everything per metre of the cut's depth (Wb/m, H/m); an axisymmetric one
for the whole ring (Wb, H).
"""

from dataclasses import dataclass

import numpy as np

from fem import CoilInductance, coil_inductance
from fem.inductance import flux_linkage


def position_inductance(problem, fields):
    """fem.CoilInductance of ``problem`` at each current (A) of ``fields`` (FieldSolutions)."""
    currents = np.array(sorted(fields))
    if not problem.is_linear:
        return coil_inductance(problem, currents, fields)
    # linear fields are one field scaled (MagnetostaticProblem.solve_currents): so is Psi
    inductance = flux_linkage(problem, fields[currents[0]]) / currents[0]
    return CoilInductance(currents, inductance * currents, np.full(currents.size, inductance),
                          np.full(currents.size, inductance), problem.formulation.per_unit_length)


@dataclass(frozen=True)
class SweepInductance:
    """Psi, Psi / I and dPsi / dI of the coil at every position (rows) and current (columns).

    Attributes
    ----------
    formulation : str
        "planar" or "axisymmetric".
    per_unit_length : bool
        True for the planar cut: values per metre of its depth (Wb/m, H/m); else Wb and H.
    position : str
        What the rows are: "eccentricity_m" (the eccentric sweep) or "clearance_m".
    positions_m : ndarray, shape (n_positions,)
    current_A : ndarray, shape (n_currents,)
    flux_linkage_Wb, apparent_H, differential_H : ndarray, shape (n_positions, n_currents)
        The whole winding's (all coil regions in series) flux linkage and inductances.
    """

    formulation: str
    per_unit_length: bool
    position: str
    positions_m: np.ndarray
    current_A: np.ndarray
    flux_linkage_Wb: np.ndarray
    apparent_H: np.ndarray
    differential_H: np.ndarray

    @classmethod
    def of(cls, positions, position="eccentricity_m"):
        """From the PositionResults of a sweep (each with its ``inductance``)."""
        rows = [p.inductance for p in positions]
        first = rows[0]
        return cls("planar" if first.per_unit_length else "axisymmetric",
                   bool(first.per_unit_length), position,
                   np.array([p.eccentricity for p in positions]), np.asarray(first.current_A),
                   *(np.array([getattr(r, k) for r in rows])
                     for k in ("flux_linkage_Wb", "apparent_H", "differential_H")))

    @property
    def unit(self):
        """Unit of the inductances: "H/m" (per metre of the planar cut's depth) or "H"."""
        return "H/m" if self.per_unit_length else "H"

    @property
    def meaning(self):
        """One phrase on what the numbers are per."""
        return ("per metre of the planar cut's depth (both halves of the cut, every coil "
                "region in series)" if self.per_unit_length else
                "of the whole ring (every coil in series)")

    def at(self, k=0):
        """fem.CoilInductance of position ``k`` (0: the first, concentric or nominal)."""
        return CoilInductance(self.current_A, self.flux_linkage_Wb[k], self.apparent_H[k],
                              self.differential_H[k], self.per_unit_length)

    def record(self):
        """The ``inductance`` block of calibration.json (lists of floats)."""
        unit, flux = self.unit, "Wb/m" if self.per_unit_length else "Wb"
        return {"formulation": self.formulation, "per_unit_length": self.per_unit_length,
                "meaning": self.meaning, "position": self.position,
                "positions_m": self.positions_m.tolist(), "current_A": self.current_A.tolist(),
                "flux_linkage_Wb": self.flux_linkage_Wb.tolist(),
                "apparent_H": self.apparent_H.tolist(),
                "differential_H": self.differential_H.tolist(),
                "units": {"flux_linkage_Wb": flux, "apparent_H": unit,
                          "differential_H": unit, "rows": self.position,
                          "columns": "current_A"}}

    def columns(self):
        """One row per position and current, CSV columns with units."""
        n, m = self.flux_linkage_Wb.shape
        suffix = "_per_m" if self.per_unit_length else ""
        return {self.position: np.repeat(self.positions_m, m),
                "current_A": np.tile(self.current_A, n),
                f"flux_linkage_Wb{suffix}": self.flux_linkage_Wb.ravel(),
                f"apparent_inductance_H{suffix}": self.apparent_H.ravel(),
                f"differential_inductance_H{suffix}": self.differential_H.ravel()}

    def __repr__(self):
        first = self.at(0)
        return (f"SweepInductance({self.formulation}, {self.flux_linkage_Wb.shape[0]} positions x "
                f"{self.current_A.size} currents; first position: L = "
                f"{first.apparent_H[0]:.4g} {self.unit} at {first.current_A[0]:g} A, "
                f"{first.apparent_H[-1]:.4g} at {first.current_A[-1]:g} A)")


@dataclass(frozen=True)
class CoilFlux:
    """Psi(I) of the whole coil from the FEM, for the R-L drive (dynamics.coil), per clearance.

    Attributes
    ----------
    source : str
        Where it comes from, stated: the axisymmetric model, or the planar one times half the
        mean turn length (an estimate: the cut shows each turn twice, top and bottom).
    turns : int
        Turns of the coil model (geometry.turns) when it was computed.
    clearances_m : ndarray, shape (n_h,)
        Concentric film thicknesses of the rows, m (one row for the planar estimate).
    current_A : ndarray, shape (n + 1,)
        From 0 A.
    flux_linkage_Wb : ndarray, shape (n_h, n + 1)
        The whole winding's Psi, Wb, from 0.
    """

    source: str
    turns: int
    clearances_m: np.ndarray
    current_A: np.ndarray
    flux_linkage_Wb: np.ndarray

    @classmethod
    def axisymmetric(cls, inductance, turns):
        """From an axisymmetric SweepInductance over the clearance (its rows as they are)."""
        return cls("axisymmetric FEM, concentric, interpolated at the run-up's film between "
                   "the clearances of its sweep", int(turns), np.asarray(inductance.positions_m),
                   *cls._from_zero(inductance.current_A, inductance.flux_linkage_Wb))

    @classmethod
    def first_position(cls, inductance, clearance, turns):
        """From the first position of an axisymmetric drawing's sweep (its film ``clearance``,
        m, nominal)."""
        return cls("axisymmetric FEM of the drawing, its first position", int(turns),
                   np.array([clearance]),
                   *cls._from_zero(inductance.current_A, inductance.flux_linkage_Wb[:1]))

    @classmethod
    def planar(cls, inductance, turn_length, clearance, turns):
        """From a planar SweepInductance (per metre of depth): its concentric row (clearance
        ``clearance``, m) times half the mean turn length ``turn_length`` (m)."""
        return cls(f"planar FEM per metre of depth, concentric {clearance * 1e3:.3g} mm film, "
                   f"times half the mean turn length {turn_length:.4g} m: an estimate, the cut "
                   "shows each turn twice", int(turns), np.array([clearance]),
                   *cls._from_zero(inductance.current_A,
                                   inductance.flux_linkage_Wb[:1] * turn_length / 2.0))

    @staticmethod
    def _from_zero(currents, psi):
        psi = np.atleast_2d(psi)
        return (np.concatenate(([0.0], currents)),
                np.hstack((np.zeros((psi.shape[0], 1)), psi)))

    def at(self, clearance):
        """Psi (Wb, shape (n + 1,)) at the concentric film ``clearance`` (m).

        I / Psi is interpolated linearly in h: exact for a circuit of a steel and a film
        reluctance in series (I / Psi = (R_steel + R_film(h)) / N^2, R_film linear in h), as
        the calibrated law B = I / (X1 + X2 h) is; outside the rows, the nearest row.
        """
        if self.clearances_m.size == 1:
            return self.flux_linkage_Wb[0]
        ratio = self.current_A[1:] / self.flux_linkage_Wb[:, 1:]
        at = [np.interp(clearance, self.clearances_m, ratio[:, j]) for j in range(ratio.shape[1])]
        return np.concatenate(([0.0], self.current_A[1:] / np.array(at)))

    def record(self, clearance):
        """calibration.json's ``coil_flux`` block, with the apparent inductance at the concentric
        film ``clearance`` (m) for the summary."""
        psi = self.at(clearance)
        return {"source": self.source, "turns": self.turns,
                "clearances_m": self.clearances_m.tolist(), "current_A": self.current_A.tolist(),
                "flux_linkage_Wb": self.flux_linkage_Wb.tolist(),
                "at_clearance_m": clearance,
                "apparent_H": (psi[1:] / self.current_A[1:]).tolist(),
                "units": {"clearances_m": "m (rows)", "current_A": "A (columns, from 0)",
                          "flux_linkage_Wb": "Wb, the whole winding",
                          "apparent_H": "H, at at_clearance_m, from the second column"}}

    @classmethod
    def from_record(cls, record):
        """The CoilFlux of a ``coil_flux`` block of calibration.json."""
        return cls(record["source"], int(record["turns"]), np.asarray(record["clearances_m"]),
                   np.asarray(record["current_A"]), np.asarray(record["flux_linkage_Wb"]))


def carrying_coil_flux(law, record):
    """``law`` (a dynamics.InductionLaw) carrying a calibration's ``coil_flux`` block as
    ``law.coil_flux``, for coil.inductance_model = "calibration"; the law is otherwise unchanged
    (the attribute is outside its fields: equality, hashing and its B(h, I) ignore it)."""
    if record is not None:
        object.__setattr__(law, "coil_flux", record)
    return law

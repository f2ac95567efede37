"""The flux linkage per turn Psi(I) of a coil and its differential inductance N dPsi/dI.

Two objects with the same interface: ``flux(I)`` (Wb per turn) and ``differential(I)``
(dPsi/dI, H per turn), each for a scalar or an array of currents (A). The coil multiplies by its
turns N. A calibration's FEM Psi(I) enters as a :class:`TabulatedFluxLinkage` of its (I, Psi) rows.
"""

import dataclasses
import math

import numpy as np
from scipy.interpolate import PchipInterpolator

from dynamics.errors import DynamicsError
from dynamics.summary import Summarised


@dataclasses.dataclass(frozen=True)
class ConstantInductance(Summarised):
    """A linear coil: Psi = L I / N.

    Parameters
    ----------
    inductance : float
        Inductance L of the whole coil, H (> 0).
    turns : int
        Turns N; only sets the per-turn scale of Psi.
    """

    SUMMARY = {"inductance": "H", "turns": ""}

    inductance: float
    turns: int

    def __post_init__(self):
        if not (math.isfinite(self.inductance) and self.inductance > 0):
            raise DynamicsError("inductance", f"must be finite and > 0 H, got {self.inductance!r}")
        if not self.turns > 0:
            raise DynamicsError("turns", f"must be > 0, got {self.turns!r}")

    def flux(self, current):
        """Flux linkage per turn at ``current`` (A), Wb."""
        return self.inductance / self.turns * np.asarray(current, dtype=float)

    def differential(self, current):
        """dPsi/dI at ``current`` (A), H per turn."""
        return np.full_like(np.asarray(current, dtype=float), self.inductance / self.turns)


@dataclasses.dataclass(frozen=True)
class TabulatedFluxLinkage(Summarised):
    """Psi(I) through tabulated rows, odd in I, monotone cubic (PCHIP) between rows.

    PCHIP keeps Psi monotone and its slope continuous, so the differential inductance is
    continuous and saturates as the rows flatten. Past the last row Psi continues with the last
    row's slope (the steel is saturated there; the slope is the air path's).

    Parameters
    ----------
    currents : sequence of float
        Currents, A, strictly increasing, from 0 (shape (n,), n >= 2).
    fluxes : sequence of float
        Flux linkage per turn at each current, Wb, from 0 and strictly increasing.
    """

    SUMMARY = {"currents": "A", "fluxes": "Wb"}

    currents: tuple
    fluxes: tuple
    _spline: object = dataclasses.field(init=False, repr=False, compare=False, default=None)
    _top_slope: float = dataclasses.field(init=False, repr=False, compare=False, default=None)

    def __post_init__(self):
        i = np.asarray(self.currents, dtype=float)
        psi = np.asarray(self.fluxes, dtype=float)
        if i.ndim != 1 or i.shape != psi.shape or i.size < 2:
            raise DynamicsError("flux_table", "needs two equal-length lists of >= 2 values")
        if not (np.all(np.isfinite(i)) and np.all(np.isfinite(psi))):
            raise DynamicsError("flux_table", "values must be finite")
        if i[0] != 0 or psi[0] != 0:
            raise DynamicsError("flux_table", "must start at (0 A, 0 Wb)")
        if np.any(np.diff(i) <= 0) or np.any(np.diff(psi) <= 0):
            raise DynamicsError("flux_table", "currents and fluxes must be strictly increasing")
        object.__setattr__(self, "currents", tuple(i))
        object.__setattr__(self, "fluxes", tuple(psi))
        # mirrored rows make Psi odd, so dPsi/dI is continuous through I = 0
        spline = PchipInterpolator(np.concatenate((-i[:0:-1], i)),
                                   np.concatenate((-psi[:0:-1], psi)), extrapolate=False)
        object.__setattr__(self, "_spline", spline)
        object.__setattr__(self, "_top_slope", float(spline(i[-1], 1)))

    def flux(self, current):
        """Flux linkage per turn at ``current`` (A), Wb."""
        i = np.asarray(current, dtype=float)
        inside = np.clip(i, -self.currents[-1], self.currents[-1])
        return self._spline(inside) + self._top_slope * (i - inside)

    def differential(self, current):
        """dPsi/dI at ``current`` (A), H per turn (the last row's slope beyond the table)."""
        if np.ndim(current) == 0:  # the chain's right-hand side: one scalar per call
            current = float(current)
            return self._top_slope if abs(current) >= self.currents[-1] else float(
                self._spline(current, 1))
        i = np.asarray(current, dtype=float)
        inside = np.clip(i, -self.currents[-1], self.currents[-1])
        return np.where(np.abs(i) >= self.currents[-1], self._top_slope, self._spline(inside, 1))

"""Yield-stress laws tau_y(B) of an MR fluid: the extension point of the damper's fluid.

A yield-stress law is an object with ``tau_y(B) -> Pa`` for an induction B in T (any array shape,
the sign of B irrelevant) and a ``name``; :class:`dynamics.ShortMRDamper` takes one as
``yield_stress`` (default: :class:`QuadraticYieldStress` of its ``k_tau``, the paper's law). It
combines with any induction law with ``B(h, current)`` (:class:`dynamics.InductionLaw` or a
tabulated one): the damper evaluates tau_y(B(h, I)), so both the induction and the yield stress
may saturate (docs/theory.md §3.5, §8). A law with a ``compiled()`` method that returns a
:class:`~dynamics.film.compiled_laws.CompiledForm` runs in the damper's compiled kernel (both
built-in laws do); any other runs on the damper's generic path.
"""

from __future__ import annotations

import dataclasses

import numpy as np
from numpy.typing import ArrayLike

from dynamics.errors import DynamicsError
from dynamics.film.compiled_laws import STRESS_QUADRATIC, STRESS_TABLE, CompiledForm
from dynamics.summary import Summarised


@dataclasses.dataclass(frozen=True)
class QuadraticYieldStress(Summarised):
    """tau_y = k_tau B^2, the paper's law (no saturation).

    Parameters
    ----------
    k_tau : float
        Pa/T^2 (>= 0).
    """

    SUMMARY = {"name": "", "k_tau": "Pa_per_T2"}

    k_tau: float
    name = "quadratic"

    def __post_init__(self):
        value = self.k_tau
        if isinstance(value, bool) or not isinstance(value, (int, float, np.floating,
                                                             np.integer)) \
                or not np.isfinite(value) or value < 0:
            raise DynamicsError("k_tau", f"must be a finite number >= 0, got {value!r}")

    def tau_y(self, B: ArrayLike) -> np.ndarray:
        """Yield stress, Pa, for the induction ``B`` (T, array)."""
        return self.k_tau * B * B

    def compiled(self) -> CompiledForm | None:
        """The kernel's form (STRESS_QUADRATIC: k_tau), None for a subclass that changes tau_y."""
        if type(self).tau_y is not QuadraticYieldStress.tau_y:
            return None
        return CompiledForm(STRESS_QUADRATIC, np.array([float(self.k_tau)]))


@dataclasses.dataclass(frozen=True)
class TabulatedYieldStress(Summarised):
    """tau_y(|B|) linear between the rows of a table, constant beyond its last row (saturation).

    Parameters
    ----------
    inductions : tuple of float
        |B| at the rows, T, strictly increasing, the first 0.
    stresses : tuple of float
        tau_y at the rows, Pa (>= 0, the first 0: no yield stress without a field).
    name : str
        The fluid's name, for the summary.
    """

    SUMMARY = {"name": "", "inductions": "T", "stresses": "Pa"}

    inductions: tuple
    stresses: tuple
    name: str = "table"

    def __post_init__(self):
        b = np.asarray(self.inductions, dtype=float)
        tau = np.asarray(self.stresses, dtype=float)
        if b.ndim != 1 or b.shape != tau.shape or b.size < 2:
            raise DynamicsError("yield_stress_table", f"needs two tables of one length >= 2, "
                                f"got {b.size} inductions and {tau.size} stresses")
        if not (np.isfinite(b).all() and np.isfinite(tau).all()):
            raise DynamicsError("yield_stress_table", "must be finite")
        if b[0] != 0.0 or tau[0] != 0.0:
            raise DynamicsError("yield_stress_table", f"must start at B = 0 T with tau_y = 0 Pa, "
                                f"got ({b[0]} T, {tau[0]} Pa)")
        if np.any(np.diff(b) <= 0) or np.any(tau < 0):
            raise DynamicsError("yield_stress_table", "inductions must increase strictly and "
                                "stresses be >= 0")
        object.__setattr__(self, "inductions", tuple(float(x) for x in b))
        object.__setattr__(self, "stresses", tuple(float(x) for x in tau))

    def tau_y(self, B: ArrayLike) -> np.ndarray:
        """Yield stress, Pa, for the induction ``B`` (T, array): linear in the table, the last
        value beyond it."""
        return np.interp(np.abs(B), self.inductions, self.stresses)

    def compiled(self) -> CompiledForm | None:
        """The kernel's form (STRESS_TABLE: n, the inductions, the stresses), None for a subclass
        that changes tau_y."""
        if type(self).tau_y is not TabulatedYieldStress.tau_y:
            return None
        return CompiledForm(STRESS_TABLE, np.concatenate(([len(self.inductions)],
                                                          self.inductions, self.stresses)))


def _mrf_132dg_kPa(b):
    """LORD MRF-132DG: tau_y(B) = 52.962 B^4 - 176.51 B^3 + 158.79 B^2 + 13.708 B + 0.1442 kPa,
    the fit of the yield stress against the flux density in the fluid that combines the two
    graphs of LORD's MRF-132DG product bulletin (yield stress vs. field strength H, and the
    fluid's B-H curve), as published by Nguyen and Choi (Smart Materials and Structures 18,
    2009, MR damper design with MRF-132DG). It rises to 50 kPa at 1.2 T (the bulletin's
    saturation, about 48-50 kPa) and is held there beyond.

    Provenance UNVERIFIED: a search of the sources available to the project found neither these
    coefficients nor that paper nor the bulletin's graphs; it found only the manufacturer's
    general statement that its iron-based fluids reach 50-100 kPa at 150-250 kA/m, which the
    curve's 50 kPa saturation agrees with. Treat the curve as a plausible commercial-class
    fluid, not as the measured MRF-132DG, until it is checked against the bulletin."""
    return 52.962 * b**4 - 176.51 * b**3 + 158.79 * b**2 + 13.708 * b + 0.1442


MRF_132DG_INDUCTIONS_T = (0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0, 1.1, 1.2)
"""Rows of the built-in MRF-132DG table, T (saturated above 1.2 T)."""

MRF_132DG_VISCOSITY = 0.112
"""Plastic viscosity of LORD MRF-132DG at 40 C, Pa s (product bulletin: 0.112 +- 0.02 Pa s,
the slope between shear rates 500 and 800 1/s; unverified like the curve, see
:func:`_mrf_132dg_kPa`)."""


def mrf_132dg() -> TabulatedYieldStress:
    """The built-in yield-stress table of LORD MRF-132DG (see :func:`_mrf_132dg_kPa`): 0 at 0 T
    (the fit's 0.14 kPa offset is its error at zero field, where the fluid has no yield stress),
    then the fit at every 0.1 T up to its saturation at 1.2 T, constant beyond."""
    b = np.asarray(MRF_132DG_INDUCTIONS_T)
    kpa = _mrf_132dg_kPa(b)
    kpa[0] = 0.0
    return TabulatedYieldStress(tuple(b), tuple(1e3 * kpa), name="MRF-132DG")


BUILT_IN = {"MRF-132DG": (mrf_132dg, MRF_132DG_VISCOSITY)}
"""Named commercial fluids: name -> (yield-stress law factory, plastic viscosity in Pa s)."""

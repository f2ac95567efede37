"""The contracts of the run-up's extension points, as :class:`typing.Protocol` classes.

Each names what the integrator, the damper and its compiled kernel actually call (read from
:mod:`dynamics.rotor.runup`, :mod:`dynamics.rotor.integrate`, :mod:`dynamics.film.damper` and
:mod:`dynamics.coil.drive`); the members a caller only looks for with ``getattr`` are optional and
listed in the docstring, not in the Protocol, so that ``isinstance(obj, SpeedProfile)`` (they are
runtime-checkable: by the presence of the members, not their signatures) is True exactly for the
objects that run. A plug-in registered in a :class:`dynamics.registry.Registry` is checked
against its Protocol when its choice is built (docs/extending.md).

Every time and state argument is a scalar or a numpy array of one broadcast shape, SI units.
"""

from __future__ import annotations

from typing import Any, Protocol, runtime_checkable

import numpy as np
from numpy.typing import ArrayLike

from dynamics.film.compiled_laws import CompiledForm


@runtime_checkable
class SpeedProfile(Protocol):
    """The rotor's angular speed over time (:mod:`dynamics.rotor.profiles`).

    Optional: ``state_at(t) -> (omega, epsilon, phi_T)`` as floats for one float time, the fast
    scalar path of the integrators (:class:`dynamics.SineRamp` has it); without it they call the
    three array methods.
    """

    def omega_at(self, t: ArrayLike) -> np.ndarray:
        """Angular speed omega(t), rad/s, for times ``t`` (s); the shape of ``t``."""

    def epsilon_at(self, t: ArrayLike) -> np.ndarray:
        """Angular acceleration d omega / dt, rad/s^2 (the imbalance's tangential load, eq. 15:
        the integrator needs it at every step)."""

    def angle_at(self, t: ArrayLike) -> np.ndarray:
        """Imbalance angle phi_T(t) = phi_T(0) + int_0^t omega dt, rad."""

    def speed_range(self, t_end: float) -> tuple[float, float]:
        """Lowest and highest omega (rad/s) on [0, t_end] (s): the report's speed axis, the
        optimiser's window bounds and the critical speeds a run can cross."""


@runtime_checkable
class CurrentProfile(Protocol):
    """The coil current of a run-up case: ``current(t, omega) -> I`` in A (>= 0).

    Called with one float time and speed by the integrators (return a float there) and with
    arrays by the output columns (return their broadcast shape).
    """

    def __call__(self, t: ArrayLike, omega: ArrayLike) -> Any:
        """Current, A, at time ``t`` (s) and speed ``omega`` (rad/s)."""


@runtime_checkable
class InductionModel(Protocol):
    """The mean film induction B(h, I) (:class:`dynamics.InductionLaw` is the built-in family).

    Optional: ``compiled() -> CompiledForm | None`` (:class:`CompiledLaw`): the damper's kernel
    evaluates the form instead of calling ``B``.
    """

    def B(self, h: ArrayLike, current: ArrayLike) -> np.ndarray:
        """Induction, T, for film thicknesses ``h`` (m) and currents (A), broadcast."""

    def summary(self) -> dict:
        """A JSON-ready description, written into the run's summary.json."""


@runtime_checkable
class YieldStressLaw(Protocol):
    """The fluid's yield stress tau_y(B) (:mod:`dynamics.film.yield_stress`).

    Optional: ``compiled() -> CompiledForm | None`` (:class:`CompiledLaw`).
    """

    name: str
    """The fluid's name, for the summary."""

    def tau_y(self, B: ArrayLike) -> np.ndarray:
        """Yield stress, Pa, for inductions ``B`` (T, any shape, the sign irrelevant)."""


@runtime_checkable
class Rheology(Protocol):
    """The film's constitutive law: the axial pressure of a short squeeze film
    (:mod:`dynamics.film.rheology`, docs/theory.md §3, §4).

    Optional: ``gradient(h, tau_y, eta, hdot, Z)`` (pressure plots), ``yield_margin(h, tau_y,
    eta, hdot, half_length)`` (a regularised law's yield-onset layer, graded by the quadrature),
    ``sticks = True`` (set-valued at zero squeeze velocity: the stick-slip integrator), and
    ``compiled() -> float | None`` (the nu = 1 / kappa of the Bingham family's compiled closed
    forms).
    """

    name: str
    """The model's name (the damper's ``model``, in the summary)."""

    def centre_drop(self, h: ArrayLike, tau_y: ArrayLike, eta: float, hdot: ArrayLike,
                    Z: ArrayLike) -> np.ndarray:
        """int_0^Z |p'| dZ, Pa (>= 0): the pressure drop from the middle plane to Z (m)."""

    def film_load(self, h: ArrayLike, tau_y: ArrayLike, eta: float, hdot: ArrayLike,
                  half_length: float, drop_to_cavitation: float) -> np.ndarray:
        """int_{-L/2}^{L/2} (p_d - p_A) dZ, Pa m, the cavitated zone held at p_cav."""


@runtime_checkable
class CompiledLaw(Protocol):
    """A law the damper's compiled kernel can evaluate (issue 21's compile protocol): an
    induction or yield-stress law's ``compiled()`` returns a :class:`CompiledForm` (its kind and
    flat SI parameters) or None, in which case the law runs on the damper's generic path. A
    subclass that overrides the law's method must return None (the built-ins check this)."""

    def compiled(self) -> CompiledForm | None:
        """The kernel's form of this law, or None."""


__all__ = ["CompiledForm", "CompiledLaw", "CurrentProfile", "InductionModel", "Rheology",
           "SpeedProfile", "YieldStressLaw"]

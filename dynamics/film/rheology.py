"""Constitutive laws of the film (rheologies): the interface the short damper integrates.

A rheology answers, for one circumferential position of a short squeeze film (thickness h, yield
stress tau_y, plastic viscosity eta, squeeze velocity hdot = dh/dt), how the pressure varies along
the axis Z (from the middle plane, p = p_A at Z = +-L/2; mass conservation gives the axial flow
q = -hdot Z, see docs/theory.md §3):

- ``gradient``: the pressure gradient p'(Z) for Z >= 0, Pa/m (it has the sign of hdot);
- ``centre_drop``: its closed-form axial integral int_0^Z |p'| dZ, Pa;
- ``film_load``: int_{-L/2}^{L/2} (p_d - p_A) dZ, Pa m, with the cavitated zone at p_cav
  (docs/theory.md §4);
- optional ``yield_margin``: where the film is unyielded up to its ends (>= 0), for a regularised
  law whose load has a thin yield-onset layer near the zeros of hdot, which the circumferential
  quadrature then grades panels into. A law without such a layer leaves the method out.

Every argument is an array of nodes of one broadcast shape, SI units. A new fluid model is one new
class with these methods (and a ``name``); :class:`dynamics.ShortMRDamper` takes an instance.

Compiled path (a protocol): a rheology's ``compiled()`` returns the nu = 1 / kappa of the
Bingham family's closed forms (:mod:`dynamics.film.bingham`) that the damper kernel
(:mod:`dynamics.film.kernel`) then evaluates, or None. The built-in :class:`Bingham` and
:class:`BilinearBingham` return their nu unless a subclass overrides one of their methods (the
kernel would silently ignore the override); any other class (no method, or None) is integrated
through its own array methods (the damper's generic path, slower but the same quadrature).
:data:`RHEOLOGIES` maps the configuration's ``damper.model`` strings to the classes: a registry
(:class:`dynamics.registry.Registry`) a user extends with ``RHEOLOGIES.register(name, cls)`` or the
entry-point group ``mrcal.rheologies``; the contract is :class:`dynamics.protocols.Rheology`.
"""

from __future__ import annotations

import dataclasses

import numpy as np
from numpy.typing import ArrayLike

from dynamics.defaults import KAPPA
from dynamics.errors import DynamicsError
from dynamics.film import bingham
from dynamics.protocols import Rheology
from dynamics.registry import Registry
from dynamics.summary import Summarised

DEFAULT_KAPPA = KAPPA.value
"""Default viscosity ratio kappa of the bilinear core (-): the command line's ``damper.kappa``
(:data:`dynamics.defaults.KAPPA`)."""


def plug_gradient(h: ArrayLike, tau_y: ArrayLike) -> np.ndarray:
    """a = 2 tau_y / h, Pa/m: the gradient at which the wall stress reaches the yield stress."""
    return 2 * tau_y / h


def newtonian_coefficient(h: ArrayLike, eta: float, hdot: ArrayLike) -> np.ndarray:
    """k = 12 eta |hdot| / h^3, Pa/m^2: the Newtonian gradient is k Z."""
    return (12 * eta) * np.abs(hdot) / (h * h * h)


@dataclasses.dataclass(frozen=True)
class _BinghamFamily:
    """Bingham-type slit flow with a Newtonian core of viscosity eta / nu (nu = 0: rigid plug),
    integrated in closed form by :mod:`dynamics.film.bingham` (docs/theory.md §3, §4)."""

    @property
    def nu(self) -> float:
        """1 / kappa of the unyielded core (-); 0 for the rigid plug of the Bingham fluid."""
        raise NotImplementedError

    def gradient(self, h: ArrayLike, tau_y: ArrayLike, eta: float, hdot: ArrayLike,
                 Z: ArrayLike) -> np.ndarray:
        """Pressure gradient p' at Z >= 0, Pa/m, of the sign of hdot.

        Parameters
        ----------
        h : ndarray
            Film thickness, m (> 0).
        tau_y : ndarray
            Yield stress, Pa (>= 0).
        eta : float
            Plastic viscosity, Pa s.
        hdot : ndarray
            Squeeze velocity dh/dt, m/s.
        Z : ndarray
            Axial position from the middle plane, m (>= 0).

        Returns
        -------
        ndarray
            Pa/m.
        """
        a, k = plug_gradient(h, tau_y), newtonian_coefficient(h, eta, hdot)
        return np.sign(hdot) * bingham.gradient(a, k * Z, self.nu)[0]

    def centre_drop(self, h: ArrayLike, tau_y: ArrayLike, eta: float, hdot: ArrayLike,
                    Z: ArrayLike) -> np.ndarray:
        """int_0^Z |p'| dZ, Pa: the pressure difference between Z and the middle plane.

        Parameters as in ``gradient``; returns ndarray, Pa (>= 0).
        """
        a, k = plug_gradient(h, tau_y), newtonian_coefficient(h, eta, hdot)
        return bingham.centre_drop(a, k, Z, self.nu)[0]

    def film_load(self, h: ArrayLike, tau_y: ArrayLike, eta: float, hdot: ArrayLike,
                  half_length: float, drop_to_cavitation: float) -> np.ndarray:
        """int_{-L/2}^{L/2} (p_d - p_A) dZ, Pa m, the cavitated zone held at p_cav.

        Parameters
        ----------
        h, tau_y, eta, hdot : ndarray
            As in ``gradient``.
        half_length : float
            L / 2, m.
        drop_to_cavitation : float
            p_A - p_cav, Pa (>= 0).

        Returns
        -------
        ndarray
            Pa m.
        """
        a, k = plug_gradient(h, tau_y), newtonian_coefficient(h, eta, hdot)
        return bingham.film_load(a, k, np.sign(hdot), half_length, drop_to_cavitation, self.nu)

    def compiled(self) -> float | None:
        """nu (-) of the compiled closed forms, or None when a subclass changes a method that
        they replace (``nu``, ``gradient``, ``centre_drop``, ``film_load``, ``yield_margin``)."""
        owner = next((c for c in type(self).__mro__ if c in _BUILT_IN), None)
        changed = owner is None or any(getattr(type(self), name, None)
                                       is not getattr(owner, name, None)
                                       for name in _COMPILED_METHODS)
        return None if changed else float(self.nu)

@dataclasses.dataclass(frozen=True)
class Bingham(_BinghamFamily, Summarised):
    """The Bingham fluid of the paper: rigid below the yield stress (docs/theory.md §3).

    Its film force is set-valued at zero squeeze velocity (the film sticks), which makes a stiff
    integrator crawl; prefer :class:`BilinearBingham` for run-ups.
    """

    SUMMARY = {"name": ""}

    name = "bingham"
    sticks = True
    """Set-valued at zero squeeze velocity: a run-up on this film needs the stick-slip
    integrator of :mod:`dynamics.rotor.stick` (docs/theory.md §8)."""

    @property
    def nu(self) -> float:
        """0: the unyielded core is rigid."""
        return 0.0


@dataclasses.dataclass(frozen=True)
class BilinearBingham(_BinghamFamily, Summarised):
    """Regularised Bingham fluid: below the yield stress it flows as a Newtonian fluid of
    viscosity kappa * eta (docs/theory.md §4); smooth in the velocity, for stiff integrators.

    Parameters
    ----------
    kappa : float
        Viscosity ratio of the unyielded core to the yielded fluid (-), > 1; the force tends to
        the Bingham one at first order in 1 / kappa.
    """

    SUMMARY = {"name": "", "kappa": ""}

    kappa: float = DEFAULT_KAPPA
    name = "bilinear"

    def __post_init__(self):
        value = self.kappa
        if isinstance(value, bool) or not isinstance(value, (int, float, np.floating, np.integer)) \
                or not np.isfinite(value) or not value > 1.0:
            raise DynamicsError("kappa", f"must be a finite number > 1.0, got {value!r}")

    @property
    def nu(self) -> float:
        """1 / kappa (-)."""
        return 1.0 / self.kappa

    def yield_margin(self, h: ArrayLike, tau_y: ArrayLike, eta: float, hdot: ArrayLike,
                     half_length: float) -> np.ndarray:
        """nu a - k L/2, Pa/m: >= 0 where the film is unyielded up to its ends.

        Parameters as in ``film_load``; returns ndarray, Pa/m.
        """
        a, k = plug_gradient(h, tau_y), newtonian_coefficient(h, eta, hdot)
        return self.nu * a - k * half_length


_BUILT_IN = (Bingham, BilinearBingham)
_COMPILED_METHODS = ("nu", "gradient", "centre_drop", "film_load", "yield_margin")


def compiled_nu(rheology: Rheology) -> float | None:
    """nu = 1 / kappa of a rheology the compiled damper kernel implements (its ``compiled()``),
    else None (no such method, or it returns None)."""
    compiled = getattr(rheology, "compiled", None)
    return compiled() if callable(compiled) else None


RHEOLOGIES = Registry("damper.model", "mrcal.rheologies",
                      {"bingham": Bingham, "bilinear": BilinearBingham}, contract=Rheology)
"""The configuration's ``damper.model`` names -> rheology builders: a class (or callable) whose
parameters named like keys of [damper] (``kappa``) are filled from the configuration; the
built-ins are the classes, ``BilinearBingham`` taking ``kappa``."""


def rheology(model: str, kappa: float = DEFAULT_KAPPA) -> Rheology:
    """The rheology named by the configuration's ``damper.model``.

    Parameters
    ----------
    model : str
        "bilinear", "bingham" or a registered choice (a key of :data:`RHEOLOGIES`).
    kappa : float
        Viscosity ratio of the bilinear core (-); ignored by "bingham", passed to a registered
        builder that takes a ``kappa``.

    Returns
    -------
    Rheology
        Bingham, BilinearBingham or the registered builder's product.

    Raises
    ------
    DynamicsError
        An unknown name (``field`` "model") or a bad kappa (``field`` "kappa").
    """
    if model not in RHEOLOGIES:
        raise DynamicsError("model", f"must be one of {tuple(RHEOLOGIES)}, got {model!r}"
                            f"{RHEOLOGIES.why_missing(model)}")
    builder = RHEOLOGIES[model]
    takes_kappa = dataclasses.is_dataclass(builder) and \
        "kappa" in {field.name for field in dataclasses.fields(builder)}
    return RHEOLOGIES.build(model, **({"kappa": kappa} if takes_kappa else {}))

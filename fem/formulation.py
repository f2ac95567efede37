"""The formulation seam: the weak forms and B = curl A of one kind of 2D magnetostatic model.

A formulation object owns what depends on the geometry of the cut: its scikit-fem forms of
-div(nu grad A) = J with their Newton tangent (fem.forms), the measure of its means and energy,
and the flux density of the potential. ``Planar`` is the A_z formulation of a plane cut through
the damper axis (docs/theory.md §1); fem.axisymmetric.Axisymmetric is the A_phi one (§11).
fem.magnetostatic.MagnetostaticProblem takes either as ``formulation=``, or any object of the
:class:`Formulation` contract (docs/extending.md).

Fields at the quadrature points have shape (n_elements, n_points); ``a`` is a scikit-fem
DiscreteField of the potential (``basis.interpolate``), ``x`` the quadrature points (2, ...).
"""

from typing import Any, Protocol, runtime_checkable

from fem import forms


@runtime_checkable
class Formulation(Protocol):
    """What fem.MagnetostaticProblem, Newton's method (fem.newton) and the inductance
    (fem.inductance) read of a formulation: scikit-fem forms and the field of the potential."""

    name: str
    """Its name in messages and in the calibration record ("planar", "axisymmetric")."""
    per_unit_length: bool
    """True when extensive results (energy, flux linkage) are per metre of depth."""
    quadrature_order: int
    """``intorder`` of the P2 basis."""
    stiffness: Any
    """skfem BilinearForm of int nu grad A . grad v (field ``nu``)."""
    tangent: Any
    """skfem BilinearForm of Newton's tangent (the fields of :meth:`tangent_fields`)."""
    internal: Any
    """skfem LinearForm of the internal force (fields ``nu``, ``a``)."""
    source: Any
    """skfem LinearForm of the coil load (field ``J``)."""
    energy: Any
    """skfem Functional of the magnetic energy (field ``energy``)."""
    linkage: Any
    """skfem Functional of the flux linkage of a coil."""

    def measure(self, basis) -> Any:
        """Quadrature weights times the Jacobian (the measure of means), m^2 or m^3."""

    def flux_density(self, a, x=None) -> tuple:
        """(bx, by), T, at the quadrature points ``x`` from the potential's DiscreteField."""

    def tangent_fields(self, nu, dnu, a, x=None) -> dict:
        """The fields of ``tangent`` at reluctivity ``nu``, its derivative and the potential."""

    def b_squared(self, a, x=None) -> Any:
        """|B|^2, T^2, at the quadrature points."""

    def axis_facets(self, mesh) -> Any:
        """Facets held by the formulation itself (the axis r = 0), or None."""


class Planar:
    """A_z formulation of a planar cut: -div(nu grad A_z) = J_z, B = (dA/dy, -dA/dx).

    A in Wb/m, B in T; everything per unit depth (m).
    """

    name = "planar"
    per_unit_length = True  # extensive results per metre of depth (fem.inductance)
    quadrature_order = 2  # the 3-point rule: exact for the P2 stiffness with P0 nu (§1.5)
    stiffness = forms.STIFFNESS
    tangent = forms.TANGENT
    internal = forms.INTERNAL
    source = forms.SOURCE
    energy = forms.ENERGY
    linkage = forms.LINKAGE

    def measure(self, basis):
        """Quadrature weights times the Jacobian, m^2 (per unit depth), for means."""
        return basis.dx

    def flux_density(self, a, x=None):
        """B = curl A_z at the quadrature points: (bx, by), T."""
        return a.grad[1], -a.grad[0]

    def tangent_fields(self, nu, dnu, a, x=None):
        """The fields of the tangent form (fem.forms.tangent) at nu, dnu and the potential a."""
        return forms.tangent_reluctivity(nu, dnu, a.grad)

    def b_squared(self, a, x=None):
        """|B|^2 = |grad A_z|^2, T^2."""
        return a.grad[0] ** 2 + a.grad[1] ** 2

    def axis_facets(self, mesh):
        """Facets with a condition of the formulation itself: none in the plane."""
        return None

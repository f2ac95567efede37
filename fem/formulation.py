"""The formulation seam: the weak forms and B = curl A of one kind of 2D magnetostatic model.

A formulation object owns what depends on the geometry of the cut: its scikit-fem forms of
-div(nu grad A) = J with their Newton tangent (fem.forms), the measure of its means and energy,
and the flux density of the potential. ``Planar`` is the A_z formulation of a plane cut through
the damper axis (docs/theory.md §1); fem.axisymmetric.Axisymmetric is the A_phi one (§11).
fem.magnetostatic.MagnetostaticProblem takes either as ``formulation=``.

Fields at the quadrature points have shape (n_elements, n_points); ``a`` is a scikit-fem
DiscreteField of the potential (``basis.interpolate``), ``x`` the quadrature points (2, ...).
"""

from fem import forms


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

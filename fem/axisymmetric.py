"""The axisymmetric A_phi formulation on the (z, r) drawing (docs/theory.md §11).

The drawing is the project's: x runs along the axis (z) and y is the radius r >= 0, the axis
being the line y = 0. With annular coils the current density is azimuthal, J = J_phi e_phi, and
so is the potential, A = A_phi(r, z) e_phi. Then

    B = curl(A_phi e_phi) = (B_r, B_z) = (-dA/dz, (1/r) d(r A)/dr) = (-dA/dz, A/r + dA/dr),

and the energy of the field, 2 pi int W(|B|^2) r dr dz, is minimised over A_phi with A_phi = 0
on the axis (B_z stays finite there) and on the far boundary. Its weak form is

    int nu B(u) . B(v) 2 pi r dr dz = int J v 2 pi r dr dz,

with B(u) = (u_y + u/r, -u_x) in the drawing's (x, y) components; Newton's tangent adds
2 dnu/d(B^2) (B . B(u))(B . B(v)), as in the plane. Everything is per whole ring (the factor
2 pi is kept): the energy in J, the flux linkage in Wb. The quadrature points lie inside the
triangles, so 1/r is never evaluated on the axis; the integrands are not polynomials there
(u/r), so the basis uses a 6-point rule (exact for degree 4) instead of the plane's 3 points.

B_r and B_z are returned as (bx, by) = (B_z, B_r), the drawing's axial and radial components,
so a film normal (0, 1) is the radial one, as in the planar model; flux lines are the contours
of r A_phi (the flux 2 pi r A_phi through the circle of radius r), see ``flux_function``.
"""

import numpy as np
from skfem import BilinearForm, Functional, LinearForm
from skfem.helpers import grad

from fem.forms import ASSEMBLY_THREADS, tangent_reluctivity
from geometry.errors import GeometryError

TWO_PI = 2.0 * np.pi


def ring_flux_density(a, r):
    """B = curl(A_phi e_phi) as the drawing's (x, y) = (z, r) components, T.

    Parameters
    ----------
    a : DiscreteField (or anything with ``.grad`` that is its value)
        A_phi at the quadrature points, Wb/m.
    r : ndarray
        Radius at the same points, m (> 0).
    """
    return grad(a)[1] + np.asarray(a) / r, -grad(a)[0]


def _b_dot(b, u, r):
    """B . B(u) for the field components b = (bx, by) and a trial or test function u."""
    bu = ring_flux_density(u, r)
    return b[0] * bu[0] + b[1] * bu[1]


def stiffness(u, v, w):
    """2 pi int nu B(u) . B(v) r dr dz, 1/H."""
    r = w.x[1]
    return TWO_PI * r * w.nu * _b_dot(ring_flux_density(u, r), v, r)


def tangent(u, v, w):
    """Newton's tangent 2 pi int B(v) . nu_t B(u) r dr dz, 1/H, with the differential
    reluctivity tensor nu_t = nu I + 2 dnu B B^T (entries ``w.n00``, ``w.n01``, ``w.n11``)."""
    r = w.x[1]
    bu, bv = ring_flux_density(u, r), ring_flux_density(v, r)
    return TWO_PI * r * (bv[0] * (w.n00 * bu[0] + w.n01 * bu[1])
                         + bv[1] * (w.n01 * bu[0] + w.n11 * bu[1]))


def internal(v, w):
    """2 pi int nu B(A) . B(v) r dr dz, A."""
    r = w.x[1]
    return TWO_PI * r * w.nu * _b_dot(ring_flux_density(w.a, r), v, r)


def source(v, w):
    """2 pi int J v r dr dz, A m."""
    return TWO_PI * w.x[1] * w.j * v


def energy(w):
    """2 pi int W(|B|^2) r dr dz, J."""
    return TWO_PI * w.x[1] * w.energy


def linkage(w):
    """2 pi int A J1 r dr dz, Wb: the flux linkage of a coil with J1 = sign N / S per ampere."""
    return TWO_PI * w.x[1] * w.a * w.j


class Axisymmetric:
    """A_phi formulation of an axisymmetric model on the (z, r) = (x, y) drawing.

    Selected as ``formulation=Axisymmetric()`` of fem.MagnetostaticProblem, next to
    fem.formulation.Planar; materials, Newton's method and the sweep are shared. A in Wb/m,
    B in T, measures in m^3 (2 pi r dS), energy in J.
    """

    name = "axisymmetric"
    per_unit_length = False  # extensive results per metre of depth (fem.inductance)
    quadrature_order = 4
    stiffness = BilinearForm(stiffness, nthreads=ASSEMBLY_THREADS)
    tangent = BilinearForm(tangent)
    internal = LinearForm(internal)
    source = LinearForm(source)
    energy = Functional(energy)
    linkage = Functional(linkage)

    def measure(self, basis):
        """2 pi r times the quadrature weights and Jacobian, m^3: volume means of the rings."""
        return TWO_PI * np.asarray(basis.global_coordinates())[1] * basis.dx

    def flux_density(self, a, x):
        """(B_z, B_r) at the quadrature points ``x`` (2, n_elements, n_points), T."""
        return ring_flux_density(a, x[1])

    def tangent_fields(self, nu, dnu, a, x):
        """The entries of nu I + 2 dnu B B^T (m/H) for the tangent form, at nu, dnu and a."""
        return tangent_reluctivity(nu, dnu, self.flux_density(a, x))

    def b_squared(self, a, x):
        """|B|^2, T^2."""
        bz, br = self.flux_density(a, x)
        return bz ** 2 + br ** 2

    def axis_facets(self, mesh):
        """The facets on the axis r = 0, where A_phi = 0; GeometryError if the drawing crosses
        it."""
        if mesh.p[1].min() < 0.0:
            raise GeometryError("formulation", "an axisymmetric drawing must lie at r = y >= 0")
        on_axis = np.all(mesh.p[1, mesh.facets] == 0.0, axis=0)
        return np.flatnonzero(on_axis)


def flux_function(points, a_vertices):
    """r A_phi at the mesh vertices, Wb (per radian): its contours are the flux lines.

    Parameters
    ----------
    points : ndarray, shape (2, n_nodes)
        Vertex coordinates (z, r), m.
    a_vertices : ndarray, shape (n_nodes,)
        A_phi at the vertices, Wb/m.
    """
    return points[1] * a_vertices

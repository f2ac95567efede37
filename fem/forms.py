"""The weak forms of planar magnetostatics as plain scikit-fem form functions (docs/theory.md §1).

Each function is what ``skfem.BilinearForm`` / ``LinearForm`` / ``Functional`` wrap: ``u`` and
``v`` are the trial and test functions at the quadrature points, ``w`` the extra fields passed
to ``assemble`` as arrays of shape (n_elements, n_quadrature_points):

* ``w.nu``: the reluctivity nu(|B|^2), m/H, evaluated by the caller from each region's material;
* ``w.dnu``: its derivative d nu / d(|B|^2), m/(H T^2) (Newton's tangent);
* ``w.a``: the current potential A_z as a field (``basis.interpolate``), Wb/m;
* ``w.j``: the coil current density J_z, A/m^2;
* ``w.energy``: the magnetic energy density, J/m^3.

In the plane B = curl A_z = (dA/dy, -dA/dx), so B . curl u = grad A . grad u and
|B|^2 = |grad A|^2: the forms read as the Laplacian weighted by nu.
"""

from skfem import BilinearForm, Functional, LinearForm
from skfem.helpers import dot, grad


def stiffness(u, v, w):
    """int nu grad u . grad v: the system matrix of linear materials, 1/H."""
    return w.nu * dot(grad(u), grad(v))


def tangent(u, v, w):
    """Newton's tangent int nu grad u . grad v + 2 dnu (grad A . grad u)(grad A . grad v), 1/H."""
    grad_a = grad(w.a)
    return w.nu * dot(grad(u), grad(v)) + 2.0 * w.dnu * dot(grad_a, grad(u)) * dot(grad_a, grad(v))


def internal(v, w):
    """int nu grad A . grad v, A: Newton's residual is internal - source."""
    return w.nu * dot(grad(w.a), grad(v))


def source(v, w):
    """int J v, A."""
    return w.j * v


def energy(w):
    """int W(|B|^2), J/m (per unit depth): the magnetic energy of the line search."""
    return w.energy


# nthreads: the 36 local-matrix entries of P2 split over two threads (numpy releases the GIL),
# 0.144 s -> 0.085 s for the stiffness at 200k unknowns (benchmarks/peers_ngsolve.py); the
# vectors are too cheap to gain from threads.
ASSEMBLY_THREADS = 2
STIFFNESS = BilinearForm(stiffness, nthreads=ASSEMBLY_THREADS)
TANGENT = BilinearForm(tangent, nthreads=ASSEMBLY_THREADS)
INTERNAL = LinearForm(internal)
SOURCE = LinearForm(source)
ENERGY = Functional(energy)

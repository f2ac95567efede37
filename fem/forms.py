"""The weak forms of planar magnetostatics as plain scikit-fem form functions (docs/theory.md §1).

Each function is what ``skfem.BilinearForm`` / ``LinearForm`` / ``Functional`` wrap: ``u`` and
``v`` are the trial and test functions at the quadrature points, ``w`` the extra fields passed
to ``assemble`` as arrays of shape (n_elements, n_quadrature_points):

* ``w.nu``: the reluctivity nu(|B|^2), m/H, evaluated by the caller from each region's material;
* ``w.n00``, ``w.n01``, ``w.n11``: the differential reluctivity tensor of Newton's tangent,
  m/H (``tangent_reluctivity``, from nu and its derivative d nu / d(|B|^2));
* ``w.a``: the current potential A_z as a field (``basis.interpolate``), Wb/m;
* ``w.j``: the coil current density J_z, A/m^2;
* ``w.energy``: the magnetic energy density, J/m^3;
* ``w.j`` in ``linkage``: the current density per ampere, 1/m^2.

In the plane B = curl A_z = (dA/dy, -dA/dx), so B . curl u = grad A . grad u and
|B|^2 = |grad A|^2: the forms read as the Laplacian weighted by nu.
"""

import numpy as np
from skfem import BilinearForm, Functional, LinearForm
from skfem.helpers import grad


def plain(field):
    """A field of ``w`` (a DiscreteField, an ndarray subclass) as a plain ndarray view.

    Arithmetic with a subclass operand goes through the subclass' ufunc wrapping and numpy
    then allocates every temporary anew instead of reusing it in place; on plain arrays the
    36 P2 entries of the stiffness take 0.175 s of CPU instead of 0.23 s at 800k unknowns
    (the same operations in the same order: the same bits).
    """
    return np.asarray(field)


def stiffness(u, v, w):
    """int nu grad u . grad v: the system matrix of linear materials, 1/H."""
    gu, gv = grad(u), grad(v)  # the dot product written out: helpers.dot's einsum is slower
    return plain(w.nu) * (gu[0] * gv[0] + gu[1] * gv[1])


def tangent(u, v, w):
    """Newton's tangent int grad v . nu_t grad u, 1/H, with the differential reluctivity tensor
    nu_t = nu I + 2 dnu grad A grad A^T (in the plane B . curl u = grad A . grad u), whose
    entries ``w.n00``, ``w.n01``, ``w.n11`` (m/H) are computed once per Newton step by
    ``tangent_reluctivity`` rather than once per pair of shape functions."""
    gu, gv = grad(u), grad(v)
    # written symmetric in u and v (IEEE + and * commute): the element matrices are exactly
    # symmetric, as fem.system sums all their entries
    return (plain(w.n00) * (gu[0] * gv[0]) + plain(w.n11) * (gu[1] * gv[1])
            + plain(w.n01) * (gu[0] * gv[1] + gu[1] * gv[0]))


def tangent_reluctivity(nu, dnu, grad_a):
    """The entries n00, n01, n11 of nu I + 2 dnu grad A grad A^T at the quadrature points."""
    g0, g1 = grad_a
    twice = 2.0 * dnu
    return {"n00": nu + twice * g0 * g0, "n01": twice * g0 * g1, "n11": nu + twice * g1 * g1}


def internal(v, w):
    """int nu grad A . grad v, A: Newton's residual is internal - source."""
    ga, gv = grad(w.a), grad(v)
    return plain(w.nu) * (ga[0] * gv[0] + ga[1] * gv[1])


def source(v, w):
    """int J v, A."""
    return w.j * v


def energy(w):
    """int W(|B|^2), J/m (per unit depth): the magnetic energy of the line search."""
    return w.energy


def linkage(w):
    """int A J1, Wb/m: the flux linkage per unit depth of a coil with J1 = sign N / S (1/m^2)
    per ampere (fem.inductance)."""
    return w.a * w.j


# nthreads: the 36 local-matrix entries of P2 split over two threads (numpy releases the GIL),
# 0.144 s -> 0.085 s for the stiffness at 200k unknowns before the gradients were stored
# element-fastest (fem.mesh.element_fastest); since then the arithmetic of the 36 entries is
# about 0.04 s there and what is left of BilinearForm.elemental is scikit-fem's own
# single-threaded bookkeeping (its COO rows and columns, two copies of the data), so on the
# loaded 2-core machine 0, 1 and 2 threads measured within the noise (0.17-0.18 s, best of 7).
# A linear sweep assembles in one process, so the threads stay. The tangent stays on one
# thread: a saturating sweep already runs two processes on the two cores
# (mrcal.calibration.sweep.default_workers), and the vectors are too cheap to gain from threads.
ASSEMBLY_THREADS = 2
STIFFNESS = BilinearForm(stiffness, nthreads=ASSEMBLY_THREADS)
TANGENT = BilinearForm(tangent)
INTERNAL = LinearForm(internal)
SOURCE = LinearForm(source)
ENERGY = Functional(energy)
LINKAGE = Functional(linkage)

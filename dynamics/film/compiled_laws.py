"""The compiled forms of the induction law B(h, I) and the yield-stress law tau_y(B).

The compiled-path protocol (docs/theory.md §5.4): an induction law, a yield-stress law and a
rheology each have a method ``compiled()`` that returns how the damper kernel evaluates them, or
None when they have no compiled form (the damper then takes its generic path and says so). For
the two laws it is a :class:`CompiledForm`, a kind and a flat float vector; the damper appends
both vectors to its kernel parameter vector, so the kernel's signature does not change with the
law. Kinds:

- ``LAW_PAPER``: ``(X1, X2)``, B = I / (X1 + X2 h);
- ``LAW_TABLE``: the tabulated law of :class:`dynamics.film.law.TabulatedLaw` (its
  :meth:`~dynamics.film.law.TabulatedLaw.compiled` gives the layout): per film node a PCHIP of B
  in |I|, then I / B linear in h between the film nodes;
- ``STRESS_QUADRATIC``: ``(k_tau,)``, tau_y = k_tau B^2;
- ``STRESS_TABLE``: ``(n, B_1..B_n, tau_1..tau_n)``, tau_y linear in |B| between the rows,
  the end rows' values beyond them (:class:`dynamics.film.yield_stress.TabulatedYieldStress`).

The current is the same at every node of one film force, so the kernel interpolates the table in
I once per state (:func:`law_curve`: I / B at the film nodes) and only in h per node
(:func:`induction`). The Python laws compute the same interpolants with numpy; tests/test_kernel.py
checks both paths against each other.
"""

import dataclasses

import numba
import numpy as np

LAW_PAPER, LAW_TABLE = 0, 1
STRESS_QUADRATIC, STRESS_TABLE = 0, 1

_jit = numba.njit(cache=True, nogil=True, error_model="numpy")   # IEEE division, as numpy


@dataclasses.dataclass(frozen=True)
class CompiledForm:
    """How the damper kernel evaluates a law: its ``kind`` (``LAW_*`` or ``STRESS_*``) and its
    parameters ``data`` (a flat float vector, SI)."""

    kind: int
    data: np.ndarray


def table_layout(n_films, n_currents):
    """Offsets in a LAW_TABLE vector: (films, currents, B, dB/dI, dB/dI beyond the last
    current), each a start index; the vector is [n_h, n_i, h (n_h), I (n_i, from 0), B (n_i x
    n_h, row per current), dB/dI (the same), dB/dI beyond (n_h)]."""
    films = 2
    currents = films + n_films
    b = currents + n_currents
    slopes = b + n_currents * n_films
    return films, currents, b, slopes, slopes + n_currents * n_films


@_jit
def _segment(x, start, n, value):
    """Index k in [0, n - 2] with x[start + k] <= value < x[start + k + 1] (clamped)."""
    lo, hi = 0, n - 1
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if x[start + mid] <= value:
            lo = mid
        else:
            hi = mid
    return lo


@_jit
def law_curve(p, at, kind, current):
    """I / B (A/T) at the film nodes of a tabulated law for the coil current ``current`` (A);
    an empty array for the paper law. ``p[at:]`` is the law's vector (see :func:`table_layout`)."""
    if kind != LAW_TABLE:
        return np.empty(0)
    n_h, n_i = int(p[at]), int(p[at + 1])
    films = at + 2
    currents = films + n_h
    b0 = currents + n_i
    d0 = b0 + n_i * n_h
    beyond = d0 + n_i * n_h
    magnitude = abs(current)
    top = p[currents + n_i - 1]
    curve = np.empty(n_h)
    k = _segment(p, currents, n_i, magnitude)
    dx = p[currents + k + 1] - p[currents + k]
    s = (magnitude - p[currents + k]) / dx
    h00, h10 = (1 + 2 * s) * (1 - s) ** 2, s * (1 - s) ** 2
    h01, h11 = s * s * (3 - 2 * s), s * s * (s - 1)
    for j in range(n_h):
        if magnitude == 0.0:          # the linear limit: I / B -> 1 / (dB/dI at 0)
            curve[j] = 1.0 / p[d0 + j]
            continue
        if magnitude > top:            # the films' common relative slope
            b = p[b0 + (n_i - 1) * n_h + j] + p[beyond + j] * (magnitude - top)
        else:
            lo, hi = k * n_h + j, (k + 1) * n_h + j
            b = (h00 * p[b0 + lo] + h10 * dx * p[d0 + lo] + h01 * p[b0 + hi]
                 + h11 * dx * p[d0 + hi])
        curve[j] = magnitude / b
    return curve


@_jit
def induction(p, at, kind, curve, h, current):
    """Mean film induction B (T) at film thickness ``h`` (m), current ``current`` (A); ``curve``
    is :func:`law_curve` at that current (unused by the paper law)."""
    if kind == LAW_PAPER:
        return current / (p[at] + p[at + 1] * h)
    n_h = int(p[at])
    films = at + 2
    j = _segment(p, films, n_h, h)
    x0, x1 = p[films + j], p[films + j + 1]
    reluctance = curve[j] + (curve[j + 1] - curve[j]) * ((h - x0) / (x1 - x0))
    return current / reluctance


@_jit
def yield_stress(p, at, kind, b):
    """Yield stress tau_y (Pa) at the induction ``b`` (T)."""
    if kind == STRESS_QUADRATIC:
        return p[at] * b * b
    n = int(p[at])
    inductions, stresses = at + 1, at + 1 + n
    magnitude = abs(b)
    if magnitude >= p[inductions + n - 1]:
        return p[stresses + n - 1]
    k = _segment(p, inductions, n, magnitude)
    x0, x1 = p[inductions + k], p[inductions + k + 1]
    return p[stresses + k] + (p[stresses + k + 1] - p[stresses + k]) * ((magnitude - x0)
                                                                         / (x1 - x0))

"""The friction set of a Bingham film at rest: which forces a stuck journal's film can hold.

At zero squeeze velocity every film node is a rigid plug, so the film can carry any force F
whose resistance in every direction e of a possible motion stays below the plug limit
(docs/theory.md §8):

    F in S  <=>  -F . e <= D(e) = -F_0(e) . e   for every unit e,

with F_0(e) the plug-limit force of slipping in direction e (``damper.plug_limit_forces``).
D is the film's dissipation per unit speed, a convex, positively homogeneous function, so S is a
convex set (not a circle: off-centre the thin side holds more, and cavitation caps the suction
side); F_0(e) is the point of S whose outer normal is -e. The gauge of a force,
g(F) = max_e (-F . e) / D(e), is < 1 inside S, 1 on its boundary; the maximising e is the
direction the journal starts to slip in when F leaves S.
"""

import dataclasses

import numpy as np

from dynamics.film import kernel

DIRECTIONS = 256
"""Velocity directions sampled around the circle. The gauge is refined by a parabola through
the three samples about its maximum; its error falls like 1 / directions^3 (the support
function has kinks in its higher derivatives where cavitation edges appear). MEASURED against
8192 directions, worst over 37 force directions, at 1.5 A on the example damper: 6e-8 centred,
4.0e-6 at e = 0.67 c and 2.9e-5 at e = 0.93 c (128 directions: 2.9e-5 and 2.4e-4; 512: 5e-7 and
3e-6), tests/test_nonsmooth.py. A gauge error d moves a release by d / (dg/dt), ~1e-5 s."""


@dataclasses.dataclass(frozen=True)
class FrictionSet:
    """The set S of film forces a journal at rest can hold, sampled by its plug limits.

    Parameters
    ----------
    angles : ndarray, shape (n,)
        Velocity directions, rad, uniform on [0, 2 pi).
    limits : ndarray, shape (2, n)
        Plug-limit forces F_0(e) of slipping in each direction, N.
    """

    angles: np.ndarray
    limits: np.ndarray

    def __post_init__(self):
        # the directions' cosines and sines and D(e), once: gauge() runs at every step of a stuck
        # journal and at every event test, with the same set while the journal stays put
        cos, sin = np.cos(self.angles), np.sin(self.angles)
        object.__setattr__(self, "_directions", (cos, sin))
        object.__setattr__(self, "_resistance", -(self.limits[0] * cos + self.limits[1] * sin))

    @classmethod
    def of_film(cls, film, y, z, current, directions=DIRECTIONS):
        """The friction set of ``film`` (with ``plug_limit_forces``) with its journal at
        (y, z) (m) and the coil at ``current`` (A)."""
        angles = 2 * np.pi * np.arange(directions) / directions
        fy, fz = film.plug_limit_forces(y, z, angles, current)
        return cls(angles, np.array([fy, fz], dtype=float))

    @classmethod
    def of_kernel(cls, parameters, y, z, current, directions=DIRECTIONS):
        """The friction set of a compiled damper (its kernel ``parameters``) with its journal
        at (y, z) (m) and the coil at ``current`` (A), every direction in one compiled call
        (:func:`dynamics.film.kernel.plug_limits`); None for a state the kernel refuses."""
        limits = kernel.plug_limit_forces(parameters, y, z, current, directions)
        if limits is None:
            return None
        return cls(2 * np.pi * np.arange(directions) / directions, np.array(limits))

    @property
    def resistance(self):
        """D(e) = -F_0(e) . e, N, shape (n,): the largest force the film holds against e."""
        return self._resistance

    def gauge(self, force):
        """g(F) = max_e (-F . e) / D(e) (-) and the maximising direction (rad).

        Parameters
        ----------
        force : array-like, shape (2,)
            Film force on the journal needed to hold it at rest, N.

        Returns
        -------
        gauge : float
            < 1: the film holds F; inf when the film has no yield stress and F is not 0.
        angle : float
            Direction of the slip that F starts, rad.
        """
        f = np.asarray(force, dtype=float)
        d, (cos, sin) = self._resistance, self._directions
        push = -(f[0] * cos + f[1] * sin)
        if not np.all(d > 0):
            return (0.0 if not np.any(f) else np.inf), float(np.arctan2(f[1], f[0]) + np.pi)
        ratio = push / d
        k = int(np.argmax(ratio))
        left, mid, right = ratio[k - 1], ratio[k], ratio[(k + 1) % ratio.size]
        curvature = left - 2 * mid + right
        shift = 0.5 * (left - right) / curvature if curvature < 0 else 0.0
        step = self.angles[1] - self.angles[0]
        return float(mid - 0.25 * (left - right) * shift), float(self.angles[k] + shift * step)

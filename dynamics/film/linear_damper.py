"""Linear viscous (and optionally elastic) damper: the reference for the rotor's linear checks.

It has the same ``force(y, z, vy, vz, current)`` signature as the MR damper, so a rotor run-up
can swap one for the other; with it the equations of motion are linear and have closed-form
steady and free responses.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
from numpy.typing import ArrayLike

from dynamics.errors import DynamicsError


@dataclasses.dataclass(frozen=True)
class LinearDamper:
    """F = -damping * v - stiffness * displacement, independent of the current.

    Parameters
    ----------
    damping : float
        Viscous damping coefficient, N s/m (>= 0).
    stiffness : float
        Additional radial stiffness, N/m (>= 0); default 0.
    """

    damping: float
    stiffness: float = 0.0

    def __post_init__(self):
        for name in ("damping", "stiffness"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value >= 0):
                raise DynamicsError(name, f"must be >= 0, got {value!r}")

    def force(self, y: ArrayLike, z: ArrayLike, vy: ArrayLike, vz: ArrayLike,
              current: ArrayLike = 0.0) -> tuple[np.ndarray, np.ndarray]:
        """Force on the journal (N) at displacement (y, z) (m) and velocity (vy, vz) (m/s)."""
        y, z, vy, vz = (np.asarray(a, dtype=float) for a in (y, z, vy, vz))
        return -self.damping * vy - self.stiffness * y, -self.damping * vz - self.stiffness * z

    def compiled_support(self) -> tuple | None:
        """(kernel.LINEAR_DAMPER, (damping, stiffness), no rule) for the rotor kernel, or None
        for a subclass that changes ``force``."""
        from dynamics.film import kernel
        if type(self).force is not LinearDamper.force:
            return None
        rule = tuple(np.zeros(1) for _ in range(4))
        return kernel.LINEAR_DAMPER, np.array([self.damping, self.stiffness]), rule

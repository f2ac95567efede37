"""The MR fluid's response: its yield stress follows the field with a first-order lag.

For the linear law B proportional to I (at the nominal film) a lag of the induction the fluid
sees is a lag of an effective current I_f: dI_f/dt = (I - I_f) / tau.
"""

import dataclasses
import math

from dynamics.errors import DynamicsError
from dynamics.summary import Summarised

# Published MR-fluid response: the fluid's own structuring time is of the order of a millisecond
# and a damper's response a few ms once the circuit's is removed (Koo, Goncalves & Ahmadian 2006,
# "A comprehensive analysis of the response time of MR dampers", Smart Mater. Struct. 15,
# 351-358; Carlson & Jolly 2000, "MR fluid, foam and elastomer devices", Mechatronics 10,
# 555-569). 2 ms is taken inside that range.
FLUID_RESPONSE_TIME = 2.0e-3  # s


@dataclasses.dataclass(frozen=True)
class FluidLag(Summarised):
    """First-order lag of the fluid behind the coil current.

    Parameters
    ----------
    time_constant : float
        tau, s (> 0).
    """

    SUMMARY = {"time_constant": "s"}

    time_constant: float = FLUID_RESPONSE_TIME

    def __post_init__(self):
        if not (math.isfinite(self.time_constant) and self.time_constant > 0):
            raise DynamicsError("time_constant", f"must be finite and > 0 s, "
                                f"got {self.time_constant!r}")

    def rate(self, coil_current, fluid_current):
        """dI_f/dt, A/s."""
        return (coil_current - fluid_current) / self.time_constant

"""The coil circuit, its current amplifier and the MR fluid's lag (docs/theory.md §13).

The chain command -> PI amplifier (±V_max, optional first-order bandwidth) -> coil
N dPsi/dt + R I = V -> fluid lag is driven by time alone (the speed is prescribed), so
:meth:`CoilDrive.response` integrates it once with a stiff solver and hands the rotor a current
profile ``(t, omega) -> I`` built from the dense output.
"""

from dynamics.coil.amplifier import PIAmplifier
from dynamics.coil.circuit import Coil, CopperWire
from dynamics.coil.drive import CoilDrive, CurrentResponse
from dynamics.coil.flux import ConstantInductance, TabulatedFluxLinkage
from dynamics.coil.fluid_lag import FluidLag

__all__ = ["Coil", "CoilDrive", "ConstantInductance", "CopperWire", "CurrentResponse",
           "FluidLag", "PIAmplifier", "TabulatedFluxLinkage"]

"""The coil: turns, resistance (given or from its copper wire) and flux linkage Psi(I).

Its circuit is N dPsi/dt + R I = V, i.e. dI/dt = (V - R I) / L_d(I) with the differential
inductance L_d = N dPsi/dI.
"""

import dataclasses
import math

import numpy as np
from scipy.integrate import simpson

from dynamics.errors import DynamicsError
from dynamics.summary import Summarised

# Annealed copper, IEC 60028 (the International Annealed Copper Standard): resistivity
# 1/58 ohm mm^2/m at 20 degC and temperature coefficient 0.00393 1/K at 20 degC.
COPPER_RESISTIVITY_20C = 1.0 / 58.0 * 1e-6  # ohm m
COPPER_TEMPERATURE_COEFFICIENT = 0.00393  # 1/K, at 20 degC
REFERENCE_TEMPERATURE = 20.0  # degC


@dataclasses.dataclass(frozen=True)
class CopperWire:
    """The winding's copper: its resistance from the wire.

    Parameters
    ----------
    diameter : float
        Bare copper diameter, m.
    turns : int
        Turns N.
    mean_turn_length : float
        Length of the mean turn, m (2 pi times the radius of the winding's centre).
    temperature : float
        Winding temperature, degC (resistivity linear in it about 20 degC).
    """

    diameter: float
    turns: int
    mean_turn_length: float
    temperature: float = REFERENCE_TEMPERATURE

    def __post_init__(self):
        for name in ("diameter", "mean_turn_length"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0):
                raise DynamicsError(name, f"must be finite and > 0 m, got {value!r}")
        if not self.turns > 0:
            raise DynamicsError("turns", f"must be > 0, got {self.turns!r}")
        if not (math.isfinite(self.temperature) and self.temperature > -200):
            raise DynamicsError("temperature", f"must be above -200 degC, got {self.temperature!r}")

    @property
    def resistivity(self):
        """Copper resistivity at the winding temperature, ohm m."""
        return COPPER_RESISTIVITY_20C * (1.0 + COPPER_TEMPERATURE_COEFFICIENT
                                         * (self.temperature - REFERENCE_TEMPERATURE))

    @property
    def resistance(self):
        """R = rho N l_mean / (pi d^2 / 4), ohm."""
        return self.resistivity * self.turns * self.mean_turn_length / (
            math.pi * self.diameter ** 2 / 4.0)


@dataclasses.dataclass(frozen=True)
class Coil(Summarised):
    """A coil circuit N dPsi/dt + R I = V.

    Parameters
    ----------
    turns : int
        Turns N.
    resistance : float
        Resistance R, ohm (> 0); ``CopperWire(...).resistance`` computes it from the wire.
    flux : ConstantInductance or TabulatedFluxLinkage
        The flux linkage per turn Psi(I), Wb.
    """

    SUMMARY = {"turns": "", "resistance": "ohm", "flux": ""}

    turns: int
    resistance: float
    flux: object

    def __post_init__(self):
        if not (math.isfinite(self.resistance) and self.resistance > 0):
            raise DynamicsError("resistance", f"must be finite and > 0 ohm, "
                                f"got {self.resistance!r}")
        if not self.turns > 0:
            raise DynamicsError("turns", f"must be > 0, got {self.turns!r}")

    def inductance(self, current):
        """Differential inductance N dPsi/dI at ``current`` (A), H."""
        return self.turns * self.flux.differential(current)

    def current_rate(self, current, voltage):
        """dI/dt = (V - R I) / L_d(I), A/s."""
        return (voltage - self.resistance * current) / self.inductance(current)

    def stored_energy(self, current):
        """Magnetic energy W = N integral_0^Psi I dPsi = N (I Psi - integral_0^I Psi dI), J.

        Equal to the co-energy N integral Psi dI only for a linear coil (L I^2 / 2).
        """
        i = float(current)
        grid = np.linspace(0.0, i, 2001)
        co_energy = self.turns * float(simpson(self.flux.flux(grid), x=grid))
        return self.turns * i * float(self.flux.flux(i)) - co_energy

    def time_constant(self, current=0.0):
        """L_d(I) / R at ``current`` (A), s."""
        return float(self.inductance(current)) / self.resistance


"""The current amplifier: a PI controller on the coil current, a voltage limit ±V_max and an
optional first-order bandwidth of its output stage."""

import dataclasses
import math

import numpy as np

from dynamics.errors import DynamicsError
from dynamics.summary import Summarised


@dataclasses.dataclass(frozen=True)
class PIAmplifier(Summarised):
    """V = sat(Kp e + x), dx/dt = Ki e + (sat(u) - u) / T_t, e = I_command - I.

    The integral state x (V) is wound back (back-calculation, tracking time T_t = Kp / Ki) while
    the output is at its limit, so the current does not overshoot after a saturated step.

    Parameters
    ----------
    proportional_gain : float
        Kp, V/A (> 0).
    integral_gain : float
        Ki, V/(A s) (> 0).
    max_voltage : float
        Supply limit V_max, V (> 0): |V| <= V_max.
    output_bandwidth : float or None
        Corner frequency of the output stage, rad/s: dV/dt = w_a (sat(u) - V); None: V = sat(u).
    """

    SUMMARY = {"proportional_gain": "V_per_A", "integral_gain": "V_per_A_s", "max_voltage": "V",
               "output_bandwidth": "rad_per_s"}

    proportional_gain: float
    integral_gain: float
    max_voltage: float
    output_bandwidth: float = None

    def __post_init__(self):
        for name in ("proportional_gain", "integral_gain", "max_voltage"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0):
                raise DynamicsError(name, f"must be finite and > 0, got {value!r}")
        if self.output_bandwidth is not None and not (
                math.isfinite(self.output_bandwidth) and self.output_bandwidth > 0):
            raise DynamicsError("output_bandwidth", f"must be > 0 rad/s or None, "
                                f"got {self.output_bandwidth!r}")

    @classmethod
    def designed(cls, coil, bandwidth, max_voltage, output_bandwidth=None, current=0.0):
        """Gains that cancel the coil's pole: Kp = w_c L, Ki = w_c R.

        The open loop is then (Kp s + Ki) / (s (L s + R)) = w_c / s and the closed loop
        I / I_command = w_c / (s + w_c): a first-order response with -3 dB bandwidth w_c
        (rad/s), exact while the voltage stays inside ±V_max, the inductance at ``current`` (A)
        holds and the output stage is much faster (``output_bandwidth`` >> w_c).
        """
        if not (math.isfinite(bandwidth) and bandwidth > 0):
            raise DynamicsError("bandwidth", f"must be finite and > 0 rad/s, got {bandwidth!r}")
        inductance = float(coil.inductance(current))
        return cls(bandwidth * inductance, bandwidth * coil.resistance, max_voltage,
                   output_bandwidth)

    @property
    def tracking_time(self):
        """T_t of the anti-windup, s."""
        return self.proportional_gain / self.integral_gain

    def demand(self, error, integral):
        """Unsaturated and saturated controller output (V) for ``error`` (A) and ``integral``
        (V)."""
        u = self.proportional_gain * error + integral
        if np.ndim(u) == 0:  # the chain's right-hand side: plain floats are 10 times faster
            return u, min(max(float(u), -self.max_voltage), self.max_voltage)
        return u, np.clip(u, -self.max_voltage, self.max_voltage)

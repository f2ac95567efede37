"""The coil drive: command -> PI amplifier -> coil -> fluid lag, integrated once in time.

The speed is prescribed, so the command I*(t, omega(t)) is a function of time alone and nothing
of the rotor's state feeds back into the chain: the chain can be integrated before the rotor,
with a stiff solver (its time constants are 1/w_c, L/R and tau, far shorter than the rotor's
steps), and its dense output is the current profile ``(t, omega) -> I`` the rotor sees
(docs/theory.md §13).
"""

import bisect
import dataclasses
import math

import numpy as np
from scipy.integrate import OdeSolution, solve_ivp
from scipy.optimize import brentq

from dynamics.errors import DynamicsError
from dynamics.summary import Summarised

# state of the chain: coil current (A), the PI's integral (V), the output stage's voltage (V),
# the current the fluid follows (A)
COIL, INTEGRAL, OUTPUT, FLUID = range(4)
STATE_SIZE = 4
# the chain's solver: L-stable and exact for the stiff linear parts (fast coil, fast fluid)
METHOD = "Radau"
RTOL = 1e-9  # relative tolerance; the rotor's is 1e-6, so the chain adds no visible error
ATOL_CURRENT = 1e-10  # A: 1e-10 of the 1 A scale
# pieces per solver step of the current table the rotor reads: a cubic Hermite on a quarter of
# a step the solver took for 1e-9 is far inside the rotor's 1e-6 (tests/test_coil.py)
SUBSTEPS = 4


@dataclasses.dataclass(frozen=True)
class CoilDrive(Summarised):
    """A coil on a PI current amplifier, optionally behind a fluid lag.

    Parameters
    ----------
    coil : dynamics.coil.Coil
    amplifier : dynamics.coil.PIAmplifier
    fluid_lag : dynamics.coil.FluidLag or None
        None: the fluid follows the coil current at once.
    """

    SUMMARY = {"coil": "", "amplifier": "", "fluid_lag": ""}

    coil: object
    amplifier: object
    fluid_lag: object = None

    def steady_state(self, current):
        """The chain's state holding ``current`` (A): shape (4,)."""
        voltage = self.coil.resistance * current
        if abs(voltage) > self.amplifier.max_voltage:
            raise DynamicsError("max_voltage", f"R I = {voltage:.4g} V at {current:g} A exceeds "
                                f"the amplifier's {self.amplifier.max_voltage:g} V")
        return np.array([current, voltage, voltage, current])

    def voltage(self, state, command):
        """Voltage across the coil, V, for ``state`` (shape (4,) or (4, n)) and ``command`` (A)."""
        if self.amplifier.output_bandwidth is not None:
            return state[OUTPUT]
        return self.amplifier.demand(command - state[COIL], state[INTEGRAL])[1]

    def fluid_current(self, state):
        """The current the fluid follows, A."""
        return state[COIL] if self.fluid_lag is None else state[FLUID]

    def rate(self, state, command):
        """d(state)/dt for ``state`` (shape (4,)) under the command ``command`` (A)."""
        amp = self.amplifier
        error = command - state[COIL]
        demand, limited = amp.demand(error, state[INTEGRAL])
        out = np.zeros(STATE_SIZE)
        out[INTEGRAL] = amp.integral_gain * error + (limited - demand) / amp.tracking_time
        if amp.output_bandwidth is not None:
            out[OUTPUT] = amp.output_bandwidth * (limited - state[OUTPUT])
        out[COIL] = self.coil.current_rate(state[COIL], self.voltage(state, command))
        if self.fluid_lag is not None:
            out[FLUID] = self.fluid_lag.rate(state[COIL], state[FLUID])
        return out

    def response(self, command, speed, t_end, breaks=(), rtol=RTOL, atol=ATOL_CURRENT):
        """Integrate the chain from its steady state at t = 0 to ``t_end`` (s).

        Parameters
        ----------
        command : callable
            ``command(t, omega) -> I*`` in A (a current profile of dynamics.rotor.profiles).
        speed : profile
            ``omega_at(t)``, rad/s.
        t_end : float
            End time, s (> 0).
        breaks : sequence of float
            Times (s) where the command has a kink or a jump; the solver restarts there.
        rtol, atol : float
            Relative tolerance, absolute tolerance on the currents (A); voltages get
            ``atol`` times the coil resistance.

        Returns
        -------
        CurrentResponse
        """
        if not (math.isfinite(t_end) and t_end > 0):
            raise DynamicsError("t_end", f"must be finite and > 0 s, got {t_end!r}")

        def commanded(t):
            return float(command(t, float(speed.omega_at(t))))

        scale = np.array([1.0, self.coil.resistance, self.coil.resistance, 1.0])
        stops = np.unique(np.clip([0.0, *breaks, t_end], 0.0, t_end))
        state = self.steady_state(commanded(0.0))
        times, pieces = [0.0], []
        for start, stop in zip(stops[:-1], stops[1:]):
            sol = solve_ivp(lambda t, y: self.rate(y, commanded(t)), (start, stop), state,
                            method=METHOD, rtol=rtol, atol=atol * scale, dense_output=True)
            if not sol.success:
                raise DynamicsError("coil", f"the coil circuit's integration failed at "
                                    f"t = {sol.t[-1]:.6g} s: {sol.message}")
            times.extend(sol.sol.ts[1:])
            pieces.extend(sol.sol.interpolants)
            state = sol.y[:, -1]
        solution = OdeSolution(np.array(times), pieces)
        return CurrentResponse(self, command, speed, float(t_end), solution,
                               self._fluid_table(solution, commanded))

    def _fluid_table(self, solution, commanded, per_step=SUBSTEPS):
        """The fluid current as a cubic Hermite table on the solver's steps, each cut into
        ``per_step`` pieces, with the exact slopes of the chain (a fast scalar lookup)."""
        ts = solution.ts
        fractions = np.arange(per_step) / per_step
        knots = np.append((ts[:-1, None] + np.diff(ts)[:, None] * fractions).ravel(), ts[-1])
        states = solution(knots)
        slot = COIL if self.fluid_lag is None else FLUID
        slopes = [self.rate(states[:, k], commanded(t))[slot] for k, t in enumerate(knots)]
        return HermiteTable(knots, states[slot], np.array(slopes))


def command_breaks(command, speed, t_end, samples=4001):
    """Times (s) in (0, t_end) where a table command has a row: its ``times``, or the times the
    speed crosses its ``speeds`` (found by bisection between samples of omega(t))."""
    times = [t for t in getattr(command, "times", ()) if 0 < t < t_end]
    grid = np.linspace(0.0, t_end, samples)
    omega = speed.omega_at(grid)
    for row in getattr(command, "speeds", ()):
        side = np.sign(omega - row)
        for k in np.flatnonzero(side[:-1] * side[1:] < 0):
            times.append(brentq(lambda t: float(speed.omega_at(t)) - row, grid[k], grid[k + 1],
                                xtol=1e-13))
        times.extend(grid[1:-1][side[1:-1] == 0])
    return tuple(sorted(times))


@dataclasses.dataclass(frozen=True)
class CurrentResponse:
    """The chain's dense solution: a current profile ``(t, omega) -> I`` for the rotor.

    Before 0 and after ``t_end`` the state is held at its end value.
    """

    drive: CoilDrive
    command: object
    speed: object
    t_end: float
    solution: object = dataclasses.field(repr=False)
    table: object = dataclasses.field(repr=False)

    def state(self, t):
        """Chain state at ``t`` (s): shape (4,) or (4, n)."""
        return self.solution(np.clip(t, 0.0, self.t_end))

    def __call__(self, t, omega):
        """The current the damper's fluid sees at ``t`` (s), A; ``omega`` (rad/s) only shapes
        the result (the response already follows the prescribed speed)."""
        if np.ndim(t) == 0 and np.ndim(omega) == 0:
            return self.table.at(float(t))
        return self.table(np.asarray(t, dtype=float)) + 0.0 * np.asarray(omega, dtype=float)

    def columns(self, times):
        """Commanded, coil and fluid current (A), coil voltage (V) at ``times`` (s)."""
        t = np.asarray(times, dtype=float)
        omega = self.speed.omega_at(t)
        command = np.asarray(self.command(t, omega), dtype=float) + 0.0 * t
        state = self.state(t)
        return {"time_s": t, "omega_rad_per_s": omega, "commanded_current_A": command,
                "coil_current_A": state[COIL], "fluid_current_A": self.drive.fluid_current(state),
                "coil_voltage_V": self.drive.voltage(state, command)}


@dataclasses.dataclass(frozen=True)
class HermiteTable:
    """A piecewise cubic through (knot, value, slope); held constant outside the knots.

    The rotor's right-hand side reads its current once per call, so the scalar lookup
    (:meth:`at`) is plain Python arithmetic: a tenth of the cost of scipy's dense output.
    """

    knots: np.ndarray
    values: np.ndarray
    slopes: np.ndarray
    _lists: tuple = dataclasses.field(init=False, repr=False, compare=False, default=None)

    def __post_init__(self):
        object.__setattr__(self, "_lists", (self.knots.tolist(), self.values.tolist(),
                                            self.slopes.tolist()))

    def at(self, t):
        """Value at the scalar time ``t``."""
        knots, values, slopes = self._lists
        if t <= knots[0]:
            return values[0]
        if t >= knots[-1]:
            return values[-1]
        k = bisect.bisect_right(knots, t) - 1
        h = knots[k + 1] - knots[k]
        s = (t - knots[k]) / h
        return (values[k] * (1 + 2 * s) * (1 - s) ** 2 + h * slopes[k] * s * (1 - s) ** 2
                + values[k + 1] * s * s * (3 - 2 * s) + h * slopes[k + 1] * s * s * (s - 1))

    def __call__(self, t):
        """Values at the times ``t`` (array)."""
        t = np.clip(t, self.knots[0], self.knots[-1])
        k = np.clip(np.searchsorted(self.knots, t, side="right") - 1, 0, self.knots.size - 2)
        h = self.knots[k + 1] - self.knots[k]
        s = (t - self.knots[k]) / h
        return (self.values[k] * (1 + 2 * s) * (1 - s) ** 2 + h * self.slopes[k] * s * (1 - s) ** 2
                + self.values[k + 1] * s * s * (3 - 2 * s)
                + h * self.slopes[k + 1] * s * s * (s - 1))

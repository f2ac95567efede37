"""The coil drive inside ``mrcal simulate`` (current.dynamics = 'rl'): the current each case's
damper sees, its columns (commanded, coil and fluid current, coil voltage) and how late the
current reaches its high and low values (docs/theory.md §13)."""

import numpy as np

from dynamics.coil.drive import command_breaks

# share of the low-to-high step at which a current counts as switched: 95 % (three time
# constants of a first-order lag), the same level for the command and for the actual current
SWITCHED_SHARE = 0.95


def coil_response(setup, command):
    """The :class:`dynamics.coil.CurrentResponse` of ``setup.drive`` to ``command``, over the
    run (the solver restarts at the command's rows)."""
    breaks = command_breaks(command, setup.speed, setup.end_time)
    return setup.drive.response(command, setup.speed, setup.end_time, breaks)


def _first_crossing(t, values, level, rising):
    """First time (s) ``values`` reach ``level`` going up (``rising``) or down; None if never.
    Linear between samples."""
    beyond = values >= level if rising else values <= level
    k = int(np.argmax(beyond))
    if not beyond[k]:
        return None
    if k == 0:
        return float(t[0])
    v0, v1 = values[k - 1], values[k]
    return float(t[k - 1] + (level - v0) / (v1 - v0) * (t[k] - t[k - 1]))


def switch_delays(columns, low, high):
    """When the commanded and the fluid's current reach the high value (rise) and come back to
    the low value (fall), and how much later the actual current does, s and rad/s.

    Parameters
    ----------
    columns : dict of ndarray
        ``CurrentResponse.columns`` of one case (coil_<case>.csv).
    low, high : float
        The low and high currents of the schedule, A.
    """
    t, omega = columns["time_s"], columns["omega_rad_per_s"]
    step = high - low
    out = {"switched_share": SWITCHED_SHARE}
    for edge, level, rising in (("rise", low + SWITCHED_SHARE * step, True),
                                ("fall", high - SWITCHED_SHARE * step, False)):
        start = 0
        if not rising:  # the fall after the rise: search from the commanded high value on
            start = int(np.argmax(columns["commanded_current_A"] >= high))
        times = {}
        for who, column in (("commanded", "commanded_current_A"), ("actual", "fluid_current_A")):
            times[who] = _first_crossing(t[start:], columns[column][start:], level, rising)
        out[f"{edge}_commanded_time_s"] = times["commanded"]
        out[f"{edge}_actual_time_s"] = times["actual"]
        both = None not in times.values()
        out[f"{edge}_delay_s"] = times["actual"] - times["commanded"] if both else None
        out[f"{edge}_actual_speed_rad_per_s"] = (
            float(np.interp(times["actual"], t, omega)) if times["actual"] is not None else None)
    out["peak_voltage_V"] = float(np.max(np.abs(columns["coil_voltage_V"])))
    return out


def peaks_side_by_side(ideal, rl):
    """Peak orbit and force of the controlled case with the ideal and the R-L current."""
    keys = ("peak_amplitude_m", "peak_amplitude_speed_rad_per_s", "peak_transmitted_force_N",
            "peak_force_speed_rad_per_s")
    return {"ideal": {k: ideal[k] for k in keys}, "rl": {k: rl[k] for k in keys},
            "peak_amplitude_ratio_rl_to_ideal": rl["peak_amplitude_m"] / ideal["peak_amplitude_m"],
            "peak_force_ratio_rl_to_ideal":
                rl["peak_transmitted_force_N"] / ideal["peak_transmitted_force_N"]}


def drive_summary(drive):
    """The coil's resistance, inductance and time constant at 0 A, the loop's gains."""
    coil, amp = drive.coil, drive.amplifier
    return {"resistance_ohm": coil.resistance,
            "inductance_at_0A_H": float(coil.inductance(0.0)),
            "time_constant_at_0A_s": coil.time_constant(0.0),
            "proportional_gain_V_per_A": amp.proportional_gain,
            "integral_gain_V_per_A_s": amp.integral_gain, "max_voltage_V": amp.max_voltage,
            "fluid_response_time_s": (drive.fluid_lag.time_constant
                                      if drive.fluid_lag is not None else 0.0)}

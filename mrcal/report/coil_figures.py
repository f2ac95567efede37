"""The figure of the coil drive (current.dynamics = 'rl'): commanded and actual current against
time and against speed (beside the paper's fig. 17), and the coil voltage."""

from mrcal.report.canvas import subplots


def figure_coil(coil):
    """Current against time and speed, and voltage against time, of each case, as a Figure.

    Parameters
    ----------
    coil : dict
        ``{case name: columns}`` of ``CurrentResponse.columns`` (SI).
    """
    fig, (by_time, by_speed, voltage) = subplots(3, 1, figsize=(7, 9))
    for name, col in coil.items():
        t, omega = col["time_s"], col["omega_rad_per_s"]
        line, = by_time.plot(t, col["commanded_current_A"], lw=0.8, ls="--",
                             label=f"{name}: commanded")
        by_time.plot(t, col["fluid_current_A"], lw=1.2, color=line.get_color(),
                     label=f"{name}: actual (the fluid's)")
        by_speed.plot(omega, col["commanded_current_A"], lw=0.8, ls="--", color=line.get_color())
        by_speed.plot(omega, col["fluid_current_A"], lw=1.2, color=line.get_color())
        voltage.plot(t, col["coil_voltage_V"], lw=1.0, color=line.get_color(), label=name)
    by_time.set(xlabel="time [s]", ylabel="current [A]",
                title="Coil current: commanded (dashed) and actual")
    by_speed.set(xlabel="speed [rad/s]", ylabel="current [A]",
                 title="Current against speed (the paper's fig. 17 is the commanded one)")
    voltage.set(xlabel="time [s]", ylabel="coil voltage [V]", title="Amplifier output voltage")
    by_time.legend(fontsize=7)
    for ax in (by_time, by_speed, voltage):
        ax.grid(True, lw=0.3)
    fig.tight_layout()
    return fig

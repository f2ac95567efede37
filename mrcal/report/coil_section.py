"""The report's coil block (current.dynamics = 'rl'): how much later the current reaches its
high value, and the controlled peaks with the ideal and the R-L current side by side."""

from mrcal.report.document import Paragraph, Table

UM = 1e6  # m -> µm


def _ms(seconds):
    return "n/a" if seconds is None else f"{seconds * 1e3:.1f} ms"


def coil_blocks(summary):
    """Blocks of summary.json's ``coil``; [] for the ideal current."""
    coil = summary.get("coil")
    if not coil:
        return []
    drive = coil["drive"]
    blocks = [Paragraph(
        f"Coil drive (current.dynamics = \"rl\", docs/theory.md §13): R = "
        f"{drive['resistance_ohm']:.3g} Ω, L = {drive['inductance_at_0A_H']:.3g} H at 0 A "
        f"(L/R = {drive['time_constant_at_0A_s'] * 1e3:.0f} ms), supply ±"
        f"{drive['max_voltage_V']:g} V, fluid lag {drive['fluid_response_time_s'] * 1e3:g} ms. "
        "Commanded and actual current: coil_current.png.")]
    switch = coil.get("controlled_switch")
    if switch:
        share = f"{switch['switched_share']:.0%}"
        blocks.append(Paragraph(
            f"The controlled current reaches {share} of its high value "
            f"{_ms(switch['rise_delay_s'])} after the command does (at "
            f"{switch['rise_actual_speed_rad_per_s'] or float('nan'):.0f} rad/s), and comes back "
            f"to the low value {_ms(switch['fall_delay_s'])} after it; the amplifier's voltage "
            f"peaks at {switch['peak_voltage_V']:.3g} V."))
    peaks = coil.get("controlled_peaks")
    if peaks:
        ideal, rl = peaks["ideal"], peaks["rl"]
        rows = tuple(
            (label, f"{ideal[key] * scale:.4g}", f"{rl[key] * scale:.4g}",
             f"{rl[key] / ideal[key]:.4f}")
            for label, key, scale in (("peak orbit [µm]", "peak_amplitude_m", UM),
                                      ("at speed [rad/s]", "peak_amplitude_speed_rad_per_s", 1.0),
                                      ("peak transmitted force [N]", "peak_transmitted_force_N",
                                       1.0)))
        blocks.append(Table(("controlled case", "ideal current", "R–L current", "R–L / ideal"),
                            rows))
    return blocks

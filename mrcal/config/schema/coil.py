"""Sections of the coil drive: [coil] (the R-L circuit) and [amplifier] (the PI current
amplifier), used when current.dynamics = 'rl' (docs/theory.md §13).

The inductance comes from the run-up's own induction law by default (the flux crossing the film
once, Psi(I) = 2 pi R L B(c, I) per turn: the magnetic circuit the law was fitted to, saturating
when the law does), or is given, or is a Psi(I) table (the seam for the FEM flux linkage of a
calibration). The resistance comes from the copper wire of [geometry] at coil.temperature, or is
given.
"""

import math

import numpy as np

from dynamics.coil import (Coil, CoilDrive, ConstantInductance, CopperWire, FluidLag,
                           PIAmplifier, TabulatedFluxLinkage)
from dynamics.registry import Registry
from mrcal.config.study import Param
from mrcal.errors import ConfigError

# rows of the Psi(I) table the law gives, from 0 to LAW_TABLE_SPAN x the coil's maximum current:
# PCHIP through 41 rows of a smooth law is far inside the chain's tolerance, and the span covers
# the transient overshoot of a PI loop
LAW_TABLE_ROWS = 41
LAW_TABLE_SPAN = 1.5


def _law_flux(study, law):
    """Psi(I) per turn of the flux crossing the film once: 2 pi R L B(c, I) (the run-up's
    [damper] film and law)."""
    d = study.si("damper")
    currents = np.linspace(0.0, LAW_TABLE_SPAN * study.si("geometry")["max_current"],
                           LAW_TABLE_ROWS)
    area = 2.0 * math.pi * d["radius"] * d["length"]
    inductions = np.array([float(law.B(d["clearance"], i)) for i in currents])
    flat = np.flatnonzero(np.diff(inductions) <= 0)
    if flat.size:   # a tabulated law held constant above its table: Psi(I) would not rise
        raise ConfigError(
            f"{study.key('coil', 'inductance_model')}: 'law' needs B(c, I) rising up to "
            f"{LAW_TABLE_SPAN:g} x {study.key('geometry', 'max_current')} = {currents[-1]:g} A, "
            f"and the run-up's law stops rising at {currents[flat[0]]:.3g} A (a tabulated law "
            "is constant above its top current, and its end slope is 0 where the top rows "
            "saturate): add rows near the top of sweep.currents_A, or take "
            "coil.inductance_model = 'calibration' or 'given'")
    return TabulatedFluxLinkage(tuple(currents), tuple(area * inductions))


def _given_flux(study, law):
    return study.build("coil", ConstantInductance, {"inductance": study.key("coil", "inductance")},
                       turns=int(study.si("geometry")["turns"]))


def _table_flux(study, law):
    c = study.si("coil")
    return study.build("coil", TabulatedFluxLinkage,
                       {"flux_table": study.key("coil", "flux_table")},
                       currents=c["flux_table_currents"], fluxes=c["flux_table"])


def _calibration_flux(study, law):
    """Psi(I) per turn of the calibration's FEM (its ``coil_flux``, carried by the law it gave:
    mrcal.calibration.inductance), at the run-up's concentric film damper.clearance, divided by
    the turns of [geometry] so that N dPsi/dI is the FEM's whole winding's."""
    from mrcal.calibration.inductance import CoilFlux

    record = getattr(law, "coil_flux", None)
    if record is None:
        raise ConfigError(f"{study.key('coil', 'inductance_model')}: 'calibration' needs a "
                          "calibration with the coil's flux linkage (a calibration.json with "
                          "'coil_flux': --calibration FILE, mrcal run, or a Calibration's law)")
    flux = CoilFlux.from_record(record)
    psi = flux.at(study.si("damper")["clearance"]) / int(study.si("geometry")["turns"])
    return TabulatedFluxLinkage(tuple(flux.current_A), tuple(psi))


# coil.inductance_model -> builder(study, law) of Psi(I): a new source of the flux linkage is
# FLUX_MODELS.register(name, builder) or an entry point of mrcal.flux_models
FLUX_MODELS = Registry("coil.inductance_model", "mrcal.flux_models",
                       {"law": _law_flux, "given": _given_flux, "table": _table_flux,
                        "calibration": _calibration_flux})


def mean_turn_length(geometry):
    """2 pi times the radius of the winding's centre, m: the coil of [geometry] sits outside
    the film, from ring_radius + clearance over its height turns / (density x width)."""
    height = geometry["turns"] / geometry["current_density_per_ampere"] / geometry["coil_width"]
    return 2.0 * math.pi * (geometry["ring_radius"] + geometry["clearance"] + height / 2.0)


def _wire_resistance(study):
    g = study.si("geometry")
    wire = study.build("coil", CopperWire, {"diameter": study.key("geometry", "wire_diameter")},
                       diameter=g["wire_diameter"], turns=int(g["turns"]),
                       mean_turn_length=mean_turn_length(g))
    return wire.resistance


def _given_resistance(study):
    return study.si("coil")["resistance"]


# coil.resistance_model -> builder(study) of R, ohm (or an entry point of mrcal.resistance_models)
RESISTANCE_MODELS = Registry("coil.resistance_model", "mrcal.resistance_models",
                             {"wire": _wire_resistance, "given": _given_resistance})


def build_coil(study, law):
    """The coil of [coil]: turns of [geometry], its resistance and Psi(I)."""
    c = study.si("coil")
    flux = FLUX_MODELS[c["inductance_model"]](study, law)
    return study.build("coil", Coil, turns=int(study.si("geometry")["turns"]),
                       resistance=RESISTANCE_MODELS[c["resistance_model"]](study), flux=flux)


def build_amplifier(study, coil):
    """The PI amplifier of [amplifier], its gains designed for the coil at current.low."""
    a = study.si("amplifier")
    output = a["output_bandwidth"] or None
    try:
        return PIAmplifier.designed(coil, a["bandwidth"], a["max_voltage"], output,
                                    current=study.si("current")["low"])
    except ValueError as error:  # the gains follow from the bandwidth
        field = error.field if error.field in SECTIONS["amplifier"] else "bandwidth"
        raise ConfigError(f"{study.key('amplifier', field)}: {error.message}") from error


def _ideal(study, law):
    return None


def _rl(study, law):
    coil = build_coil(study, law)
    lag = study.si("fluid")["response_time"]
    return CoilDrive(coil, build_amplifier(study, coil), FluidLag(lag) if lag > 0 else None)


# current.dynamics -> builder(study, law) of the coil drive (None: the ideal current), or an
# entry point of mrcal.current_drives
DRIVES = Registry("current.dynamics", "mrcal.current_drives", {"ideal": _ideal, "rl": _rl})


def build_drive(study, law):
    """The coil drive of current.dynamics ('rl'), or None ('ideal')."""
    return DRIVES[study.si("current")["dynamics"]](study, law)


SECTIONS = {
    "coil": {
        "inductance_model": Param(
            "law", None, "flux linkage Psi(I) of the coil: 'law' (the flux of the run-up's "
            "induction law through the film, 2 pi R L B(c, I) per turn: the magnetic circuit "
            "the law describes, a planar law's flux taken over the ring's circumference), "
            "'given' (a constant coil.inductance), 'table' (flux_table_currents / "
            "flux_table) or 'calibration' (the FEM flux linkage of the calibration, its "
            "coil_flux: axisymmetric when fem.formulation = 'axisymmetric', else the planar "
            "value times half the mean turn length, stated as such)", source="choice",
            choices=FLUX_MODELS),
        "inductance": Param(1500.0, "mH", "inductance of the whole coil (inductance_model = "
                            "'given'); the paper's law gives about 1.6 H at the 1 mm film",
                            check="positive"),
        "flux_table_currents": Param([0.0, 1.0, 2.0, 3.0], "A", "currents of the Psi(I) "
                                     "table, from 0 (inductance_model = 'table')",
                                     source="choice", check="nonnegative"),
        "flux_table": Param([0.0, 6.0e-3, 11.0e-3, 13.0e-3], "Wb", "flux linkage per turn "
                            "at each current, from 0 and increasing (saturating here)",
                               source="choice", check="nonnegative"),
        "resistance_model": Param("wire", None, "coil resistance: 'wire' (copper of "
                                  "geometry.wire_diameter, geometry.turns turns of the mean "
                                  "turn of [geometry] at coil.temperature) or 'given' "
                                  "(coil.resistance)", source="choice",
                                  choices=RESISTANCE_MODELS),
        "resistance": Param(4.0, "ohm", "coil resistance (resistance_model = 'given')",
                            check="positive"),
        "temperature": Param(20.0, "degC", "winding temperature of the copper resistivity "
                             "(IEC 60028: 1/58 ohm mm^2/m at 20 degC, +0.393 %/K)"),
    },
    "amplifier": {
        "bandwidth": Param(20.0, "Hz", "closed-loop bandwidth of the PI current loop (gains "
                           "Kp = w L, Ki = w R cancel the coil's pole); 20 Hz: a 1 A step is "
                           "voltage-limited anyway with a 1.6 H coil", check="positive"),
        "max_voltage": Param(24.0, "V", "supply voltage limit ±V_max of the amplifier: a "
                             "common industrial 24 V supply; R I at the maximum current must "
                             "stay below it", check="positive"),
        "output_bandwidth": Param(0.0, "Hz", "first-order bandwidth of the amplifier's output "
                                  "stage; 0: none (ideal voltage source)",
                                  check="nonnegative"),
    },
}


def before_calibration(study):
    """``study`` as validated before its calibration exists: coil.inductance_model =
    'calibration' takes its Psi(I) from the calibration the run-up is built with (checked
    then, naming the key), so the rest of the drive (resistance, supply, gains) is checked
    now with the law's Psi(I)."""
    if study.si("coil")["inductance_model"] != "calibration":
        return study
    return study.with_values({"coil.inductance_model": "law"})


def validate(study):
    """The drive builds, and its voltage holds the largest commanded current (R I <= V_max)."""
    from mrcal.config.schema.dynamics import build_law

    study = before_calibration(study)
    drive = build_drive(study, build_law(study))
    if drive is None:
        return
    c = study.si("current")
    largest = max(c["high"], *c["control_currents"], *c["table_currents"])
    needed, supply = drive.coil.resistance * largest, drive.amplifier.max_voltage
    if needed > supply:
        raise ConfigError(f"{study.key('amplifier', 'max_voltage')}: {supply:g} V cannot hold "
                          f"{largest:g} A in the {drive.coil.resistance:.3g} ohm coil (needs "
                          f"R I = {needed:.3g} V)")

"""Sections of the rotor run-up: [damper], [fluid], [rotor], [speed], [current], [integrator].

The defaults are the documented example of dynamics/example.py (paper section 5): the paper gives
the speeds, the currents and the magnetic law; everything else is an assumption whose reason is
the ``doc`` of the key. ``validate`` builds the rotor, the damper, the profiles and the integrator
settings, so every cross-field check runs before a run-up starts.
"""

import dataclasses
import logging

import numpy as np

from dynamics import example
from dynamics.film.damper import ShortMRDamper
from dynamics.film.law import PAPER_X1, PAPER_X2_PRINTED, PaperLaw
from dynamics.film.rheology import RHEOLOGIES
from dynamics.film.yield_stress import BUILT_IN as BUILT_IN_FLUIDS
from dynamics.film.yield_stress import QuadraticYieldStress, TabulatedYieldStress
from dynamics.protocols import SpeedProfile, YieldStressLaw
from dynamics.registry import Registry
from dynamics.rotor.integrate import IntegratorSettings
from dynamics.rotor.profiles import (ConstantCurrent, ConstantSpeed, CurrentVsSpeed,
                                     CurrentVsTime, SineRamp, SpeedTable)
from dynamics.rotor.rigid import RigidRotor
from mrcal.config.schema.coil import DRIVES
from mrcal.config.study import Param
from mrcal.errors import ConfigError
from mrcal.scenario import PAPER_ROLES, CurrentCase, CurrentLevels, Scenario
from mrcal.config.units import from_si


def _from(table, name, unit, check=None, extra=""):
    """A Param whose default, reason and source are those of the example's ``table[name]``."""
    entry = table[name]
    default = from_si(entry.value, unit) if unit else entry.value
    return Param(default, unit, entry.reason + extra, source=entry.source, check=check)


log = logging.getLogger("mrcal")

QUICK_TIME_SCALE = 0.25  # --quick: the whole speed profile 4 times faster (a smoke test)


# --------------------------------------------------------------------------- builders
# Each choice of the sections below maps to its builder here, beside its schema entry.


def _labels(study, section, **names):
    """``{dataclass field: configuration key}`` for fields named unlike their schema param."""
    return {field: study.key(section, name) for field, name in names.items()}


def build_law(study):
    """The induction law of the [damper] X1, X2 (the paper's by default)."""
    damper = study.si("damper")
    return study.build("damper", PaperLaw, X1=damper["X1"], X2=damper["X2"])


def _constant_speed(study, s, time_scale):
    return study.build("speed", ConstantSpeed, _labels(study, "speed", omega="omega_start"),
                       omega=s["omega_start"])


def _speed_table(study, s, time_scale):
    times = tuple(t * time_scale for t in s["table_times"])
    return study.build("speed", SpeedTable, _labels(study, "speed", speed_table="table_times"),
                       times=times, omegas=s["table_speeds"])


def _sine_ramp(study, s, time_scale):
    return study.build("speed", SineRamp, ramp_start=s["ramp_start"] * time_scale,
                       ramp_duration=s["ramp_duration"] * time_scale)


# speed.profile -> builder(study, [speed] in SI, time scale) of a SpeedProfile: a new profile is
# a class with the SpeedProfile members and SPEED_PROFILES.register(name, builder) (or an entry
# point of the group mrcal.speed_profiles): docs/extending.md
SPEED_PROFILES = Registry("speed.profile", "mrcal.speed_profiles",
                          {"ramp": _sine_ramp, "constant": _constant_speed, "table": _speed_table},
                          contract=SpeedProfile)


def build_speed(study, time_scale=1.0):
    """The speed profile of [speed] and its end time (s); times multiplied by ``time_scale``."""
    s = study.si("speed")
    return SPEED_PROFILES.build(s["profile"], study, s, time_scale), s["end_time"] * time_scale


def build_currents(study, time_scale=1.0, levels=None):
    """``{role: CurrentCase}`` of the cases [current] asks for, in run order (``levels``: the
    study's :func:`build_levels`, if already built)."""
    c, levels = study.si("current"), levels or build_levels(study)

    def constant(role):
        profile = study.build("current", ConstantCurrent,
                              _labels(study, "current", current=role), current=c[role])
        return CurrentCase(role, f"{c[role]:g} A", profile)

    cases = {
        "low": lambda: constant("low"),
        "high": lambda: constant("high"),
        "controlled": lambda: CurrentCase("controlled", "controlled", levels.schedule),
        "time_table": lambda: CurrentCase("time_table", "time table", study.build(
            "current", CurrentVsTime, _labels(study, "current", current_table="table_times"),
            times=tuple(t * time_scale for t in c["table_times"]), currents=c["table_currents"])),
    }
    wanted = PAPER_ROLES if c["cases"] == "paper" else (c["cases"],)
    return {role: cases[role]() for role in wanted}


def build_levels(study):
    """The low, high and largest currents of the study, A, and its controlled schedule."""
    c = study.si("current")
    schedule = study.build("current", CurrentVsSpeed,
                           _labels(study, "current", current_table="control_speeds"),
                           speeds=c["control_speeds"], currents=c["control_currents"])
    return CurrentLevels(c["low"], c["high"], study.si("geometry")["max_current"], schedule)


def _quadratic_yield(study, fluid):
    return study.build("fluid", QuadraticYieldStress)


def _table_yield(study, fluid):
    labels = {"yield_stress_table": study.key("fluid", "yield_table_stress")}
    return study.build("fluid", TabulatedYieldStress, labels,
                       inductions=fluid["yield_table_B"], stresses=fluid["yield_table_stress"])


def _named_fluid(name):
    return lambda study, fluid: BUILT_IN_FLUIDS[name][0]()


# fluid.yield_stress -> builder(study, [fluid] in SI) of a YieldStressLaw tau_y(B): a new law is
# YIELD_STRESS_LAWS.register(name, builder) or an entry point of mrcal.yield_stress_laws
YIELD_STRESS_LAWS = Registry("fluid.yield_stress", "mrcal.yield_stress_laws",
                             {"quadratic": _quadratic_yield, "table": _table_yield,
                              **{name: _named_fluid(name) for name in BUILT_IN_FLUIDS}},
                             contract=YieldStressLaw)


def build_yield_stress(study):
    """The yield-stress law of [fluid] (tau_y = k_tau B^2 by default)."""
    fluid = study.si("fluid")
    return YIELD_STRESS_LAWS.build(fluid["yield_stress"], study, fluid)


def fluid_viscosity(study):
    """The plastic viscosity, Pa s: a named fluid's own unless fluid.viscosity is set."""
    fluid = study.si("fluid")
    if fluid["yield_stress"] in BUILT_IN_FLUIDS and study.is_default("fluid", "viscosity"):
        return BUILT_IN_FLUIDS[fluid["yield_stress"]][1]
    return fluid["viscosity"]


def effective_study(study):
    """``study`` with the values the run uses written out: a named fluid's own viscosity in
    fluid.viscosity when that key was left at its default (the saved config.toml then shows the
    viscosity of the run, and running it again gives the same run)."""
    used = fluid_viscosity(study)
    if used == study.si("fluid")["viscosity"]:
        return study
    return study.with_values({study.key("fluid", "viscosity"): used})


def build_rheology(study):
    """The rheology of damper.model: a dataclass builder (the built-ins, a plug-in's class)
    gets its fields named like [damper] keys (kappa) from the configuration; any other
    callable is called without arguments."""
    name = study.si("damper")["model"]
    builder = RHEOLOGIES[name]
    return RHEOLOGIES.checked(name, study.build("damper", builder)
                              if dataclasses.is_dataclass(builder) else builder())


def build_damper(study, law):
    """The short MR damper of [damper] and [fluid] with the induction law ``law``."""
    return study.build("damper", ShortMRDamper, viscosity=fluid_viscosity(study), law=law,
                       rheology=build_rheology(study), yield_stress=build_yield_stress(study))


def build_scenario(study, law=None, quick=False):
    """The :class:`~mrcal.scenario.Scenario` of ``study``: rotor, damper, profiles, cases and
    settings, built and checked (every check runs here, before computing).

    Parameters
    ----------
    study : mrcal.config.Study
    law : dynamics.InductionLaw, optional
        B(h, I); default the [damper] X1, X2 of the study (the paper's law).
    quick : bool
        Every time of the profiles scaled by QUICK_TIME_SCALE (a smoke test).
    """
    from mrcal.config.schema.coil import build_drive

    law = build_law(study) if law is None else law
    scale = QUICK_TIME_SCALE if quick else 1.0
    speed, end_time = build_speed(study, scale)
    s, levels = study.si("speed"), build_levels(study)
    return Scenario(
        rotor=study.build("rotor", RigidRotor), damper=build_damper(study, law), speed=speed,
        end_time=end_time, cases=build_currents(study, scale, levels), levels=levels,
        settings=study.build("integrator", IntegratorSettings),
        bearing_stiffness=study.si("rotor")["bearing_stiffness"],
        campbell_speeds=np.linspace(0.0, s["campbell_max_speed"],
                                    max(int(s["campbell_points"]), 2)),
        min_film=study.si("damper")["min_film"], drive=build_drive(study, law),
        time_scale=scale)


def resolved_scenario(study, law=None, quick=False):
    """The scenario of ``study`` for a stage that runs no run-up with a calibrated coil (the
    Campbell diagram, the report, the optimiser's bounds): a coil whose Psi(I) is to come from
    the calibration is built with the law's meanwhile (:func:`~mrcal.config.schema.coil.
    before_calibration`), which changes nothing they read."""
    from mrcal.config.schema.coil import before_calibration
    return build_scenario(before_calibration(study), law, quick)


# --------------------------------------------------------------------------- schema


# L / (2 R) above which the short-damper (Ocvirk) pressure is a poor approximation: the usual
# limit of the short-bearing theory is L/D <= 0.5 (the example has 0.43)
SHORT_DAMPER_LIMIT = 0.5

_R, _D, _F, _S, _C = example.ROTOR, example.DAMPER, example.FLUID, example.SPEED, example.CURRENT

SECTIONS = {
    "damper": {
        "radius": _from(_D, "radius", "mm", "positive"),
        "length": _from(_D, "length", "mm", "positive"),
        "clearance": _from(_D, "clearance", "mm", "positive"),
        "min_film": _from(_D, "min_film", "um", "nonnegative"),
        "p_ambient": _from(_D, "p_ambient", "kPa", "nonnegative"),
        "p_cavitation": _from(_D, "p_cavitation", "kPa", "nonnegative"),
        "model": Param("bilinear", None, "fluid model of the run-up: 'bilinear' (regularised "
                       "Bingham: the unyielded core flows with viscosity kappa * eta, an ODE "
                       "the integrator can follow through stick) or 'bingham' (the paper's, "
                       "integrated exactly through stick and slip: docs/theory.md §8)",
                       source="choice", choices=RHEOLOGIES),
        "kappa": Param(example.KAPPA.value, None, example.KAPPA.reason, source="choice",
                       check="positive", maximum=1e9),  # beyond, the core is rigid anyway
        "X1": Param(PAPER_X1, "A_per_T", "induction law B = I / (X1 + X2 h): steel-path constant "
                    "(paper's fit); replaced by --calibration FILE", source="paper",
                    check="positive"),
        "X2": Param(PAPER_X2_PRINTED, "A_per_T_mm", "induction law: film constant, the paper's "
                    f"{PAPER_X2_PRINTED} read per millimetre (docs/theory.md §2); replaced by "
                    "--calibration FILE", source="paper", check="nonnegative"),
    },
    "fluid": {
        "viscosity": _from(_F, "viscosity", "Pa_s", "positive"),
        "k_tau": _from(_F, "k_tau", "Pa_per_T2", "nonnegative"),
        "yield_stress": Param("quadratic", None, "yield-stress law tau_y(B): 'quadratic' "
                              "(k_tau B^2, the paper's), 'table' (yield_table_B / "
                              "yield_table_stress, linear between rows, constant beyond: "
                              "saturation) or a built-in commercial fluid, "
                              + ", ".join(f"'{n}'" for n in BUILT_IN_FLUIDS)
                              + " (its published curve and, unless fluid.viscosity is set, "
                              "its viscosity; dynamics/film/yield_stress.py names the source)",
                              source="choice", choices=YIELD_STRESS_LAWS),
        "yield_table_B": Param([0.0, 0.5, 1.0, 1.5], "T", "inductions of a yield-stress "
                               "table (yield_stress = 'table'), from 0", source="choice",
                               check="nonnegative"),
        "yield_table_stress": Param([0.0, 20.0, 40.0, 45.0], "kPa", "yield stresses of the "
                                    "table, from 0 at 0 T", source="choice",
                                    check="nonnegative"),
        "response_time": Param(0.0, "ms", "first-order lag of the fluid's yield stress behind "
                               "the coil current (current.dynamics = 'rl'); 0: none, the "
                               "paper's; published MR fluids respond in about 1-5 ms (2 ms: "
                               "dynamics/coil/fluid_lag.py names the sources)",
                               check="nonnegative"),
    },
    "rotor": {
        "mass": _from(_R, "mass", "kg", "positive"),
        "diametral_inertia": _from(_R, "diametral_inertia", "kg_m2", "positive"),
        "axial_inertia": _from(_R, "axial_inertia", "kg_m2", "positive"),
        "eccentricity": _from(_R, "eccentricity", "um", "nonnegative"),
        "support_positions": _from(_R, "support_positions", "mm"),
        "cage_stiffness": _from(_R, "cage_stiffness", "N_per_m", "positive"),
        "bearing_stiffness": _from(_R, "bearing_stiffness", "N_per_m", "positive"),
    },
    "speed": {
        "profile": Param("ramp", None, "speed profile: 'ramp' (the paper's: omega_start, a sine "
                         "ramp to omega_end, then constant), 'constant' (omega_start) or 'table' "
                         "(table_times / table_speeds, linear between rows)", source="choice",
                         choices=SPEED_PROFILES),
        "omega_start": _from(_S, "omega_start", "rad_per_s", "nonnegative"),
        "omega_end": _from(_S, "omega_end", "rad_per_s", "nonnegative"),
        "ramp_start": _from(_S, "ramp_start", "s", "nonnegative"),
        "ramp_duration": _from(_S, "ramp_duration", "s", "positive"),
        "end_time": _from(_S, "end_time", "s", "positive"),
        "table_times": Param([0.0, 3.0], "s", "times of a speed table (profile = 'table')",
                             source="choice", check="nonnegative"),
        "table_speeds": Param([50.0, 400.0], "rad_per_s", "speeds of a speed table",
                              source="choice", check="nonnegative"),
        "campbell_max_speed": Param(600.0, "rad_per_s", "top of the Campbell diagram's speed "
                                    "axis (1.5 x the top speed)", source="choice",
                                    check="positive"),
        "campbell_points": Param(601, None, "speeds of the Campbell diagram (critical speeds "
                                 "are refined between them)", source="choice", check="positive"),
    },
    "current": {
        "cases": Param("paper", None, "which cases to simulate: 'paper' (low, high and "
                       "controlled), or one of 'low', 'high', 'controlled', 'time_table'",
                       source="choice",
                       choices=("paper", "low", "high", "controlled", "time_table")),
        "low": _from(_C, "low", "A", "nonnegative"),
        "high": _from(_C, "high", "A", "nonnegative"),
        "control_speeds": _from(_C, "control_speeds", "rad_per_s", "nonnegative"),
        "control_currents": _from(_C, "control_currents", "A", "nonnegative"),
        "table_times": Param([0.0, 3.6], "s", "times of a current-vs-time table "
                             "(cases = 'time_table')", source="choice", check="nonnegative"),
        "table_currents": Param([1.0, 2.0], "A", "currents of the current-vs-time table",
                                source="choice", check="nonnegative"),
        "dynamics": Param("ideal", None, "how the damper's current follows the command: "
                          "'ideal' (at once, the paper's) or 'rl' (the coil's R-L circuit on a "
                          "PI amplifier with a voltage limit, [coil] and [amplifier], and the "
                          "fluid's lag fluid.response_time: docs/theory.md §13)",
                          source="choice", choices=DRIVES),
    },
    "integrator": {
        "method": Param("LSODA", None, "scipy integrator: LSODA (switches between Adams and "
                        "BDF when the film stiffens), Radau, BDF, or the explicit RK45, DOP853",
                        source="choice", choices=("LSODA", "Radau", "BDF", "RK45", "DOP853")),
        "rtol": Param(example.RTOL.value, None, example.RTOL.reason, source="choice",
                      check="positive", maximum=0.1),  # above 10 %, no digit is kept
        "atol": Param(from_si(example.ATOL.value, "um"), "um", example.ATOL.reason,
                      source="choice", check="positive"),
        "record_interval": Param(from_si(example.RECORD.value, "ms"), "ms",
                                 example.RECORD.reason, source="choice", check="positive"),
        "max_step": Param(from_si(example.MAX_STEP.value, "ms"), "ms", example.MAX_STEP.reason,
                          source="choice", check="positive"),
        "max_rhs": Param(example.MAX_RHS.value, None, example.MAX_RHS.reason, source="choice",
                         check="positive"),
    },
}


def validate(study):
    """Check the cross-field limits, then build the rotor, damper, profiles and integrator
    settings (raises ConfigError; warns through the "mrcal" logger on extrapolation)."""
    from mrcal.config.schema.coil import before_calibration

    _check_currents(study)
    _check_film(study)
    _warn_outside_assumptions(study)
    for quick in (False, True):
        build_scenario(before_calibration(study), build_law(study), quick)


def _refuse(study, section, name, problem):
    raise ConfigError(f"{study.key(section, name)}: {problem}")


def _check_currents(study):
    """Low below high (two cases, two names), every current within the coil's maximum."""
    c = study.si("current")
    if not c["low"] < c["high"]:
        _refuse(study, "current", "high", f"must exceed {study.key('current', 'low')} "
                f"({c['low']:g} A), got {c['high']:g} A")
    limit = study.si("geometry")["max_current"]
    for name in ("low", "high", "control_currents", "table_currents"):
        values = c[name] if isinstance(c[name], tuple) else (c[name],)
        if max(values, default=0.0) > limit:
            _refuse(study, "current", name, f"{max(values):g} A exceeds "
                    f"{study.key('geometry', 'max_current')} = {limit:g} A")


def _check_film(study):
    """The thinnest film inside the clearance, the clearance inside the ring radius."""
    d = study.si("damper")
    if not d["min_film"] < d["clearance"]:
        _refuse(study, "damper", "min_film", f"must be below {study.key('damper', 'clearance')} "
                f"({d['clearance'] * 1e3:g} mm), got {d['min_film'] * 1e6:g} um")
    if not d["clearance"] < d["radius"]:
        _refuse(study, "damper", "clearance", f"must be below {study.key('damper', 'radius')} "
                f"({d['radius'] * 1e3:g} mm), got {d['clearance'] * 1e3:g} mm")


def _warn_outside_assumptions(study):
    """Warn when the induction law is extrapolated or the damper is not short."""
    d, sweep = study.si("damper"), study.si("sweep")
    if not sweep["film_min"] <= d["clearance"] <= sweep["film_max"]:
        log.warning("%s = %g mm lies outside the calibrated films [%g, %g] mm (%s, %s): the "
                    "induction law is extrapolated", study.key("damper", "clearance"),
                    d["clearance"] * 1e3, sweep["film_min"] * 1e3, sweep["film_max"] * 1e3,
                    study.key("sweep", "film_min"), study.key("sweep", "film_max"))
    ratio = d["length"] / (2.0 * d["radius"])
    if ratio > SHORT_DAMPER_LIMIT:
        log.warning("%s / (2 %s) = %.2f exceeds %g: the short-damper approximation of the "
                    "film pressure is doubtful", study.key("damper", "length"),
                    study.key("damper", "radius"), ratio, SHORT_DAMPER_LIMIT)

"""Dynamics: short MR squeeze-film damper force, rigid rotor run-up, Campbell diagram.

This package never imports ``fem``, ``geometry``, scikit-fem or ``mrcal``: it receives the
induction law B(h, I) and the fluid and rotor parameters as plain SI values. The contracts of its
extension points are the Protocols of :mod:`dynamics.protocols`; :class:`dynamics.registry.Registry`
holds the named choices a configuration selects (docs/extending.md).
"""

from dynamics import defaults
from dynamics.rotor.campbell import campbell, locked_campbell
from dynamics.film.damper import ShortMRDamper
from dynamics.errors import DynamicsError, FilmContactError
from dynamics.example import damper_example, rotor_example
from dynamics.rotor.integrate import IntegratorSettings, integrate
from dynamics.film.law import InductionLaw, PaperLaw, TabulatedLaw
from dynamics.film.linear_damper import LinearDamper
from dynamics.film.rheology import RHEOLOGIES, BilinearBingham, Bingham, rheology
from dynamics.protocols import (CompiledLaw, CurrentProfile, InductionModel, Rheology,
                                SpeedProfile, YieldStressLaw)
from dynamics.registry import Registry
from dynamics.rotor.profiles import (ConstantCurrent, ConstantSpeed, CurrentVsSpeed, CurrentVsTime,
                               SineRamp, SpeedTable)
from dynamics.rotor.rigid import RigidRotor
from dynamics.rotor.runup import RunUp

__all__ = [
    "BilinearBingham", "Bingham", "RHEOLOGIES", "defaults", "rheology", "ConstantCurrent", "ConstantSpeed", "CurrentVsSpeed", "CurrentVsTime", "DynamicsError",
    "FilmContactError", "InductionLaw", "IntegratorSettings", "LinearDamper", "PaperLaw", "RigidRotor",
    "RunUp", "ShortMRDamper", "SineRamp", "SpeedTable", "TabulatedLaw", "campbell", "damper_example",
    "integrate", "locked_campbell", "rotor_example",
    # the contracts of the extension points and the registry of a configuration choice
    "CompiledLaw", "CurrentProfile", "InductionModel", "Registry", "Rheology", "SpeedProfile",
    "YieldStressLaw",
]

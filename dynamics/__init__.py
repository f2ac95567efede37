"""Dynamics: short MR squeeze-film damper force, rigid rotor run-up, Campbell diagram.

This package never imports ``fem``, ``geometry``, scikit-fem or ``mrcal``: it receives the
induction law B(h, I) and the fluid and rotor parameters as plain SI values. The contracts of its
extension points are the Protocols of :mod:`dynamics.protocols`; :class:`dynamics.registry.Registry`
holds the named choices a configuration selects (docs/extending.md).
"""

import importlib

# public name -> the module that defines it: imported on first use, so that a light user of the
# package (a registry, the errors, a command's --help) does not load numba and scipy
_EXPORTS = {
    "defaults": None, "campbell": "dynamics.rotor.campbell",
    "locked_campbell": "dynamics.rotor.campbell", "ShortMRDamper": "dynamics.film.damper",
    "DynamicsError": "dynamics.errors", "FilmContactError": "dynamics.errors",
    "damper_example": "dynamics.example", "rotor_example": "dynamics.example",
    "IntegratorSettings": "dynamics.rotor.integrate", "integrate": "dynamics.rotor.integrate",
    "InductionLaw": "dynamics.film.law", "PaperLaw": "dynamics.film.law",
    "TabulatedLaw": "dynamics.film.law", "LinearDamper": "dynamics.film.linear_damper",
    "RHEOLOGIES": "dynamics.film.rheology", "BilinearBingham": "dynamics.film.rheology",
    "Bingham": "dynamics.film.rheology", "rheology": "dynamics.film.rheology",
    # the contracts of the extension points and the registry of a configuration choice
    **{name: "dynamics.protocols" for name in ("CompiledLaw", "CurrentProfile",
                                               "InductionModel", "Rheology", "SpeedProfile",
                                               "YieldStressLaw")},
    "Registry": "dynamics.registry",
    **{name: "dynamics.rotor.profiles" for name in ("ConstantCurrent", "ConstantSpeed",
                                                    "CurrentVsSpeed", "CurrentVsTime",
                                                    "SineRamp", "SpeedTable")},
    "RigidRotor": "dynamics.rotor.rigid", "RunUp": "dynamics.rotor.runup",
}

__all__ = sorted(_EXPORTS)


def __getattr__(name):
    module = _EXPORTS.get(name, "")
    if module == "":
        raise AttributeError(f"module 'dynamics' has no attribute {name!r}")
    value = importlib.import_module(f"dynamics.{name}" if module is None else module)
    value = value if module is None else getattr(value, name)
    globals()[name] = value
    return value


def __dir__():
    return sorted({*globals(), *__all__})

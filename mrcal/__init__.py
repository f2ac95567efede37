"""mrcal: magnetic calibration and rotor run-up simulation of short MR squeeze-film dampers.

The chain: ``geometry`` (damper cross-section, mesh) -> ``fem`` (planar magnetostatics) ->
``mrcal`` (sweep, fit of B = I / (X1 + X2 h), comparison with the paper, command line, report)
-> ``dynamics`` (short MR squeeze-film damper force, rigid rotor run-up, Campbell diagram).

The library API (:mod:`mrcal.api`) is available at the top level: ``mrcal.Study``,
``mrcal.calibrate``, ``mrcal.campbell``, ``mrcal.simulate``, ``mrcal.compare``, ``mrcal.mesh``,
``mrcal.run``. It is imported on first use, so ``import mrcal`` stays light. ``mrcal.plugins``
holds the registries of the configuration's choices a user extends (docs/extending.md).
"""

__version__ = "0.1.0"
DISTRIBUTION = "mrcal-sfd"


def __getattr__(name: str) -> object:
    import importlib

    api = importlib.import_module("mrcal.api")
    if name in api.__all__:
        return getattr(api, name)
    raise AttributeError(f"module 'mrcal' has no attribute {name!r}")


def __dir__() -> list[str]:
    import importlib

    api = importlib.import_module("mrcal.api")
    return sorted({*globals(), *api.__all__})

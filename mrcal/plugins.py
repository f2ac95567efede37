"""The plug-in routes: every configuration choice a user can extend without editing mrcal.

Each attribute is a :class:`dynamics.registry.Registry`; ``register(name, builder)`` adds a
choice (a duplicate name is refused unless ``replace=True``), and an installed package adds one
through the registry's entry-point group, loaded once, on the first read::

    import mrcal
    mrcal.plugins.speed_profiles.register("hold", lambda study, speed, time_scale: MyProfile())
    study = mrcal.Study.default().with_values({"speed.profile": "hold"})

========================  =============================  ==================================
registry                  configuration key / option     builder -> product (its contract)
========================  =============================  ==================================
``speed_profiles``        ``speed.profile``              ``(study, [speed] SI, time_scale)``
                                                         -> SpeedProfile
``rheologies``            ``damper.model``               a dataclass (fields from [damper])
                                                         or ``()`` -> Rheology
``yield_stress_laws``     ``fluid.yield_stress``         ``(study, [fluid] SI)``
                                                         -> YieldStressLaw
``steel_curves``          ``materials.steel_curve``      ``()`` -> fem.BHCurve
``fluid_curves``          ``materials.fluid_curve``      ``()`` -> fem.BHCurve
``flux_models``           ``coil.inductance_model``      ``(study, law)`` -> flux linkage
``resistance_models``     ``coil.resistance_model``      ``(study)`` -> ohm
``current_drives``        ``current.dynamics``           ``(study, law)`` -> drive or None
``executors``             ``--executor``                 ``(workers, scheduler)`` -> Executor
========================  =============================  ==================================

The contracts are the Protocols of :mod:`dynamics.protocols` and
:class:`mrcal.studies.executors.Executor`; docs/extending.md has a worked example of each route.
A choice registered in a script exists in that process (and in the workers a fork starts); an
entry point exists wherever the package is installed, the workers of a study included.
"""

from dynamics.film.rheology import RHEOLOGIES as rheologies
from dynamics.registry import Registry
from mrcal.config.schema.coil import DRIVES as current_drives
from mrcal.config.schema.coil import FLUX_MODELS as flux_models
from mrcal.config.schema.coil import RESISTANCE_MODELS as resistance_models
from mrcal.config.schema.dynamics import SPEED_PROFILES as speed_profiles
from mrcal.config.schema.dynamics import YIELD_STRESS_LAWS as yield_stress_laws
from mrcal.config.schema.magnetics import FLUID_CURVES as fluid_curves
from mrcal.config.schema.magnetics import STEEL_CURVES as steel_curves
from mrcal.studies.executors import EXECUTORS as executors

REGISTRIES: dict[str, Registry] = {
    registry.group: registry
    for registry in (speed_profiles, rheologies, yield_stress_laws, steel_curves, fluid_curves,
                     flux_models, resistance_models, current_drives, executors)}
"""Every registry by its entry-point group (``"mrcal.speed_profiles"`` ...)."""

__all__ = ["REGISTRIES", "Registry", "current_drives", "executors", "fluid_curves",
           "flux_models", "resistance_models", "rheologies", "speed_profiles", "steel_curves",
           "yield_stress_laws"]

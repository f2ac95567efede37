"""The configuration schema, assembled from one module per area of the chain.

Each module defines ``SECTIONS = {section: {name: Param}}`` and may define ``validate(study)``,
which builds its library objects so that every cross-field check runs before any computation.
"""

import importlib

MODULES = ("mrcal.config.schema.magnetics", "mrcal.config.schema.dynamics",
           "mrcal.config.schema.outputs", "mrcal.config.schema.bearing",
           "mrcal.config.schema.coil", "mrcal.config.schema.drawing")
# outputs first: its [limits] checks bound the sizes that the other checks allocate; the
# drawing last: it meshes, once every cheaper check has passed
VALIDATION_ORDER = (MODULES[2], MODULES[0], MODULES[1], MODULES[3], MODULES[4], MODULES[5])


def _modules(order=MODULES):
    return [importlib.import_module(name) for name in order]


def load_schema():
    """The whole schema: ``{section: {name: Param}}`` in the order a study file lists them."""
    schema = {}
    for module in _modules():
        for section, params in module.SECTIONS.items():
            if section in schema:
                raise RuntimeError(f"section {section!r} defined twice in the schema")
            schema[section] = params
    return schema


def validate(study):
    """Run every area's cross-field validation on ``study`` (raises ConfigError)."""
    for module in _modules(VALIDATION_ORDER):
        check = getattr(module, "validate", None)
        if check is not None:
            check(study)

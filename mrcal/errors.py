"""Typed errors of the mrcal package (configuration and command-line level)."""


class ConfigError(ValueError):
    """Invalid configuration: unknown key, wrong type or unit, or a non-physical value.

    The message is one line and starts with the offending key, ``section.key_unit: problem``.
    """

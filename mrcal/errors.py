"""Typed errors of the mrcal package (configuration and command-line level)."""


class ConfigError(ValueError):
    """Invalid configuration: unknown key, wrong type or unit, or a non-physical value.

    The message is one line and starts with the offending key, ``section.key_unit: problem``.
    """


class ArgumentError(ConfigError, TypeError):
    """A library function called with an argument of the wrong kind (a ``str`` where a
    :class:`mrcal.Study` belongs, the options of another stage): both a ValueError and a
    TypeError, and its one-line message starts with the argument's name."""


def short_repr(value, limit=60):
    """``repr(value)`` cut to ``limit`` characters, for a one-line message."""
    text = repr(value)
    return text if len(text) <= limit else text[: limit - 3] + "..."

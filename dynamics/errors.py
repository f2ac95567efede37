"""Typed errors of the dynamics package.

Every error names the offending parameter or state in ``field`` so that the command line can
turn it into a one-line message naming the configuration key.
"""


class DynamicsError(ValueError):
    """A non-physical parameter or state in the damper or rotor model.

    Parameters
    ----------
    field : str or None
        Name of the offending parameter (as the dataclass field / schema name), or None.
    message : str
        What is wrong, in one line.
    """

    def __init__(self, field, message):
        self.field = field
        self.message = message
        super().__init__(f"{field}: {message}" if field else message)


class FilmContactError(DynamicsError):
    """The squeeze film closed (h <= 0): the journal touches the outer ring.

    Raised by the damper force with the offending state, and by the rotor integration, which
    keeps everything computed up to that time in ``partial`` (set by the integrator).
    """

    def __init__(self, message, partial=None):
        super().__init__(None, message)
        self.partial = partial

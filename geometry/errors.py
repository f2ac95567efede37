"""Typed errors of the geometry package."""


class GeometryError(ValueError):
    """An invalid damper cross-section or mesh request.

    Parameters
    ----------
    field : str
        Name of the offending parameter, spelled like the dataclass field (and the schema key
        without its unit suffix), so that the command line can name the configuration key.
    message : str
        What is wrong, in one line.
    """

    def __init__(self, field, message):
        self.field = field
        self.message = message
        super().__init__(f"{field}: {message}")


def mm(length):
    """A length in metres written in millimetres for messages, e.g. '2.5 mm'."""
    return f"{length * 1e3:.6g} mm"

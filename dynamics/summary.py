"""``summary()``: a built object described in plain JSON values, with the units in the keys.

Every object a scenario is built of (rotor, damper, rheology, yield-stress law, speed and current
profiles, integrator settings, coil drive) says what it is in the same way as the induction law
does (:meth:`dynamics.InductionLaw.summary`), so that a run's ``summary.json`` records the objects
the run used, and a report reads them back instead of re-deriving them from the configuration.
"""

import numpy as np


class Summarised:
    """Mixin giving a (dataclass) object ``summary()`` from its class's ``SUMMARY`` table.

    ``SUMMARY`` maps an attribute name to its unit suffix (``"kg"``, ``"rad_per_s"``; ``""``
    for a pure number or a name). Nested objects with a ``summary()`` are summarised in turn;
    an attribute that is None (an option not taken) is left out.
    """

    SUMMARY = {}

    def summary(self):
        """``{"kind": class name, "<attribute>_<unit>": value, ...}``, JSON-ready, SI."""
        out = {"kind": type(self).__name__}
        for name, unit in self.SUMMARY.items():
            value = getattr(self, name)
            if value is not None:
                out[f"{name}_{unit}" if unit else name] = plain(value)
        return out


def plain(value):
    """``value`` as JSON data: a summary for an object that has one, lists for sequences."""
    summary = getattr(value, "summary", None)
    if callable(summary):
        return summary()
    if isinstance(value, (tuple, list, np.ndarray)):
        return [plain(v) for v in value]
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    if isinstance(value, (int, np.integer)):
        return int(value)
    if isinstance(value, (float, np.floating)):
        return float(value)
    if value is None or isinstance(value, str):
        return value
    # an object of the user's without a summary: its class, its name if it has one, its repr
    name = getattr(value, "name", None)
    return {"kind": type(value).__name__, **({"name": name} if isinstance(name, str) else {}),
            "repr": repr(value)}

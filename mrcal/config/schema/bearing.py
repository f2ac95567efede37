"""The ``[bearing]`` section: the grid of the equivalent-coefficient map (``mrcal bearing``).

The map samples circular centred orbits (docs/theory.md §12): whirl frequency = rotor speed
(the imbalance whirls synchronously), orbit radius as a share of the clearance, coil current.
The same orbit shares are the static eccentricities of the small-perturbation coefficients.
"""

import dataclasses

from mrcal.config.study import Param
from mrcal.errors import ConfigError

# One grid point is ORBIT_PHASES (8) film states of the compiled kernel. Measured on the shared
# 2-core machine at load 6.6: 0.42 ms a point (bilinear, 20 000 points in 8.4 s), 0.24 ms
# (Bingham); the bilinear figure, rounded up, bounds the cost
SECONDS_PER_POINT = 4.5e-4

SECTIONS = {
    "bearing": {
        "speeds": Param([50.0, 100.0, 150.0, 200.0, 250.0, 300.0, 350.0, 400.0], "rad_per_s",
                        "rotor speeds (= whirl frequencies) of the coefficient map: the run-up's "
                        "range", source="choice", check="positive"),
        "orbit_ratios": Param([0.1, 0.3, 0.5, 0.7], None, "orbit radii of the map as shares "
                              "of the clearance, each in (0, 1); also the static "
                              "eccentricities of the small-perturbation coefficients",
                              source="choice", check="positive"),
        "currents": Param([0.0, 1.0, 2.0], "A", "coil currents of the map", source="choice",
                          check="nonnegative"),
        "max_points": Param(200_000, None, "most points (speeds x orbits x currents) of the "
                            f"map: about {SECONDS_PER_POINT * 200_000:.0f} s", source="choice",
                            check="positive"),
    },
}


def validate(study):
    """Orbit shares inside the clearance, currents within the coil's maximum, the grid's cost."""
    b = study.si("bearing")
    key = study.key
    if not all(0.0 < r < 1.0 for r in b["orbit_ratios"]):
        raise ConfigError(f"{key('bearing', 'orbit_ratios')}: every share of the clearance must "
                          f"lie in (0, 1), got {list(b['orbit_ratios'])}")
    limit = study.si("geometry")["max_current"]
    if max(b["currents"], default=0.0) > limit:
        raise ConfigError(f"{key('bearing', 'currents')}: {max(b['currents']):g} A exceeds "
                          f"{key('geometry', 'max_current')} = {limit:g} A")
    points = len(b["speeds"]) * len(b["orbit_ratios"]) * len(b["currents"])
    if points > b["max_points"]:
        raise ConfigError(f"{key('bearing', 'speeds')}: the map has {points} points (about "
                          f"{points * SECONDS_PER_POINT:.3g} s), above "
                          f"{key('bearing', 'max_points')} = {b['max_points']}; raise it with "
                          f"--set {key('bearing', 'max_points')}=N if you mean it")


@dataclasses.dataclass(frozen=True)
class BearingGrid:
    """The grid of the coefficient map.

    Parameters
    ----------
    speeds : tuple of float
        Rotor speeds = whirl frequencies, rad/s.
    orbit_ratios : tuple of float
        Orbit radii as shares of the clearance, each in (0, 1).
    currents : tuple of float
        Coil currents, A.
    """

    speeds: tuple
    orbit_ratios: tuple
    currents: tuple


def bearing_grid_of(study):
    """The [bearing] grid of ``study``."""
    b = study.si("bearing")
    return BearingGrid(tuple(b["speeds"]), tuple(b["orbit_ratios"]), tuple(b["currents"]))

"""The parametric planar cross-section of the MR squeeze-film damper (a cut through its axis).

x is the axial coordinate (0 at the middle of the damper), y the radial one (the cut shows the
top half at y > 0 and the bottom half at y < 0). The inner assembly (shaft, sleeve, bearing,
inner ring, lower end of the cage spring) is displaced by the eccentricity e along +y, so the top
film is h = c - e thick and the bottom one c + e.

Magnetic layout (an assumption: the paper's figure 4 is not in the text). Each coil sits in a
steel casing beside the outer ring; its flux loop runs outer ring -> film -> inner ring -> cage
spring -> casing -> outer ring, so it crosses the film once and returns through steel that
bypasses the film. This is what the paper's X2 = 1 / (mu0 * 5 * 240) implies (docs/theory.md
§1). Both coils push their flux outward through the same film (opposite windings), which is why
the film spans the whole damper length between them and is averaged over its whole length.
"""

import math
from dataclasses import dataclass, replace

from geometry import regions as R
from geometry.errors import GeometryError, mm
from geometry.rectangles import Rect, check_disjoint

_POSITIVE = ("shaft_radius", "sleeve_radius", "bearing_radius", "ring_radius", "clearance",
            "damper_length", "bearing_length", "coil_width", "casing_thickness",
            "spring_width", "air_margin", "current_density_per_ampere", "wire_diameter")

# Densest packing of round wires (hexagonal): a coil window holding the turns needs at least this.
_MAX_FILL = 0.9069


@dataclass(frozen=True)
class DamperSection:
    """Dimensions of the damper cross-section, SI units (metres, A/m^2).

    Parameters
    ----------
    shaft_radius : float
        Shaft radius, m.
    sleeve_radius : float
        Outer radius of the aluminium sleeve on the shaft, m.
    bearing_radius : float
        Outer radius of the ball bearing (modelled as a solid steel ring), m.
    ring_radius : float
        Outer radius R of the inner ring = inner radius of the film, m.
    clearance : float
        Nominal film thickness c, m.
    damper_length : float
        Axial length L of the film and of the outer ring, m.
    bearing_length : float
        Axial length of the bearing and the sleeve, m.
    coil_width : float
        Axial width of each coil, m. The radial height follows from the coil area.
    casing_thickness : float
        Thickness of the casing plate over the coils, m.
    spring_width : float
        Axial width of the cage spring web and of the casing end wall it joins, m.
    turns : int
        Turns per coil.
    current_density_per_ampere : float
        Coil current density at 1 A, A/m^2 (it fixes the coil area turns / density).
    wire_diameter : float
        Wire diameter, m (checked against the coil area).
    air_margin : float
        Distance from the damper to the far boundary in every direction, m.
    eccentricity : float
        Vertical displacement e of the inner assembly, m; |e| < clearance.
    """

    shaft_radius: float
    sleeve_radius: float
    bearing_radius: float
    ring_radius: float
    clearance: float
    damper_length: float
    bearing_length: float
    coil_width: float
    casing_thickness: float
    spring_width: float
    turns: int
    current_density_per_ampere: float
    wire_diameter: float
    air_margin: float
    eccentricity: float = 0.0

    def __post_init__(self):
        for name in _POSITIVE:
            value = getattr(self, name)
            if not value > 0.0:
                raise GeometryError(name, f"must be positive, got {value!r}")
        if not (isinstance(self.turns, int) and self.turns > 0):
            raise GeometryError("turns", f"must be a positive integer, got {self.turns!r}")
        self._check_radial_order()
        if not abs(self.eccentricity) < self.clearance:
            raise GeometryError(
                "eccentricity", f"|e| = {mm(abs(self.eccentricity))} must be below the "
                f"clearance {mm(self.clearance)} (the film would close)")
        if self.bearing_length > self.inner_ring_length:
            raise GeometryError(
                "bearing_length", f"{mm(self.bearing_length)} exceeds the inner ring length "
                f"{mm(self.inner_ring_length)}")
        fill = self.turns * math.pi * self.wire_diameter ** 2 / 4 / self.coil_area
        if fill > _MAX_FILL:
            raise GeometryError(
                "wire_diameter", f"{self.turns} turns of {mm(self.wire_diameter)} wire do not "
                f"fit in the coil area {self.coil_area:.4g} m^2 (fill {fill:.2f})")
        check_disjoint(self.rectangles(), R.NAMES)

    def _check_radial_order(self):
        radii = ("shaft_radius", "sleeve_radius", "bearing_radius", "ring_radius")
        for inner, outer in zip(radii, radii[1:]):
            if not getattr(self, outer) > getattr(self, inner):
                raise GeometryError(
                    outer, f"{mm(getattr(self, outer))} must exceed {inner} "
                    f"{mm(getattr(self, inner))} (the parts would overlap)")

    # Derived dimensions -----------------------------------------------------------------------
    @property
    def coil_area(self):
        """Cross-section area of one coil, m^2: turns / current density at 1 A."""
        return self.turns / self.current_density_per_ampere

    @property
    def coil_height(self):
        """Radial height of one coil, m."""
        return self.coil_area / self.coil_width

    @property
    def housing_radius(self):
        """Outer radius of the outer ring and casings, m."""
        return self.ring_radius + self.clearance + self.coil_height + self.casing_thickness

    @property
    def inner_ring_length(self):
        """Axial length of the inner ring (it reaches the cage springs), m."""
        return self.damper_length + 2 * (self.coil_width + self.spring_width)

    @property
    def box(self):
        """Far boundary (x0, x1, y0, y1), m: the damper plus air_margin on every side."""
        half_x = self.inner_ring_length / 2 + self.air_margin
        half_y = self.housing_radius + self.air_margin
        return (-half_x, half_x, -half_y, half_y)

    def with_eccentricity(self, eccentricity):
        """The same section with another eccentricity (validated), m."""
        return replace(self, eccentricity=eccentricity)

    # The geometry protocol of the sweep (shared with geometry.drawing.Drawing) ----------------
    shares_topology = True
    """Every eccentricity gives the same mesh topology (the sweep reuses patterns and fields)."""

    def mesh_at(self, eccentricity, spacing):
        """The TaggedMesh of this section at eccentricity e (m) (geometry.mesher)."""
        from geometry.mesher import mesh_section
        return mesh_section(self.with_eccentricity(eccentricity), spacing)

    @property
    def density_per_ampere(self):
        """Coil current density at 1 A, A/m^2."""
        return self.current_density_per_ampere

    # Regions ----------------------------------------------------------------------------------
    def rectangles(self):
        """All non-air regions as tagged rectangles (list of Rect), metres.

        The radial stack of the top half is mirrored to the bottom; the inner assembly is then
        shifted by the eccentricity.
        """
        x_box = self.box[1]
        rects = [Rect(R.SHAFT, -x_box, x_box, -self.shaft_radius + self.eccentricity,
                      self.shaft_radius + self.eccentricity, "shaft_radius")]
        for side in (+1, -1):
            rects += self._moving_half(side) + self._stationary_half(side)
        return rects

    def _moving_half(self, side):
        e, half_b, half_i = self.eccentricity, self.bearing_length / 2, self.inner_ring_length / 2

        def band(tag, x0, x1, r0, r1, field):
            y0, y1 = sorted((side * r0 + e, side * r1 + e))
            return Rect(tag, x0, x1, y0, y1, field)

        return [band(R.SLEEVE, -half_b, half_b, self.shaft_radius, self.sleeve_radius,
                     "sleeve_radius"),
                band(R.BEARING, -half_b, half_b, self.sleeve_radius, self.bearing_radius,
                     "bearing_radius"),
                band(R.INNER_RING, -half_i, half_i, self.bearing_radius, self.ring_radius,
                     "ring_radius")]

    def _stationary_half(self, side):
        """Film, seals, springs (gap band) and outer ring, coils, casings (housing band)."""
        e, c, r = self.eccentricity, self.clearance, self.ring_radius
        half_l, w_c, w_s = self.damper_length / 2, self.coil_width, self.spring_width
        bore, coil_top, top = r + c, r + c + self.coil_height, self.housing_radius

        def band(tag, x0, x1, r0, r1, field, moving_r0=False):
            y0 = side * r0 + (e if moving_r0 else 0.0)
            y0, y1 = sorted((y0, side * r1))
            return Rect(tag, x0, x1, y0, y1, field)

        film = R.FILM_TOP if side > 0 else R.FILM_BOTTOM
        coils = ((R.COIL_LEFT_TOP, R.COIL_RIGHT_TOP) if side > 0
                 else (R.COIL_LEFT_BOTTOM, R.COIL_RIGHT_BOTTOM))
        rects = [band(film, -half_l, half_l, r, bore, "clearance", moving_r0=True),
                 band(R.OUTER_RING, -half_l, half_l, bore, top, "damper_length")]
        for sign, coil in zip((-1, +1), coils):
            def span(a, b, sign=sign):
                return sorted((sign * a, sign * b))
            rects += [
                band(R.SEAL, *span(half_l, half_l + w_c), r, bore, "coil_width", moving_r0=True),
                band(R.SPRING, *span(half_l + w_c, half_l + w_c + w_s), r, bore,
                     "spring_width", moving_r0=True),
                band(coil, *span(half_l, half_l + w_c), bore, coil_top, "coil_width"),
                band(R.CASING, *span(half_l + w_c, half_l + w_c + w_s), bore, coil_top,
                     "spring_width"),
                band(R.CASING, *span(half_l, half_l + w_c + w_s), coil_top, top,
                     "casing_thickness"),
            ]
        return rects


DEFAULT_SECTION = DamperSection(
    shaft_radius=15e-3, sleeve_radius=20e-3, bearing_radius=30e-3, ring_radius=35e-3,
    clearance=2.5e-3, damper_length=30e-3, bearing_length=30e-3, coil_width=8e-3,
    casing_thickness=5e-3, spring_width=3e-3, turns=240, current_density_per_ampere=1.76e6,
    wire_diameter=0.63e-3, air_margin=60e-3)
"""The default reconstructed damper, SI units: the one source of the [geometry] defaults of
mrcal.config.schema.magnetics (which documents each value and where it comes from)."""

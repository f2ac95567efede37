"""Region tags of the damper cross-section, shared by the mesher and the FEM.

Tags are small integers stored per triangle. The coils carry the sign of their current density
(docs/theory.md §1): the two coils of the damper are wound in opposite directions and an annular
coil cut by the plane through the axis appears at the top and at the bottom with opposite
directions, so the four coil rectangles carry +J, -J (top, left to right) and -J, +J (bottom).
"""

from dataclasses import dataclass, field

AIR = 0
SHAFT = 1
SLEEVE = 2
BEARING = 3
INNER_RING = 4
FILM_TOP = 5
FILM_BOTTOM = 6
OUTER_RING = 7
CASING = 8
SPRING = 9
SEAL = 10
COIL_LEFT_TOP = 11
COIL_RIGHT_TOP = 12
COIL_LEFT_BOTTOM = 13
COIL_RIGHT_BOTTOM = 14

NAMES = {
    AIR: "air", SHAFT: "shaft", SLEEVE: "sleeve", BEARING: "bearing",
    INNER_RING: "inner ring", FILM_TOP: "film (top)", FILM_BOTTOM: "film (bottom)",
    OUTER_RING: "outer ring", CASING: "coil casing", SPRING: "cage spring", SEAL: "seal",
    COIL_LEFT_TOP: "coil 1 (top)", COIL_RIGHT_TOP: "coil 2 (top)",
    COIL_LEFT_BOTTOM: "coil 1 (bottom)", COIL_RIGHT_BOTTOM: "coil 2 (bottom)",
}

# Material of each region: keys of the relative-permeability table of fem.materials.
MATERIAL = {
    AIR: "air", SHAFT: "steel", SLEEVE: "aluminium", BEARING: "steel", INNER_RING: "steel",
    FILM_TOP: "mr_fluid", FILM_BOTTOM: "mr_fluid", OUTER_RING: "steel", CASING: "steel",
    SPRING: "steel", SEAL: "air", COIL_LEFT_TOP: "copper", COIL_RIGHT_TOP: "copper",
    COIL_LEFT_BOTTOM: "copper", COIL_RIGHT_BOTTOM: "copper",
}

COIL_CURRENT_SIGN = {
    COIL_LEFT_TOP: +1, COIL_RIGHT_TOP: -1, COIL_LEFT_BOTTOM: -1, COIL_RIGHT_BOTTOM: +1,
}

# Outward radial unit normal (y component) of each film: the induction "normal to the film"
# is reported as the outward component, so both films give positive values for outward flux.
FILM_OUTWARD = {FILM_TOP: +1.0, FILM_BOTTOM: -1.0}
FILM_NAME = {FILM_TOP: "top", FILM_BOTTOM: "bottom"}


def film_thickness(clearance, normal, eccentricity):
    """Thickness (m) of the film of outward unit normal ``normal`` when the inner assembly is
    displaced by ``eccentricity`` (m) along +y: c - e n_y (top film c - e, bottom c + e)."""
    return clearance - eccentricity * normal[1]


# --- The region table: what each tag of a mesh is, for the built-in section or a user's drawing.


@dataclass(frozen=True)
class Region:
    """One region (a tag) of a meshed cross-section.

    Parameters
    ----------
    name : str
        Display name; for a user's drawing, the gmsh physical group's name.
    material : str
        Key of the material table (fem.materials.Materials): "steel", "mr_fluid", "air", ...
    current_sign : float
        Direction of the coil current in this region: +1 or -1 for a coil, 0 otherwise.
    turns : float or None
        Turns of a coil region. None: the problem's uniform ``density_per_ampere`` (A/m^2 at
        1 A) applies, as for the built-in section; otherwise J / I = sign * turns / area of the
        region on the mesh (A/m^2 per A).
    film_normal : tuple of float or None
        Outward unit normal (n_x, n_y) of a film region, along which the film's normal induction
        is reported; None for a region that is not a film.
    """

    name: str
    material: str
    current_sign: float = 0.0
    turns: float | None = None
    film_normal: tuple | None = None

    @property
    def is_coil(self):
        return self.current_sign != 0

    @property
    def is_film(self):
        return self.film_normal is not None


@dataclass(frozen=True)
class RegionTable:
    """Tag -> Region of every region of a mesh.

    Parameters
    ----------
    regions : dict of int to Region
    """

    regions: dict = field(default_factory=dict)

    def __getitem__(self, tag):
        return self.regions[tag]

    def __iter__(self):
        return iter(sorted(self.regions))

    def names(self):
        """tag -> display name."""
        return {t: r.name for t, r in self.regions.items()}

    def materials(self):
        """tag -> material name."""
        return {t: r.material for t, r in self.regions.items()}

    def coil_signs(self):
        """tag -> current sign of every coil region."""
        return {t: r.current_sign for t, r in self.regions.items() if r.is_coil}

    def films(self):
        """tag -> outward unit normal (n_x, n_y) of every film region."""
        return {t: tuple(r.film_normal) for t, r in self.regions.items() if r.is_film}

    def tag(self, name):
        """The tag of the region called ``name`` (KeyError if none)."""
        for t, r in self.regions.items():
            if r.name == name:
                return t
        raise KeyError(name)


BUILT_IN = RegionTable({
    tag: Region(NAMES[tag], MATERIAL[tag], float(COIL_CURRENT_SIGN.get(tag, 0.0)), None,
                (0.0, FILM_OUTWARD[tag]) if tag in FILM_OUTWARD else None)
    for tag in NAMES
})
"""The built-in section's regions (the constants above as one table)."""

"""The ``[drawing]`` section: the roles of the physical groups of a user's gmsh drawing.

``geometry.file`` (or ``--geometry FILE``) selects a drawing instead of the built-in section; this
section says what each named physical group is (docs/theory.md §10)::

    [geometry]
    file = "examples/geometries/paper_section.geo"
    clearance_mm = 2.5                 # c: the film of outward normal n is c - e n_y thick
    [drawing]
    length_unit = "mm"
    eccentricity_parameter = "eccentricity_mm"
    far_boundary = "far"
    materials = {shaft = "steel", film_top = "mr_fluid", coil_a = "copper", air = "air"}
    coils = {coil_a = {turns = 240, sign = 1}}
    films = {film_top = [0, 1]}

Every check here is cheap (names and values); the drawing itself is opened and meshed at the
concentric and the extreme position by :func:`validate` before anything is written.
"""

from pathlib import Path

from mrcal.config.study import Param
from mrcal.errors import ConfigError

MATERIALS = ("steel", "mr_fluid", "air", "aluminium", "copper")
LENGTH_UNITS = {"mm": 1e-3, "m": 1.0}
CONSTANT_SLOTS = (1, 2)

_DRAWING = {
    "length_unit": Param("mm", None, "unit of the drawing's coordinates and of its gmsh "
                         "parameters", source="choice", choices=tuple(LENGTH_UNITS)),
    "eccentricity_parameter": Param(
        "", None, "gmsh parameter (DefineConstant) set to the eccentricity e, in length_unit, "
        "before each position is meshed: the displacement of the inner assembly along +y; "
        "empty: one position (a .msh)", source="choice"),
    "far_boundary": Param("", None, "physical curve group where A = 0; empty: every outer "
                          "edge of the drawing", source="choice"),
    "materials": Param({}, None, "material of every physical surface group, by group name: "
                       + ", ".join(MATERIALS) + " (their mu_r or B-H curve from [materials])",
                       source="choice"),
    "coils": Param({}, None, "coil groups: {group = {turns = N, sign = 1 or -1}}; all in "
                   "series on one current, J = sign N I / area of the group", source="choice"),
    "films": Param({}, None, "film groups where B is averaged: {group = [n_x, n_y]}, the "
                   "outward unit normal along which the normal induction is reported",
                   source="choice"),
}
for _k in CONSTANT_SLOTS:
    _DRAWING[f"constant_{_k}_name"] = Param(
        "", None, f"name of a gmsh parameter (DefineConstant) set to constant_{_k}, for a "
        "study that varies a dimension of the drawing; empty: none", source="choice")
    _DRAWING[f"constant_{_k}"] = Param(0.0, "mm", f"value of the gmsh parameter "
                                       f"constant_{_k}_name (a length)", source="choice")

SECTIONS = {"drawing": _DRAWING}

# DrawingError fields -> the configuration key they come from
_FIELD_KEYS = {"file": ("geometry", "file"), "max_elements": ("limits", "max_elements")}


def _key(study, name):
    if name == "constants":
        return "drawing.constant_*_name"
    section, field = _FIELD_KEYS.get(name, ("drawing", name))
    return study.key(section, field) if field in study.schema[section] else f"{section}.{name}"


def _unit_normal(where, value):
    if not (isinstance(value, list) and len(value) == 2 and
            all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in value)):
        raise ConfigError(f"{where}: expected the outward normal [n_x, n_y], got {value!r}")
    length = (value[0] ** 2 + value[1] ** 2) ** 0.5
    if abs(length - 1.0) > 1e-6:
        raise ConfigError(f"{where}: the outward normal {value} is not a unit vector")
    return (float(value[0]), float(value[1]))


def _coil(where, value):
    """(turns, sign) of a coil entry."""
    if not isinstance(value, dict):
        raise ConfigError(f"{where}: expected {{turns = N, sign = 1 or -1}}, got {value!r}")
    unknown = set(value) - {"turns", "sign"}
    if unknown:
        raise ConfigError(f"{where}: unknown entry {sorted(unknown)[0]} (turns, sign)")
    turns, sign = value.get("turns"), value.get("sign")
    if not (isinstance(turns, (int, float)) and not isinstance(turns, bool) and turns > 0):
        raise ConfigError(f"{where}: the coil needs turns > 0, got {turns!r}")
    if sign not in (1, -1) or isinstance(sign, bool):
        raise ConfigError(f"{where}: the coil needs a current sign 1 or -1, got {sign!r}")
    return float(turns), float(sign)


def regions_of(study):
    """``{group name: geometry.regions.Region}`` of the [drawing] role map."""
    from geometry.regions import Region

    values = study.si("drawing")
    materials, coils, films = values["materials"], values["coils"], values["films"]
    if not materials:
        raise ConfigError(f"{study.key('drawing', 'materials')}: a drawing needs the material "
                          "of each of its physical groups")
    for name, material in materials.items():
        if material not in MATERIALS:
            raise ConfigError(f"{study.key('drawing', 'materials')}.{name}: unknown material "
                              f"{material!r} (one of {', '.join(MATERIALS)})")
    for role, table in (("coils", coils), ("films", films)):
        for name in table:
            if name not in materials:
                raise ConfigError(f"{study.key('drawing', role)}.{name}: the group has no "
                                  f"material in {study.key('drawing', 'materials')}")
    if not films:
        raise ConfigError(f"{study.key('drawing', 'films')}: a drawing needs a film group")
    if not coils:
        raise ConfigError(f"{study.key('drawing', 'coils')}: a drawing needs a coil group")
    regions = {}
    for name, material in materials.items():
        turns, sign = _coil(f"{study.key('drawing', 'coils')}.{name}", coils[name]) \
            if name in coils else (None, 0.0)
        normal = _unit_normal(f"{study.key('drawing', 'films')}.{name}", films[name]) \
            if name in films else None
        regions[name] = Region(name, material, sign, turns, normal)
    return regions


def drawing_of(study):
    """The study's drawing (geometry.drawing.Drawing), or None for the built-in section."""
    from geometry.drawing import Drawing, DrawingError

    path = study.si("geometry")["file"]
    if not path:
        return None
    values = study.si("drawing")
    constants = {values[f"constant_{k}_name"]: values[f"constant_{k}"]
                 for k in CONSTANT_SLOTS if values[f"constant_{k}_name"]}
    try:
        return Drawing(Path(path), regions_of(study), LENGTH_UNITS[values["length_unit"]],
                       values["eccentricity_parameter"], constants, values["far_boundary"],
                       study.si("geometry")["clearance"], int(study.si("mesh")["film_layers"]),
                       int(study.si("limits")["max_elements"]))
    except DrawingError as error:
        raise as_config_error(study, error) from None


def as_config_error(study, error):
    """A geometry.drawing.DrawingError as a ConfigError naming its configuration key."""
    return ConfigError(f"{_key(study, error.field)}: {error.message}")


def check_drawing(study, drawing, spacing, eccentricities):
    """Mesh ``drawing`` at each eccentricity (m); its first error as a ConfigError."""
    from geometry.drawing import DrawingError

    try:
        return drawing.check(spacing, eccentricities)
    except DrawingError as error:
        raise as_config_error(study, error) from None


def validate(study):
    """The role map, then the drawing meshed at the concentric and the extreme position (a
    group not mapped, a film not between steel, a missing parameter, gmsh failing, too many
    elements) before anything is written."""
    from mrcal.config.schema.magnetics import check_axisymmetric_meshes, spacing_of, sweep_of

    drawing = drawing_of(study)
    if drawing is None:
        return
    ends = sweep_of(study).eccentricities()[[0, -1]] if drawing.eccentricity_parameter else (0.0,)
    check_axisymmetric_meshes(study, check_drawing(study, drawing, spacing_of(study), tuple(ends)))


def check_sweepable(study, drawing):
    """A calibration sweeps the eccentricity: refuse a drawing that has no parameter for it."""
    if not drawing.eccentricity_parameter:
        raise ConfigError(f"{study.key('drawing', 'eccentricity_parameter')}: the calibration "
                          f"sweeps the eccentricity, and {drawing.path.name} has no parameter "
                          "for it (a .msh is one position: mrcal mesh only)")

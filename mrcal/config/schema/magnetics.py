"""Sections of the magnetic calibration: [geometry], [materials], [mesh], [sweep].

The paper (Zapomel & Ferfecki 2009, section 4) gives the coil data, the permeabilities, the nominal
film and the swept range; every other dimension of the damper of Forte et al. is reconstructed
here as an assumption: their drawing and dimensions are not available to the project, so the
sizes are plausible round values for a rig damper of that kind, not measurements. The
reconstruction was chosen as follows (see docs/theory.md §6):
  * layout: each coil's flux crosses the film once and returns through the cage spring, which is
    what the paper's X2 = 1 / (mu0 * 5 * 240) implies;
  * radial stack (shaft, sleeve, bearing, inner ring) of a small test-rig damper, round millimetres;
  * the steel path (spring web, casing plate, inner ring) sets X1; the cage spring web width was
    picked from a scan of 2, 3 and 4 mm (X1 = 0.40, 0.32, 0.28 A/T at the other defaults) as the
    round value nearest the paper's X1, and is reported as such: X1 is not a prediction.
"""

import logging

from geometry.section import DEFAULT_SECTION
from dynamics.registry import Registry
from mrcal.config.study import Param
from mrcal.errors import ConfigError


def _mm(name):
    """Default of a length of geometry.section.DEFAULT_SECTION (the one source), in mm."""
    return round(getattr(DEFAULT_SECTION, name) * 1e3, 9)

_GEOMETRY = {
    "file": Param("", None, "a gmsh drawing of the section (.geo, Python gmsh script or .msh; "
                  "its groups' roles in [drawing]) instead of the built-in one below, whose "
                  "dimensions it then ignores (clearance and max_current still apply); empty: "
                  "the built-in section", source="choice"),
    "shaft_radius": Param(
        _mm("shaft_radius"), "mm", "radius of the steel shaft (a test-rig size)",
        check="positive"),
    "sleeve_radius": Param(
        _mm("sleeve_radius"), "mm", "outer radius of the aluminium sleeve on the shaft "
        "(5 mm wall)", check="positive"),
    "bearing_radius": Param(
        _mm("bearing_radius"), "mm", "outer radius of the ball bearing, modelled as a solid "
        "steel ring (10 mm section of a 6206-size bearing)",
        check="positive"),
    "ring_radius": Param(
        _mm("ring_radius"), "mm", "outer radius R of the inner ring = film inner radius "
        "(5 mm ring wall)", check="positive"),
    "clearance": Param(
        _mm("clearance"), "mm", "nominal film thickness c (paper: films (2.5-2.5) mm "
        "concentric, 0.25-4.75 mm eccentric)", source="paper", check="positive"),
    "damper_length": Param(
        _mm("damper_length"), "mm", "axial length L of the film and of the outer ring "
        "(short damper L/2R = 0.43)", check="positive"),
    "bearing_length": Param(
        _mm("bearing_length"), "mm", "axial length of the bearing and sleeve (taken equal "
        "to the damper length)", check="positive"),
    "coil_width": Param(
        _mm("coil_width"), "mm", "axial width of each coil; its radial height follows from "
        "the coil area turns / current density", check="positive"),
    "casing_thickness": Param(
        _mm("casing_thickness"), "mm", "thickness of the steel casing plate over the coils "
        "(the outer ring then spans coil height + plate)", check="positive"),
    "spring_width": Param(
        _mm("spring_width"), "mm", "axial width of the flexible cage-spring web and of the "
        "casing end wall it joins: the narrowest steel path, it sets X1; chosen "
        "from a 2/3/4 mm scan as the value nearest the paper's X1",
        check="positive"),
    "turns": Param(
        DEFAULT_SECTION.turns, None, "turns per coil", source="paper", check="positive",
        maximum=1e6),
    "wire_diameter": Param(
        _mm("wire_diameter"), "mm", "copper wire diameter (checked against the coil area)",
        source="paper", check="positive"),
    "current_density_per_ampere": Param(
        DEFAULT_SECTION.current_density_per_ampere, "A_per_m2", "coil current density at a "
        "current of 1 A (it fixes the coil area 240 / 1.76e6 = 136 mm^2)", source="paper",
        check="positive"),
    "max_current": Param(2.0, "A", "maximum coil current", source="paper", check="positive"),
    "air_margin": Param(
        _mm("air_margin"), "mm", "air between the damper and the far boundary (A_z = 0) on "
        "every side; doubling it changes the film induction by < 0.5 % "
        "(tests/test_fem.py)", source="choice", check="positive"),
}


def _built_in_curve(name):
    """The builder of fem.BH_CURVES[name] (fem is imported only then: it loads scikit-fem)."""
    def curve():
        from fem import BH_CURVES
        return BH_CURVES[name]
    curve.__qualname__ = f"BH_CURVES[{name!r}]"
    return curve


def _configured_table():
    """'table': the curve of the configuration's table keys, built by :func:`bh_curve_of`."""
    raise RuntimeError("the 'table' curve is built by bh_curve_of from its table keys")


# materials.steel_curve / fluid_curve -> builder() of a fem.BHCurve: built-in names of
# fem.BH_CURVES (tests/test_nonlinear_calibration.py checks they exist there), 'table', and what
# STEEL_CURVES.register(name, builder) or the entry points mrcal.steel_curves / mrcal.fluid_curves
# add (docs/extending.md)
STEEL_CURVES = Registry("materials.steel_curve", "mrcal.steel_curves",
                        {**{n: _built_in_curve(n) for n in ("paper_steel_saturating",
                                                           "aisi_1010")},
                         "table": _configured_table})
MAX_MU_R = 1e6  # a sanity bound: mu-metal, the most permeable alloy, reaches a few 10^5
FLUID_CURVES = Registry("materials.fluid_curve", "mrcal.fluid_curves",
                        {"lord_mrf_132dg": _built_in_curve("lord_mrf_132dg"),
                         "table": _configured_table})

_MATERIALS = {
    "mu_r_steel": Param(2000.0, None, "relative permeability of the steel parts (rings, casings, "
                        "spring, bearing, shaft); linear, no saturation", source="paper",
                        check="positive", maximum=MAX_MU_R),
    "mu_r_mr_fluid": Param(5.0, None, "relative permeability of the MR fluid", source="paper",
                           check="positive", maximum=MAX_MU_R),
    "mu_r_aluminium": Param(1.0, None, "relative permeability of the aluminium sleeve (paper: "
                            "all other parts 1)", source="paper", check="positive",
                            maximum=MAX_MU_R),
    "mu_r_copper": Param(1.0, None, "relative permeability of the coils (paper: all other "
                         "parts 1)", source="paper", check="positive",
                         maximum=MAX_MU_R),
    "model": Param("linear", None, "linear: the paper's constant mu_r (the reproduction); "
                   "nonlinear: saturating B-H curves for the steel and the MR fluid (aluminium, "
                   "copper and air stay linear), solved by Newton's method at every current",
                   source="paper", choices=("linear", "nonlinear")),
    "steel_curve": Param(
        "paper_steel_saturating", None, "B-H curve of the steel parts in the nonlinear model: a "
        "built-in of fem.BH_CURVES, or 'table' for steel_table_H/B; default: the paper's "
        "mu_r = 2000 saturating at Js = 2.15 T (iron) by the Langevin law, flat at low field, so "
        "that at low field the nonlinear model "
        "is the paper's and the difference is saturation alone (aisi_1010 is measured data with "
        "mu_r 668)", choices=STEEL_CURVES),
    "fluid_curve": Param(
        "lord_mrf_132dg", None, "B-H curve of the MR fluid in the nonlinear model: a built-in "
        "of fem.BH_CURVES (LORD MRF-132DG, Carlson's law, mu_r_initial 6.8), or 'table' for "
        "fluid_table_H/B", choices=FLUID_CURVES),
    "steel_table_H": Param([], "A_per_m", "H of the steel's B-H table (used when steel_curve = "
                           "'table'; initial magnetisation curve from H = 0 or its first point "
                           "above it, strictly increasing)", empty=True),
    "steel_table_B": Param([], "T", "B of the steel's B-H table, one per H", empty=True),
    "fluid_table_H": Param([], "A_per_m", "H of the MR fluid's B-H table (used when "
                           "fluid_curve = 'table')", empty=True),
    "fluid_table_B": Param([], "T", "B of the MR fluid's B-H table, one per H", empty=True),
}

_MESH = {
    "size": Param(1.0, "mm", "cell size inside the damper at resolution 1 (about 22 000 P2 "
                  "triangles, the paper's 'approximately 20 000')", source="choice",
                  check="positive"),
    "resolution": Param(1.0, None, "refinement factor: sizes are divided by it (2 gives about "
                        "4 times the elements)", source="choice", check="positive"),
    "quick_resolution": Param(0.4, None, "resolution used by --quick (smoke tests, about 6 000 "
                              "triangles)", source="choice", check="positive"),
    "film_layers": Param(4, None, "minimum element layers across each film, at any eccentricity",
                         source="choice", check="positive"),
    "growth": Param(1.3, None, "size ratio of neighbouring cells in the air margin",
                    source="choice", check="positive", maximum=10.0),
}

_SWEEP = {
    "film_min": Param(0.25, "mm", "thinnest film of the sweep", source="paper", check="positive"),
    "film_max": Param(4.75, "mm", "thickest film of the sweep", source="paper", check="positive"),
    "positions": Param(10, None, "eccentric positions from concentric to the extreme one; each "
                       "gives a top and a bottom film (19 distinct thicknesses by default)",
                       source="choice", check="positive"),
    "quick_positions": Param(4, None, "eccentric positions used by --quick", source="choice",
                             check="positive"),
    "currents": Param([0.5, 1.0, 1.5, 2.0], "A", "coil currents of the B(h) table (the paper's "
                      "figure 8 values are not legible in the text; up to the 2 A maximum)",
                      check="positive"),
    "low_currents": Param([0.01, 0.03, 0.1, 0.25], "A", "extra currents solved when "
                          "materials.model = 'nonlinear' (ignored by the linear model): they "
                          "find the low-field range where B is within 2 % of linear (0.01 A: no "
                          "element above 20 % of its saturation) and resolve the knee of the "
                          "tabulated law", source="choice", check="positive"),
}

FORMULATIONS = ("planar", "axisymmetric")

_FEM = {
    "formulation": Param(
        "planar", None, "2D model of the calibration: 'planar' (A_z on the cut through the "
        "axis, the paper's) or 'axisymmetric' (A_phi on the same (z, r) drawing, r = y >= 0: "
        "the coils are the real annular ones, docs/theory.md §11, §14). With the built-in "
        "section the eccentric sweep stays planar (an eccentric film is not axisymmetric) and "
        "'axisymmetric' adds a concentric sweep over the clearance on the upper half, fitted "
        "planar and axisymmetric side by side; a drawing is solved axisymmetrically and must "
        "lie at y >= 0", source="choice", choices=FORMULATIONS),
}

SECTIONS = {"geometry": _GEOMETRY, "materials": _MATERIALS, "mesh": _MESH, "sweep": _SWEEP,
            "fem": _FEM}


def section_of(study, eccentricity=0.0, label="eccentricity"):
    """The damper cross-section (geometry.DamperSection) of a study, in SI.

    ``label`` names the eccentricity (m) in error messages, e.g. the option it came from.
    """
    from geometry import DamperSection
    return study.build("geometry", DamperSection, labels={"eccentricity": label},
                       eccentricity=eccentricity)


def geometry_of(study):
    """What the sweep meshes: the study's drawing (geometry.file) or its built-in section."""
    from mrcal.config.schema.drawing import drawing_of
    return drawing_of(study) or section_of(study)


def bh_curve_of(study, material):
    """The B-H curve (fem.BHCurve) chosen for ``material`` ("steel" or "fluid").

    A table given in the configuration is validated by fem.BHCurve; its error (naming the point)
    becomes a ConfigError naming both keys of the table.
    """
    from fem import BHCurve, BHCurveError
    values = study.si("materials")
    choice = values[f"{material}_curve"]
    table = values[f"{material}_table_H"], values[f"{material}_table_B"]
    keys = [study.key("materials", f"{material}_table_{q}") for q in "HB"]
    if choice != "table":
        if table[0] or table[1]:
            raise ConfigError(f"{' and '.join(keys)}: a table is given but "
                              f"{study.key('materials', material + '_curve')} = {choice!r}; "
                              "set it to \"table\" to use the table")
        return (STEEL_CURVES if material == "steel" else FLUID_CURVES).build(choice)
    if len(table[0]) != len(table[1]):
        raise ConfigError(f"{keys[0]} and {keys[1]}: {len(table[0])} H values but "
                          f"{len(table[1])} B values")
    try:
        return BHCurve(*table, name=" / ".join(keys))
    except BHCurveError as error:
        raise ConfigError(str(error)) from None


def materials_of(study):
    """The materials (fem.Materials) of a study.

    ``materials.model = "linear"``: the constant mu_r of the section (the paper's model).
    ``"nonlinear"``: the steel and the MR fluid follow their B-H curves (bh_curve_of).
    """
    from fem import Materials
    curves = {"steel": bh_curve_of(study, "steel"), "mr_fluid": bh_curve_of(study, "fluid")}
    if study.si("materials")["model"] == "linear":
        return study.build("materials", Materials)
    return study.build("materials", Materials, **curves)


def spacing_of(study, quick=False):
    """The mesh spacing (geometry.MeshSpacing); ``quick`` uses mesh.quick_resolution."""
    from geometry import MeshSpacing
    extra = {"resolution": study.si("mesh")["quick_resolution"]} if quick else {}
    return study.build("mesh", MeshSpacing, **extra)


def sweep_of(study, quick=False):
    """The film sweep (mrcal.calibration.sweep.FilmSweep); ``quick`` uses sweep.quick_positions."""
    from mrcal.calibration.sweep import FilmSweep
    geometry = study.si("geometry")
    extra = {"positions": study.si("sweep")["quick_positions"]} if quick else {}
    if study.si("materials")["model"] == "linear":
        extra["low_currents"] = ()
    return study.build("sweep", FilmSweep, clearance=geometry["clearance"],
                       max_current=geometry["max_current"], **extra)


def asks_for_nonlinear_magnetics(study):
    """True unless materials.model = 'linear': the B-H curves are solved, and a run-up needs
    the tabulated law of a nonlinear calibration."""
    return study.si("materials")["model"] != "linear"


def material_choices_of(study):
    """``{"model", "steel_curve", "fluid_curve"}``: the [materials] choices, as written."""
    values = study.si("materials")
    return {name: values[name] for name in ("model", "steel_curve", "fluid_curve")}


def winding_of(study):
    """(turns, mean turn length in m) of the coil of [geometry] (the mean turn of the built-in
    section's annular coil: :func:`mrcal.config.schema.coil.mean_turn_length`)."""
    from mrcal.config.schema.coil import mean_turn_length
    geometry = study.si("geometry")
    return int(geometry["turns"]), mean_turn_length(geometry)


def is_axisymmetric(study):
    """True when fem.formulation = 'axisymmetric'."""
    return study.si("fem")["formulation"] == "axisymmetric"


def check_axisymmetric_meshes(study, meshes):
    """Refuse an axisymmetric drawing whose meshes reach y < 0 (r is y): ConfigError naming
    fem.formulation."""
    low = min((float(m.points[1].min()) for m in meshes), default=0.0)
    if is_axisymmetric(study) and low < 0.0:
        raise ConfigError(f"{study.key('fem', 'formulation')}: an axisymmetric drawing must lie "
                          f"at r = y >= 0 (the axis is y = 0), and the drawing reaches y = "
                          f"{low * 1e3:.4g} mm")


def validate(study):
    """Build every magnetic dataclass so that all cross-field checks run before computing."""
    section_of(study)
    materials_of(study)
    _warn_unused_curves(study)
    spacing_of(study)
    spacing_of(study, quick=True)
    sweep_of(study)
    sweep_of(study, quick=True)


NONLINEAR_ONLY = ("steel_curve", "fluid_curve", "steel_table_H", "steel_table_B",
                  "fluid_table_H", "fluid_table_B")


def _warn_unused_curves(study):
    """A B-H curve set while the linear model ignores it: one line saying so."""
    if study.si("materials")["model"] != "linear":
        return
    changed = [study.key("materials", n) for n in NONLINEAR_ONLY
               if not study.is_default("materials", n)]
    if changed:
        logging.getLogger("mrcal").warning(
            "%s set, but materials.model = linear ignores the B-H curves (constant mu_r); set "
            "materials.model = nonlinear to use them", ", ".join(changed))

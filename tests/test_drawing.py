"""A user's gmsh drawing as the section (geometry.drawing, [drawing], docs/theory.md §10).

Fast checks mesh coarse drawings and solve one linear field each; the full calibration of the
paper section drawn in gmsh against the built-in one is marked slow.
"""

import json
from pathlib import Path

import numpy as np
import pytest

from fem import MU0, MagnetostaticProblem
from geometry import DEFAULT_SECTION, MeshSpacing, mesh_section
from mrcal.cli import main
from mrcal.config import Study
from mrcal.config.schema.drawing import drawing_of
from mrcal.config.schema.magnetics import materials_of

ROOT = Path(__file__).resolve().parents[1]
GEOMETRIES = ROOT / "examples" / "geometries"
COARSE = MeshSpacing(resolution=0.4)  # mesh.quick_resolution: a few thousand triangles


def study_of(name, **values):
    """The example study ``name``.toml with its drawing path made absolute (tests run anywhere)."""
    study = Study.from_toml(GEOMETRIES / f"{name}.toml")
    file = GEOMETRIES / Path(study.si("geometry")["file"]).name
    return study.with_values({"geometry.file": str(file), **values})


def film_b(mesh, study, current=1.0):
    """{film name: mean |B| (T)} of the linear field at ``current`` (A)."""
    field = MagnetostaticProblem(mesh, materials_of(study), 0.0).solve(current)
    return {mesh.regions[t].name: b for t, (b, _) in field.film_means().items()}


# --------------------------------------------------------------------------- the paper section


@pytest.mark.parametrize("eccentricity", [0.0, 2.25e-3])
def test_paper_section_drawn_in_gmsh_gives_the_built_in_film_induction(eccentricity):
    study = study_of("paper_section")
    drawing = drawing_of(study)
    drawn = film_b(drawing.mesh_at(eccentricity, COARSE), study)
    built_in = mesh_section(DEFAULT_SECTION.with_eccentricity(eccentricity), COARSE)
    field = MagnetostaticProblem(built_in, materials_of(study),
                                 DEFAULT_SECTION.current_density_per_ampere).solve(1.0)
    means = field.film_means()
    # the two meshes share no node (tensor grid against Frontal-Delaunay), so agreement is
    # their common discretisation error; the bound is 0.5 %, measured 0.03 %
    assert drawn["film_top"] == pytest.approx(means[5][0], rel=5e-3)
    assert drawn["film_bottom"] == pytest.approx(means[6][0], rel=5e-3)


@pytest.mark.slow
def test_paper_section_drawn_in_gmsh_calibrates_as_the_built_in_one():
    from mrcal.stages.calibrate import calibrate

    drawn, built_in = calibrate(study_of("paper_section")), calibrate(Study.default())
    assert drawn.positions[0].mesh.n_elements != built_in.positions[0].mesh.n_elements

    def rows(table):
        order = np.lexsort((table["current_A"], table["film_thickness_m"]))
        return table["film_thickness_m"][order], table["B_mean_abs_T"][order]

    (h_drawn, b_drawn), (h_built, b_built) = rows(drawn.table), rows(built_in.table)
    np.testing.assert_allclose(h_drawn, h_built, rtol=1e-12)
    # 0.5 %: the bound at every sweep point and in X1, X2 (measured: 0.02 %, 0.03 %)
    np.testing.assert_allclose(b_drawn, b_built, rtol=5e-3)
    assert drawn.X1 == pytest.approx(built_in.X1, rel=5e-3)
    assert drawn.X2 == pytest.approx(built_in.X2, rel=5e-3)


# --------------------------------------------------------------------------- magnetic circuits


def test_c_core_gap_follows_the_magnetic_circuit_formula():
    """B = mu0 N I / (g + l / mu_r) in the gap of a C-core, l its mean path (a square of side
    s - w) less the gap; the ratio of two gaps removes what the formula shares."""
    b = {}
    for gap in (0.5e-3, 2.0e-3):
        study = study_of("c_core", **{"drawing.constant_1_name": "gap_mm",
                                      "drawing.constant_1_mm": gap * 1e3})
        mesh = drawing_of(study).mesh_at(0.0, MeshSpacing())
        b[gap] = film_b(mesh, study)["gap"]
        path = 4 * (60e-3 - 10e-3) - gap
        formula = MU0 * 100 * 1.0 / (gap + path / 2000.0)
        # the formula neglects the leakage across the window and the flux spreading at the gap
        # and the corners, which lower the gap's mean B by 1.3 % (g/w = 0.05) to 1.9 % (0.2),
        # with the mesh converged to 0.05 % (resolution 1 against 2); 3 % bounds both
        assert b[gap] == pytest.approx(formula, rel=3e-2)
    formula_ratio = (2.0e-3 + 199.5e-3 / 2000) / (0.5e-3 + 198.0e-3 / 2000)  # 0.5 / 2.0 mm
    assert b[0.5e-3] / b[2.0e-3] == pytest.approx(formula_ratio, rel=1e-2)  # measured 0.6 %


def test_central_coil_crosses_the_film_twice_so_x2_doubles():
    """I / B = X1 + X2 h with X2 = 2 / (mu0 mu_f N): the flux crosses two films in series."""
    study = study_of("central_coil")
    drawing = drawing_of(study)
    i_over_b = []
    for e in (0.0, 1.5e-3):
        b = film_b(drawing.mesh_at(e, COARSE), study)
        i_over_b.append(1.0 / np.mean([b["film_top_left"], b["film_top_right"]]))
    x2 = (i_over_b[0] - i_over_b[1]) / 1.5e-3  # the top films go from c to c - e
    # fringing at the pole edges and the leakage through the coil groove shift X2 from the
    # circuit value by 0.4 % on the full sweep; 3 % leaves room for the coarse mesh
    assert x2 == pytest.approx(2 / (MU0 * 5.0 * 240), rel=3e-2)


def test_a_ready_msh_with_physical_names_gives_the_same_mesh_and_field(tmp_path):
    assert main(["mesh", "--config", str(GEOMETRIES / "c_core.toml"), "--set",
                 f"geometry.file={json.dumps(str(GEOMETRIES / 'c_core.py'))}", "-q", "--quick",
                 "--set", "outputs.figures=false", "--out", str(tmp_path / "mesh")]) == 0
    drawn = study_of("c_core")
    msh = drawn.with_values({"geometry.file": str(tmp_path / "mesh" / "mesh.msh"),
                             "drawing.length_unit": "m"})
    original, again = drawing_of(drawn).mesh_at(0.0, COARSE), drawing_of(msh).mesh_at(0.0, COARSE)
    assert again.n_elements == original.n_elements
    assert film_b(again, msh)["gap"] == pytest.approx(film_b(original, drawn)["gap"], rel=1e-9)


# --------------------------------------------------------------------------- bad drawings


BAD_GEO = """SetFactory("OpenCASCADE");
Rectangle(1) = {0, 0, 0, 1, 1}
Physical Surface("a") = {1};
"""


@pytest.mark.parametrize("settings, names", [
    ({"drawing.materials": {"core": "steel", "gap": "air", "coil_in": "copper",
                            "coil_out": "copper"}}, "air"),                  # a group unmapped
    ({"drawing.materials": {"core": "steel", "gap": "air", "coil_in": "copper", "air": "air",
                            "coil_out": "copper", "pole": "steel"}}, "pole"),  # no such group
    ({"drawing.films": {"gap": [1, 0]}}, "gap"),                  # the film's faces see air
    ({"drawing.coils": {"coil_in": {"sign": 1},
                        "coil_out": {"turns": 100, "sign": -1}}}, "turns"),
    ({"drawing.coils": {"coil_in": {"turns": 100},
                        "coil_out": {"turns": 100, "sign": -1}}}, "sign"),
    ({"drawing.constant_1_name": "pole_mm"}, "pole_mm"),          # a parameter not in the file
    ({"limits.max_elements": 300, "mesh.size_mm": 10.0}, "elements (estimated)"),  # cost
    ({"drawing.materials": {"core": "steel", "gap": "unobtainium", "coil_in": "copper",
                            "coil_out": "copper", "air": "air"}}, "unobtainium"),
])
def test_a_bad_drawing_is_one_line_exit_2_and_nothing_written(tmp_path, capsys, settings,
                                                              names):
    overrides = [f"geometry.file={json.dumps(str(GEOMETRIES / 'c_core.py'))}"]
    overrides += [f"{k}={_toml(v)}" for k, v in settings.items()]
    out = tmp_path / "out"
    argv = ["mesh", "--config", str(GEOMETRIES / "c_core.toml"), "--out", str(out)]
    assert main(argv + [a for o in overrides for a in ("--set", o)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and names in err and "Traceback" not in err, err
    assert not out.exists()


def test_a_drawing_gmsh_cannot_read_gives_its_message_shortened(tmp_path, capsys):
    bad = tmp_path / "bad.geo"
    bad.write_text(BAD_GEO)
    out = tmp_path / "out"
    assert main(["calibrate", "--geometry", str(bad), "--out", str(out), "--set",
                 'drawing.materials={a = "steel"}', "--set", "drawing.films={a = [0, 1]}",
                 "--set", "drawing.coils={a = {turns = 1, sign = 1}}", "--set",
                 'drawing.eccentricity_parameter="e"']) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and len(err) < 300, err
    assert "parameter e is not in bad.geo" in err
    bad.write_text(BAD_GEO.replace("Rectangle", "DefineConstant[e = 0];\nRectangle"))
    assert main(["mesh", "--geometry", str(bad), "--out", str(out), "--set",
                 'drawing.materials={a = "steel"}', "--set", "drawing.films={a = [0, 1]}",
                 "--set", "drawing.coils={a = {turns = 1, sign = 1}}"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "gmsh" in err and "syntax error" in err, err
    assert not out.exists()
    # gmsh's parser stays broken after a syntax error in the process that met it: mrcal's
    # runs in a child process, so the next drawing still meshes
    assert drawing_of(study_of("c_core")).mesh_at(0.0, COARSE).n_elements > 0


def _toml(value):
    from mrcal.config.study import _toml_value
    return _toml_value(value)


# --------------------------------------------------------------------------- configuration


def test_the_role_map_round_trips_through_the_written_configuration():
    import tomllib

    study = study_of("central_coil")
    again = Study.defaults().updated(tomllib.loads(study.to_toml()))
    assert again.hash() == study.hash()
    assert again.si("drawing")["coils"]["coil_bottom"] == {"turns": 240, "sign": -1}


def test_a_study_varies_a_gmsh_parameter_and_calibrates_each_value(monkeypatch):
    from mrcal.studies.spec import parse_study_file
    from mrcal.studies.work import upstream_hash

    monkeypatch.chdir(ROOT)  # geometry.file of the example is relative to the repository
    spec = parse_study_file(GEOMETRIES / "pole_width_study.toml", ["mesh.resolution=0.4"])
    points = [study for _, _, study in spec.studies()]
    widths = [drawing_of(s).parameters(0.0)["pole_width_mm"] for s in points]
    assert widths == pytest.approx([10.0, 14.0])
    assert len({upstream_hash(s, spec.quick) for s in points}) == 2  # two calibrations


def test_the_built_in_film_labels_survive_a_process_boundary():
    """A parallel sweep's meshes come back pickled: their region table is a copy."""
    import pickle

    from geometry.regions import BUILT_IN, FILM_TOP
    from mrcal.calibration.sweep import film_label

    assert film_label(pickle.loads(pickle.dumps(BUILT_IN)), FILM_TOP) == "top"

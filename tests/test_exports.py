"""Files for other tools: the VTU and MSH files carry the region names, B as a 3-vector and the
P2 solution at P2 resolution; gmsh's physical groups are named and air is not group 0."""

import meshio
import numpy as np
import pytest

from geometry.export import MSH_PHYSICAL_OFFSET
from geometry.regions import AIR, NAMES


def _region_names(read):
    return {name: int(np.ravel(value)[0]) for name, value in read.field_data.items()}


IDS = {name: tag + MSH_PHYSICAL_OFFSET for tag, name in NAMES.items()}  # the region ids


def test_mesh_vtu_carries_the_region_names_with_their_ids(quick_run):
    read = meshio.read(quick_run / "mesh" / "mesh.vtu")
    assert _region_names(read) == IDS
    assert set(np.unique(read.cell_data["region"][0])) <= set(NAMES)
    assert np.array_equal(read.cell_data["region_id"][0],
                          read.cell_data["region"][0] + MSH_PHYSICAL_OFFSET)


def test_vtu_and_msh_number_and_name_the_regions_alike(quick_run):
    # ParaView's reader (meshio's as its proxy) and gmsh see one id and one name per triangle
    vtu = meshio.read(quick_run / "mesh" / "mesh.vtu")
    msh = meshio.read(quick_run / "mesh" / "mesh.msh")
    assert np.array_equal(vtu.cell_data["region_id"][0], msh.cell_data["gmsh:physical"][0])
    assert _region_names(vtu) == _region_names(msh) == IDS


def test_msh_names_its_physical_groups_and_air_is_not_group_zero(quick_run):
    path = quick_run / "mesh" / "mesh.msh"
    text = path.read_text()
    assert "$PhysicalNames" in text and "$EndPhysicalNames" in text
    read = meshio.read(path)
    names = _region_names(read)
    assert names["air"] == AIR + MSH_PHYSICAL_OFFSET != 0
    assert names == {name: tag + MSH_PHYSICAL_OFFSET for tag, name in NAMES.items()}
    physical = read.cell_data["gmsh:physical"][0]
    assert physical.min() >= 1
    assert np.array_equal(physical, read.cell_data["gmsh:geometrical"][0] + MSH_PHYSICAL_OFFSET)


def _p2_gradient_at_centroid(points, values):
    """Gradient at the centroid of the quadratic interpolant of the six triangle6 values.

    VTK's triangle6 order: vertices 0, 1, 2, then the mid-edge nodes of 0-1, 1-2, 2-0. With
    barycentric l_i the shape functions are l_i (2 l_i - 1) and 4 l_i l_j; at the centroid their
    gradients are grad(l_i) / 3 and 4/3 (grad l_i + grad l_j).
    """
    p = points[:, :3, :2]                                         # (n, 3, 2)
    d1, d2 = p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]
    det = d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0]
    g1 = np.stack([d2[:, 1], -d2[:, 0]], axis=1) / det[:, None]  # grad l_1
    g2 = np.stack([-d1[:, 1], d1[:, 0]], axis=1) / det[:, None]  # grad l_2
    g = [-(g1 + g2), g1, g2]
    shape = [g[0] / 3, g[1] / 3, g[2] / 3, 4 / 3 * (g[0] + g[1]), 4 / 3 * (g[1] + g[2]),
             4 / 3 * (g[2] + g[0])]
    return sum(values[:, k, None] * shape[k] for k in range(6))


def test_field_vtu_is_quadratic_and_its_b_vector_is_the_curl_of_its_a(quick_run):
    read = meshio.read(quick_run / "calibrate" / "field_eccentric_2A.vtu")
    assert {k: v for k, v in _region_names(read).items() if k in IDS} == IDS
    (block,) = read.cells
    assert block.type == "triangle6"
    cells = block.data
    a = read.point_data["A_z_Wb_per_m"]
    assert a.shape == (read.points.shape[0],)
    b = read.cell_data["B_T"][0]
    assert b.shape == (cells.shape[0], 3) and np.all(b[:, 2] == 0)
    points = read.points[cells]
    # mid-edge nodes sit at the midpoints of their edges, in VTK's order
    for k, (i, j) in enumerate(((0, 1), (1, 2), (2, 0))):
        assert np.allclose(points[:, 3 + k], 0.5 * (points[:, i] + points[:, j]), atol=1e-12)
    # the P2 gradient is linear, so its element mean is its centroid value: B = (dA/dy, -dA/dx)
    # from the file's own nodes reproduces the written area-mean B (the solver's quadrature is
    # exact for it); only round-off of the 11-digit ASCII/float64 write separates them
    grad = _p2_gradient_at_centroid(points, a[cells])
    scale = np.abs(b[:, :2]).max()
    assert np.abs(grad[:, 1] - b[:, 0]).max() < 1e-8 * scale
    assert np.abs(-grad[:, 0] - b[:, 1]).max() < 1e-8 * scale
    # mean |B| >= |mean B| on every element (Jensen): B_abs_T is the mean of the magnitude
    assert np.all(np.hypot(b[:, 0], b[:, 1]) <= read.cell_data["B_abs_T"][0] * (1 + 1e-9))


@pytest.mark.parametrize("name", ["field_concentric_1A.vtu", "field_eccentric_2A.vtu"])
def test_each_field_file_has_more_points_than_the_vertex_mesh(quick_run, name):
    mesh = meshio.read(quick_run / "mesh" / "mesh.vtu")
    field = meshio.read(quick_run / "calibrate" / name)
    # P2: the vertices plus one node per edge (about three times as many as vertices)
    assert field.points.shape[0] > 2.5 * mesh.points.shape[0]


def test_nodal_b_is_the_exact_curl_of_a_quadratic_a():
    # P2 holds A = x^2 + 3xy - y^2 exactly, so every element's B = curl A at a node is exact
    # and so is their mean: B = (dA/dy, -dA/dx) = (3x - 2y, -(2x + 3y)) to round-off
    from fem.export import nodal_induction, p2_points_and_cells
    from geometry import MeshSpacing, mesh_section, section_example

    points, cells = p2_points_and_cells(mesh_section(section_example(), MeshSpacing(0.3)))
    x, y = points[:, 0], points[:, 1]
    b = nodal_induction(points, cells, x ** 2 + 3 * x * y - y ** 2)
    scale = np.abs(points).max()
    assert np.abs(b[:, 0] - (3 * x - 2 * y)).max() < 1e-9 * scale
    assert np.abs(b[:, 1] + (2 * x + 3 * y)).max() < 1e-9 * scale
    assert np.all(b[:, 2] == 0)


def test_field_vtu_carries_the_material_its_reluctivity_and_the_coil_current(quick_run):
    from fem import MU0
    from geometry.regions import COIL_CURRENT_SIGN, MATERIAL

    read = meshio.read(quick_run / "calibrate" / "field_eccentric_2A.vtu")
    tags, material = read.cell_data["region"][0], read.cell_data["material"][0]
    table = {k[len("material_"):]: int(np.ravel(v)[0]) for k, v in read.field_data.items()
             if k.startswith("material_")}
    assert {tag: material[tags == tag][0] for tag in np.unique(tags)} == \
        {tag: table[MATERIAL[tag]] for tag in np.unique(tags)}
    # the paper's linear materials: nu = 1 / (mu0 mu_r), mu_r 2000 in the steel, 1 in air
    nu = read.cell_data["nu_m_per_H"][0]
    assert np.allclose(nu[material == table["steel"]], 1 / (MU0 * 2000), rtol=1e-12)
    assert np.allclose(nu[material == table["air"]], 1 / MU0, rtol=1e-12)
    # J: the paper's 1.76e6 A/m^2 per ampere at 2 A in the coils (both signs), 0 elsewhere
    j = read.cell_data["J_A_per_m2"][0]
    coil = j != 0
    assert np.allclose(np.abs(j[coil]), 2 * 1.76e6, rtol=1e-12)
    assert set(np.unique(tags[coil])) == set(COIL_CURRENT_SIGN)
    assert j.min() < 0 < j.max()
    assert read.point_data["B_nodal_T"].shape == (len(read.points), 3)


def test_all_fields_make_a_paraview_collection_of_every_position_and_current(tmp_path):
    import xml.etree.ElementTree as ElementTree

    import mrcal

    study = mrcal.Study.default().with_values({
        "outputs.fields": "all", "outputs.figures": False, "sweep.quick_positions": 3,
        "sweep.currents_A": [1.0, 2.0]})
    calibration = mrcal.calibrate(study, mrcal.CalibrateOptions(quick=True))
    calibration.save(tmp_path / "cal")
    fields = tmp_path / "cal" / "fields"
    sets = ElementTree.parse(fields / "sweep.pvd").getroot().find("Collection")
    listed = [(d.get("file"), d.get("name")) for d in sets]
    assert len(listed) == 3 * 2 == len({f for f, _ in listed})
    assert [int(d.get("timestep")) for d in sets] == list(range(6))
    for k, position in enumerate(calibration.positions):
        for current in (1.0, 2.0):
            assert (f"field_e{k:02d}_{current:g}A.vtu",
                    f"eccentricity {position.eccentricity * 1e3:.4g} mm, {current:g} A") in listed
    for file, _ in listed:
        read = meshio.read(fields / file)
        assert {k: v for k, v in _region_names(read).items() if k in IDS} == IDS
    manifest = (tmp_path / "cal" / "manifest.json").read_text()
    assert all(file in manifest for file, _ in listed) and "sweep.pvd" in manifest


def test_all_fields_beyond_the_file_limit_are_refused_before_anything_runs(tmp_path, cli):
    out = tmp_path / "cal"
    status, _, err = cli(["calibrate", "--set", "outputs.fields=all", "--set",
                          "sweep.positions=150", "--out", out])
    assert status == 2 and "limits.max_field_files" in err and "GB" in err
    assert len(err.strip().splitlines()) == 1 and not out.exists()

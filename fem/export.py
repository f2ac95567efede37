"""Export of a magnetostatic field to VTU for ParaView, at the P2 resolution of the solution.

The file holds quadratic triangles (VTK ``triangle6``, meshio "triangle6"): the six P2 degrees of
freedom of each element are its points, so ParaView interpolates A_z with the same quadratic
polynomial as the solution (docs/theory.md §1). scikit-fem numbers the P2 dofs as the mesh
vertices, then one per edge; its element edges are (0, 1), (1, 2), (0, 2), which is VTK's order of
the mid-edge nodes of triangle6 (the last edge is 2-0, the same edge). The region ids and names
travel as in the mesh files (geometry.export); the materials get a name table of their own.

B = curl A of a P2 field is linear on each element (P1, discontinuous across elements). The
point array ``B_nodal_T`` is each node's mean of the elements' values there, the continuous P1
field ParaView draws smoothly; the cell arrays are the exact element means.

A sweep's fields (every position and current) go into one ParaView collection (.pvd), each
data set named by its position and current.
"""

import html
from pathlib import Path

import numpy as np

from geometry.export import region_cell_data, region_field_data, write_meshio

# the six triangle6 nodes in barycentric coordinates (l0, l1, l2): vertices, then mid-edges
_NODES = np.array([[1, 0, 0], [0, 1, 0], [0, 0, 1], [.5, .5, 0], [0, .5, .5], [.5, 0, .5]])


def p2_points_and_cells(tagged_mesh):
    """Coordinates of the P2 dofs (n_dofs, 3), m, and the triangle6 cells (n_elements, 6)."""
    from fem.magnetostatic import p2_space
    space = p2_space(tagged_mesh)
    points = np.column_stack((space.doflocs.T, np.zeros(space.n_dofs)))
    return points, np.ascontiguousarray(space.element_dofs.T, dtype=np.int64)


def cell_mean_induction(field):
    """Area-mean B per element as a 3-vector (B_x, B_y, 0), T, shape (n_elements, 3)."""
    m = field.measure
    area = m.sum(axis=1)
    bx, by = (field.bx * m).sum(axis=1) / area, (field.by * m).sum(axis=1) / area
    return np.column_stack((bx, by, np.zeros_like(bx)))


def p2_gradient_at_nodes(points, cells, a):
    """grad A of the P2 interpolant at the six nodes of every element, shape (n, 6, 2).

    With barycentric coordinates l_i (gradients g_i) the triangle6 shape functions are
    l_i (2 l_i - 1) and 4 l_i l_j (edges 0-1, 1-2, 2-0); their gradients are linear in l.
    """
    p = points[cells][:, :3, :2]                                      # (n, 3, 2)
    d1, d2 = p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]
    det = (d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0])[:, None]
    g1 = np.stack([d2[:, 1], -d2[:, 0]], axis=1) / det
    g2 = np.stack([-d1[:, 1], d1[:, 0]], axis=1) / det
    g = (-(g1 + g2), g1, g2)
    v = a[cells]                                                      # (n, 6)
    grads = []
    for l0, l1, l2 in _NODES:
        l = (l0, l1, l2)
        shape = [(4 * l[i] - 1) * g[i] for i in range(3)]
        shape += [4 * (l[j] * g[i] + l[i] * g[j]) for i, j in ((0, 1), (1, 2), (2, 0))]
        grads.append(sum(v[:, k, None] * shape[k] for k in range(6)))
    return np.stack(grads, axis=1)


def nodal_induction(points, cells, a):
    """B = (dA/dy, -dA/dx, 0) at every point, the mean over the elements meeting there, T,
    shape (n_points, 3)."""
    grad = p2_gradient_at_nodes(points, cells, a)
    total, count = np.zeros((len(points), 2)), np.zeros(len(points))
    np.add.at(total, cells.ravel(), np.stack((grad[..., 1], -grad[..., 0]), axis=-1)
              .reshape(-1, 2))
    np.add.at(count, cells.ravel(), 1.0)
    b = total / np.maximum(count, 1.0)[:, None]
    return np.column_stack((b, np.zeros(len(points))))


def material_arrays(field, materials):
    """Cell arrays ``material`` (an id of the ``material_<name>`` table) and ``nu_m_per_H``
    (the element mean of the reluctivity at the solved field, m/H), and that table."""
    by_tag = field.regions.materials()
    names = sorted(set(by_tag.values()))
    ids = {name: i for i, name in enumerate(names)}
    material = np.array([ids[by_tag[t]] for t in field.tags], dtype=np.int32)
    b2, m = field.bx ** 2 + field.by ** 2, field.measure
    nu = np.empty_like(b2)
    for tag, name in by_tag.items():
        cells = field.tags == tag
        nu[cells] = materials.material(name).nu(b2[cells])
    cells = {"material": [material], "nu_m_per_H": [(nu * m).sum(axis=1) / m.sum(axis=1)]}
    return cells, {f"material_{name}": np.array([i, 2]) for name, i in ids.items()}


def current_density_array(field, density_per_ampere):
    """Cell array ``J_A_per_m2``: the coil current density of each element at the field's
    current (the mesh's coil signs and turns), A/m^2."""
    from fem.materials import current_density
    regions = field.regions
    turns = {t: regions[t].turns for t in regions if regions[t].is_coil
             and regions[t].turns is not None}
    return {"J_A_per_m2": [current_density(field.tags, density_per_ampere, field.current,
                                           regions.coil_signs(), turns,
                                           field.measure.sum(axis=1))]}


def write_field_vtu(path, tagged_mesh, field, materials=None, density_per_ampere=None):
    """Write a FieldSolution as quadratic triangles.

    Point data: ``A_z_Wb_per_m`` at the P2 dofs (Wb/m) and ``B_nodal_T`` (the continuous P1
    B, 3 components, T). Cell data: ``region_id`` and ``region`` (geometry.export), ``B_T``
    (area-mean B as a 3-component vector, T, the z component 0 in the plane problem),
    ``B_abs_T`` (area-mean |B|, T); given ``materials`` (fem.Materials) also ``material`` and
    ``nu_m_per_H``, given ``density_per_ampere`` (A/m^2 at 1 A) ``J_A_per_m2``. Field data:
    the region and material name tables.
    """
    import meshio

    points, cells = p2_points_and_cells(tagged_mesh)
    cell_data = {**region_cell_data(tagged_mesh), "B_T": [cell_mean_induction(field)],
                 "B_abs_T": [field.element_mean_induction()]}
    field_data = region_field_data(tagged_mesh)
    if materials is not None:
        arrays, table = material_arrays(field, materials)
        cell_data.update(arrays)
        field_data.update(table)
    if density_per_ampere is not None:
        cell_data.update(current_density_array(field, density_per_ampere))
    mesh = meshio.Mesh(points, [("triangle6", cells)],
                       point_data={"A_z_Wb_per_m": field.a,
                                   "B_nodal_T": nodal_induction(points, cells, field.a)},
                       cell_data=cell_data, field_data=field_data)
    return write_meshio(path, mesh)


def pvd_text(entries):
    """A ParaView collection (.pvd) of ``(file, name)`` entries, one time step each in order
    (ParaView steps through them), each data set named."""
    rows = "".join(f'<DataSet timestep="{i}" part="0" name="{html.escape(name, quote=True)}" '
                   f'file="{html.escape(str(file), quote=True)}"/>\n'
                   for i, (file, name) in enumerate(entries))
    return ('<?xml version="1.0"?>\n<VTKFile type="Collection" version="0.1">\n<Collection>\n'
            f"{rows}</Collection>\n</VTKFile>\n")


def write_pvd(path, entries):
    """Write the collection of ``(file relative to path's folder, name)`` entries whole."""
    path = Path(path)
    tmp = path.with_name(f".{path.name}.tmp")
    tmp.write_text(pvd_text(entries))
    tmp.replace(path)
    return path

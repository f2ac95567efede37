"""Export of a magnetostatic solution to VTU for ParaView."""

from geometry.export import to_meshio, write_meshio
from fem.induction import element_mean_induction, flux_density


def vertex_values(basis, a):
    """P2 solution at the mesh vertices (the first nodal degree of freedom of each vertex)."""
    return a[basis.nodal_dofs[0]]


def write_field_vtu(path, tagged_mesh, solution, current):
    """Write A_z (point data, Wb/m) and B_x, B_y, |B| (cell means, T) at ``current`` (A)."""
    a = solution.scaled(current)
    bx, by = flux_density(solution.basis, a)
    dx = solution.basis.dx
    area = dx.sum(axis=1)
    mesh = to_meshio(
        tagged_mesh, point_data={"A_z_Wb_per_m": vertex_values(solution.basis, a)},
        cell_data={"B_x_T": (bx * dx).sum(axis=1) / area, "B_y_T": (by * dx).sum(axis=1) / area,
                   "B_abs_T": element_mean_induction(solution.basis, a)})
    return write_meshio(path, mesh)

"""Mesh export through meshio (VTU for ParaView, MSH for gmsh), with region tags."""

import os
from pathlib import Path

import numpy as np


def write_meshio(path, mesh, **options):
    """``meshio.write`` to a temporary name beside ``path``, then rename: never a truncated file.

    The temporary name keeps the suffix, from which meshio picks the format.
    """
    import meshio

    path = Path(path)
    tmp = path.with_name(f".{path.stem}.tmp{path.suffix}")
    try:
        meshio.write(tmp, mesh, **options)
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)
    return path


def to_meshio(tagged_mesh, point_data=None, cell_data=None):
    """A meshio.Mesh of the triangles, with the region tag as cell data "region".

    Parameters
    ----------
    tagged_mesh : geometry.TaggedMesh
    point_data : mapping of str to ndarray (n_nodes,), optional
    cell_data : mapping of str to ndarray (n_triangles, ...), optional
    """
    import meshio

    points = np.column_stack((tagged_mesh.points.T, np.zeros(tagged_mesh.n_nodes)))
    cells = {"region": [tagged_mesh.tags.astype(np.int32)]}
    cells.update({name: [np.asarray(v)] for name, v in (cell_data or {}).items()})
    return meshio.Mesh(points, [("triangle", tagged_mesh.triangles.T.astype(np.int64))],
                       point_data=dict(point_data or {}), cell_data=cells)


def write_mesh(path, tagged_mesh):
    """Write the mesh to ``path``; the suffix chooses the format (.vtu, .msh, ...).

    For .msh the tags are also written as gmsh physical groups. Coordinates in metres.
    """
    mesh = to_meshio(tagged_mesh)
    if str(path).endswith(".msh"):
        tags = mesh.cell_data["region"][0]
        mesh.cell_data = {"gmsh:physical": [tags], "gmsh:geometrical": [tags]}
        return write_meshio(path, mesh, file_format="gmsh22", binary=False)
    return write_meshio(path, mesh)

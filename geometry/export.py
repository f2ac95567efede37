"""Mesh export through meshio (VTU for ParaView, MSH for gmsh), with region ids and names.

Every file numbers the regions alike: the region id is the mesh's tag plus
:data:`MSH_PHYSICAL_OFFSET` (gmsh reserves physical group 0 for "no group", and air has tag 0,
geometry.regions.AIR: air 1, shaft 2, ... coil 2 (bottom) 15), and the name table goes with it:

* VTU: the integer cell array ``region_id``, and a ``<FieldData>`` block of one integer array
  per region, named after it, whose value is its id (ParaView lists them under Information >
  Data Arrays and colours by ``region_id``; meshio reads them back as ``field_data``). The cell
  array ``region`` keeps the mesh's own tag.
* MSH (gmsh 2.2): the physical group of each triangle is its region id, named in
  ``$PhysicalNames``; the elementary (geometrical) entity keeps the tag itself.

The names are those of the mesh's region table (``TaggedMesh.regions``: the built-in section's,
or the physical groups of a user's drawing).
"""

import html
import os
from pathlib import Path

import numpy as np

from geometry.regions import NAMES

MSH_PHYSICAL_OFFSET = 1
"""Physical group of a region in a .msh file = its geometry.regions tag + this offset."""


def write_meshio(path, mesh, **options):
    """``meshio.write`` to a temporary name beside ``path``, then rename: never a truncated file.

    The temporary name keeps the suffix, from which meshio picks the format. A .vtu file also gets
    the mesh's ``field_data`` as a ``<FieldData>`` block (meshio 5 does not write it).
    """
    import meshio

    path = Path(path)
    tmp = path.with_name(f".{path.stem}.tmp{path.suffix}")
    try:
        meshio.write(tmp, mesh, **options)
        if tmp.suffix == ".vtu" and mesh.field_data:
            _add_vtu_field_data(tmp, mesh.field_data)
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)
    return path


def _add_vtu_field_data(path, field_data):
    """Insert one ASCII Int32 ``DataArray`` per entry of ``field_data`` into the VTU grid."""
    arrays = "".join(
        f'<DataArray type="Int32" Name="{html.escape(name, quote=True)}" '
        f'NumberOfTuples="{np.size(values)}" format="ascii">'
        f'{" ".join(str(int(v)) for v in np.ravel(values))}</DataArray>'
        for name, values in field_data.items())
    text = path.read_bytes()
    marker = b"<UnstructuredGrid>"
    if marker not in text:
        raise ValueError(f"{path}: no <UnstructuredGrid> element to attach the field data to")
    path.write_bytes(text.replace(marker, marker + f"<FieldData>{arrays}</FieldData>".encode(), 1))


def region_names(tagged_mesh=None):
    """``{tag: name}`` of the mesh's region table (the built-in names without a mesh)."""
    regions = getattr(tagged_mesh, "regions", None)
    return dict(NAMES) if regions is None else regions.names()


def region_field_data(tagged_mesh=None):
    """``{region name: [region id, 2]}`` (meshio's field_data: number and dimension), the id
    being the tag plus :data:`MSH_PHYSICAL_OFFSET` in every file."""
    return {name: np.array([tag + MSH_PHYSICAL_OFFSET, 2])
            for tag, name in sorted(region_names(tagged_mesh).items())}


def region_cell_data(tagged_mesh):
    """Cell arrays ``region_id`` (tag + :data:`MSH_PHYSICAL_OFFSET`, the id of the name table)
    and ``region`` (the mesh's tag), int32, shape (n_triangles,)."""
    tags = tagged_mesh.tags.astype(np.int32)
    return {"region_id": [tags + MSH_PHYSICAL_OFFSET], "region": [tags]}


def to_meshio(tagged_mesh, point_data=None, cell_data=None):
    """A meshio.Mesh of the triangles, with the region tag as cell data "region".

    Parameters
    ----------
    tagged_mesh : geometry.TaggedMesh
    point_data : mapping of str to ndarray (n_nodes, ...), optional
    cell_data : mapping of str to ndarray (n_triangles, ...), optional
    """
    import meshio

    points = np.column_stack((tagged_mesh.points.T, np.zeros(tagged_mesh.n_nodes)))
    cells = region_cell_data(tagged_mesh)
    cells.update({name: [np.asarray(v)] for name, v in (cell_data or {}).items()})
    return meshio.Mesh(points, [("triangle", tagged_mesh.triangles.T.astype(np.int64))],
                       point_data=dict(point_data or {}), cell_data=cells,
                       field_data=region_field_data(tagged_mesh))


def write_mesh(path, tagged_mesh):
    """Write the mesh to ``path``; the suffix chooses the format (.vtu, .msh, ...).

    For .msh the regions are gmsh physical groups, their region ids, with their names in
    ``$PhysicalNames``: the ids and names of the VTU. Coordinates in metres.
    """
    mesh = to_meshio(tagged_mesh)
    if str(path).endswith(".msh"):
        mesh.cell_data = {"gmsh:physical": mesh.cell_data["region_id"],
                          "gmsh:geometrical": mesh.cell_data["region"]}
        return write_meshio(path, mesh, file_format="gmsh22", binary=False)
    return write_meshio(path, mesh)

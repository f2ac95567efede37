"""A user's damper drawing: a gmsh geometry (.geo or Python script) or a ready .msh, meshed into a
TaggedMesh whose RegionTable comes from the configuration's role map (docs/theory.md §10).

The drawing names its regions by physical groups; the configuration says what each group is
(material, coil with turns and current sign, film with its outward normal). A named gmsh
parameter (``DefineConstant``) is the displacement e of the inner assembly along +y, set before
each position is meshed, so that the film whose outward normal is n is h = c - e n_y thick.
Every position is meshed afresh: two positions need not share one topology.
"""

import math
import multiprocessing
import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from geometry.errors import GeometryError
from geometry.mesher import TaggedMesh
from geometry.regions import RegionTable, film_thickness

SUFFIXES = (".geo", ".py", ".msh")
# Materials that carry the flux of a film on both sides (fem.materials' saturable steel).
MAGNETIC = ("steel",)
# Triangles per unit area of a mesh of size h: an equilateral triangle has area sqrt(3)/4 h^2,
# and Frontal-Delaunay meshes come within a factor of about 1.5 of that count.
_TRIANGLES_PER_H2 = 1.5 * 4 / math.sqrt(3)
# gmsh log lines that say what went wrong (errors first, then warnings)
_LOG_LEVELS = ("Error", "Warning")
MESSAGE_CHARS = 160
_FACING = math.cos(math.radians(45))  # an edge faces +n or -n within 45 degrees


class DrawingError(GeometryError):
    """An invalid drawing or role map; ``field`` is the configuration key (e.g. "films")."""


@dataclass(frozen=True)
class Drawing:
    """A gmsh drawing with the roles of its physical groups (SI units).

    Parameters
    ----------
    path : pathlib.Path
        The .geo file, Python gmsh script (defining ``PARAMETERS``, a dict of defaults, and
        ``draw(gmsh, parameters)``, which builds the model with named physical groups) or .msh.
    regions : dict of str to Region
        Role of every physical surface group, by group name.
    length_unit : float
        Metres per length unit of the drawing (1e-3 for a drawing in mm).
    eccentricity_parameter : str
        gmsh parameter set to e (in the drawing's unit) at each position; "" for none (a
        single position: a .msh, or a drawing without a sweep).
    constants : dict of str to float
        Other gmsh parameters set before meshing, m (converted to the drawing's unit).
    far_boundary : str
        Physical curve group where A = 0; "" for every outer edge.
    clearance : float
        Nominal film thickness c, m (the film of normal n is c - e n_y thick).
    film_layers : int
        Minimum element layers across each film.
    max_elements : int
        Largest number of triangles a position may have (estimated before meshing).
    """

    path: Path
    regions: dict
    length_unit: float = 1e-3
    eccentricity_parameter: str = ""
    constants: dict = field(default_factory=dict)
    far_boundary: str = ""
    clearance: float = 2.5e-3
    film_layers: int = 4
    max_elements: int = 2_000_000

    shares_topology = False
    density_per_ampere = 0.0  # every coil of a drawing has its turns: J = sign N I / area

    def __post_init__(self):
        path = Path(self.path)
        if path.suffix not in SUFFIXES:
            raise DrawingError("file", f"{path}: a drawing is a {', '.join(SUFFIXES)} file")
        if not path.is_file():
            raise DrawingError("file", f"{path}: file not found")
        for name, region in self.regions.items():
            if region.is_coil and not (region.turns and region.turns > 0):
                raise DrawingError("coils", f"coil {name}: needs turns > 0")
            if region.is_coil and region.current_sign not in (1.0, -1.0):
                raise DrawingError("coils", f"coil {name}: needs a current sign +1 or -1")
        if self.eccentricity_parameter and path.suffix == ".msh":
            raise DrawingError("eccentricity_parameter", f"{path}: a .msh is one position; "
                               "it has no parameter to set")

    def digest(self):
        """SHA-256 of the drawing file (hex, 16 characters): what a result was computed from."""
        import hashlib
        return hashlib.sha256(Path(self.path).read_bytes()).hexdigest()[:16]

    def record(self):
        """The drawing as a JSON-ready record: its file, digest and gmsh parameters."""
        return {"file": str(self.path), "sha256": self.digest(),
                "eccentricity_parameter": self.eccentricity_parameter,
                "constants_m": dict(self.constants), "length_unit_m": self.length_unit}

    @property
    def is_mesh(self):
        return Path(self.path).suffix == ".msh"

    def table(self):
        """The RegionTable: tag k + 1 for the k-th group name in sorted order."""
        return RegionTable({k + 1: self.regions[name] for k, name in
                            enumerate(sorted(self.regions))})

    def parameters(self, eccentricity):
        """gmsh parameter values (drawing units) of the position ``eccentricity`` (m)."""
        values = {name: value / self.length_unit for name, value in self.constants.items()}
        if self.eccentricity_parameter:
            values[self.eccentricity_parameter] = eccentricity / self.length_unit
        return values

    def mesh_at(self, eccentricity, spacing):
        """The TaggedMesh of the drawing at eccentricity e (m); see mesh_drawing."""
        return mesh_drawing(self, eccentricity, spacing)

    def check(self, spacing, eccentricities=(0.0,)):
        """Mesh every position once (DrawingError on the first bad one); returns the meshes."""
        return [self.mesh_at(e, spacing) for e in eccentricities]


# --------------------------------------------------------------------------- gmsh session


def _shorten(text):
    text = " ".join(str(text).split())
    return text if len(text) <= MESSAGE_CHARS else text[:MESSAGE_CHARS - 3] + "..."


def gmsh_message(log, fallback):
    """The first error (else warning) line of gmsh's log, shortened to one line."""
    for level in _LOG_LEVELS:
        for line in log:
            if line.startswith(level):
                return _shorten(line.split(":", 1)[-1])
    return _shorten(fallback)


class _Session:
    """gmsh initialised with the parameters on its command line, its log captured, and always
    finalised (gmsh is a process-wide singleton)."""

    def __init__(self, values):
        self.argv = ["gmsh"] + [a for n, v in values.items()
                                for a in ("-setnumber", n, repr(float(v)))]

    def __enter__(self):
        import gmsh
        # not interruptible: gmsh would set Ctrl-C to its default action (killed, no line, pool
        # workers left computing) instead of the command line's handler
        gmsh.initialize(self.argv, readConfigFiles=False, interruptible=False)
        gmsh.option.setNumber("General.Terminal", 0)
        gmsh.logger.start()
        self.gmsh = gmsh
        return gmsh

    def log(self):
        return self.gmsh.logger.get()

    def __exit__(self, *exc):
        self.gmsh.logger.stop()
        self.gmsh.finalize()
        return False


def _declares(text, name):
    return re.search(rf"\b{re.escape(name)}\b", text) is not None


def _load(gmsh, drawing, values):
    """Open or build the model of ``drawing`` with the gmsh parameters ``values``."""
    path = Path(drawing.path)
    if path.suffix == ".py":
        namespace = {"__file__": str(path), "__name__": "mrcal_drawing"}
        exec(compile(path.read_text(), str(path), "exec"), namespace)
        defaults = namespace.get("PARAMETERS", {})
        for name in values:
            if name not in defaults:
                raise DrawingError(_field(drawing, name), f"parameter {name} is not in "
                                   f"PARAMETERS of {path.name}")
        gmsh.model.add(path.stem)
        namespace["draw"](gmsh, {**defaults, **values})
        return
    if path.suffix == ".geo":
        text = path.read_text()
        for name in values:
            if not _declares(text, name):
                raise DrawingError(_field(drawing, name), f"parameter {name} is not in "
                                   f"{path.name} (declare it with DefineConstant)")
    gmsh.open(str(path))
    for name, value in values.items():
        got = gmsh.parser.getNumber(name)
        if len(got) == 0 or not math.isclose(got[0], value, rel_tol=1e-12, abs_tol=1e-12):
            raise DrawingError(_field(drawing, name), f"parameter {name} of {path.name} is "
                               "assigned in the file; declare it with DefineConstant so mrcal "
                               "can set it")


def _field(drawing, name):
    """The error field of gmsh parameter ``name``: the eccentricity's or a constant's."""
    return "eccentricity_parameter" if name == drawing.eccentricity_parameter else "constants"


def mesh_drawing(drawing, eccentricity, spacing):
    """Mesh ``drawing`` at eccentricity e (m) with 3-node triangles.

    Element size: ``spacing.h`` (m) in every region that is not air, growing with the distance
    from them in the air, and at most the film thickness divided by ``drawing.film_layers``
    inside each film. gmsh runs in a child process: a syntax error leaves gmsh's parser broken
    for the rest of the process that met it (gmsh 4.15, even across finalize), and a crash of
    gmsh must not take the sweep with it (in a daemonic process, which may not have children,
    it runs in the process itself).

    Returns
    -------
    TaggedMesh
        Tags from ``drawing.table()``; ``far_boundary`` the edges of the far-boundary group.

    Raises
    ------
    DrawingError
        A group the roles do not map or a role with no group, a film not between steel, a
        parameter missing from the file, gmsh failing (its message, shortened), or more
        elements than ``drawing.max_elements`` (estimated before meshing).
    """
    args = (drawing, eccentricity, spacing)
    outcome = _mesh_arrays(*args) if multiprocessing.current_process().daemon else \
        _in_child(_mesh_arrays, args, Path(drawing.path).name)
    if outcome[0] == "error":
        raise DrawingError(*outcome[1:])
    mesh = TaggedMesh(*outcome[1:3], outcome[3], drawing.table(), outcome[4])
    _check_size(drawing, mesh.n_elements, "elements")
    _check_films(mesh)
    return mesh


def _mesh_arrays(drawing, eccentricity, spacing):
    """("mesh", points, triangles, tags, far_boundary) of the drawing at e, or ("error",
    field, message): plain data, which crosses a process boundary."""
    values = drawing.parameters(eccentricity)
    session = _Session(values)
    try:
        with session as gmsh:
            try:
                _load(gmsh, drawing, values)
                groups = _physical_groups(gmsh)
                _check_roles(gmsh, drawing, groups)
                if not drawing.is_mesh:
                    _set_sizes(gmsh, drawing, groups, eccentricity, spacing)
                    gmsh.model.mesh.generate(2)
                return ("mesh",) + _arrays(gmsh, drawing, groups)
            except DrawingError:
                raise
            except Exception as error:  # gmsh raises a bare Exception with its last message
                raise DrawingError("file", f"{Path(drawing.path).name}: gmsh: "
                                   f"{gmsh_message(session.log(), error)}") from None
    except DrawingError as error:
        return ("error", error.field, error.message)


def _in_child(function, args, name):
    """``function(*args)`` in a child process (fork where there is one)."""
    methods = multiprocessing.get_all_start_methods()
    context = multiprocessing.get_context("fork" if "fork" in methods else "spawn")
    receive, send = context.Pipe(duplex=False)
    child = context.Process(target=_child, args=(send, function, args))
    child.start()
    send.close()
    try:
        return receive.recv()
    except EOFError:
        child.join()
        return ("error", "file", f"{name}: gmsh stopped without an answer (exit status "
                f"{child.exitcode})")
    finally:
        receive.close()
        child.join()


def _child(send, function, args):
    try:
        send.send(function(*args))
    except Exception as error:  # e.g. a Python drawing script's own error
        send.send(("error", "file", _shorten(f"{type(error).__name__}: {error}")))
    finally:
        send.close()


def _physical_groups(gmsh):
    """``{(dim, name): [entity tags]}`` of the model's named physical groups."""
    groups = {}
    for dim, tag in gmsh.model.getPhysicalGroups():
        name = gmsh.model.getPhysicalName(dim, tag) or str(tag)
        groups.setdefault((dim, name), []).extend(
            int(t) for t in gmsh.model.getEntitiesForPhysicalGroup(dim, tag))
    return groups


def _check_roles(gmsh, drawing, groups):
    surfaces = {name for dim, name in groups if dim == 2}
    for name in sorted(surfaces - set(drawing.regions)):
        raise DrawingError("materials", f"physical group {name} of {Path(drawing.path).name} "
                           "has no material")
    for name in sorted(set(drawing.regions) - surfaces):
        raise DrawingError("materials", f"group {name} is not a physical surface of "
                           f"{Path(drawing.path).name}")
    if drawing.far_boundary and (1, drawing.far_boundary) not in groups:
        raise DrawingError("far_boundary", f"group {drawing.far_boundary} is not a physical "
                           f"curve of {Path(drawing.path).name}")
    if not drawing.is_mesh:
        grouped = {t for (dim, _), tags in groups.items() if dim == 2 for t in tags}
        loose = [t for _, t in gmsh.model.getEntities(2) if t not in grouped]
        if loose:
            raise DrawingError("materials", f"surface {loose[0]} of {Path(drawing.path).name} "
                               "is in no physical group")


def estimated_elements(area, h):
    """Triangles of a region of ``area`` (m^2) meshed at size ``h`` (m)."""
    return _TRIANGLES_PER_H2 * area / h ** 2


def _check_size(drawing, elements, what):
    if elements > drawing.max_elements:
        raise DrawingError("max_elements", f"{Path(drawing.path).name}: {elements:.3g} {what} "
                           f"above the limit {drawing.max_elements}")


def _set_sizes(gmsh, drawing, groups, eccentricity, spacing):
    """Size spacing.h inside the damper (every region that is not air), growing by
    ``spacing.growth - 1`` per unit distance away from it, and thickness / film_layers inside
    each film; refuse above the element bound, estimated from the areas before gmsh meshes."""
    unit, h, slope = drawing.length_unit, spacing.h, spacing.growth - 1.0
    gmsh.option.setNumber("Mesh.Algorithm", 6)  # Frontal-Delaunay: well-shaped triangles
    solid = [t for name, region in drawing.regions.items() if region.material != "air"
             for t in groups[(2, name)]]
    curves = sorted({abs(c) for _, c in gmsh.model.getBoundary([(2, t) for t in solid],
                                                                combined=False, oriented=False)})
    sizes = [_graded_field(gmsh, curves, h / unit, slope)]
    estimate = sum(estimated_elements(_area(gmsh, t, unit), h) for t in solid)
    # air: a size h + slope d at distance d from a boundary of length P holds about
    # P / (slope h) elements per unit of the triangle density
    perimeter = sum(_length(gmsh, c, unit) for c in curves)
    estimate += _TRIANGLES_PER_H2 * perimeter / (slope * h)
    for name, region in drawing.regions.items():
        if not region.is_film:
            continue
        thickness = film_thickness(drawing.clearance, region.film_normal, eccentricity)
        if not thickness > 0:
            raise DrawingError("eccentricity_parameter", f"film {name} closes at e = "
                               f"{eccentricity * 1e3:.6g} mm")
        size = min(h, thickness / drawing.film_layers)
        sizes.append(_constant_field(gmsh, groups[(2, name)], size / unit))
        estimate += sum(estimated_elements(_area(gmsh, t, unit), size) for t in groups[(2, name)])
    _check_size(drawing, estimate, "elements (estimated)")
    field = gmsh.model.mesh.field
    smallest = field.add("Min")
    field.setNumbers(smallest, "FieldsList", sizes)
    field.setAsBackgroundMesh(smallest)
    for option in ("MeshSizeExtendFromBoundary", "MeshSizeFromPoints", "MeshSizeFromCurvature"):
        gmsh.option.setNumber(f"Mesh.{option}", 0)


def _graded_field(gmsh, curves, h, slope):
    """Background size h (drawing units) on ``curves``, growing linearly by ``slope`` with the
    distance from them (the geometric growth of neighbouring elements) up to 30 h."""
    field = gmsh.model.mesh.field
    distance = field.add("Distance")
    field.setNumbers(distance, "CurvesList", curves)
    field.setNumber(distance, "Sampling", 20)
    threshold = field.add("Threshold")
    field.setNumber(threshold, "InField", distance)
    field.setNumber(threshold, "SizeMin", h)
    field.setNumber(threshold, "SizeMax", 30 * h)
    field.setNumber(threshold, "DistMin", 0.0)
    field.setNumber(threshold, "DistMax", 29 * h / slope)
    return threshold


def _constant_field(gmsh, surfaces, size):
    """Size ``size`` (drawing units) inside and on the boundary of ``surfaces``."""
    field = gmsh.model.mesh.field
    constant = field.add("Constant")
    field.setNumbers(constant, "SurfacesList", surfaces)
    field.setNumber(constant, "VIn", size)
    field.setNumber(constant, "VOut", 1e22)
    field.setNumber(constant, "IncludeBoundary", 1)
    return constant


def _length(gmsh, tag, unit):
    """Length of curve ``tag``, m: exact for OpenCASCADE, else its bounding box's diagonal."""
    if _is_occ(gmsh, 1, tag):
        return gmsh.model.occ.getMass(1, tag) * unit
    x0, y0, _, x1, y1, _ = gmsh.model.getBoundingBox(1, tag)
    return math.hypot(x1 - x0, y1 - y0) * unit


def _is_occ(gmsh, dim, tag):
    return (dim, tag) in gmsh.model.occ.getEntities(dim)


def _area(gmsh, tag, unit):
    """Area of surface ``tag``, m^2: exact for OpenCASCADE, else its bounding box's (an upper
    bound, which is what a cost estimate needs)."""
    if _is_occ(gmsh, 2, tag):
        return gmsh.model.occ.getMass(2, tag) * unit ** 2
    x0, y0, _, x1, y1, _ = gmsh.model.getBoundingBox(2, tag)
    return (x1 - x0) * (y1 - y0) * unit ** 2


def _arrays(gmsh, drawing, groups):
    """(points, triangles, tags, far_boundary) of every physical surface's triangles with
    their region tags, nodes renumbered from 0 (see TaggedMesh)."""
    table = drawing.table()
    tag_of = {region.name: t for t, region in table.regions.items()}
    triangles, tags = [], []
    for name, tag in tag_of.items():
        for entity in groups[(2, name)]:
            types, _, nodes = gmsh.model.mesh.getElements(2, entity)
            for kind, conn in zip(types, nodes):
                if kind != 2:
                    raise DrawingError("file", f"group {name}: elements of gmsh type {kind}; "
                                       "mrcal needs 3-node triangles")
                conn = np.asarray(conn, dtype=np.int64).reshape(-1, 3)
                triangles.append(conn)
                tags.append(np.full(len(conn), tag))
    if not triangles:
        raise DrawingError("file", f"{Path(drawing.path).name}: no triangles")
    triangles, tags = np.vstack(triangles), np.concatenate(tags)
    node_tags, coords, _ = gmsh.model.mesh.getNodes()
    used, local = np.unique(triangles, return_inverse=True)
    position = {int(n): k for k, n in enumerate(node_tags)}
    rows = np.array([position[int(n)] for n in used])
    points = coords.reshape(-1, 3)[rows, :2].T * drawing.length_unit
    triangles = _counter_clockwise(points, local.reshape(-1, 3))
    far = None
    if drawing.far_boundary:
        edges = []
        for entity in groups[(1, drawing.far_boundary)]:
            _, _, nodes = gmsh.model.mesh.getElements(1, entity)
            edges += [np.asarray(n, dtype=np.int64).reshape(-1, 2) for n in nodes]
        edges = np.vstack(edges)
        far = np.searchsorted(used, edges).T
    return points, triangles.T.copy(), tags, far


def _counter_clockwise(points, triangles):
    """``triangles`` (n, 3) with the clockwise ones' last two vertices swapped."""
    x, y = points[:, triangles]
    area2 = (x[:, 1] - x[:, 0]) * (y[:, 2] - y[:, 0]) - (x[:, 2] - x[:, 0]) * (y[:, 1] - y[:, 0])
    flipped = triangles.copy()
    flipped[area2 < 0, 1], flipped[area2 < 0, 2] = triangles[area2 < 0, 2], triangles[area2 < 0, 1]
    return flipped


# --------------------------------------------------------------------------- film check


def boundary_neighbours(mesh, tag):
    """Outward unit normals of the boundary edges of region ``tag`` and the tag across each
    (-1: the mesh boundary); shapes (2, n_edges) and (n_edges,)."""
    tri = mesh.triangles
    edges = np.hstack([tri[[0, 1]], tri[[1, 2]], tri[[2, 0]]])  # counter-clockwise
    owner = np.tile(mesh.tags, 3)
    key = np.sort(edges, axis=0)
    _, index, counts = np.unique(key, axis=1, return_inverse=True, return_counts=True)
    index = index.ravel()
    mine = owner == tag
    across = np.full(counts.size, -1)
    others = ~mine
    across[index[others]] = owner[others]
    own_edges = mine & (np.bincount(index, weights=mine, minlength=counts.size)[index] == 1)
    a, b = mesh.points[:, edges[0, own_edges]], mesh.points[:, edges[1, own_edges]]
    d = b - a
    normals = np.vstack((d[1], -d[0])) / np.hypot(*d)  # right of a counter-clockwise edge
    return normals, across[index[own_edges]]


def _check_films(mesh):
    """Every film must touch a magnetic material across both faces: the boundary edges whose
    outward normal is within 45 degrees of +n (outer face) and of -n (inner face)."""
    table = mesh.regions
    for tag, normal in table.films().items():
        normals, across = boundary_neighbours(mesh, tag)
        facing = np.asarray(normal) @ normals
        for side, faces in (("outer", facing > _FACING), ("inner", facing < -_FACING)):
            materials = {table[t].material if t >= 0 else "boundary" for t in across[faces]}
            if not materials & set(MAGNETIC):
                touched = ", ".join(sorted(materials)) or "nothing"
                raise DrawingError("films", f"film {table[tag].name} does not touch steel on "
                                   f"its {side} face (it touches {touched}); check the group "
                                   "and its outward normal")

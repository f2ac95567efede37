"""Conforming triangle mesh of a cross-section made of axis-aligned rectangles.

A non-uniform tensor-product grid through every rectangle edge, each cell split into two
triangles, follows every material interface exactly. The number of cells in each interval is
counted on the concentric section, and only node coordinates move with the eccentricity: all
eccentric meshes of one section share one topology (same triangles, same tags, same sparsity).
"""

import math
from dataclasses import dataclass

import numpy as np

from geometry.errors import GeometryError
from geometry.regions import AIR, BUILT_IN, FILM_BOTTOM, FILM_TOP, RegionTable

_TOL = 1e-12


@dataclass(frozen=True)
class MeshSpacing:
    """Target element sizes of the tensor grid.

    Parameters
    ----------
    size : float
        Cell size inside the damper, m (divided by ``resolution``).
    resolution : float
        Refinement factor (> 0); 2 halves every size, giving about 4 times the elements.
    film_layers : int
        Minimum number of cell layers across each film (>= 4).
    growth : float
        Ratio of neighbouring cell sizes in the air margin (> 1).
    """

    size: float = 1.0e-3
    resolution: float = 1.0
    film_layers: int = 4
    growth: float = 1.3

    def __post_init__(self):
        if not self.size > 0:
            raise GeometryError("size", f"must be positive, got {self.size!r}")
        if not self.resolution > 0:
            raise GeometryError("resolution", f"must be positive, got {self.resolution!r}")
        if not (isinstance(self.film_layers, int) and self.film_layers >= 4):
            raise GeometryError("film_layers", f"must be an integer >= 4, got {self.film_layers!r}")
        if not self.growth > 1.0:
            raise GeometryError("growth", f"must exceed 1, got {self.growth!r}")

    @property
    def h(self):
        """Cell size inside the damper, m."""
        return self.size / self.resolution


@dataclass(frozen=True)
class TaggedMesh:
    """Triangles with region tags.

    Attributes
    ----------
    points : ndarray, shape (2, n_nodes)
        Node coordinates x, y in metres.
    triangles : ndarray of int, shape (3, n_triangles)
        Node indices, counter-clockwise.
    tags : ndarray of int, shape (n_triangles,)
        Region tag of each triangle (geometry.regions).
    regions : geometry.regions.RegionTable
        What each tag is: name, material, coil sign and turns, film normal. Default: the
        built-in section's table (geometry.regions.BUILT_IN).
    far_boundary : ndarray of int, shape (2, n_edges), or None
        Vertex pairs of the edges where A = 0 (the far boundary). None: every edge that belongs
        to one triangle only.
    """

    points: np.ndarray
    triangles: np.ndarray
    tags: np.ndarray
    regions: RegionTable = BUILT_IN
    far_boundary: np.ndarray | None = None

    @property
    def n_elements(self):
        return self.triangles.shape[1]

    @property
    def n_nodes(self):
        return self.points.shape[1]


def interval_fractions(n_cells, growth=1.0):
    """Node positions in [0, 1] for n_cells cells whose sizes grow by ``growth`` from 0."""
    sizes = growth ** np.arange(n_cells, dtype=float)
    return np.concatenate(([0.0], np.cumsum(sizes) / sizes.sum()))


def graded_count(length, h0, growth):
    """Cells of sizes h0, h0*g, h0*g^2 ... needed to cover ``length`` (at least 1)."""
    if length <= h0:
        return 1
    return max(1, math.ceil(math.log(1 + length * (growth - 1) / h0) / math.log(growth)))


def _unique_lines(nominal, actual):
    """Sorted unique grid lines as (nominal, actual) pairs; equal nominal lines must coincide."""
    order = np.argsort(nominal, kind="stable")
    lines = []
    for k in order:
        if lines and abs(nominal[k] - lines[-1][0]) <= _TOL:
            if abs(actual[k] - lines[-1][1]) > _TOL:
                raise GeometryError("eccentricity", "a moving and a fixed interface coincide in "
                                    "the concentric section; the mesh topology would change")
            continue
        lines.append((nominal[k], actual[k]))
    nom, act = np.array(lines).T
    if np.any(np.diff(act) <= 0):
        raise GeometryError("eccentricity", "interfaces cross at this eccentricity")
    return nom, act


def _axis_nodes(nominal, actual, spacing, inner, fine=()):
    """Node coordinates along one axis.

    Intervals inside ``inner`` (lo, hi) get uniform cells of size spacing.h; the two outer
    intervals (air margin) grow geometrically away from the damper; intervals listed in ``fine``
    (nominal lower edges) get at least spacing.film_layers cells.
    """
    h = spacing.h
    nodes = [np.array([actual[0]])]
    for k in range(len(nominal) - 1):
        a0, a1, b0, b1 = nominal[k], nominal[k + 1], actual[k], actual[k + 1]
        if a1 <= inner[0] + _TOL or a0 >= inner[1] - _TOL:
            n = graded_count(a1 - a0, h, spacing.growth)
            frac = interval_fractions(n, growth=spacing.growth)
            if a1 <= inner[0] + _TOL:
                frac = 1.0 - frac[::-1]
        else:
            n = max(1, math.ceil((a1 - a0) / h - 1e-9))
            if any(abs(a0 - f) <= _TOL for f in fine):
                n = max(n, spacing.film_layers)
            frac = np.linspace(0.0, 1.0, n + 1)
        nodes.append(b0 + (b1 - b0) * frac[1:])
    return np.concatenate(nodes)


def _tag_cells(xs, ys, rects):
    """Tag of each grid cell, shape (ny, nx): the rectangle containing its centre, else AIR."""
    xc, yc = 0.5 * (xs[1:] + xs[:-1]), 0.5 * (ys[1:] + ys[:-1])
    tags = np.full((len(yc), len(xc)), AIR, dtype=int)
    for r in rects:
        ix = (xc > r.x0) & (xc < r.x1)
        iy = (yc > r.y0) & (yc < r.y1)
        tags[np.ix_(iy, ix)] = r.tag
    return tags


def _triangulate(xs, ys, cell_tags, nominal_centres):
    """Split each grid cell into two counter-clockwise triangles.

    The diagonal runs away from the origin in every quadrant of the nominal grid (centres
    ``nominal_centres`` = (xc, yc)), so a grid symmetric about x = 0 and y = 0 gives a mesh with
    the same mirror symmetries (the concentric damper's top and bottom films then see identical
    meshes), and the choice does not change with the eccentricity.
    """
    nx, ny = len(xs), len(ys)
    X, Y = np.meshgrid(xs, ys)
    points = np.vstack((X.ravel(), Y.ravel()))
    j, i = np.meshgrid(np.arange(ny - 1), np.arange(nx - 1), indexing="ij")
    n00 = (j * nx + i).ravel()
    n10, n01, n11 = n00 + 1, n00 + nx, n00 + nx + 1
    xc, yc = np.meshgrid(*nominal_centres)
    rising = (xc * yc).ravel() >= 0  # diagonal n00-n11 in quadrants I and III
    first = np.where(rising, [n00, n10, n11], [n00, n10, n01])
    second = np.where(rising, [n00, n11, n01], [n10, n11, n01])
    triangles = np.hstack((first, second))
    tags = np.concatenate((cell_tags.ravel(), cell_tags.ravel()))
    return points, triangles, tags


def mesh_rectangles(nominal_rects, rects, box, spacing, inner, fine_y=()):
    """Mesh a box of tagged rectangles.

    Parameters
    ----------
    nominal_rects, rects : sequence of Rect
        The same rectangles (same order) in the reference configuration, which fixes the cell
        counts, and in the actual one, which fixes the coordinates; metres.
    box : tuple (x0, x1, y0, y1)
        Far boundary, m.
    spacing : MeshSpacing
        Element sizes.
    inner : tuple ((x_lo, x_hi), (y_lo, y_hi))
        Extent of the damper, m; outside it cells grow geometrically.
    fine_y : sequence of float
        Nominal lower edges of y intervals that need spacing.film_layers layers, m.

    Returns
    -------
    TaggedMesh
    """
    def lines(attr_lo, attr_hi, lo, hi):
        nom = [lo, hi] + [getattr(r, a) for r in nominal_rects for a in (attr_lo, attr_hi)]
        act = [lo, hi] + [getattr(r, a) for r in rects for a in (attr_lo, attr_hi)]
        nom, act = np.clip(nom, lo, hi), np.clip(act, lo, hi)
        return _unique_lines(nom, act)

    x_lines = lines("x0", "x1", box[0], box[1])
    y_lines = lines("y0", "y1", box[2], box[3])
    xs = _axis_nodes(*x_lines, spacing, inner[0])
    ys = _axis_nodes(*y_lines, spacing, inner[1], fine_y)
    x_nom = _axis_nodes(x_lines[0], x_lines[0], spacing, inner[0])
    y_nom = _axis_nodes(y_lines[0], y_lines[0], spacing, inner[1], fine_y)
    centres = (0.5 * (x_nom[1:] + x_nom[:-1]), 0.5 * (y_nom[1:] + y_nom[:-1]))
    points, triangles, tags = _triangulate(xs, ys, _tag_cells(xs, ys, rects), centres)
    return TaggedMesh(points, triangles, tags)


def mesh_section(section, spacing=None):
    """Mesh a DamperSection; every eccentricity of one section gives the same topology.

    Parameters
    ----------
    section : geometry.section.DamperSection
        The cross-section (dimensions in metres).
    spacing : MeshSpacing, optional
        Element sizes; default MeshSpacing().

    Returns
    -------
    TaggedMesh
    """
    spacing = spacing or MeshSpacing()
    nominal = section.with_eccentricity(0.0)
    films = [r.y0 for r in nominal.rectangles() if r.tag in (FILM_TOP, FILM_BOTTOM)]
    half_x, half_y = section.inner_ring_length / 2, section.housing_radius
    return mesh_rectangles(nominal.rectangles(), section.rectangles(), section.box, spacing,
                           ((-half_x, half_x), (-half_y, half_y)), films)

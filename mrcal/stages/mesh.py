"""``mrcal mesh``: mesh the damper cross-section, export it (VTU, MSH) and draw it (paper fig. 4).

Outputs: mesh.vtu and mesh.msh (cell data "region" / gmsh physical groups = geometry.regions
tags), mesh.png (tagged cross-section with the mesh), mesh_film_zoom.png (film layers),
mesh.json (sizes and the tag table).
"""

from __future__ import annotations

import dataclasses
import logging
import os
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from geometry.drawing import Drawing
from geometry.errors import mm
from geometry.export import MSH_PHYSICAL_OFFSET, to_meshio, write_mesh, write_meshio
from geometry.regions import FILM_BOTTOM, FILM_TOP, NAMES
from mrcal.io.output import save_figure, write_json
from mrcal.io.folder import record_written, result_folder
from mrcal.io.notebook import Displayed, inline
from mrcal.io.provenance import write_run_info
from mrcal.config.schema.drawing import check_drawing, drawing_of
from mrcal.config.schema.magnetics import section_of, spacing_of
from mrcal.errors import ConfigError
from mrcal.stages import COMMANDS

if TYPE_CHECKING:  # names of the annotations only (matplotlib loads on first figure)
    from matplotlib.figure import Figure

log = logging.getLogger("mrcal")

HELP = COMMANDS["mesh"].help


def add_arguments(parser):
    parser.add_argument("--quick", action="store_true",
                        help="coarse mesh (mesh.quick_resolution)")
    parser.add_argument("--eccentricity-mm", type=float, default=0.0, metavar="E",
                        help="vertical displacement of the inner assembly, mm (default 0: "
                             "concentric); the top film is c - E, the bottom one c + E")


def film_layers(tagged_mesh, tag):
    """Number of element layers across a film (distinct y levels of its nodes minus one)."""
    nodes = np.unique(tagged_mesh.triangles[:, tagged_mesh.tags == tag])
    return int(np.unique(np.round(tagged_mesh.points[1, nodes], 12)).size - 1)


def mesh_summary(tagged_mesh, section):
    """Sizes of the mesh and the film layer counts, JSON-ready."""
    from fem import p2_dof_count
    counts = {NAMES[t]: int(np.sum(tagged_mesh.tags == t)) for t in sorted(NAMES)}
    return {"elements": tagged_mesh.n_elements, "nodes": tagged_mesh.n_nodes,
            "dofs_P2": p2_dof_count(tagged_mesh), "eccentricity_m": section.eccentricity,
            "film_layers": {"top": film_layers(tagged_mesh, FILM_TOP),
                            "bottom": film_layers(tagged_mesh, FILM_BOTTOM)},
            "elements_per_region": counts, "region_tags": {str(t): n for t, n in NAMES.items()},
            "box_m": list(section.box)}


def drawing_summary(tagged_mesh, drawing):
    """Sizes of a drawing's mesh, elements per group and the film element sizes, JSON-ready."""
    from fem import p2_dof_count
    table, x = tagged_mesh.regions, tagged_mesh.points
    edges = np.hstack([tagged_mesh.triangles[[0, 1]], tagged_mesh.triangles[[1, 2]],
                       tagged_mesh.triangles[[2, 0]]])
    lengths = np.hypot(*(x[:, edges[0]] - x[:, edges[1]])).reshape(3, -1).mean(axis=0)
    return {"elements": tagged_mesh.n_elements, "nodes": tagged_mesh.n_nodes,
            "dofs_P2": p2_dof_count(tagged_mesh), "drawing": drawing.record(),
            "elements_per_region": {table[t].name: int(np.sum(tagged_mesh.tags == t))
                                    for t in table},
            "film_mean_edge_m": {table[t].name: float(lengths[tagged_mesh.tags == t].mean())
                                 for t in table.films()},
            "region_tags": {str(t): table[t].name for t in table}}


def write_drawing_mesh(path, tagged_mesh):
    """mesh.vtu / mesh.msh of a drawing, its regions named after its groups (write_mesh names
    the built-in section's)."""
    mesh = to_meshio(tagged_mesh)
    offset = MSH_PHYSICAL_OFFSET if str(path).endswith(".msh") else 0
    mesh.field_data = {r.name: np.array([t + offset, 2])
                       for t, r in tagged_mesh.regions.regions.items()}
    if not offset:
        return write_meshio(path, mesh)
    tags = mesh.cell_data["region"][0]
    mesh.cell_data = {"gmsh:physical": [tags + offset], "gmsh:geometrical": [tags]}
    return write_meshio(path, mesh, file_format="gmsh22", binary=False)


def figure_mesh(tagged_mesh, section, zoom=False):
    """Paper fig. 4: the named regions of the cross-section, one colour per kind (the legend
    lists each once), with the mesh; ``zoom`` frames the right end of the top film."""
    from mrcal.report.canvas import subplots
    from fem.plots import plot_regions
    fig, ax = subplots(figsize=(8, 7) if not zoom else (8, 4))
    plot_regions(ax, tagged_mesh, edge_width=0.4 if zoom else 0.08)
    if zoom:
        x_end, y_film = section.damper_length / 2, section.ring_radius + section.eccentricity
        ax.set_xlim(1e3 * (x_end - 5e-3), 1e3 * (x_end + section.coil_width + 2e-3))
        ax.set_ylim(1e3 * (y_film - 3e-3), 1e3 * (y_film + section.clearance + 3e-3))
        ax.set_title("mesh at the end of the top film (element layers across the film)")
    else:
        half_x, half_y, box = section.inner_ring_length / 2, section.housing_radius, section.box
        ax.set_xlim(-1e3 * (half_x + 10e-3), 1e3 * (half_x + 10e-3))
        ax.set_ylim(-1e3 * (half_y + 10e-3), 1e3 * (half_y + 10e-3))
        ax.set_title(f"damper cross-section (paper fig. 4): {tagged_mesh.n_elements} P2 "
                     f"triangles; far "
                     f"boundary {1e3 * (box[1] - box[0]):.0f} x {1e3 * (box[3] - box[2]):.0f} mm "
                     "(not shown)", fontsize=9)
    return fig


@dataclasses.dataclass(frozen=True)
class MeshOptions:
    """Options of ``mrcal mesh``.

    Parameters
    ----------
    eccentricity : float
        Vertical displacement of the inner assembly, m (0: concentric).
    quick : bool
        Coarse mesh (``mesh.quick_resolution``).
    """

    eccentricity: float = 0.0
    quick: bool = False


@dataclasses.dataclass(frozen=True, repr=False)
class MeshResult(Displayed):
    """The tagged mesh of one cross-section and its summary (sizes, film layers, tags)."""

    study: object
    section: object
    mesh: object
    summary: dict

    @property
    def is_drawing(self) -> bool:
        return isinstance(self.section, Drawing)

    def figures(self) -> dict[str, Figure]:
        """``{file name: Figure}``: the tagged section (paper fig. 4) and a film zoom."""
        if self.is_drawing:
            from mrcal.report.drawing_figures import figure_drawing
            return {"mesh.png": figure_drawing(
                self.mesh, f"{self.section.path.name}: {self.mesh.n_elements} P2 triangles")}
        return {"mesh.png": figure_mesh(self.mesh, self.section),
                "mesh_film_zoom.png": figure_mesh(self.mesh, self.section, zoom=True)}

    def plot(self) -> Figure:
        """The tagged cross-section (paper fig. 4), a matplotlib Figure."""
        return inline(figure_mesh(self.mesh, self.section))

    def _headline(self):
        s = self.summary
        return (f"{s['elements']} elements, {s['nodes']} nodes, {s['dofs_P2']} P2 unknowns, "
                f"eccentricity {s['eccentricity_m'] * 1e3:.3g} mm")

    def _summary_rows(self):
        s = self.summary
        return [("elements", s["elements"], ""), ("nodes", s["nodes"], ""),
                ("P2 unknowns", s["dofs_P2"], ""), ("eccentricity", s["eccentricity_m"], "m"),
                ("film layers (top, bottom)",
                 f"{s['film_layers']['top']}, {s['film_layers']['bottom']}", "")]

    def save(self, folder: str | os.PathLike, argv: Sequence[str] = ("mesh",)) -> None:
        """Write mesh.vtu, mesh.msh, mesh.json, the figures and the provenance."""
        outputs = self.study.si("outputs")
        with result_folder(folder) as folder:
            write_run_info(folder, self.study, argv)
            write = write_drawing_mesh if self.is_drawing else write_mesh
            for name in ("mesh.vtu", "mesh.msh"):
                record_written(write(folder / name, self.mesh))
            write_json(folder / "mesh.json", self.summary)
            if outputs["figures"]:
                for name, fig in self.figures().items():
                    save_figure(fig, folder / name, dpi=outputs["dpi"])


def mesh(study, options=MeshOptions()):
    """Mesh the cross-section of ``study``; writes no file.

    Returns
    -------
    MeshResult
    """
    from geometry import mesh_section

    drawing = drawing_of(study)
    if drawing is not None:
        tagged, = check_drawing(study, drawing, spacing_of(study, options.quick),
                                (options.eccentricity,))
        return MeshResult(study, drawing, tagged, drawing_summary(tagged, drawing))
    section = section_of(study, eccentricity=options.eccentricity, label="--eccentricity-mm")
    tagged = mesh_section(section, spacing_of(study, options.quick))
    return MeshResult(study, section, tagged, mesh_summary(tagged, section))


def check(study, options):
    """Every input error of ``mesh`` (the eccentricity option) before anything is written."""
    drawing = drawing_of(study)
    if drawing is None:
        section_of(study, eccentricity=options.eccentricity, label="--eccentricity-mm")
    elif not abs(options.eccentricity) < drawing.clearance:
        raise ConfigError(f"--eccentricity-mm: |e| = {mm(abs(options.eccentricity))} must be "
                          f"below the clearance {mm(drawing.clearance)} (the film would close)")
    elif options.eccentricity and not drawing.eccentricity_parameter:
        raise ConfigError(f"--eccentricity-mm: {drawing.path.name} has no "
                          f"{study.key('drawing', 'eccentricity_parameter')} to set")


def options_from(args):
    """The typed options of the parsed command line."""
    return MeshOptions(eccentricity=args.eccentricity_mm * 1e-3, quick=bool(args.quick))


def execute(study, out, options):
    """Mesh, then save into ``out``; returns the sizes the command line reports."""
    result = mesh(study, options)
    result.save(out)
    summary = result.summary
    films = "film_layers" if "film_layers" in summary else "film_mean_edge_m"
    log.info("mesh: %d triangles, %d nodes, %d P2 dofs; %s %s", summary["elements"],
             summary["nodes"], summary["dofs_P2"], films.replace("_", " "), summary[films])
    return {k: summary[k] for k in ("elements", "nodes", "dofs_P2", films)}

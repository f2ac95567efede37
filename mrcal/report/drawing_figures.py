"""Figures of a user's drawing (geometry.drawing): its regions, and |B| with flux lines.

The built-in section's figures frame and outline its rectangles; a drawing has neither, so these
colour by the role of each group and frame the regions that are not air.
"""

import numpy as np
from matplotlib.patches import Patch

from mrcal.report.canvas import subplots

_MM = 1e3
_COLOURS = {"steel": "#1f5fa8", "mr_fluid": "#ff9f1c", "air": "#f4f7fb",
            "aluminium": "#d8d8d8", "copper": "#b87333"}
_COIL = {+1.0: "#d62728", -1.0: "#2ca02c"}


def region_colour(region):
    """Colour of a region: coils by current sign, the others by material."""
    return _COIL[region.current_sign] if region.is_coil else _COLOURS[region.material]


def frame(ax, tagged_mesh, margin=5e-3):
    """Limit ``ax`` to the regions that are not air plus ``margin`` (m)."""
    solid = [t for t in tagged_mesh.regions if tagged_mesh.regions[t].material != "air"]
    nodes = np.unique(tagged_mesh.triangles[:, np.isin(tagged_mesh.tags, solid)])
    (x0, y0), (x1, y1) = tagged_mesh.points[:, nodes].min(axis=1), \
        tagged_mesh.points[:, nodes].max(axis=1)
    ax.set_xlim(_MM * (x0 - margin), _MM * (x1 + margin))
    ax.set_ylim(_MM * (y0 - margin), _MM * (y1 + margin))
    ax.set_aspect("equal")
    ax.set_xlabel("x [mm]")
    ax.set_ylabel("y [mm]")


def figure_drawing(tagged_mesh, title, edge_width=0.08):
    """The groups of a drawing, coloured by role, with the mesh and a legend per group."""
    from fem.plots import triangulation

    table = tagged_mesh.regions
    tags = sorted(table)
    fig, ax = subplots(figsize=(8, 7))
    tri = triangulation(tagged_mesh)
    colours = np.array([region_colour(table[t]) for t in tags])
    ax.tripcolor(tri, facecolors=np.searchsorted(tags, tagged_mesh.tags).astype(float),
                 cmap=_listed(colours), vmin=-0.5, vmax=len(tags) - 0.5)
    if edge_width:
        ax.triplot(tri, color="#333333", linewidth=edge_width)
    ax.legend(handles=[Patch(facecolor=region_colour(table[t]), edgecolor="#333333",
                             label=f"{table[t].name} ({_role(table[t])})") for t in tags],
              loc="center left", bbox_to_anchor=(1.01, 0.5), fontsize=7)
    frame(ax, tagged_mesh)
    ax.set_title(title, fontsize=9)
    return fig


def _role(region):
    if region.is_coil:
        return f"coil, {region.turns:g} turns, {'+' if region.current_sign > 0 else '-'}J"
    if region.is_film:
        return f"film {region.material}, n = ({region.film_normal[0]:g}, " \
               f"{region.film_normal[1]:g})"
    return region.material


def _listed(colours):
    from matplotlib.colors import ListedColormap
    return ListedColormap(list(colours))


def figure_drawing_field(result, current, title):
    """|B| and flux lines of a solved position (PositionResult) of a drawing at ``current``."""
    from fem.plots import plot_field
    from mrcal.report.calibration_figures import CLIP_FACTOR

    fig, ax = subplots(figsize=(8, 7))
    field = result.field(current)
    film_mean = max(b for b, _ in field.film_means().values())
    image = plot_field(ax, result.mesh, field, levels=24, b_max=CLIP_FACTOR * film_mean)
    fig.colorbar(image, ax=ax, label="|B| [T]", extend=image.extend)
    frame(ax, result.mesh)
    ax.set_title(title, fontsize=9)
    return fig


def drawing_calibration_figures(calibration):
    """``{file name: Figure}`` of a drawing's calibration: B(h), the fit, and the field of the
    concentric and the most eccentric position."""
    from mrcal.report.calibration_figures import (CONCENTRIC_CURRENT, ECCENTRIC_CURRENT,
                                                  figure_fit, figure_fit_both, figure_induction,
                                                  figure_induction_both, _swept)

    c = calibration
    first, last = c.positions[0], c.positions[-1]
    linear = c.is_linear
    return {
        "fig8_induction_vs_film.png": figure_induction(c.table) if linear else
        figure_induction_both(c.table, _swept(c)),
        "fig9_fit.png": figure_fit(c.table, c.fit) if linear else figure_fit_both(c),
        "flux_concentric_1A.png": figure_drawing_field(
            first, CONCENTRIC_CURRENT, f"{c.section.path.name}: concentric, "
            f"{CONCENTRIC_CURRENT:g} A"),
        "flux_eccentric_2A.png": figure_drawing_field(
            last, ECCENTRIC_CURRENT, f"{c.section.path.name}: e = "
            f"{_MM * last.eccentricity:.3g} mm, {ECCENTRIC_CURRENT:g} A"),
    }

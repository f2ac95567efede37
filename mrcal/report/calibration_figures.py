"""Calibration figures: the paper's figures 5-9 computed from a :class:`Calibration`, and |B|
along the films' mid-lines."""

import numpy as np

from mrcal.calibration.fit import PAPER_X1, PAPER_X2, fit_table
from mrcal.report.canvas import subplots

# The paper's field figures: concentric at 1 A (fig. 5), the extreme position at 2 A (figs. 6, 7).
CONCENTRIC_CURRENT = 1.0
ECCENTRIC_CURRENT = 2.0


def _mm(value):
    return value * 1e3


def calibration_figures(calibration):
    """``{file name: Figure}``: the paper's figures 5-9 of ``calibration`` and the film profile.

    Parameters
    ----------
    calibration : mrcal.stages.calibrate.Calibration
        A finished calibration (its table, fits, section and the solved positions).
    """
    c = calibration
    from geometry.drawing import Drawing
    if isinstance(c.section, Drawing):
        from mrcal.report.drawing_figures import drawing_calibration_figures
        return drawing_calibration_figures(c)
    first, last = c.positions[0], c.positions[-1]
    extreme = c.section.with_eccentricity(last.eccentricity)
    linear = c.is_linear
    figures = {
        "fig8_induction_vs_film.png": figure_induction(c.table) if linear else
        figure_induction_both(c.table, _swept(c)),
        "fig9_fit.png": figure_fit(c.table, c.fit) if linear else figure_fit_both(c),
        "flux_concentric_1A.png": figure_field(first, c.section, CONCENTRIC_CURRENT),
        "flux_eccentric_2A.png": figure_field(last, extreme, ECCENTRIC_CURRENT),
        "flux_film_zoom_2A.png": figure_film(last, extreme, ECCENTRIC_CURRENT),
        "film_midline_2A.png": figure_film_midline(last, extreme, ECCENTRIC_CURRENT),
    }
    if not linear:
        figures["saturation_map_2A.png"] = figure_saturation(last, extreme, ECCENTRIC_CURRENT,
                                                             c.materials)
        figures["induction_vs_current.png"] = figure_induction_current(c)
        figures["bh_curves.png"] = figure_bh_curves(c.materials)
    return figures


def _swept(calibration):
    """The swept currents of the study (without the low currents of the nonlinear model), A."""
    from mrcal.config.schema.magnetics import sweep_of
    return tuple(sweep_of(calibration.study).currents)


def _panel_induction(ax, table, column, currents, title):
    for current in currents:
        rows = np.isclose(table["current_A"], current)
        order = np.argsort(table["film_thickness_m"][rows])
        ax.plot(_mm(table["film_thickness_m"][rows][order]), table[column][rows][order],
                "o-", ms=3.5, label=f"{current:g} A")
    ax.set_xlabel("film thickness h [mm]")
    ax.set_title(title, fontsize=9)
    ax.grid(alpha=0.3)


def figure_induction_both(table, currents):
    """Paper fig. 8, both models side by side, each on its own y-axis (the linear one grows
    without bound): linear (initial mu_r) and saturating."""
    fig, axes = subplots(1, 2, figsize=(11, 4.4))
    _panel_induction(axes[0], table, "B_linear_reference_T", currents,
                     "linear: each material at its initial mu_r")
    _panel_induction(axes[1], table, "B_mean_abs_T", currents, "nonlinear: B-H curves")
    for ax in axes:
        ax.set_ylabel("mean induction in the film |B| [T]")
    axes[1].legend(title="coil current")
    fig.suptitle("FEM: mean film induction (top and bottom films)")
    return fig


def figure_fit_both(calibration):
    """Paper fig. 9, both models: the linear reference with its fit, and the saturating FEM
    with the tabulated law and the paper-form fit of the 2 % linear range."""
    c, table = calibration, calibration.table
    currents = _swept(c)
    fig, axes = subplots(1, 2, figsize=(11, 4.4), sharey=True)
    h = table["film_thickness_m"]
    h_line = np.linspace(h.min(), h.max(), 200)
    reference = dict(table, B_mean_abs_T=table["B_linear_reference_T"])
    linear_fit = fit_table(reference)["nonlinear"]
    for k, current in enumerate(currents):
        rows, color = np.isclose(table["current_A"], current), f"C{k}"
        axes[0].plot(_mm(h[rows]), table["B_linear_reference_T"][rows], "o", ms=3.5,
                     color=color, label=f"FEM {current:g} A")
        axes[0].plot(_mm(h_line), linear_fit.induction(h_line, current), "-", color=color, lw=1)
        axes[1].plot(_mm(h[rows]), table["B_mean_abs_T"][rows], "o", ms=3.5, color=color,
                     label=f"FEM {current:g} A")
        axes[1].plot(_mm(h_line), c.tabulated.B(h_line, current), "-", color=color, lw=1)
        axes[1].plot(_mm(h_line), c.fit.induction(h_line, current), ":", color=color, lw=1)
        for ax in axes:
            ax.plot(_mm(h_line), current / (PAPER_X1 + PAPER_X2 * h_line), "--", color=color,
                    lw=0.8)
    axes[0].plot([], [], "k-", lw=1, label=f"fit: X1 = {linear_fit.X1:.4f} A/T, X2 = "
                 f"{linear_fit.X2 * 1e-3:.4f} A/(T mm)")
    axes[1].plot([], [], "k-", lw=1, label="tabulated law (whole sweep)")
    axes[1].plot([], [], "k:", lw=1, label=f"paper form fitted within 2 % of linear: X1 = "
                 f"{c.fit.X1:.4f}, X2 = {c.fit.X2 * 1e-3:.4f}")
    for ax in axes:
        ax.plot([], [], "k--", lw=0.8, label="paper's law")
        ax.set_xlabel("film thickness h [mm]")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=6.5)
    axes[0].set_ylabel("mean induction in the film |B| [T]")
    axes[0].set_title("linear (initial mu_r): B = I / (X1 + X2 h) fitted", fontsize=9)
    axes[1].set_title("nonlinear: saturation; the paper's form holds only at low field",
                      fontsize=9)
    return fig


SATURATED = 0.9  # an element is marked saturated above 90 % of its material's knee


def knee_ratio(field, materials):
    """|B| per element over the knee of its material (fem.BHCurve.knee); NaN where linear."""
    from geometry.regions import MATERIAL
    b = field.element_mean_induction()
    ratio = np.full(b.shape, np.nan)
    for tag, name in MATERIAL.items():
        material = materials.material(name)
        if not material.is_linear:
            cells = field.tags == tag
            ratio[cells] = b[cells] / material.knee
    return ratio


def figure_saturation(result, section, current, materials):
    """|B| over the knee of each saturating material, saturated elements (> 90 %) outlined."""
    from fem.plots import outline, triangulation
    field = result.field(current)
    ratio = knee_ratio(field, materials)
    tri = triangulation(result.mesh)
    fig, ax = subplots(figsize=(7.5, 6.5))
    shown = np.where(np.isnan(ratio), 0.0, ratio)
    image = ax.tripcolor(tri, facecolors=shown, cmap="viridis", vmin=0.0,
                         vmax=max(1.5, float(np.nanmax(ratio))))
    saturated = np.nan_to_num(ratio) > SATURATED
    if saturated.any():
        from matplotlib.colors import ListedColormap
        ax.tripcolor(tri.x, tri.y, tri.triangles[saturated], facecolors=np.ones(saturated.sum()),
                     cmap=ListedColormap(["red"]), alpha=0.6, edgecolors="none")
    outline(ax, section.rectangles(), color="w", linewidth=0.3)
    bar = fig.colorbar(image, ax=ax, shrink=0.8)
    bar.set_label("|B| / knee of the material (steel, MR fluid), element mean", fontsize=8)
    half_x, top_y = section.inner_ring_length / 2, section.housing_radius
    ax.set_xlim(_mm(-half_x - 5e-3), _mm(half_x + 5e-3))
    ax.set_ylim(_mm(-top_y - 5e-3), _mm(top_y + 5e-3))
    ax.set_aspect("equal")
    ax.set_xlabel("axial position x [mm]")
    ax.set_ylabel("radial position y [mm]")
    share = float(np.mean(saturated[~np.isnan(ratio)]))
    ax.set_title(f"saturation at {current:g} A, extreme position: red = above "
                 f"{100 * SATURATED:.0f} % of the knee\n({100 * share:.0f} % of the steel and "
                 "fluid elements); air, aluminium, copper: linear, shown as 0", fontsize=8)
    return fig


def figure_induction_current(calibration):
    """B(I) at the nominal film: linear reference against the saturating FEM and its law."""
    c, table = calibration, calibration.table
    h = c.section.clearance
    rows = np.isclose(table["film_thickness_m"], h)
    currents = np.unique(table["current_A"][rows])
    b = [table["B_mean_abs_T"][rows & (table["current_A"] == i)].mean() for i in currents]
    i_line = np.linspace(0.0, currents.max(), 200)
    fluid_knee = c.materials.material("mr_fluid").knee
    fig, ax = subplots(figsize=(6.4, 4.4))
    slope = table["B_linear_reference_T"][rows][0] / table["current_A"][rows][0]
    ax.plot(i_line, slope * i_line, "-", color="C0", label="linear (initial mu_r)")
    ax.plot(i_line, i_line / (PAPER_X1 + PAPER_X2 * h), "--", color="C2", lw=0.8,
            label="paper's law")
    ax.plot(currents, b, "o", color="C3", ms=4, label="FEM, B-H curves")
    ax.plot(i_line, c.tabulated.B(h, i_line), "-", color="C3", lw=1, label="tabulated law")
    ax.axhline(fluid_knee, color="k", lw=0.8, ls=":",
               label=f"knee of the MR fluid {fluid_knee:.2f} T (mu_r halved)")
    steel_knee = c.materials.material("steel").knee
    peak = np.array([table["B_peak_steel_T"][rows & (table["current_A"] == i)].max()
                     for i in currents])
    if peak.max() > steel_knee:  # peaks rise with I: the current where the steel's knee is hit
        knee_current = float(np.interp(steel_knee, peak, currents))
        ax.axvline(knee_current, color="0.4", lw=0.8, ls="-.",
                   label=f"steel peak |B| reaches its knee {steel_knee:.2f} T at "
                         f"{knee_current:.2g} A")
    ax.set_ylim(0, 1.1 * max(max(b), min(slope * currents.max(), 3 * fluid_knee)))
    ax.set_xlabel("coil current I [A]")
    ax.set_ylabel("mean induction in the film |B| [T]")
    ax.set_title(f"B(I) at the nominal film h = {_mm(h):g} mm", fontsize=9)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    return fig


def figure_bh_curves(materials):
    """The B-H curves solved (steel, MR fluid), each with its initial permeability and its
    knee (fem.BHCurve.knee: the secant mu_r halved)."""
    from fem import MU0
    fig, axes = subplots(1, 2, figsize=(11, 4.2))
    for ax, name, label in ((axes[0], "steel", "steel"), (axes[1], "mr_fluid", "MR fluid")):
        curve = materials.material(name)
        if curve.is_linear:
            ax.set_title(f"{label}: linear, mu_r = {curve.mu_r_initial:g}", fontsize=9)
            continue
        knee = curve.knee
        h_knee = float(curve.h_of_b(knee))
        h = np.geomspace(h_knee * 1e-3, max(curve.h_max, 30 * h_knee), 300)
        ax.semilogx(h, curve.b_of_h(h), "-", color="C0",
                    label=f"{getattr(curve, 'name', label)}")
        initial = MU0 * curve.mu_r_initial * h
        shown = initial <= 1.3 * curve.b_max
        ax.semilogx(h[shown], initial[shown], "--", color="0.5", lw=0.8,
                    label=f"initial mu_r = {curve.mu_r_initial:.4g} (the linear model)")
        ax.plot([h_knee], [knee], "o", color="C3", label=f"knee {knee:.3g} T at "
                f"{h_knee:.3g} A/m (secant mu_r halved)")
        ax.axhline(knee, color="C3", lw=0.6, ls=":")
        ax.set_title(f"{label}: B-H curve solved", fontsize=9)
        ax.legend(fontsize=7)
    for ax in axes:
        ax.set_xlabel("field strength H [A/m]")
        ax.set_ylabel("flux density B [T]")
        ax.grid(alpha=0.3, which="both")
    fig.suptitle("B-H curves of the saturating materials, with their knees")
    return fig


def run_currents(scenario):
    """The coil currents the run-up holds, A: the low and the high current of the scenario
    (:meth:`mrcal.Scenario.summary`; both even when current.cases picks one: they bound the
    controlled table too)."""
    levels = scenario["current_levels"]
    return tuple(sorted({float(levels["low_A"]), float(levels["high_A"])}))


def figure_run_currents(table, law, currents, clearance):
    """The saturation story at the run-up's ``currents`` (A) and ``clearance`` (m): B(I) at
    that film on log axes (the linear model a line of slope 1, saturation bending below it),
    and B(h) at those currents for the linear model and for the saturating law, each on its
    own y-axis. ``table`` is the calibration's induction.csv, ``law`` its tabulated law."""
    lowest = np.isclose(table["current_A"], table["current_A"].min())
    order = np.argsort(table["film_thickness_m"][lowest])
    h = table["film_thickness_m"][lowest][order]
    per_ampere = (table["B_linear_reference_T"][lowest] / table["current_A"][lowest])[order]
    fig, axes = subplots(1, 3, figsize=(15, 4.4))
    i_line = np.geomspace(min(min(currents), table["current_A"].min()) / 2,
                          table["current_A"].max(), 200)
    axes[0].loglog(i_line, np.interp(clearance, h, per_ampere) * i_line, "-", color="C0",
                   label="linear (initial mu_r)")
    axes[0].loglog(i_line, law.B(clearance, i_line), "-", color="C3", label="saturating law")
    for k, current in enumerate(currents):
        b = float(law.B(clearance, current))
        axes[0].plot([current], [b], "o", color=f"C{k + 1}", label=f"{current:g} A: {b:.3g} T")
        axes[1].plot(_mm(h), per_ampere * current, "o-", ms=3, color=f"C{k + 1}",
                     label=f"{current:g} A")
        h_line = np.linspace(h.min(), h.max(), 200)
        axes[2].plot(_mm(h_line), law.B(h_line, current), "-", color=f"C{k + 1}",
                     label=f"{current:g} A")
    axes[0].set_xlabel("coil current I [A]")
    axes[0].set_title(f"B(I) at the run-up clearance h = {_mm(clearance):g} mm", fontsize=9)
    for ax, title in ((axes[1], "B(h), linear: each material at its initial mu_r"),
                      (axes[2], "B(h), nonlinear: the tabulated law of the run-up")):
        ax.axvline(_mm(clearance), color="k", lw=0.7, ls="--",
                   label=f"run-up clearance {_mm(clearance):g} mm")
        ax.set_xlabel("film thickness h [mm]")
        ax.set_title(title, fontsize=9)
    for ax in axes:
        ax.set_ylabel("mean induction in the film |B| [T]")
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=7)
    fig.suptitle("The run-up's currents on the calibration")
    return fig


def figure_induction(table):
    """Paper fig. 8: mean film induction against film thickness, one line per current."""
    fig, ax = subplots(figsize=(6.4, 4.4))
    for current in np.unique(table["current_A"]):
        rows = table["current_A"] == current
        order = np.argsort(table["film_thickness_m"][rows])
        ax.plot(_mm(table["film_thickness_m"][rows][order]), table["B_mean_abs_T"][rows][order],
                "o-", ms=3.5, label=f"{current:g} A")
    ax.set_xlabel("film thickness h [mm]")
    ax.set_ylabel("mean induction in the film |B| [T]")
    ax.set_title("FEM: mean film induction (top and bottom films)")
    ax.grid(alpha=0.3)
    ax.legend(title="coil current")
    return fig


def figure_fit(table, fit):
    """Paper fig. 9: FEM points, the fitted law and the paper's law (X2 read per mm)."""
    fig, ax = subplots(figsize=(6.4, 4.4))
    h_line = np.linspace(table["film_thickness_m"].min(), table["film_thickness_m"].max(), 200)
    for k, current in enumerate(np.unique(table["current_A"])):
        rows = table["current_A"] == current
        color = f"C{k}"
        ax.plot(_mm(table["film_thickness_m"][rows]), table["B_mean_abs_T"][rows], "o", ms=3.5,
                color=color, label=f"FEM {current:g} A")
        ax.plot(_mm(h_line), fit.induction(h_line, current), "-", color=color, lw=1)
        ax.plot(_mm(h_line), current / (PAPER_X1 + PAPER_X2 * h_line), "--", color=color, lw=1)
    ax.plot([], [], "k-", lw=1, label=f"fit: X1 = {fit.X1:.4f} A/T, X2 = {fit.X2 * 1e-3:.4f} "
            "A/(T mm)")
    ax.plot([], [], "k--", lw=1, label=f"paper: X1 = {PAPER_X1:.4f} A/T, X2 = "
            f"{PAPER_X2 * 1e-3:.4f} A/(T mm)")
    ax.set_xlabel("film thickness h [mm]")
    ax.set_ylabel("mean induction in the film |B| [T]")
    ax.set_title("B = I / (X1 + X2 h): FEM, fitted law, paper's law")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    return fig


FLUX_LINES = 16  # A_z contours of figs. 5-6: enough to follow the paths, few enough to see steel
CLIP_FACTOR = 2.5  # colour scale of figs. 5-6 up to 2.5 x the film mean: the steel corners
# reach several times the film's induction and would otherwise leave the films black


def _colorbar(fig, ax, image, b_max, peak):
    """A colour bar that says whether, and where, the colour scale is clipped."""
    label = "|B| [T], element mean"
    if image.extend in ("max", "both"):
        label += f"\nclipped above {b_max:.2f} T (peak {peak:.1f} T)"
    bar = fig.colorbar(image, ax=ax, shrink=0.8, extend=image.extend)
    bar.set_label(label, fontsize=8)


def figure_field(result, section, current):
    """Paper figs. 5-6: flux lines and |B| over the damper section."""
    from fem.plots import plot_field
    top, bottom = section.clearance - section.eccentricity, section.clearance + section.eccentricity
    fig, ax = subplots(figsize=(7.5, 6.5))
    field = result.field(current)
    b_film = max(m[0] for m in result.means(current).values())
    b_max = CLIP_FACTOR * b_film
    image = plot_field(ax, result.mesh, field, section.rectangles(), levels=FLUX_LINES,
                       b_max=b_max)
    _colorbar(fig, ax, image, b_max, float(field.element_mean_induction().max()))
    half_x, top_y = section.inner_ring_length / 2, section.housing_radius
    ax.set_xlim(_mm(-half_x - 5e-3), _mm(half_x + 5e-3))
    ax.set_ylim(_mm(-top_y - 5e-3), _mm(top_y + 5e-3))
    ax.set_title(f"films {_mm(top):.2f} mm (top) and {_mm(bottom):.2f} mm (bottom), "
                 f"{current:g} A; {FLUX_LINES} flux lines (equal flux between them)", fontsize=9)
    return fig


def _film(section, tag):
    from geometry.regions import FILM_TOP
    return next(r for r in section.rectangles() if r.tag == (FILM_TOP if tag is None else tag))


def figure_film(result, section, current):
    """Paper fig. 7: the thinnest (top) film over its whole length, on the film's colour scale.

    The film is 30 mm long and a fraction of a millimetre thick, so the radial axis is stretched;
    the colour scale spans 0 to twice the film mean, so a uniform colour means a homogeneous field.
    """
    from fem.plots import outline, plot_field
    film = _film(section, None)
    field = result.field(current)
    b = field.element_mean_induction()
    in_film = field.tags == film.tag
    b_mean = float(np.mean(b[in_film]))
    fig, ax = subplots(figsize=(8, 3.8))
    image = plot_field(ax, result.mesh, field, levels=0, b_max=2 * b_mean)
    _colorbar(fig, ax, image, 2 * b_mean, float(b.max()))
    outline(ax, [film], color="#00e5ff", linewidth=1.2)
    margin_y = max(film.y1 - film.y0, 0.5e-3)
    ax.set_xlim(_mm(film.x0 - 3e-3), _mm(film.x1 + 3e-3))
    ax.set_ylim(_mm(film.y0 - margin_y), _mm(film.y1 + margin_y))
    ax.set_aspect("auto")
    ax.set_ylabel("radial position y [mm] (stretched)")
    spread = np.ptp(b[in_film]) / b_mean
    ax.set_title(f"top film, {_mm(film.y1 - film.y0):.2f} mm thick (cyan outline), {current:g} A: "
                 f"mean |B| {b_mean:.3f} T, element values within ±{50 * spread:.0f} %",
                 fontsize=9)
    return fig


def midline_profile(tagged_mesh, b, film):
    """|B| along the mid-line of ``film``: (x in m, element-mean |B| in T), sorted by x.

    Takes the film elements the mid-line crosses (or touches, when it runs along element edges)
    and averages those sharing a centroid abscissa.
    """
    y = tagged_mesh.points[1, tagged_mesh.triangles]
    x = tagged_mesh.points[0, tagged_mesh.triangles].mean(axis=0)
    mid = 0.5 * (film.y0 + film.y1)
    tol = 1e-9 * max(abs(mid), 1.0)
    on = (tagged_mesh.tags == film.tag) & (y.min(axis=0) <= mid + tol) & (y.max(axis=0) >= mid - tol)
    keys = np.round(x[on], 9)
    xs = np.unique(keys)
    return xs, np.array([b[on][keys == k].mean() for k in xs])


def figure_film_midline(result, section, current):
    """|B| along the mid-line of both films (element means), against axial position."""
    from geometry.regions import FILM_BOTTOM, FILM_NAME, FILM_TOP
    field = result.field(current)
    b = field.element_mean_induction()
    fig, ax = subplots(figsize=(7, 3.8))
    for tag, style in ((FILM_TOP, "o-"), (FILM_BOTTOM, "s--")):
        film = _film(section, tag)
        x, values = midline_profile(result.mesh, b, film)
        ax.plot(_mm(x), values, style, ms=2.5, lw=0.9,
                label=f"{FILM_NAME[tag]} film, h = {_mm(film.y1 - film.y0):.2f} mm")
    ax.set_ylim(bottom=0)
    ax.set_xlabel("axial position x [mm]")
    ax.set_ylabel("|B| on the film mid-line [T]")
    ax.set_title(f"|B| along the films' mid-lines, extreme position, {current:g} A "
                 "(element means)", fontsize=9)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    return fig

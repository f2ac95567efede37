"""Figures of ``mrcal simulate`` and of the rotor: the paper's figures 10, 11, 13-18, an overlay
of the cases and the journal orbits.

Each figure is built from the output columns of the cases (SI units; the axes show displacements
in µm) as a :class:`matplotlib.figure.Figure` of its own. Per-case plots of one quantity share
their y-scale, so the cases compare by eye.
"""

import numpy as np
from matplotlib.patches import Circle, Rectangle

from dynamics.rotor import response
from mrcal.report.canvas import subplots

UM = 1e6  # m -> µm on the axes

# Paper figure of each per-case plot, by the case's role.
PAPER_NUMBER = {"displacement": {"low": 13, "high": 14, "controlled": 18},
                "transmitted_force_B2": {"low": 15, "high": 16}}
# (file stem, column, scale, y label, title, second line (column, scale, legend) or None). Figs.
# 15-16 plot what the paper plots, the damping force through damper B2 (on the foundation: minus
# the film force on the journal), with the total force into the foundation there (cage spring
# plus damper) as a second line.
QUANTITIES = (
    ("displacement", "y_m", UM, "horizontal displacement y [µm]",
     "Rotor centre, horizontal displacement", None),
    ("transmitted_force_B2", "damper_force_y_B2_N", -1.0,
     "force into the foundation at B2, y [N]", "Damping force through damper B2",
     ("transmitted_force_y_B2_N", 1.0, "total: cage spring plus damper")),
)
# Speeds of the orbit figure, as fractions of the first forward critical speed in the run-up.
ORBIT_SPEED_FRACTIONS = (0.6, 1.0, 1.5)
ORBIT_COLUMNS = ("journal_y_B2_m", "journal_z_B2_m")  # the journal in the damper at B2


def by_label(columns, labels):
    """``columns`` keyed by the cases' display labels (``{role: label}``; a role without one
    keeps its name), for legends."""
    return {(labels or {}).get(name, name): col for name, col in columns.items()}


def runup_figures(columns, critical_speeds, labels=None):
    """``{file name: Figure}``: the paper's figures 11, 13-18 for the cases, the overlay, orbits.

    Parameters
    ----------
    columns : dict
        ``{case role: output columns}`` (SI, as :func:`dynamics.rotor.integrate.outputs`);
        the roles ``low``, ``high``, ``controlled`` are the paper's figures 13-16 and 18.
    critical_speeds : dict
        ``forward_rad_per_s`` and ``backward_rad_per_s`` lists (rad/s) marked on the overlay.
    labels : dict, optional
        ``{case role: display label}`` (``"1 A"``) for titles and legends; default the roles.
    """
    shown = by_label(columns, labels)
    labels = {name: (labels or {}).get(name, name) for name in columns}
    figures = {"speed.png": figure_speed(next(iter(columns.values())))}
    for stem, key, scale, ylabel, title, second in QUANTITIES:
        lines = [(key, scale)] + ([second[:2]] if second else [])
        limit = 1.05 * max(np.abs(col[k] * f).max() for col in columns.values()
                           for k, f in lines if k in col)
        for name, col in columns.items():
            number = PAPER_NUMBER[stem].get(name)
            paper = f" (paper fig. {number})" if number else ""
            figures[f"{stem}_{name}.png"] = figure_case(col, key, scale, limit, ylabel,
                                                        f"{title}: {labels[name]}{paper}", second)
    figures["current_vs_speed.png"] = figure_current(shown)
    figures["overlay.png"] = figure_overlay(shown, critical_speeds)
    orbits = figure_orbits(shown, critical_speeds)
    if orbits is not None:
        figures["orbits.png"] = orbits
    return figures


def figure_case(col, key, scale, limit, ylabel, title, second=None):
    """One quantity of one case against time, on the y-range ``[-limit, limit]`` shared by all;
    ``second`` = (column, scale, legend) draws a second quantity behind it."""
    fig, ax = subplots(figsize=(7, 3.5))
    if second and second[0] in col:
        ax.plot(col["time_s"], col[second[0]] * second[1], lw=0.5, color="0.7",
                label=second[2])
        ax.plot(col["time_s"], col[key] * scale, lw=0.5, color="C0", label="damper")
        ax.legend(loc="upper left", fontsize="small")
    else:
        ax.plot(col["time_s"], col[key] * scale, lw=0.5)
    ax.set_ylim(-limit, limit)
    _label(ax, "time [s]", ylabel, title)
    _speed_axis(ax, col)
    return fig


def _speed_axis(ax, col):
    """A top axis with the rotor speed at a few times (the speed rises monotonically)."""
    t, omega = col["time_s"], col["omega_rad_per_s"]
    if not np.all(np.diff(omega) >= 0) or omega[-1] <= omega[0]:
        return
    top = ax.twiny()
    top.set_xlim(ax.get_xlim())
    ticks = np.linspace(t[0], t[-1], 6)
    top.set_xticks(ticks)
    top.set_xticklabels([f"{w:.0f}" for w in np.interp(ticks, t, omega)], fontsize=7)
    top.set_xlabel("speed [rad/s]", fontsize=8)


def figure_speed(col):
    """Paper fig. 11: the rotor speed against time."""
    fig, ax = subplots(figsize=(6, 3.5))
    ax.plot(col["time_s"], col["omega_rad_per_s"])
    _label(ax, "time [s]", "speed ω [rad/s]", "Rotor speed (paper fig. 11)")
    right = ax.secondary_yaxis("right", functions=(_rpm, _from_rpm))
    right.set_ylabel("speed [rpm]")
    return fig


def _rpm(omega):
    return np.asarray(omega) * 30.0 / np.pi


def _from_rpm(rpm):
    return np.asarray(rpm) * np.pi / 30.0


def figure_current(columns):
    """Paper fig. 17: the coil current of each case against speed."""
    fig, ax = subplots(figsize=(6, 3.5))
    for name, col in columns.items():
        ax.plot(col["omega_rad_per_s"], col["current_A"], label=name)
    ax.legend()
    _label(ax, "speed ω [rad/s]", "coil current [A]", "Current against speed (paper fig. 17)")
    return fig


def figure_overlay(columns, critical):
    """Orbit radius and largest transmitted force of every case against speed."""
    fig, (top, bottom) = subplots(2, 1, figsize=(7, 6), sharex=True)
    for name, col in columns.items():
        top.plot(col["omega_rad_per_s"], response.orbit_radius(col) * UM, lw=0.8, label=name)
        bottom.plot(col["omega_rad_per_s"], response.transmitted_force(col), lw=0.8, label=name)
    top_speed = max(col["omega_rad_per_s"].max() for col in columns.values())
    for axis in (top, bottom):
        for key, style in (("forward_rad_per_s", "k--"), ("backward_rad_per_s", "k:")):
            for w in (w for w in critical[key] if w <= top_speed):
                axis.axvline(w, color=style[0], ls=style[1:], lw=0.6)
    top.legend()
    _label(top, "", "orbit radius, rotor centre [µm]",
           "All cases (dashed: forward, dotted: backward critical speeds)")
    _label(bottom, "speed ω [rad/s]", "transmitted force [N]\n(larger of B1, B2)", "")
    fig.align_ylabels((top, bottom))
    return fig


def orbit_speeds(columns, critical):
    """Speeds (rad/s) of the orbit figure: before, at and after the first forward critical speed
    inside every case's speed range; empty when the run-ups do not reach it."""
    low = max(col["omega_rad_per_s"].min() for col in columns.values())
    high = min(col["omega_rad_per_s"].max() for col in columns.values())
    inside = [w for w in critical.get("forward_rad_per_s", []) if low < w < high]
    if not inside:
        return ()
    return tuple(float(np.clip(f * inside[0], low, high)) for f in ORBIT_SPEED_FRACTIONS)


def one_revolution(col, speed):
    """Sample indices of the revolution that starts where the rotor first reaches ``speed``."""
    t, omega = col["time_s"], col["omega_rad_per_s"]
    start = int(np.argmax(omega >= speed))
    end = np.searchsorted(t, t[start] + 2 * np.pi / max(speed, 1e-9))
    return slice(start, max(int(end), start + 2))


def figure_orbits(columns, critical):
    """Orbits y–z of the rotor centre over one revolution at three speeds, every case (µm)."""
    speeds = orbit_speeds(columns, critical)
    if not speeds:
        return None
    fig, axes = subplots(1, len(speeds), figsize=(3.3 * len(speeds), 3.8))
    labels = ("before", "at", "after")
    y, z = ORBIT_COLUMNS if ORBIT_COLUMNS[0] in next(iter(columns.values())) else ("y_m", "z_m")
    limit = 1.1 * max(np.abs(np.concatenate([col[k][one_revolution(col, s)] for col in
                                             columns.values() for s in speeds
                                             for k in (y, z)])).max() * UM, 1e-3)
    for ax, speed, label in zip(axes, speeds, labels):
        for (name, col), style in zip(columns.items(), ("-", "--", ":", "-.") * 4):
            rev = one_revolution(col, speed)
            ax.plot(col[y][rev] * UM, col[z][rev] * UM, ls=style, lw=1.0, label=name)
        ax.set_xlim(-limit, limit)
        ax.set_ylim(-limit, limit)
        ax.set_aspect("equal", adjustable="box")
        ax.set_title(f"{label} the critical speed: {speed:.0f} rad/s", fontsize=9)
        ax.set_xlabel("y [µm]")
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("z [µm]")
    axes[-1].legend(fontsize=7, loc="upper right")
    where = "the journal at B2" if y == ORBIT_COLUMNS[0] else "the rotor centre"
    fig.suptitle(f"Orbits of {where}, one revolution each, one scale", fontsize=10)
    return fig


def figure_rotor(rotor, damper):
    """Paper fig. 10: the rotor on its supports, drawn to scale along the axis.

    Parameters
    ----------
    rotor : dict
        The rotor's summary (:meth:`dynamics.RigidRotor.summary`, as the scenario in
        summary.json has it): ``mass_kg``, ``support_positions_m`` (from the centre of
        gravity), ``cage_stiffness_N_per_m``, ``eccentricity_m``.
    damper : dict
        The damper's summary (:meth:`dynamics.ShortMRDamper.summary`): ``radius_m``,
        ``length_m``, ``clearance_m``.
    """
    fig, ax = subplots(figsize=(8.5, 4.8))
    supports = np.asarray(rotor["support_positions_m"], dtype=float) * 1e3
    stiffness = np.broadcast_to(np.asarray(rotor["cage_stiffness_N_per_m"], dtype=float),
                                supports.shape)
    span = supports.max() - supports.min()
    ends = (supports.min() - 0.15 * span, supports.max() + 0.15 * span)
    shaft = 0.04 * span
    ax.add_patch(Rectangle((ends[0], -shaft / 2), ends[1] - ends[0], shaft, color="0.55",
                           label="shaft"))
    disc = 0.35 * span
    for x in (supports.min() + 0.3 * span, supports.max() - 0.3 * span):
        ax.add_patch(Rectangle((x - 0.02 * span, -disc / 2), 0.04 * span, disc, color="0.3"))
    ax.add_patch(Rectangle((0, 0), 0, 0, color="0.3", label="discs (schematic)"))
    ax.add_patch(Circle((0, 0), 0.03 * span, facecolor="w", edgecolor="k", zorder=5))
    ax.plot([0], [0], "k+", ms=9, zorder=6, label=f"centre of gravity, m = {rotor['mass_kg']:g} kg")
    for k, (x, k_cage) in enumerate(zip(supports, stiffness)):
        _draw_support(ax, x, shaft, span, f"B{k + 1}", k_cage, damper, first=(k == 0))
        ax.annotate("", (x, 0.32 * span), (0, 0.32 * span),
                    arrowprops={"arrowstyle": "<->", "lw": 0.7})
        ax.text(x / 2, 0.34 * span, f"{abs(x):.0f} mm", ha="center", fontsize=8)
    ax.axvline(0, color="k", lw=0.4, ls=":")
    ax.set_xlim(ends[0] - 0.05 * span, ends[1] + 0.05 * span)
    ax.set_ylim(-0.72 * span, 0.42 * span)
    ax.set_aspect("equal")
    ax.set_yticks([])
    ax.set_xlabel("axial position from the centre of gravity [mm]")
    ax.set_title(f"Rotor on two MR squeeze-film dampers (paper fig. 10); imbalance "
                 f"eccentricity {rotor['eccentricity_m'] * 1e3:g} mm", fontsize=9)
    ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.2), ncol=3)
    return fig


def _draw_support(ax, x, shaft, span, name, k_cage, damper, first):
    """Bearing housing, cage spring (zigzag) and damper (dashpot) under the shaft at ``x``."""
    w = 0.06 * span
    top, ground = -shaft / 2, -0.55 * span
    ax.add_patch(Rectangle((x - w / 2, top - 0.05 * span), w, 0.05 * span, color="#4f6d8f",
                           label="bearing and MR damper ring" if first else None))
    spring_x, damper_x = x - 0.04 * span, x + 0.04 * span
    y0, y1 = top - 0.05 * span, ground
    zig = np.linspace(y0, y1, 13)
    xs = spring_x + 0.018 * span * np.array([0, *np.tile([1, -1], 5), 0, 0][:13])
    ax.plot(xs, zig, color="#c0504d", lw=1.2,
            label="cage spring" if first else None)
    mid = 0.5 * (y0 + y1)
    ax.plot([damper_x, damper_x], [y0, mid + 0.03 * span], color="#2f6f3f", lw=1.2,
            label=(f"MR squeeze-film damper: R = {damper['radius_m'] * 1e3:g} mm, "
                   f"L = {damper['length_m'] * 1e3:g} mm, c = {damper['clearance_m'] * 1e3:g} mm")
            if first else None)
    ax.plot([damper_x - 0.02 * span, damper_x + 0.02 * span], [mid + 0.03 * span] * 2,
            color="#2f6f3f", lw=1.2)
    ax.plot([damper_x - 0.025 * span] * 2 + [damper_x + 0.025 * span] * 2,
            [mid + 0.06 * span, mid - 0.04 * span, mid - 0.04 * span, mid + 0.06 * span],
            color="#2f6f3f", lw=1.2)
    ax.plot([damper_x, damper_x], [mid - 0.04 * span, y1], color="#2f6f3f", lw=1.2)
    ax.plot([x - 0.08 * span, x + 0.08 * span], [ground, ground], color="k", lw=1.5)
    for h in np.linspace(x - 0.07 * span, x + 0.07 * span, 6):
        ax.plot([h, h - 0.02 * span], [ground, ground - 0.025 * span], color="k", lw=0.6)
    ax.text(x, ground - 0.05 * span, f"{name}\ncage k = {k_cage:.3g} N/m", ha="center",
            va="top", fontsize=8)


def _label(ax, xlabel, ylabel, title):
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    if title:
        ax.set_title(title, fontsize=10)
    ax.grid(alpha=0.3)

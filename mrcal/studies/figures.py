"""Figures of a study: peak amplitude and peak force over two varied keys, and the Pareto plot
of peak amplitude against peak transmitted force. Figures are built with the object API
(matplotlib.figure.Figure); pyplot is never touched."""

import numpy as np
from matplotlib.figure import Figure

from mrcal.studies.table import peak_force


def _numeric(rows, key):
    try:
        return np.array([float(r[key]) for r in rows])
    except (TypeError, ValueError, KeyError):
        return None


def _done(rows, role):
    return [r for r in rows if r.get("status") == "done"
            and r.get(f"{role}.peak_amplitude_m") is not None and peak_force(r, role) is not None]


def figure_map(rows, keys, role):
    """Peak orbit radius and peak transmitted force of case ``role`` over ``keys`` (one or
    two numeric varied keys): colour maps of the points, or curves over one key."""
    rows = _done(rows, role)
    amplitude = np.array([r[f"{role}.peak_amplitude_m"] for r in rows]) * 1e6
    force = np.array([peak_force(r, role) for r in rows])
    fig = Figure(figsize=(10.0, 4.2), layout="constrained")  # colour bars clear the labels
    axes = fig.subplots(1, 2)
    x = _numeric(rows, keys[0])
    y = _numeric(rows, keys[1]) if len(keys) > 1 else None
    for ax, values, label in ((axes[0], amplitude, "peak orbit radius [µm]"),
                              (axes[1], force, "peak transmitted force [N]")):
        if y is None:
            order = np.argsort(x)
            ax.plot(x[order], values[order], "o-")
            ax.set_ylabel(label)
        else:
            dots = ax.scatter(x, y, c=values, s=160, marker="s", cmap="viridis")
            fig.colorbar(dots, ax=ax, label=label)
            for xi, yi, v in zip(x, y, values):
                ax.annotate(f"{v:.3g}", (xi, yi), fontsize=7, ha="center", va="bottom",
                            xytext=(0, 7), textcoords="offset points")
            ax.set_ylabel(keys[1])
        ax.set_xlabel(keys[0])
        ax.grid(alpha=0.3)
    fig.suptitle(f"case {role}: peak orbit and peak transmitted force (max of B1, B2)")
    return fig


MAP_QUANTITIES = {"peak orbit radius": lambda row, role: row[f"{role}.peak_amplitude_m"],
                  "peak transmitted force": peak_force}
FLAT = 1e-3  # relative spread below which a map shows one colour: the keys do not act on it


def flat_maps(rows, role):
    """The quantities of the map of case ``role`` that do not vary over the finished points
    (relative spread (max - min) / max below :data:`FLAT`): a study whose varied keys do not
    act on the case shown. Empty when every map varies."""
    rows = _done(rows, role)
    flat = []
    for name, of in MAP_QUANTITIES.items():
        values = np.array([of(r, role) for r in rows], dtype=float)
        if values.size > 1 and np.ptp(values) <= FLAT * np.abs(values).max():
            flat.append(name)
    return flat


def pareto_front(amplitude, force):
    """Indices of the points no other point beats in both amplitude and force, by amplitude."""
    order = np.lexsort((force, amplitude))
    front, best_force = [], np.inf
    for i in order:
        if force[i] < best_force:
            front.append(int(i))
            best_force = force[i]
    return front


def figure_pareto(rows, role):
    """Peak orbit radius against peak transmitted force of case ``role``, the front marked."""
    rows = _done(rows, role)
    amplitude = np.array([r[f"{role}.peak_amplitude_m"] for r in rows]) * 1e6
    force = np.array([peak_force(r, role) for r in rows])
    fig = Figure(figsize=(6.4, 4.8))
    ax = fig.subplots()
    ax.scatter(force, amplitude, color="0.6", label="points")
    front = pareto_front(amplitude, force)
    ax.plot(force[front], amplitude[front], "o-", color="C3", label="Pareto front")
    for i in front:
        ax.annotate(rows[i]["point"], (force[i], amplitude[i]), fontsize=7,
                    xytext=(4, 4), textcoords="offset points")
    ax.set_xlabel("peak transmitted force, max of B1 and B2 [N]")
    ax.set_ylabel("peak orbit radius [µm]")
    ax.set_title(f"case {role}: amplitude against force")
    ax.grid(alpha=0.3)
    ax.legend()
    return fig


def study_figures(rows, keys, role):
    """``{file name: Figure}`` of a study (empty when no point finished or no key is numeric)."""
    if role is None or not _done(rows, role):
        return {}
    numeric = [k for k in keys if _numeric(_done(rows, role), k) is not None]
    figures = {}
    if numeric:
        figures["study_map.png"] = figure_map(rows, numeric[:2], role)
    figures["study_pareto.png"] = figure_pareto(rows, role)
    return figures

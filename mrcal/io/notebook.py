"""How results show themselves in a notebook: a one-line ``repr``, a summary table and the
figure of ``.plot()`` inline, with no ``%matplotlib`` magic and without pyplot.

A result class mixes in :class:`Displayed` and gives ``plot()`` (a matplotlib ``Figure``),
``_headline()`` (a short text) and ``_summary_rows()`` (``(quantity, value, unit)``); the
notebook receives one bundle (text, HTML table with the figure, PNG), so the figure is drawn
once. Figures returned by ``plot()`` pass through :func:`inline`, so a bare Figure displays
itself too, whether or not the kernel set up matplotlib's inline backend.
"""

import base64
import html
import io

NOTEBOOK_DPI = 80  # inline figures: readable on a screen, a few tens of kB each


def figure_png(fig, dpi=NOTEBOOK_DPI):
    """The PNG bytes of ``fig``."""
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=dpi, bbox_inches="tight")
    return buffer.getvalue()


class _InlinePNG:
    """The ``_repr_png_`` of one figure (a picklable callable, not a lambda)."""

    def __init__(self, fig):
        self.fig = fig

    def __call__(self):
        return figure_png(self.fig)


def inline(fig):
    """``fig``, made to display itself inline in a notebook: IPython calls an object's
    ``_repr_png_``, given here to the instance, so the figure stays exactly a matplotlib
    ``Figure``. (matplotlib is imported here, not with the module: the command line's start
    stays free of it.)"""
    from matplotlib.figure import Figure
    if isinstance(fig, Figure) and not isinstance(getattr(fig, "_repr_png_", None), _InlinePNG):
        fig._repr_png_ = _InlinePNG(fig)
    return fig


def _value(value):
    if isinstance(value, float):
        return f"{value:.4g}"
    return str(value)


def summary_html(title, rows):
    """An HTML table of ``(quantity, value, unit)`` rows under ``title``."""
    body = "".join(f"<tr><td style='text-align:left'>{html.escape(q)}</td>"
                   f"<td>{html.escape(_value(v))}</td><td style='text-align:left'>"
                   f"{html.escape(u)}</td></tr>" for q, v, u in rows)
    return (f"<p><strong>{html.escape(title)}</strong></p>"
            f"<table><thead><tr><th>quantity</th><th>value</th><th>unit</th></tr></thead>"
            f"<tbody>{body}</tbody></table>")


class Displayed:
    """Mixin: ``repr`` from ``_headline()``, the notebook bundle from ``_summary_rows()`` and
    ``plot()``."""

    def plot(self):  # pragma: no cover - every result overrides it
        """The result's main figure, a matplotlib ``Figure``."""
        raise NotImplementedError

    def _headline(self):
        return ""

    def _summary_rows(self):
        return []

    def __repr__(self):
        return f"{type(self).__name__}({self._headline()})"

    def _repr_mimebundle_(self, include=None, exclude=None):
        png = figure_png(self.plot())
        encoded = base64.b64encode(png).decode("ascii")
        table = summary_html(repr(self), self._summary_rows())
        return {"text/plain": repr(self), "image/png": encoded,
                "text/html": f"{table}<img alt='{html.escape(type(self).__name__)}' "
                             f"src='data:image/png;base64,{encoded}'>"}

"""Progress bars: on a terminal (never under ``--quiet``), and in a notebook as tqdm's widget.

The command line decides with :func:`set_enabled`. A library caller that never decides gets
the notebook form of tqdm when it runs inside a Jupyter kernel with ipywidgets (the widget needs
them), and no bar anywhere else: a bar printed to a notebook's stderr is noise.
"""

import sys

_enabled = None  # None: not decided by the command line, the notebook rule applies


def set_enabled(flag):
    """Switch progress bars on or off (the command line decides: terminal and not quiet)."""
    global _enabled
    _enabled = bool(flag)


def in_notebook():
    """True inside a Jupyter kernel that can show tqdm's widget (ipywidgets installed)."""
    shell = sys.modules.get("IPython")
    shell = shell.get_ipython() if shell is not None else None
    if shell is None or "IPKernelApp" not in shell.config:
        return False
    try:
        import ipywidgets  # noqa: F401
    except ImportError:
        return False
    return True


def enabled():
    """True when progress bars are shown."""
    return _enabled if _enabled is not None else in_notebook()


def tqdm_class():
    """tqdm's class for where we run: the widget in a notebook, the text bar elsewhere."""
    if _enabled is None:
        from tqdm.notebook import tqdm
    else:
        from tqdm import tqdm
    return tqdm


def progress(iterable, total=None, desc=""):
    """Wrap ``iterable`` in a tqdm bar when progress is enabled, else return it unchanged."""
    if not enabled():
        return iterable
    return tqdm_class()(iterable, total=total, desc=desc, leave=False, dynamic_ncols=True)


class _Silent:
    """The bar when progress is off: every call does nothing."""

    def update(self, n=1):
        pass

    def set_postfix_str(self, text):
        pass

    def close(self):
        pass


def bar(total, desc="", unit="it", unit_scale=False, number_format=".3g"):
    """A manual bar of ``total`` ``unit`` (e.g. simulated seconds, shown as ``number_format``),
    or a silent one."""
    if not enabled():
        return _Silent()
    count = f"{{n:{number_format}}}/{{total:{number_format}}}"
    return tqdm_class()(total=total, desc=desc, unit=unit, leave=False, dynamic_ncols=True,
                        bar_format=f"{{l_bar}}{{bar}}| {count} {{unit}} [{{elapsed}}<"
                                   "{remaining}{postfix}]")

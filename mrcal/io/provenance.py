"""What every run writes beside its outputs: the resolved configuration and the versions."""

import datetime
import platform
import sys
from importlib import metadata

from mrcal import DISTRIBUTION, __version__
from mrcal.io.output import write_json, write_text

_LIBRARIES = ("numpy", "scipy", "scikit-fem", "matplotlib", "meshio")


def versions():
    """Version of mrcal, Python and the numerical libraries, as a dict."""
    found = {"mrcal": __version__, "distribution": DISTRIBUTION,
             "python": platform.python_version()}
    for name in _LIBRARIES:
        try:
            found[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            found[name] = None
    return found


def write_run_info(out, study, argv=()):
    """Write ``config.toml`` (resolved, annotated, with the values the run used: see
    :meth:`~mrcal.config.study.Study.effective`) and ``version.json`` into ``out``."""
    study = study.effective()
    write_text(out / "config.toml", study.to_toml())
    write_json(out / "version.json", {
        **versions(),
        "command": ["mrcal", *argv],
        "config_hash": study.hash(),
        "written": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"),
        "argv0": sys.argv[0],
    })

"""The dependency direction geometry -> fem -> mrcal -> dynamics, checked in fresh interpreters."""

import subprocess
import sys

import pytest

FORBIDDEN = {
    "geometry": ("fem", "skfem", "mrcal", "dynamics"),
    "fem": ("mrcal", "dynamics"),
    "dynamics": ("fem", "geometry", "skfem", "mrcal"),
}


@pytest.mark.parametrize("package", sorted(FORBIDDEN))
def test_package_imports_nothing_downstream(package):
    code = (f"import sys, pkgutil, importlib, {package}\n"
            f"for m in pkgutil.walk_packages({package}.__path__, '{package}.'):\n"
            "    importlib.import_module(m.name)\n"
            "print(' '.join(sorted({m.split('.')[0] for m in sys.modules})))")
    loaded = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                            check=True).stdout.split()
    assert not set(loaded) & set(FORBIDDEN[package])

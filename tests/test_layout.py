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


def test_physics_keys_are_read_only_by_the_configuration():
    """Downstream code takes the resolved Scenario (or a builder's object), never a physics
    section of the configuration: ``study.si(`` (or any ``.si(`` of a study) outside
    mrcal/config/ reads only [outputs] and [limits] (issue 23: the report's speed range, the
    fluid caveat and the optimiser's bounds were each a re-derivation that went wrong)."""
    import re
    from pathlib import Path

    root = Path(__file__).resolve().parent.parent / "mrcal"
    call = re.compile(r"\.si\((.*?)\)")
    offending = []
    for path in sorted(root.rglob("*.py")):
        if root / "config" in path.parents:
            continue
        for number, line in enumerate(path.read_text().splitlines(), 1):
            for argument in call.findall(line):
                if argument.strip("'\" ") not in ("outputs", "limits"):
                    offending.append(f"{path.relative_to(root.parent)}:{number}: {line.strip()}")
    assert offending == []

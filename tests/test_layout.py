"""The dependency directions: between the packages geometry -> fem -> mrcal -> dynamics (checked in
fresh interpreters), and between the subpackages of mrcal (checked on the source).

Inside mrcal the direction is io -> calibration -> config -> report -> stages -> studies -> api ->
cli (a module imports only from its left; errors, the package root and ross_export are leaves
anyone may import). The configuration's builders build calibration objects (the film sweep, the
coil's flux table) as they build geometry, fem and dynamics ones; the report reads the files the
stages write and never imports a stage or a study; the study commands (mrcal study, mrcal
optimize) live in mrcal.studies, above the stages they run.
"""

import ast
import functools
import subprocess
import sys
from collections import defaultdict
from pathlib import Path

import pytest

FORBIDDEN = {
    "geometry": ("fem", "skfem", "mrcal", "dynamics"),
    "fem": ("mrcal", "dynamics"),
    "dynamics": ("fem", "geometry", "skfem", "mrcal"),
}
ROOT = Path(__file__).parents[1]
REPORT_NEVER_IMPORTS = ("stages", "studies")   # the report reads files, whoever wrote them


@pytest.mark.parametrize("package", sorted(FORBIDDEN))
def test_package_imports_nothing_downstream(package):
    code = (f"import sys, pkgutil, importlib, {package}\n"
            f"for m in pkgutil.walk_packages({package}.__path__, '{package}.'):\n"
            "    importlib.import_module(m.name)\n"
            "print(' '.join(sorted({m.split('.')[0] for m in sys.modules})))")
    loaded = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                            check=True).stdout.split()
    assert not set(loaded) & set(FORBIDDEN[package])


# --------------------------------------------------------------------------- inside mrcal


def _module_name(path, root):
    parts = path.relative_to(root).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _imported(node, package):
    """The absolute names an import node (or an ``import_module("...")`` call) brings in."""
    if isinstance(node, ast.Import):
        return [alias.name for alias in node.names]
    if isinstance(node, ast.ImportFrom):
        base = node.module or ""
        if node.level:                                   # from . import x, from ..a import b
            parent = package.split(".")[:len(package.split(".")) - node.level + 1]
            base = ".".join(parent + ([node.module] if node.module else []))
        return [f"{base}.{alias.name}" for alias in node.names]
    if (isinstance(node, ast.Call) and getattr(node.func, "attr", getattr(node.func, "id", None))
            == "import_module" and node.args and isinstance(node.args[0], ast.Constant)):
        return [node.args[0].value]
    return []


@functools.cache
def _constants(package_dir):
    """The names the package's ``__init__`` assigns itself (``__version__``): leaves, unlike its
    lazy re-exports of the API (``mrcal.Study``), which import ``mrcal.api``."""
    tree = ast.parse((package_dir / "__init__.py").read_text(encoding="utf-8"))
    return {t.id for node in tree.body if isinstance(node, ast.Assign)
            for t in node.targets if isinstance(t, ast.Name)}


def _unit(name, package_dir):
    """The subpackage or top-level module of ``package_dir`` that the dotted ``name`` lies in:
    ``mrcal.stages.run`` -> ``stages``; ``mrcal.__version__`` itself for a constant of the
    package's ``__init__``; the package's name for the ``__init__`` and its re-exports."""
    parts = name.split(".")
    if len(parts) == 1:
        return parts[0]
    if (package_dir / parts[1]).is_dir() or (package_dir / f"{parts[1]}.py").is_file():
        return parts[1]
    return name if parts[1] in _constants(package_dir) else parts[0]


def import_graph(root, package="mrcal"):
    """``{(importer, imported): ["file:line", ...]}`` between the subpackages and top-level
    modules of ``root/package``, from every import of every module, those inside functions
    (the lazy ones) included."""
    package_dir = root / package
    edges = defaultdict(list)
    for path in sorted(package_dir.rglob("*.py")):
        name = _module_name(path, root)
        here = _unit(name, package_dir)
        context = name if path.name == "__init__.py" else name.rpartition(".")[0]
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"), str(path))):
            for target in _imported(node, context):
                if target.split(".")[0] != package:
                    continue
                there = _unit(target, package_dir)
                if there != here:
                    edges[(here, there)].append(f"{path.relative_to(root)}:{node.lineno}")
    return dict(edges)


def cycles(edges):
    """The groups of two or more units that import each other, directly or round a loop
    (strongly connected components), each sorted."""
    after = defaultdict(set)
    for a, b in edges:
        after[a].add(b)

    def reach(start):
        seen, todo = set(), [start]
        while todo:
            for b in after[todo.pop()] - seen:
                seen.add(b)
                todo.append(b)
        return seen

    reachable = {u: reach(u) for u in {u for edge in edges for u in edge}}
    groups = {frozenset({u} | {v for v in reachable[u] if u in reachable[v]})
              for u in reachable}
    return sorted(sorted(g) for g in groups if len(g) > 1)


def _where(edges, units):
    return "; ".join(f"{a} -> {b} at {', '.join(edges[(a, b)][:3])}"
                     for (a, b) in sorted(edges) if a in units and b in units)


def test_no_import_cycle_between_the_subpackages_of_mrcal():
    edges = import_graph(ROOT)
    assert ("stages", "report") in edges and ("studies", "stages") in edges  # the scan sees them
    found = cycles(edges)
    assert not found, " | ".join(f"cycle {' <-> '.join(g)}: {_where(edges, g)}" for g in found)


def test_the_report_imports_no_stage_and_no_study():
    edges = import_graph(ROOT)
    wrong = {k: v for k, v in edges.items() if k[0] == "report" and k[1] in REPORT_NEVER_IMPORTS}
    assert not wrong, _where(wrong, {"report", *REPORT_NEVER_IMPORTS})


def test_the_scan_finds_a_cycle_through_a_lazy_and_a_relative_import(tmp_path):
    # a checker that cannot fail is no check: a package whose cycle closes only inside a
    # function and through a relative import, and one whose attribute import is no edge
    files = {"pkg/__init__.py": ("import importlib\nVERSION = 1\n"
                                 "importlib.import_module('pkg.top')\n"),
             "pkg/low/__init__.py": "",
             "pkg/low/a.py": "def f():\n    from pkg.high.b import g\n    return g\n",
             "pkg/high/__init__.py": "from pkg import VERSION\n",
             "pkg/high/b.py": "from ..low import a\n\ndef g():\n    return a\n",
             "pkg/top.py": "import importlib\nimportlib.import_module('pkg.high.b')\n"}
    for name, text in files.items():
        (tmp_path / name).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / name).write_text(text)
    edges = import_graph(tmp_path, "pkg")
    assert set(edges) == {("low", "high"), ("high", "low"), ("high", "pkg.VERSION"),
                          ("top", "high"), ("pkg", "top")}
    assert edges[("low", "high")] == ["pkg/low/a.py:2"]
    assert cycles(edges) == [["high", "low"]]


@pytest.mark.parametrize("command", ["study", "optimize"])
def test_the_study_commands_help_imports_no_stage_and_no_numerics(command):
    # the study commands sit above the stages (mrcal.studies); their parser must still cost
    # only the command registry and their own module: no runner, no stage, no numpy
    code = ("import sys\nfrom mrcal.cli import build_parser\n"
            f"build_parser({command!r})\n"
            "print(' '.join(sorted(sys.modules)))")
    loaded = set(subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                                check=True, cwd=ROOT).stdout.split())
    assert f"mrcal.studies.{command}_command" in loaded
    # the executors' registry (dynamics.registry, standard library only, as its errors) names
    # the --executor choices; the package's own __init__ imports nothing until asked
    light = {"dynamics", "dynamics.registry", "dynamics.errors"}
    heavy = {m for m in loaded - light
             if m.split(".")[0] in ("numpy", "dynamics", "fem", "geometry")
             or m.startswith(("mrcal.stages.", "mrcal.studies.runner", "mrcal.config"))}
    assert not heavy, sorted(heavy)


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

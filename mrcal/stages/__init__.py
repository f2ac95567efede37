"""The stages of the chain, one module per subcommand (mesh, calibrate, compare, campbell,
simulate, bearing), and ``run``, which chains them with resume. The studies on top (study,
optimize) run the stages and have their command modules in :mod:`mrcal.studies`.

:data:`COMMANDS` is the light registry the command line reads without importing any stage:
``mrcal --help`` and ``mrcal --version`` stay instant, and each command imports only its own
module (:func:`module_name`).
"""

from dataclasses import dataclass


@dataclass(frozen=True)
class Command:
    """A subcommand: its one-line purpose, and whether it takes ``--config``."""

    help: str
    uses_config: bool = True
    module: str = ""
    """The command's module (``add_arguments``, ``options_from``, ``execute``); default
    ``mrcal.stages.<name>``."""


COMMANDS = {
    "mesh": Command(
        'mesh the damper cross-section; writes mesh.vtu, mesh.msh, mesh.png and mesh.json'),
    "calibrate": Command(
        'FEM sweep of the film thickness and current, fit of B = I / (X1 + X2 h); writes '
        'induction.csv, calibration.json and figures 5-9'),
    "compare": Command(
        "compare the fitted X1, X2 with the paper's (X2 read per mm); writes compare.md"),
    "campbell": Command(
        'Campbell diagram of the rigid rotor: forward and backward whirl against speed, '
        'critical speeds on the cage springs and with locked dampers'),
    "simulate": Command(
        'simulate run-ups of the rigid rotor on MR dampers: 1 A, 2 A and a speed-controlled '
        'current (CSV per case, summary.json, figures)'),
    "run": Command(
        'run the whole study: mesh, FEM sweep and fit, comparison with the paper, Campbell '
        'diagram, three run-up cases, report (default folder results/run)'),
    "study": Command(
        'run a parameter study from a study file: a grid or a random / Latin-hypercube sample'
        ' over configuration keys, on a process pool or a Dask cluster (study.csv, figures, '
        "study.html linking every point's report)",
        uses_config=False, module="mrcal.studies.study_command"),
    "bearing": Command(
        "the MR damper as a linear bearing: film stiffness and damping of circular centred "
        "orbits over speed, orbit radius and current ([bearing] grid), and the small-"
        "perturbation coefficients where they exist (bearing.csv, perturbation.csv, figure)"),
    "optimize": Command(
        'optimise the controlled current schedule (window start/end speeds, high and low '
        'current) for the smallest peak orbit under a cap on the transmitted force, by '
        'differential evolution on a process pool or a Dask cluster',
        module="mrcal.studies.optimize_command"),
}


def module_name(name):
    """The module of the subcommand ``name`` (a key of :data:`COMMANDS`)."""
    return COMMANDS[name].module or f"mrcal.stages.{name}"

"""``mrcal study FILE``: a parameter study, every point a run-up (and its calibration when the
varied keys reach it), on a local process pool or a Dask cluster.

The study file's ``[study] base`` is the base configuration (``--set`` still overrides keys of
it); ``[vary]`` lists the keys and values, ``[sample]`` asks for a random or Latin-hypercube
sample instead of a grid (see :mod:`mrcal.studies.spec`). Writes ``points/<id>/`` (what
``mrcal run`` writes for the stages each point runs), ``upstream/<hash>/`` (each distinct
calibration, once), ``study.csv``, ``study.json``, ``study_map.png``, ``study_pareto.png`` and
``study.html``.
"""

import dataclasses
from pathlib import Path

from mrcal.errors import ConfigError
from mrcal.stages import COMMANDS

HELP = COMMANDS["study"].help



def add_executor_arguments(parser):
    """--executor, --workers, --scheduler (shared with ``mrcal optimize``)."""
    group = parser.add_argument_group("where the points run")
    from mrcal.studies.executors import EXECUTORS

    group.add_argument("--executor", choices=EXECUTORS, default="local",
                       help="local: a process pool on this machine (default); dask: a "
                            "dask.distributed cluster (needs pip install 'mrcal-sfd[dask]')")
    group.add_argument("--workers", metavar="N", type=int,
                       help="processes of the local pool or of the Dask LocalCluster "
                            "(default: the number of cores)")
    group.add_argument("--scheduler", metavar="ADDRESS",
                       help="address of a running Dask scheduler, e.g. tcp://10.0.0.5:8786; "
                            "without it --executor dask starts a LocalCluster and stops it")


def add_arguments(parser):
    parser.add_argument("file", metavar="FILE", type=Path,
                        help="study file (TOML): [study] base, quick; [vary] keys with lists "
                             "or {start, stop, num}; or [sample] method = random | lhs, n, "
                             "seed with [vary] ranges {low, high}")
    parser.add_argument("--quick", action="store_true",
                        help="every point in quick mode (as [study] quick = true)")
    parser.add_argument("--resume", action="store_true",
                        help="skip points whose folder verifies and whose inputs are unchanged")
    parser.add_argument("--max-points", metavar="N", type=int,
                        help="the most points the study may run (default [study] max_points "
                             "or 2000)")
    parser.add_argument("--map", metavar="KEY", action="append", default=None,
                        help="a varied key of the figures' axes (twice: x then y; default the "
                             "first two varied keys)")
    add_executor_arguments(parser)


@dataclasses.dataclass(frozen=True)
class StudyCommand:
    """What ``mrcal study`` needs: the parsed study file, the executor and the run options."""

    spec: object
    executor: object
    options: object


def resolve(args):
    """The base study of the study file (with --set on top); keeps the parsed file on args."""
    from mrcal.studies.spec import parse_study_file

    args.study_spec = parse_study_file(args.file, args.set, quick=bool(args.quick),
                                       max_points=args.max_points)
    return args.study_spec.base


def options_from(args):
    """The typed options of the parsed command line."""
    from mrcal.studies.executors import executor_from
    from mrcal.studies.runner import StudyOptions

    spec = args.study_spec
    keys = tuple(args.map) if args.map else None
    if keys is not None:
        unknown = [k for k in keys if k not in spec.keys]
        if unknown or len(keys) > 2:
            raise ConfigError(f"--map {(unknown or keys)[0]}: give one or two of the varied "
                              f"keys: {', '.join(spec.keys)}")
    return StudyCommand(spec, executor_from(args.executor, args.workers, args.scheduler),
                        StudyOptions(resume=bool(args.resume), figure_keys=keys,
                                     argv=tuple(args.argv)))


def check(study, command):
    """Every point resolved and validated before anything is written."""
    command.spec.studies()


def execute(study, out, command):
    """Run the study into ``out``; exit status 1 when a point failed (the others are kept)."""
    from mrcal.studies.runner import run_study

    result = run_study(command.spec, out, command.executor, command.options)
    failed = result.failed
    summary = {"points": len(result.rows), "failed": len(failed), "page": str(result.page)}
    if failed:
        summary.update(exit_status=1, error=f"{len(failed)} of {len(result.rows)} points "
                                            f"failed (first: {failed[0]['point']}: "
                                            f"{failed[0]['error']}); see {out / 'study.csv'}")
    return summary

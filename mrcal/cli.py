"""The ``mrcal`` command line: ``main(argv=None) -> int``.

The command line is the only place that prints messages for the user and chooses exit codes:
library code raises typed exceptions. Every subcommand resolves the study (defaults < ``--config``
file < ``--set`` overrides), validates all of it and checks its options and costs before
writing anything, takes the output folder's lock, then computes and saves. Exit status: 0 done,
1 the computation stopped (its partial results saved), 2 bad input (one line on stderr naming the
key or option), 130 / 143 interrupted by SIGINT / SIGTERM (files written so far are whole).
"""

import argparse
import importlib
import json
import logging
import sys
from pathlib import Path

from mrcal import __version__
from mrcal.io import interrupts

log = logging.getLogger("mrcal")

# subcommand -> module implementing HELP, add_arguments(parser), options_from(args),
# check(study, options) (optional: every check before anything is written), execute(study, out,
# options)
SUBCOMMANDS = ("mesh", "calibrate", "compare", "campbell", "simulate", "run", "study",
               "optimize", "bearing")

EXIT_INPUT = 2  # bad input: configuration, options, non-physical values, unwritable outputs
EXIT_FAILED = 1  # the computation itself stopped (e.g. film contact); partial results kept
EXIT_INTERRUPTED = (130, 143)  # SIGINT, SIGTERM


class UsageError(Exception):
    """A malformed command line (argparse's error), reported on one line."""


class _Parser(argparse.ArgumentParser):
    def error(self, message):
        raise UsageError(f"{message} (see '{self.prog} --help')")


def _folder_argument(text):
    """``--out`` as given (``Path("")`` would silently be the current folder)."""
    return Path(text) if text else ""


def _common_options(config=True):
    parent = _Parser(add_help=False)
    group = parent.add_argument_group("study and output")
    if config:  # not for ``mrcal study``: its study file names the base configuration
        group.add_argument("--config", metavar="FILE", type=Path,
                           help="TOML study file layered over the built-in defaults")
        group.add_argument("--geometry", metavar="FILE", type=Path,
                           help="a gmsh drawing (.geo, .py, .msh) of the section, as "
                                "geometry.file (its groups' roles in [drawing])")
    group.add_argument("--set", metavar="SECTION.KEY=VALUE", action="append", default=[],
                       help="override one key, with its unit in the key name, e.g. "
                            "--set geometry.clearance_mm=2.0 (repeatable, applied last)")
    group.add_argument("--out", metavar="DIR", type=_folder_argument,
                       help="output folder (default: results/<subcommand>); made if missing")
    group.add_argument("-q", "--quiet", action="store_true",
                       help="no progress bars, warnings and errors only")
    group.add_argument("-v", "--verbose", action="store_true", help="debug logging")
    return parent


def build_parser(command=None):
    """The argument parser: every subcommand, with the options of ``command`` (all of them when
    None). Only the modules of those subcommands are imported, so ``mrcal --help`` and
    ``mrcal --version`` stay instant and a command pays only for its own imports."""
    from mrcal.stages import COMMANDS, module_name

    parser = _Parser(
        prog="mrcal",
        description="Magnetic calibration B(h) and rotor run-up simulation of short "
                    "magnetorheological squeeze-film dampers (after Zapomel & Ferfecki 2009). "
                    "All values in configuration keys carry their unit in the key name "
                    "(clearance_mm, viscosity_Pa_s); run 'mrcal config show' for all of them.",
    )
    parser.add_argument("--version", action="version", version=f"mrcal {__version__}")
    common, without_config = _common_options(), _common_options(config=False)
    sub = parser.add_subparsers(dest="command", metavar="SUBCOMMAND", required=True)

    config = sub.add_parser("config", help="show or write the configuration",
                            description="Show the resolved configuration, or write the "
                                        "default one to a file for editing.")
    action = config.add_subparsers(dest="action", metavar="ACTION", required=True)
    action.add_parser("show", parents=[common], help="print the resolved configuration as TOML")
    write = action.add_parser("write", parents=[common],
                              help="write the resolved configuration to FILE")
    write.add_argument("file", metavar="FILE", type=Path, help="TOML file to write")
    write.add_argument("--force", action="store_true", help="overwrite FILE if it exists")

    for name in SUBCOMMANDS:
        entry = COMMANDS[name]
        parent = common if entry.uses_config else without_config
        p = sub.add_parser(name, parents=[parent], help=entry.help, description=entry.help)
        if command in (None, name):
            importlib.import_module(module_name(name)).add_arguments(p)
    return parser


def _command_of(argv):
    """The subcommand named in ``argv`` (its first word that is not an option), if any."""
    return next((word for word in argv if not word.startswith("-")), None)


def _configure_logging(args):
    from mrcal.io import progress
    from mrcal.io.logfilter import warn_once

    level = logging.DEBUG if args.verbose else logging.WARNING if args.quiet else logging.INFO
    logging.basicConfig(level=level, format="mrcal: %(message)s", stream=sys.stderr, force=True)
    warn_once()  # a check run for every point of a study says each thing once
    interrupts.silenced_after_signal()  # an interrupted command's last line is the interrupt's
    # scikit-fem logs every assembly at INFO: noise for a user unless debugging
    logging.getLogger("skfem").setLevel(logging.DEBUG if args.verbose else logging.WARNING)
    progress.set_enabled(not args.quiet and sys.stdout.isatty())


def _config_action(study, args):
    text = study.to_toml()
    if args.action == "show":
        sys.stdout.write(text)
        return 0
    from mrcal.errors import ConfigError
    from mrcal.io.output import write_text

    path = args.file
    if path.is_dir():
        raise ConfigError(f"config write: {path} is a folder; give a file name")
    if path.exists() and not args.force:
        raise ConfigError(f"config write: {path} exists; add --force to overwrite it")
    write_text(path, text)
    log.info("wrote %s", path)
    return 0


def _output_folder(args):
    from mrcal.errors import ConfigError
    from mrcal.io.folder import check_targets

    out = Path("results") / args.command if args.out is None else args.out
    if not str(out):
        raise ConfigError("--out: empty; give the path of a folder (. for this one)")
    try:
        check_targets(out)
    except ConfigError as error:
        raise ConfigError(f"--out {error}") from None
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        raise ConfigError(f"--out {out}: cannot make the output folder: {error.strerror}") \
            from None
    return out


def _run(args, argv):
    from mrcal.config.schema import validate
    from mrcal.config.study import Study
    from mrcal.io.folder import locked
    from mrcal.stages import module_name

    module = None if args.command == "config" else \
        importlib.import_module(module_name(args.command))
    if hasattr(module, "resolve"):  # a subcommand with its own base (mrcal study FILE)
        study = module.resolve(args)
    else:
        drawing = [f"geometry.file={json.dumps(str(args.geometry))}"] \
            if getattr(args, "geometry", None) else []
        study = Study.resolve(args.config, drawing + args.set)
    validate(study)
    if args.command == "config":
        return _config_action(study, args)
    args.argv = argv
    options = module.options_from(args)
    if hasattr(module, "check"):
        module.check(study, options)  # every input error before anything is written
    out = _output_folder(args)
    with locked(out):
        result = module.execute(study, out, options) or {}
    status = int(result.get("exit_status", 0))
    if status and result.get("error"):
        print(f"mrcal: {result['error']}", file=sys.stderr)
    return status


def _is_input_error(error):
    from mrcal.errors import ConfigError

    return isinstance(error, ConfigError) or (
        isinstance(error, ValueError) and getattr(error, "field", None) is not None
    )


def _one_line(text):
    return " ".join(str(text).split())


def _report(error):
    """Exit status and one line for an exception that ended the command."""
    if _is_input_error(error):
        return EXIT_INPUT, f"mrcal: error: {error}"
    if hasattr(error, "partial"):  # a computation that stopped; what it reached is saved
        return EXIT_FAILED, f"mrcal: {error}"
    if isinstance(error, OSError):  # an output that cannot be written: full, read-only, gone
        where = f" {error.filename}" if error.filename else ""
        return EXIT_INPUT, f"mrcal: error: cannot write{where}: {error.strerror or error}"
    if isinstance(error, MemoryError):
        return EXIT_INPUT, "mrcal: error: out of memory; reduce the problem size (see limits.*)"
    log.debug("internal error", exc_info=True)
    return EXIT_FAILED, (f"mrcal: internal error: {type(error).__name__}: {error} (rerun with -v "
                         "for the traceback, and please report it)")


def _interrupted_import(error):
    """An ImportError left by Ctrl-C in the middle of an earlier import of the same module."""
    return isinstance(error, ImportError) and any(
        isinstance(e, KeyboardInterrupt) for e in (error.__cause__, error.__context__))


def main(argv=None) -> int:
    """Run the command line; returns the exit status (0 ok, 1 run failed, 2 bad input)."""
    argv = sys.argv[1:] if argv is None else list(argv)
    previous = interrupts.install()
    try:
        command = _command_of(argv)
        args = build_parser(command if command in SUBCOMMANDS else "").parse_args(argv)
        _configure_logging(args)
        # a signal that some library swallowed is not lost; a warning about the result is said
        # once the command has ended whole (interrupts.warn_at_end)
        with interrupts.said_at_end():
            status = _run(args, argv)
        return status
    except SystemExit as stop:  # --help and --version
        return int(stop.code or 0)
    except UsageError as error:
        interrupts.command_ended()  # from here on a signal adds no second line
        print(f"mrcal: error: {_one_line(error)}", file=sys.stderr)
        return EXIT_INPUT
    except KeyboardInterrupt as stop:
        interrupts.command_ended()
        print("mrcal: interrupted; files written so far are complete", file=sys.stderr)
        return 143 if isinstance(stop, interrupts.Terminated) else 130
    except Exception as error:
        interrupts.command_ended()
        if _interrupted_import(error) or interrupts.received():
            print("mrcal: interrupted; files written so far are complete", file=sys.stderr)
            return interrupts.received() or 130
        status, line = _report(error)
        print(_one_line(line), file=sys.stderr)
        if getattr(error, "partial", None) is None and status == EXIT_FAILED and \
                log.isEnabledFor(logging.DEBUG):
            import traceback
            traceback.print_exc()
        return status
    finally:
        interrupts.restore(previous)

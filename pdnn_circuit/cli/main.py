"""Command-line interface ``pdnn-circuit`` (also ``python -m pdnn_circuit``): the parser and
the dispatch.

Every command lives in a module of its group (:mod:`~pdnn_circuit.cli.solve`,
:mod:`~pdnn_circuit.cli.circuit`, :mod:`~pdnn_circuit.cli.loop`, :mod:`~pdnn_circuit.cli.design`, :mod:`~pdnn_circuit.cli.sweep`, :mod:`~pdnn_circuit.cli.crosscheck`,
:mod:`~pdnn_circuit.cli.modelica`, :mod:`~pdnn_circuit.cli.spice`, :mod:`~pdnn_circuit.cli.fmu`,
:mod:`~pdnn_circuit.cli.peer`, :mod:`~pdnn_circuit.cli.bench`) that adds it through its
``register(sub)``; what they share is in :mod:`pdnn_circuit.cli.common`.

Exit codes: 0 success; 2 invalid input or usage (one line on stderr, no traceback);
3 computed but did not meet its tolerance (not settled, infeasible, unbounded).
Every computing command accepts ``--json`` and then prints exactly one JSON object.
"""

from __future__ import annotations

import argparse
import logging
import sys

from pdnn_circuit._version import __version__
from pdnn_circuit.cli import bench as cli_bench
from pdnn_circuit.cli import circuit as cli_circuit
from pdnn_circuit.cli import crosscheck as cli_crosscheck
from pdnn_circuit.cli import design as cli_design
from pdnn_circuit.cli import fmu as cli_fmu
from pdnn_circuit.cli import loop as cli_loop
from pdnn_circuit.cli import modelica as cli_modelica
from pdnn_circuit.cli import peer as cli_peer
from pdnn_circuit.cli import solve as cli_solve
from pdnn_circuit.cli import spice as cli_spice
from pdnn_circuit.cli import sweep as cli_sweep
from pdnn_circuit.cli.common import EXIT_INPUT, EXIT_OK, JsonStdout, Parser, UsageError, log

__all__ = ["main", "build_parser"]

COMMAND_GROUPS = (cli_solve, cli_circuit, cli_loop, cli_design, cli_sweep, cli_crosscheck, cli_bench, cli_fmu, cli_peer,
                  cli_spice, cli_modelica)
"""The command modules, in the order their commands appear in ``--help``."""


class _StderrHandler(logging.StreamHandler):
    """Writes to the *current* ``sys.stderr`` (which tests and callers may replace)."""

    def __init__(self):
        super().__init__(sys.stderr)

    @property
    def stream(self):
        return sys.stderr

    @stream.setter
    def stream(self, value):
        pass


def _setup_logging(args):
    """Route the package's log records and Python warnings to stderr; returns an undo."""
    verbose = getattr(args, "verbose", 0) or 0
    level = logging.ERROR if getattr(args, "quiet", False) else (
        logging.WARNING if verbose == 0 else logging.INFO if verbose == 1 else logging.DEBUG)
    import warnings

    handler = _StderrHandler()
    handler.setFormatter(logging.Formatter("pdnn-circuit: %(levelname)s: %(message)s"))
    loggers = [logging.getLogger("pdnn_circuit")]
    saved = [(lg, lg.level, lg.propagate) for lg in loggers]
    for lg in loggers:
        lg.addHandler(handler)
        lg.setLevel(level)
        lg.propagate = False
    shown = warnings.showwarning

    def showwarning(message, category, filename, lineno, file=None, line=None):  # one line per warning
        log.warning("%s: %s", category.__name__, str(message).strip().replace("\n", " "))
        log.debug("(warning raised at %s:%s)", filename, lineno)

    warnings.showwarning = showwarning

    def undo():
        warnings.showwarning = shown
        for lg, lvl, prop in saved:
            lg.removeHandler(handler)
            lg.setLevel(lvl)
            lg.propagate = prop
    return undo


def _flag_for(parser, args, argv, msg):
    """Rewrite a library message ``"lam: ..."`` as ``"--lambda: ..."`` when the user typed
    the flag whose value the library parameter received."""
    head, sep, rest = msg.partition(":")
    if not sep or " " in head.strip():
        return msg
    sub = getattr(parser, "commands", {}).get(getattr(args, "command", None))
    if sub is None:
        return msg
    typed = [a.split("=", 1)[0] for a in (argv if argv is not None else sys.argv[1:])]
    for act in getattr(sub, "arguments", ()):
        if act.dest == head.strip() and act.option_strings:
            used = [o for o in act.option_strings if o in typed]
            if used:
                return used[0] + ":" + rest
    return msg


# ------------------------------------------------------------------- the parser
_EPILOG_MAIN = """\
examples:
  pdnn-circuit solve --example paper-circle          the paper's MPC QP, ideal circuit
  pdnn-circuit solve problem.npz --lambda 1e-6 --json
  pdnn-circuit solve --example paper-circle --circuit typical --seed 3

problems: every command that takes a QP (solve, simulate, montecarlo, crosscheck,
export-spice, export-modelica, export-fmu) reads it the same way: a file QP.npz (or
--qp FILE.npz), or a built-in MPC problem --example NAME with horizons --N and --Nu

exit codes: 0 success, 2 invalid input or usage, 3 computed but not within tolerance
outputs: every file is replaced atomically (never left half-written); an output file's
folder must exist, an output folder (--out DIR) is created one level deep

output: long commands show progress on stderr only when it is a terminal (--progress /
--no-progress to choose, -q for errors only); -v logs diagnostics, -vv debug details.

work limits (inputs above them exit 2; raise one with the environment variable
PDNN_LIMIT_<NAME>=<value>, e.g. PDNN_LIMIT_MAX_K=5000):
{limits}
"""


def build_parser() -> argparse.ArgumentParser:
    """The ``pdnn-circuit`` parser with every command of :data:`COMMAND_GROUPS`."""
    from pdnn_circuit.core import limits

    parser = Parser(prog="pdnn-circuit", description="Emulate the LVI-PDNN analog QP-solver circuit "
                    "of Li et al. (2016) and close a robot's MPC loop through it.",
                    epilog=_EPILOG_MAIN.format(limits=limits.help_text()), formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--version", action="version", version=f"pdnn-circuit {__version__}")
    parser.add_argument("-q", "--quiet", action="store_true", help="errors only on stderr (every command)")
    parser.add_argument("-v", "--verbose", action="count", default=0,
                        help="diagnostics on stderr through logging (-vv: debug; every command)")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=Parser)
    for group in COMMAND_GROUPS:
        group.register(sub)
    return parser


def main(argv=None) -> int:
    """Run the CLI; returns the exit code (``main(["solve", "--example", "paper-circle"])``)."""
    parser = args = None
    undo = None
    try:
        parser = build_parser()
        args = parser.parse_args(argv)
        undo = _setup_logging(args)
        if not getattr(args, "command", None):
            parser.print_help()
            return EXIT_INPUT
        if getattr(args, "json", False):
            with JsonStdout():
                return int(args.func(args))
        return int(args.func(args))
    except UsageError as exc:
        msg = str(exc)
        print(msg if msg.startswith("pdnn-circuit") else f"pdnn-circuit: error: {msg}", file=sys.stderr)
        return EXIT_INPUT
    except BrokenPipeError:  # e.g. piped into head
        return EXIT_OK
    except KeyboardInterrupt:
        print("pdnn-circuit: interrupted", file=sys.stderr)
        return 130
    except MemoryError:
        log.debug("out of memory", exc_info=True)
        print("pdnn-circuit: error: out of memory for this input (the work limits PDNN_LIMIT_* bound "
              "the sizes; see pdnn-circuit --help)", file=sys.stderr)
        return EXIT_INPUT
    except Exception as exc:  # every error ends in one line, never a traceback
        from pdnn_circuit.core.baselines import MissingDependency
        from pdnn_circuit.crosscheck.common import ToolMissing

        known = isinstance(exc, (ValueError, OSError, UnicodeError, MissingDependency, ToolMissing))
        text = str(exc).strip()
        msg = text.splitlines()[0] if text else type(exc).__name__
        if isinstance(exc, OSError) and getattr(exc, "filename", None) is not None and exc.strerror:
            msg = f"{exc.filename}: {exc.strerror}"
        if parser is not None and args is not None:
            msg = _flag_for(parser, args, argv, msg)
        log.debug("error", exc_info=True)
        if known:
            print(f"pdnn-circuit: error: {msg}", file=sys.stderr)
            return EXIT_INPUT
        print(f"pdnn-circuit: internal error: {type(exc).__name__}: {msg} (run with -vv for the traceback)",
              file=sys.stderr)
        return 1
    finally:
        if undo is not None:
            undo()


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())

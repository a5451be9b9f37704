"""Command-line interface ``pdnn-circuit`` (also ``python -m pdnn_circuit``).

Exit codes: 0 success; 2 invalid input or usage (one line on stderr, no traceback);
3 computed but did not meet its tolerance (not settled, infeasible, unbounded).
Every computing command accepts ``--json`` and then prints exactly one JSON object.
"""

from __future__ import annotations

import argparse
import json
import logging
import math
import sys

from pdnn_circuit._version import __version__

__all__ = ["main", "EXIT_OK", "EXIT_INPUT", "EXIT_TOLERANCE", "output_args", "want_progress",
           "pos_float", "finite_float", "pos_int", "nonneg_int"]

log = logging.getLogger("pdnn_circuit")

EXIT_OK = 0
EXIT_INPUT = 2
EXIT_TOLERANCE = 3


class UsageError(Exception):
    """Invalid command-line usage or input (exit code 2)."""


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # one clear line, exit 2
        raise UsageError(f"{self.prog}: {message} (see --help)")


class _JsonStdout:
    """While a ``--json`` command runs, whatever else is written to standard output — by
    Python code, or at the C level by a library (LAPACK's ``DLASCL`` lines, a solver's
    banner) — goes to standard error; the one JSON object is held back and written to the
    real standard output when the command ends. So ``--json`` prints exactly one object."""

    active = None

    def __init__(self):
        self.pending = None

    def __enter__(self):
        import os

        sys.stdout.flush()
        self._py = sys.stdout
        sys.stdout = sys.stderr
        try:
            self._saved = os.dup(1)
            os.dup2(2, 1)
        except OSError:  # no file descriptors (embedded interpreters)
            self._saved = None
        _JsonStdout.active = self
        return self

    def __exit__(self, *exc):
        import os

        _JsonStdout.active = None
        try:
            sys.stdout.flush()
        except (OSError, ValueError):
            pass
        sys.stdout = self._py
        if self._saved is not None:
            os.dup2(self._saved, 1)
            os.close(self._saved)
        if self.pending is not None and exc[0] is None:
            sys.stdout.write(self.pending)
            sys.stdout.flush()
        return False


# ---------------------------------------------------------- argument types
def _number(text):
    try:
        return float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None


def pos_float(text):
    """argparse type: a finite number > 0 (NaN, ±inf, 0 and negatives are refused)."""
    v = _number(text)
    if not (v > 0 and math.isfinite(v)):
        raise argparse.ArgumentTypeError(f"expected a finite number > 0, got {text!r}")
    return v


def finite_float(text):
    """argparse type: a finite number (NaN and ±inf are refused)."""
    v = _number(text)
    if not math.isfinite(v):
        raise argparse.ArgumentTypeError(f"expected a finite number, got {text!r}")
    return v


def _int(text, lo):
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected an integer ≥ {lo}, got {text!r}") from None
    if v < lo:
        raise argparse.ArgumentTypeError(f"expected an integer ≥ {lo}, got {text!r}")
    return v


def pos_int(text):
    """argparse type: an integer ≥ 1."""
    return _int(text, 1)


def nonneg_int(text):
    """argparse type: an integer ≥ 0 (seeds)."""
    v = _int(text, 0)
    if v >= 2 ** 63:
        raise argparse.ArgumentTypeError(f"expected an integer below 2**63, got {text!r}")
    return v


# ------------------------------------------------- progress, quiet, verbose
def output_args(p, *, progress: bool = True) -> None:
    """Add ``-q/--quiet``, ``-v/--verbose`` and (long commands) ``--progress/--no-progress``."""
    if progress:
        p.add_argument("--progress", action=argparse.BooleanOptionalAction, default=None,
                       help="progress on stderr (default: only when stderr is a terminal, not with --json or -q)")
    p.add_argument("-q", "--quiet", action="store_true", default=argparse.SUPPRESS,
                   help="no progress and no warnings on stderr; errors only")
    p.add_argument("-v", "--verbose", action="count", default=argparse.SUPPRESS,
                   help="diagnostics on stderr through logging (-vv: debug, with tracebacks)")


def want_progress(args) -> bool:
    """Show progress? ``--progress``/``--no-progress`` if given, else only on a terminal
    (never with ``--json`` or ``-q``)."""
    p = getattr(args, "progress", None)
    if p is not None:
        return bool(p)
    if getattr(args, "quiet", False) or getattr(args, "json", False):
        return False
    try:
        return sys.stderr.isatty()
    except (AttributeError, ValueError):
        return False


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
    sub = None
    for act in parser._actions:
        if isinstance(act, argparse._SubParsersAction):
            sub = act.choices.get(getattr(args, "command", None))
    if sub is None:
        return msg
    typed = [a.split("=", 1)[0] for a in (argv if argv is not None else sys.argv[1:])]
    for act in sub._actions:
        if act.dest == head.strip() and act.option_strings:
            used = [o for o in act.option_strings if o in typed]
            if used:
                return used[0] + ":" + rest
    return msg


def _emit_json(obj) -> None:
    """Print ``obj`` as the command's one JSON object (NaN/inf as null)."""
    from pdnn_circuit.core.solution import jsonable

    text = json.dumps(jsonable(obj), allow_nan=False) + "\n"
    guard = _JsonStdout.active
    if guard is None:
        sys.stdout.write(text)
    elif guard.pending is not None:
        raise RuntimeError("a --json command emitted a second JSON object")
    else:
        guard.pending = text


def _fmt_vec(v, prec=6):
    return "[" + ", ".join(f"{x:.{prec}g}" for x in v) + "]"


# ----------------------------------------------------------------------- solve
def _load_problem(args):
    """QP from a file argument or ``--example`` (exactly one of them)."""
    from pdnn_circuit.loop.examples import EXAMPLES, example_problem

    if args.qp and args.example:
        raise UsageError("give either QP.npz or --example, not both")
    if args.example:
        if args.example not in EXAMPLES:
            raise UsageError(f"--example: unknown example {args.example!r} (choose from {', '.join(EXAMPLES)})")
        return example_problem(args.example), f"example {args.example}"
    if not args.qp:
        raise UsageError("give a QP.npz file or --example NAME")
    return load_problem_file(args.qp), args.qp


def load_problem_file(path):
    """:func:`~pdnn_circuit.core.qp.load_qp`, with the file named in every error it raises."""
    from pdnn_circuit.core.qp import load_qp

    try:
        return load_qp(path)
    except (ValueError, TypeError, KeyError, IndexError, EOFError) as exc:
        text = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
        raise ValueError(text if str(path) in text else f"{path}: {text}") from None


def problem_args(p, what="export the circuit of this QP instead") -> None:
    """Add ``--N``, ``--Nu``, ``--example`` and ``--qp`` (an MPC example or a QP file)."""
    p.add_argument("--N", type=pos_int, default=None, help="MPC prediction horizon (default 3)")
    p.add_argument("--Nu", type=pos_int, default=None, help="MPC control horizon (default 2)")
    p.add_argument("--example", metavar="NAME", default=None,
                   help="built-in MPC problem (default paper-circle)")
    p.add_argument("--qp", metavar="FILE.npz", default=None, help=what)


def problem_from_args(args):
    """The QP named by :func:`problem_args` flags, and a description of it."""
    from dataclasses import replace

    from pdnn_circuit.loop.examples import EXAMPLES, mpc_example
    from pdnn_circuit.loop.mpc import PAPER_CIRCLE, PAPER_LANE_CHANGE

    if args.qp:
        if args.example or args.N is not None or args.Nu is not None:
            raise UsageError("--qp excludes --example, --N and --Nu")
        return load_problem_file(args.qp), args.qp
    name = args.example or "paper-circle"
    if name not in EXAMPLES:
        raise UsageError(f"--example: unknown example {name!r} (choose from {', '.join(EXAMPLES)})")
    base = PAPER_CIRCLE if name == "paper-circle" else PAPER_LANE_CHANGE
    for flag, v in (("--N", args.N), ("--Nu", args.Nu)):
        if v is not None and v < 1:
            raise UsageError(f"{flag}: must be ≥ 1, got {v}")
    N = args.N if args.N is not None else base.N
    Nu = args.Nu if args.Nu is not None else base.Nu
    check_mpc_size(N, Nu, "--N {N} --Nu {Nu}".format(N=N, Nu=Nu))
    cfg = replace(base, N=args.N if args.N is not None else base.N,
                  Nu=args.Nu if args.Nu is not None else base.Nu)
    return mpc_example(name, cfg).qp, f"example {name} (N = {cfg.N}, Nu = {cfg.Nu})"


def check_mpc_size(N, Nu, what, limit="MAX_K"):
    """Refuse MPC horizons whose QP would exceed the work limit ``limit`` (k ≤ 6N + 6N_u)."""
    from pdnn_circuit.core import limits

    limits.check(limit, limits.mpc_k(N, Nu), f"{what}: the MPC QP has k = {limits.mpc_k(N, Nu)} neurons, which")


def _circuit_args(p):
    p.add_argument("--circuit", default="ideal", metavar="ideal|typical|FILE.toml",
                   help="circuit specification: a preset name or a TOML file (default: ideal)")
    p.add_argument("--seed", type=nonneg_int, default=0, help="seed of the sampled component values (default 0)")


def _cmd_solve(args) -> int:
    from pdnn_circuit.circuit.solve import solve

    qp, source = _load_problem(args)
    pre = {"off": False, "on": True, "auto": "auto"}[args.precondition]
    sol = solve(qp, lam=args.lam, tol=args.tol, circuit=args.circuit, seed=args.seed,
                check=not args.no_check, max_wall=args.max_wall, sparse=args.sparse,
                method=args.method, precondition=pre)
    code = EXIT_OK if sol.status == "solved" else EXIT_TOLERANCE
    if args.json:
        out = sol.to_dict()
        out.update(source=source, n=qp.n, m=qp.m, meq=qp.meq, k=qp.n + qp.m + qp.meq, tol=args.tol)
        _emit_json(out)
        return code
    print(f"problem      {source}: n = {qp.n}, m = {qp.m}, meq = {qp.meq}, k = {qp.n + qp.m + qp.meq}")
    print(f"circuit      {sol.circuit}, λ = {sol.lam:g} s, tol = {args.tol:g}")
    print(f"status       {sol.status} ({sol.message})")
    if sol.status in ("solved", "not_settled", "saturated"):
        print(f"u            {_fmt_vec(sol.u)}")
        print(f"objective    {sol.objective:.10g}")
        print(f"residual     {sol.residual:.3g}   (‖P_Ω(d − (Md + p)) − d‖∞)")
        print(f"violation    {sol.violation:.3g}")
        print(f"settle time  {sol.settle_time:.4g} s = {sol.settle_time_lambda:.4g} λ (circuit time)")
    print(f"wall time    {sol.wall_time * 1e3:.3g} ms (emulation on this computer)")
    return code


# ------------------------------------------------------------------- the parser
_EPILOG_MAIN = """\
examples:
  pdnn-circuit solve --example paper-circle          the paper's MPC QP, ideal circuit
  pdnn-circuit solve problem.npz --lambda 1e-6 --json
  pdnn-circuit solve --example paper-circle --circuit typical --seed 3

exit codes: 0 success, 2 invalid input or usage, 3 computed but not within tolerance
outputs: every file is replaced atomically (never left half-written); an output file's
folder must exist, an output folder (--out DIR) is created one level deep

output: long commands show progress on stderr only when it is a terminal (--progress /
--no-progress to choose, -q for errors only); -v logs diagnostics, -vv debug details.

work limits (inputs above them exit 2; raise one with the environment variable
PDNN_LIMIT_<NAME>=<value>, e.g. PDNN_LIMIT_MAX_K=5000):
{limits}
"""

_EPILOG_SOLVE = """\
The .npz holds W, c and optionally E with b, lb, ub (missing bounds are ±inf), Aeq
with beq, and constant (added to the objective). The circuit starts discharged (d = 0)
and runs until its integrators are quiescent:

    ‖λ ḋ‖₂ ≤ tol·ς,   ς = min(1, max(max|M_ij|, max|p_i|))

(absolute for data of order one or more, relative for problems whose data are all
small), which implies a projection residual ≤ tol·ς on the ideal circuit. A tol below
4·√k·ε·max(1, max|p_i|)/ς cannot be certified in double precision and is refused.

status: solved (exit 0); not_settled, saturated (settled with nets held at the rails:
not the QP's solution), infeasible, unbounded (exit 3). The digital pre-check (two
LPs on equilibrated rows) reports infeasible/unbounded only when sure; when it cannot
tell, the circuit runs and decides. --no-check skips it. wall_time_s is the emulation's
time (not the pre-check's, reported as pre_check_time_s).

examples:
  pdnn-circuit solve --example paper-circle
  pdnn-circuit solve qp.npz --lambda 1e-7 --tol 1e-9 --json
"""


def build_parser() -> argparse.ArgumentParser:
    from pdnn_circuit.core import limits
    from pdnn_circuit.loop.examples import EXAMPLES

    parser = _Parser(prog="pdnn-circuit", description="Emulate the LVI-PDNN analog QP-solver circuit "
                     "of Li et al. (2016) and close a robot's MPC loop through it.",
                     epilog=_EPILOG_MAIN.format(limits=limits.help_text()), formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--version", action="version", version=f"pdnn-circuit {__version__}")
    parser.add_argument("-q", "--quiet", action="store_true", help="errors only on stderr (every command)")
    parser.add_argument("-v", "--verbose", action="count", default=0,
                        help="diagnostics on stderr through logging (-vv: debug; every command)")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)

    p = sub.add_parser("solve", help="solve one QP with the PDNN circuit", epilog=_EPILOG_SOLVE,
                       formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("qp", nargs="?", metavar="QP.npz", help="problem file")
    p.add_argument("--example", metavar="NAME", help="built-in problem: " + ", ".join(EXAMPLES))
    p.add_argument("--lambda", dest="lam", type=pos_float, default=None, metavar="SECONDS",
                   help="integrator time constant λ = RC (default: the circuit's, 1e-6 s for the presets)")
    p.add_argument("--tol", type=pos_float, default=1e-6,
                   help="settling tolerance: quiescent when ‖λḋ‖₂ ≤ tol·ς (see below; default 1e-6)")
    p.add_argument("--max-wall", type=pos_float, default=60.0, metavar="SECONDS",
                   help="wall-time budget of the emulation (default 60 s)")
    p.add_argument("--no-check", action="store_true",
                   help="skip the digital feasibility pre-check (an infeasible QP then ends not_settled or saturated)")
    p.add_argument("--sparse", action="store_true", help="prune structurally-zero weights (non-ideal circuits)")
    p.add_argument("--method", choices=("auto", "dopri5", "pwl"), default="auto",
                   help="integrator of the ideal circuit: adaptive Dormand-Prince, exact piecewise-linear, "
                        "or auto (pwl up to k = 400; default)")
    p.add_argument("--precondition", choices=("off", "on", "auto"), default="off",
                   help="program the circuit with the Ruiz-scaled QP and unscale its output (default off)")
    _circuit_args(p)
    p.add_argument("--json", action="store_true", help="print one JSON object")
    output_args(p, progress=False)
    p.set_defaults(func=_cmd_solve)
    from pdnn_circuit.cli import bench as cli_bench
    from pdnn_circuit.cli import circuit as cli_circuit
    from pdnn_circuit.cli import crosscheck as cli_crosscheck
    from pdnn_circuit.cli import loop as cli_loop

    cli_circuit.register(sub, _circuit_args)
    cli_loop.register(sub, _circuit_args)
    cli_crosscheck.register(sub, _circuit_args)
    cli_bench.register(sub, _circuit_args)
    from pdnn_circuit.cli import fmu as fmu_cli
    fmu_cli.register(sub, _circuit_args)
    from pdnn_circuit.cli import modelica as cli_modelica
    from pdnn_circuit.cli import peer as cli_peer
    from pdnn_circuit.cli import spice as cli_spice

    cli_peer.register(sub, _circuit_args)
    cli_spice.register(sub, _circuit_args)
    cli_modelica.register(sub, _circuit_args)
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
            with _JsonStdout():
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

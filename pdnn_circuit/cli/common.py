"""What every ``pdnn-circuit`` command shares: exit codes, usage errors, argument types,
the problem loader, JSON output, progress and logging switches.

Each command group (:mod:`~pdnn_circuit.cli.solve`, :mod:`~pdnn_circuit.cli.circuit`,
:mod:`~pdnn_circuit.cli.loop`, ...) imports only this module and the layers below the CLI;
:mod:`pdnn_circuit.cli.main` builds the parser from their ``register`` functions and runs
the command.

Exit codes: :data:`EXIT_OK` (0) success; :data:`EXIT_INPUT` (2) invalid input or usage (one
line on stderr, no traceback); :data:`EXIT_TOLERANCE` (3) computed but did not meet its
tolerance (not settled, infeasible, unbounded, disagree).
"""

from __future__ import annotations

import argparse
import json
import logging
import math
import sys

__all__ = ["EXIT_OK", "EXIT_INPUT", "EXIT_TOLERANCE", "UsageError", "Parser", "JsonStdout", "emit_json",
           "fmt_vec", "log", "pos_float", "finite_float", "pos_int", "nonneg_int", "output_args",
           "want_progress", "circuit_args", "engine_args", "engine_from_args", "engine_line", "programming_args", "problem_args", "problem_from_args",
           "load_problem_file", "check_mpc_size", "check_t_end", "prediction_arg"]

log = logging.getLogger("pdnn_circuit")
"""The package's logger; the CLI routes it to stderr (``-v``: info, ``-vv``: debug)."""

EXIT_OK = 0
"""Exit code: success."""
EXIT_INPUT = 2
"""Exit code: invalid input or usage (one line on stderr, no traceback)."""
EXIT_TOLERANCE = 3
"""Exit code: computed, but the result did not meet its tolerance."""


class UsageError(Exception):
    """Invalid command-line usage or input: the CLI prints its message as one line on
    stderr and exits with :data:`EXIT_INPUT` (2). Start the message with the flag it is
    about (``"--example: unknown example 'x' ..."``)."""


class Parser(argparse.ArgumentParser):
    """The CLI's argument parser: a usage error raises :class:`UsageError` (one line, exit 2)
    instead of printing the usage and exiting.

    Attributes
    ----------
    arguments : list of argparse.Action — every argument added, in order
    commands : dict — subcommand name -> its :class:`Parser` (after ``add_subparsers``)
    """

    def __init__(self, *args, **kwargs):
        self.arguments = []
        self.commands = {}
        super().__init__(*args, **kwargs)

    def add_argument(self, *args, **kwargs):
        action = super().add_argument(*args, **kwargs)
        self.arguments.append(action)
        return action

    def add_subparsers(self, **kwargs):
        sub = super().add_subparsers(**kwargs)
        self.commands = sub.choices
        return sub

    def error(self, message):  # one clear line, exit 2
        raise UsageError(f"{self.prog}: {message} (see --help)")


class JsonStdout:
    """While a ``--json`` command runs, whatever else is written to standard output — by
    Python code, or at the C level by a library (LAPACK's ``DLASCL`` lines, a solver's
    banner) — goes to standard error; the one JSON object (:func:`emit_json`) is held back
    and written to the real standard output when the command ends. So ``--json`` prints
    exactly one object. A context manager; :attr:`active` is the one in force, if any."""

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
        JsonStdout.active = self
        return self

    def __exit__(self, *exc):
        import os

        JsonStdout.active = None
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


def emit_json(obj) -> None:
    """Print ``obj`` as the command's one JSON object (numpy values converted by
    :func:`pdnn_circuit.core.solution.jsonable`; NaN and ±inf as ``null``).

    Inside :class:`JsonStdout` the text is held until the command ends; a second object
    is a ``RuntimeError``."""
    from pdnn_circuit.core.solution import jsonable

    text = json.dumps(jsonable(obj), allow_nan=False) + "\n"
    guard = JsonStdout.active
    if guard is None:
        sys.stdout.write(text)
    elif guard.pending is not None:
        raise RuntimeError("a --json command emitted a second JSON object")
    else:
        guard.pending = text


def fmt_vec(v, prec=6) -> str:
    """A vector as ``[x1, x2, ...]`` with ``prec`` significant digits (text output)."""
    return "[" + ", ".join(f"{x:.{prec}g}" for x in v) + "]"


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


# ------------------------------------------------------------- the circuit
def circuit_args(p, default: str = "ideal") -> None:
    """Add ``--circuit`` (a preset name or a TOML file; default ``default``) and ``--seed``."""
    p.add_argument("--circuit", default=default, metavar="ideal|typical|analog-multiplier|FILE.toml",
                   help=f"circuit specification: a preset name or a TOML file (default: {default})")
    p.add_argument("--seed", type=nonneg_int, default=0, help="seed of the sampled component values (default 0)")


ENGINE_HELP = ("what runs a board: auto (default) the compiled circuit core when a C compiler is found "
               "($CC, else gcc), else the numpy model; compiled; numpy (the reference; docs/engines.md)")


def engine_args(p, help_extra: str = "") -> None:
    """Add ``--engine auto|compiled|numpy`` (:func:`pdnn_circuit.native.engine.resolve_engine`);
    the older names ``kernel`` (compiled) and ``emulator`` (numpy) are accepted too."""
    from pdnn_circuit.native.engine import ENGINE_ALIASES, ENGINES

    p.add_argument("--engine", choices=ENGINES + tuple(ENGINE_ALIASES), default="auto",
                   metavar="{" + ",".join(ENGINES) + "}", help=ENGINE_HELP + help_extra)


def engine_from_args(args):
    """The :class:`~pdnn_circuit.native.engine.Engine` of ``--engine``; ``ValueError`` naming
    the flag when it cannot run (``compiled`` without a C compiler)."""
    from pdnn_circuit.native.engine import resolve_engine

    try:
        return resolve_engine(getattr(args, "engine", "auto"))
    except ValueError as exc:
        raise ValueError(f"--engine: {str(exc).removeprefix('engine: ')}") from None


def engine_line(eng: dict) -> str:
    """The text output's line about the engine (:meth:`~pdnn_circuit.native.engine.Engine.to_dict`)."""
    return f"engine       {eng['name']} ({eng['reason']})"


def programming_args(p) -> None:
    """Add ``--programming scaled|raw``: how a command programs its circuit's multipliers
    (:func:`pdnn_circuit.circuit.board.lower`)."""
    from pdnn_circuit.circuit.board import PROGRAMMINGS

    p.add_argument("--programming", choices=PROGRAMMINGS, default="scaled",
                   help="scaled: program the equilibrated problem, every weight within multiplier.range, and "
                        "unscale the output (default); raw: the problem as posed (a weight beyond the range is "
                        "an error)")


def check_t_end(t_end, circuit) -> None:
    """Refuse a ``--t-end`` (circuit seconds) above the work limit ``MAX_T_LAMBDA`` (in λ of
    the circuit specification ``circuit``); ``None`` passes."""
    if t_end is None:
        return
    from pdnn_circuit.circuit.spec import get_spec
    from pdnn_circuit.core import limits

    lam = get_spec(circuit).lam
    limits.check("MAX_T_LAMBDA", t_end / lam, f"--t-end {t_end:g} s = {t_end / lam:.3g} λ (λ = {lam:g} s)",
                 unit=" λ")


# ------------------------------------------------------------- the problem
def prediction_arg(p, default: str = "condensed") -> None:
    """Add ``--prediction paper|condensed``: which prediction matrix G the MPC QPs use
    (:mod:`pdnn_circuit.loop.mpc`). The parsed value is ``None`` when the flag is not given;
    ``default`` only names, in the help, what applies then."""
    from pdnn_circuit.loop.mpc import PREDICTIONS

    p.add_argument("--prediction", choices=PREDICTIONS, default=None,
                   help=f"MPC prediction: condensed (exact for the linear error model) or paper (the paper's "
                        f"printed G, whose lateral-error rows are zero: no lateral correction); default {default}")


def problem_args(p, *, default: str | None = "paper-circle", show_horizons: bool = True) -> None:
    """Add the problem flags every problem-taking command shares.

    ``QP.npz`` (positional) or its synonym ``--qp FILE.npz``: a problem file;
    ``--example NAME``: a built-in MPC problem, whose horizons ``--N`` and ``--Nu`` and
    prediction ``--prediction`` set.
    :func:`problem_from_args` reads them.

    Parameters
    ----------
    p : argparse.ArgumentParser — the command's parser
    default : str or None — the example used when no problem is given; ``None``: a problem
        must be given
    show_horizons : bool — the problem's description names an example's horizons even when
        they are the defaults (``"example paper-circle (N = 3, Nu = 2)"``)
    """
    from pdnn_circuit.loop.examples import EXAMPLES
    from pdnn_circuit.loop.mpc import PAPER_CIRCLE

    p.add_argument("qp", nargs="?", metavar="QP.npz",
                   help="problem file (.npz with W, c and optionally E, b, lb, ub, Aeq, beq, constant)")
    p.add_argument("--qp", dest="qp_file", metavar="FILE.npz", default=None, help="the same as QP.npz")
    p.add_argument("--example", metavar="NAME", default=None,
                   help="built-in MPC problem: " + ", ".join(EXAMPLES) +
                   (f" (default {default})" if default else ""))
    p.add_argument("--N", type=pos_int, default=None,
                   help=f"prediction horizon of the MPC example (default {PAPER_CIRCLE.N})")
    p.add_argument("--Nu", type=pos_int, default=None,
                   help=f"control horizon of the MPC example (default {PAPER_CIRCLE.Nu}, at most --N)")
    prediction_arg(p)
    p.set_defaults(problem_default=default, problem_show_horizons=show_horizons)


def problem_from_args(args):
    """The QP the :func:`problem_args` flags name, and a one-line description of it.

    Returns
    -------
    qp : QP
    source : str — the file name, or ``"example NAME"`` (with ``" (N = .., Nu = ..)"`` when
        horizons were given or the command shows them, and ``"paper prediction"`` in the
        parentheses with ``--prediction paper``)

    Raises
    ------
    UsageError — conflicting or missing flags, an unknown example, ``--Nu`` > ``--N`` (exit 2,
        naming the flag)
    ValueError — an unreadable problem file (naming it) or a problem above the work limits
    """
    from dataclasses import replace

    from pdnn_circuit.loop.examples import EXAMPLES, mpc_example
    from pdnn_circuit.loop.mpc import PAPER_CIRCLE, PAPER_LANE_CHANGE

    qp_pos, qp_file = getattr(args, "qp", None), getattr(args, "qp_file", None)
    N, Nu, example = getattr(args, "N", None), getattr(args, "Nu", None), getattr(args, "example", None)
    pred = getattr(args, "prediction", None)
    if qp_pos and qp_file:
        raise UsageError("--qp: give the problem file once, as QP.npz or as --qp FILE.npz")
    path = qp_pos or qp_file
    if path:
        if example:
            raise UsageError("--example: give a problem file (QP.npz or --qp) or --example, not both")
        for flag, v in (("--N", N), ("--Nu", Nu)):
            if v is not None:
                raise UsageError(f"{flag}: sets a horizon of an --example, not of a problem file (QP.npz or --qp)")
        if pred is not None:
            raise UsageError("--prediction: sets the prediction of an --example, not of a problem file "
                             "(QP.npz or --qp)")
        return load_problem_file(path), path
    name = example or getattr(args, "problem_default", None)
    if not name:
        raise UsageError("give a problem: QP.npz, --qp FILE.npz or --example NAME")
    if name not in EXAMPLES:
        raise UsageError(f"--example: unknown example {name!r} (choose from {', '.join(EXAMPLES)})")
    base = PAPER_CIRCLE if name == "paper-circle" else PAPER_LANE_CHANGE
    base = replace(base, prediction=pred or base.prediction)
    tag = "" if base.prediction == "condensed" else f"{base.prediction} prediction"
    if N is None and Nu is None and not getattr(args, "problem_show_horizons", True):
        return mpc_example(name, base).qp, f"example {name}" + (f" ({tag})" if tag else "")
    N = N if N is not None else base.N
    Nu = Nu if Nu is not None else min(base.Nu, N)
    if Nu > N:
        raise UsageError(f"--Nu: control horizon {Nu} exceeds the prediction horizon --N {N}")
    check_mpc_size(N, Nu, f"--N {N} --Nu {Nu}")
    cfg = replace(base, N=N, Nu=Nu)
    return mpc_example(name, cfg).qp, f"example {name} (N = {cfg.N}, Nu = {cfg.Nu}{', ' + tag if tag else ''})"


def load_problem_file(path):
    """:func:`~pdnn_circuit.core.qp.load_qp`, with the file named in every error it raises."""
    from pdnn_circuit.core.qp import load_qp

    try:
        return load_qp(path)
    except (ValueError, TypeError, KeyError, IndexError, EOFError) as exc:
        text = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
        raise ValueError(text if str(path) in text else f"{path}: {text}") from None


def check_mpc_size(N, Nu, what, limit="MAX_K"):
    """Refuse MPC horizons whose QP would exceed the work limit ``limit`` (k ≤ 6N + 6N_u)."""
    from pdnn_circuit.core import limits

    limits.check(limit, limits.mpc_k(N, Nu), f"{what}: the MPC QP has k = {limits.mpc_k(N, Nu)} neurons, which")

"""CLI command ``crosscheck``: the emulator against rumoca or ngspice."""

from __future__ import annotations

import argparse

from pdnn_circuit.cli import common
from pdnn_circuit.crosscheck.common import DEFAULT_MAX_WALL

__all__ = ["register"]

_EPILOG = """\
Exports the circuit (the same netlist and board the emulator runs), runs the tool,
runs the emulator, and compares the integrator outputs: the final states within
--final-tol, and the whole trajectory inside the emulator's tube (values widened by
the tube's value band, times by its time band).

Each simulation (the tool's and the emulator's) must reach --t-end within --max-wall
seconds of wall time; one that does not (an oscillating board runs slowly) ends the
command with exit 3 and the reason: there is then no verdict.

examples:
  pdnn-circuit crosscheck --tool ngspice
  pdnn-circuit crosscheck --tool rumoca --circuit typical --t-end 3e-5 --max-wall 120
  pdnn-circuit crosscheck --tool rumoca --circuit typical --json
  pdnn-circuit crosscheck --tool ngspice problem.npz --seed 3        (or --qp problem.npz)

exit codes: 0 agree; 2 invalid input or tool missing; 3 disagree, or a simulation did not finish
"""


def _cmd_crosscheck(args) -> int:
    import sys

    from pdnn_circuit.cli.common import EXIT_INPUT, EXIT_OK, EXIT_TOLERANCE, emit_json, problem_from_args, want_progress
    from pdnn_circuit.crosscheck.common import ToolMissing, Unfinished

    common.check_t_end(args.t_end, args.circuit)
    qp, source = problem_from_args(args)
    if want_progress(args):
        sys.stderr.write(f"crosscheck: exporting the circuit of {source}, running {args.tool} and the emulator ...\n")
    kw = dict(circuit=args.circuit, seed=args.seed, max_wall=args.max_wall, programming=args.programming,
              engine=common.engine_from_args(args))
    if args.t_end is not None:
        kw["t_end"] = args.t_end
    if args.final_tol is not None:
        kw["final_tol"] = args.final_tol
    try:
        if args.tool == "ngspice":
            from pdnn_circuit.crosscheck.ngspice import crosscheck_ngspice as check
        else:
            from pdnn_circuit.crosscheck.rumoca import crosscheck_rumoca as check
        res = check(qp, **kw)
    except ToolMissing as exc:
        print(f"pdnn-circuit: error: {exc}", file=sys.stderr)
        return EXIT_INPUT
    except Unfinished as exc:
        if args.json:
            emit_json({"tool": args.tool, "agrees": None, "finished": False, "reason": str(exc), "source": source})
        else:
            print(f"pdnn-circuit: crosscheck: no verdict: {exc}", file=sys.stderr)
        return EXIT_TOLERANCE
    code = EXIT_OK if res.agrees else EXIT_TOLERANCE
    if args.json:
        emit_json(dict(res.to_dict(), source=source))
        return code
    print(f"problem      {source}, k = {res.k}, circuit {args.circuit} (seed {args.seed})")
    print(f"tool         {res.tool}: {res.tool_wall_time_s:.3g} s wall; emulator {res.emulator_wall_time_s:.3g} s "
          f"({res.extra['engine']['name']} engine)")
    print(f"final        max |d_tool − d_emulator| = {res.final_max_abs_diff:.3g} (tolerance {res.final_tol:g})")
    print(f"tube         {res.tube_violations} violations (value band {res.value_tol:g}, time band {res.time_tol:g} s)")
    print(f"verdict      {'agree' if res.agrees else 'DISAGREE'}")
    return code


def register(sub, circuit_args=common.circuit_args) -> None:
    """Add the ``crosscheck`` subcommand to the subparsers ``sub``."""
    p = sub.add_parser("crosscheck", help="compare the emulator with rumoca or ngspice", epilog=_EPILOG,
                       formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--tool", required=True, choices=("rumoca", "ngspice"), help="independent simulator")
    common.problem_args(p)
    p.add_argument("--final-tol", type=common.pos_float, help="tolerance on the final states (problem units)")
    p.add_argument("--t-end", type=common.pos_float, metavar="S",
                   help="circuit seconds to simulate (default: from the settling time, see the tool's docs)")
    p.add_argument("--max-wall", type=common.pos_float, metavar="S", default=DEFAULT_MAX_WALL,
                   help=f"wall-time budget of each simulation, s (default {DEFAULT_MAX_WALL:g})")
    circuit_args(p)
    common.engine_args(p)
    common.programming_args(p)
    p.add_argument("--json", action="store_true", help="print one JSON object")
    common.output_args(p)
    p.set_defaults(func=_cmd_crosscheck)

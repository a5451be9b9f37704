"""CLI command ``bench``: the benchmark suite (see :mod:`pdnn_circuit.bench.suite`)."""

from __future__ import annotations

import argparse

from pdnn_circuit.cli import common

__all__ = ["register"]

_EPILOG = """\
Measures, in one process run and on the same QPs, DAQP, OSQP (cold and warm), SLSQP,
the Python emulator (ideal, typical), the compiled circuit (FMU), the closed loop and
Monte Carlo throughput; prints medians and ratios to the baselines of the same run,
and the speed targets. --quick is a small version for CI (it judges no target).

examples:
  pdnn-circuit bench --quick
  pdnn-circuit bench --json-out bench.json --plot scaling.png
"""


def _cmd_bench(args) -> int:
    import json

    from pdnn_circuit.bench.suite import run_bench
    from pdnn_circuit.cli.common import EXIT_OK, emit_json, want_progress

    from pdnn_circuit.core.atomic import out_file

    for flag, path in (("--plot", args.plot), ("--json-out", args.json_out)):
        if path:
            out_file(path, flag)
    res = run_bench(quick=args.quick, progress=want_progress(args), fmu=not args.no_fmu)
    if args.plot:
        res.plot(args.plot)
    if args.json_out:
        from pdnn_circuit.core.atomic import atomic_write

        with atomic_write(args.json_out) as fh:
            json.dump(res.to_dict(), fh, indent=1)
    if args.json:
        emit_json(res.to_dict())
    else:
        print(res.table())
    return EXIT_OK


def register(sub, circuit_args=common.circuit_args) -> None:
    """Add the ``bench`` subcommand to the subparsers ``sub``."""
    p = sub.add_parser("bench", help="benchmark the circuit against digital QP solvers", epilog=_EPILOG,
                       formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--quick", action="store_true", help="small, fast version (CI)")
    p.add_argument("--no-fmu", action="store_true", help="skip the compiled (FMU) measurements")
    p.add_argument("--plot", metavar="FILE.png", help="scaling plot (time per QP vs k, log-log)")
    p.add_argument("--json-out", metavar="FILE.json", help="also write the JSON result to a file")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    common.output_args(p)
    p.set_defaults(func=_cmd_bench)

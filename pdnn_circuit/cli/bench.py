"""CLI command ``bench``: the benchmark suite (see :mod:`pdnn_circuit.bench.suite`)."""

from __future__ import annotations

import argparse

from pdnn_circuit.cli import common

__all__ = ["register"]

_EPILOG = """\
Measures, in one process run and on the same QPs, DAQP, OSQP (cold and warm), SLSQP,
the Python emulator (ideal, typical), the compiled circuit (FMU), the closed loop and
Monte Carlo throughput; prints medians and ratios to the baselines of the same run,
and the speed targets with, for each one missed, what bounds it (a measured profile).
--quick is a small version for CI (it judges no target). --sections runs a subset
(paper, scaling, loop, mc). --doc FILE.md writes one full run into the document between
its markers <!-- bench-run-start/end --> and <!-- bench-targets-start/end -->.

examples:
  pdnn-circuit bench --quick
  pdnn-circuit bench --sections paper,mc
  pdnn-circuit bench --json-out bench.json --plot scaling.png --doc docs/performance.md
"""


def _cmd_bench(args) -> int:
    import json

    from pdnn_circuit.bench.suite import run_bench
    from pdnn_circuit.cli.common import EXIT_OK, emit_json, want_progress

    from pdnn_circuit.core.atomic import out_file

    from pdnn_circuit.bench.doc import check_doc, update_doc
    from pdnn_circuit.bench.suite import SECTIONS

    for flag, path in (("--plot", args.plot), ("--json-out", args.json_out)):
        if path:
            out_file(path, flag)
    sections = SECTIONS
    if args.sections is not None:
        sections = tuple(x.strip() for x in args.sections.split(",") if x.strip())
        bad = [x for x in sections if x not in SECTIONS]
        if bad or not sections:
            raise ValueError(f"--sections: expected a comma-separated subset of {','.join(SECTIONS)}, "
                             f"got {args.sections!r}")
    if args.doc:
        if args.quick or args.no_fmu or set(sections) != set(SECTIONS):
            raise ValueError("--doc: the document takes one full run (no --quick, --no-fmu or --sections)")
        check_doc(args.doc)
    res = run_bench(quick=args.quick, progress=want_progress(args), fmu=not args.no_fmu, sections=sections)
    if args.doc:
        update_doc(args.doc, res)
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
    p.add_argument("--sections", metavar="LIST", help="comma-separated sections to run: paper, scaling, loop, mc "
                   "(default: all)")
    p.add_argument("--doc", metavar="FILE.md", help="write the run (text table and targets) into FILE.md between "
                   "its bench-run and bench-targets markers (a full run only)")
    p.add_argument("--plot", metavar="FILE.png", help="scaling plot (time per QP vs k, log-log)")
    p.add_argument("--json-out", metavar="FILE.json", help="also write the JSON result to a file")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    common.output_args(p)
    p.set_defaults(func=_cmd_bench)

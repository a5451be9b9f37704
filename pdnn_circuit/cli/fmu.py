"""``pdnn-circuit export-fmu``: the CLI subcommand of the FMU exporter.

Registered from :func:`pdnn_circuit.cli.main.build_parser` through :func:`register`.
"""

from __future__ import annotations

import argparse
import sys

from pdnn_circuit.cli import common
from pdnn_circuit.cli.common import output_args, pos_float, problem_args, problem_from_args

__all__ = ["register"]

_EPILOG = """\
The FMU runs the very circuit the emulator runs (same netlist, same sampled component
values for the seed). Inputs M[i,j], p[i], lo[i], hi[i] (problem units; |x| >= 1e30
means infinite thresholds; FMI 3: the arrays M, p, lo, hi) start at the exported
problem's values; outputs d[i] (FMI 3: the array d), residual, settled, settle_time.
Needs gcc.

examples:
  pdnn-circuit export-fmu -o pdnn.fmu                        paper circle QP, N = 3, Nu = 2, ideal
  pdnn-circuit export-fmu --N 5 --Nu 3 --circuit typical --seed 2 -o pdnn.fmu
  pdnn-circuit export-fmu problem.npz --sparse -o pdnn.fmu --json     (or --qp problem.npz)
  pdnn-circuit export-fmu --fmi 3 --circuit typical -o pdnn3.fmu     FMI 3.0, array variables
"""


def register(sub, circuit_args=common.circuit_args) -> None:
    """Add the ``export-fmu`` subcommand to the subparsers ``sub``."""
    p = sub.add_parser("export-fmu", help="export the circuit as an FMI 2.0 or 3.0 co-simulation FMU",
                       epilog=_EPILOG, formatter_class=argparse.RawDescriptionHelpFormatter)
    problem_args(p)
    p.add_argument("--fmi", type=int, choices=(2, 3), default=2,
                   help="FMI version: 2 (scalar variables, binaries/linux64) or 3 (arrays, binaries/x86_64-linux, "
                        "buildDescription.xml); default 2. For large k use 3: FMI 2 has k² scalar inputs, "
                        "which fmpy's validate_fmu checks at ~3 ms each (6 min at k = 360)")
    p.add_argument("--sparse", action="store_true", help="prune structurally-zero multipliers")
    p.add_argument("--tol", type=pos_float, default=1e-6, help="start value of the settling tolerance (default 1e-6)")
    p.add_argument("--lambda", dest="lam", type=pos_float, default=None, metavar="SECONDS",
                   help="integrator time constant (default: the circuit's, 1e-6 s)")
    p.add_argument("--model-identifier", default="PDNNCircuit", help="C name of the binary (default PDNNCircuit)")
    circuit_args(p)
    common.programming_args(p)
    p.add_argument("-o", "--output", required=True, metavar="FILE.fmu",
                   help="FMU to write (replaced atomically; its folder must exist)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    output_args(p, progress=False)
    p.set_defaults(func=_cmd_export_fmu)


def _cmd_export_fmu(args) -> int:
    from pdnn_circuit.cli.common import EXIT_INPUT, EXIT_OK, emit_json
    from pdnn_circuit.export.fmu.writer import export_fmu

    from pdnn_circuit.core.atomic import out_file

    out_file(args.output, "-o/--output")
    qp, source = problem_from_args(args)
    try:
        res = export_fmu(qp, args.output, fmi_version=args.fmi, circuit=args.circuit, seed=args.seed,
                         sparse=args.sparse, tol=args.tol, lam=args.lam,
                         model_identifier=args.model_identifier, programming=args.programming)
    except RuntimeError as exc:
        print(f"pdnn-circuit: error: {str(exc).splitlines()[0]}", file=sys.stderr)
        return EXIT_INPUT
    from pdnn_circuit.cli.design import stability_warnings

    warnings = stability_warnings(qp, res.spec, lam=args.lam, seed=res.seed, sparse=res.sparse,
                                         kappa=res.kappa)
    if args.json:
        out = res.to_dict()
        out["source"] = source
        out["warnings"] = warnings
        emit_json(out)
        return EXIT_OK
    token = "guid" if res.fmi_version == 2 else "instantiationToken"
    print(f"wrote {res.path}: FMI {res.fmi_version} co-simulation, {res.model_identifier}, {token} {res.guid}")
    print(f"circuit {res.spec.name}, seed {res.seed}, k = {res.k} neurons (n = {res.n}), "
          f"kappa = {res.kappa:.6g} V/unit, {'sparse' if res.sparse else 'dense'}; from {source}")
    return EXIT_OK

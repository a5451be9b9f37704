"""``pdnn-circuit export-modelica``: the CLI subcommand of the Modelica exporter.

Registered from :func:`pdnn_circuit.cli.main.build_parser` through :func:`register`.
"""

from __future__ import annotations

import argparse

from pdnn_circuit.cli import common as cli

__all__ = ["register"]

_EPILOG = """\
Writes DIR/PDNNCircuit/ (the component package: Integrator, Limiter, Multiplier,
Summer), DIR/<MODEL>.mo (the complete circuit of the QP, its data and the board's
sampled component values as parameters; volts, physical seconds) and
DIR/simulate_<MODEL>.mos (an OpenModelica script). The model is rendered from the very
objects the emulator runs. Simulate it with rumoca:
  python -c "import rumoca; m = rumoca.Session(roots=['DIR']).load('DIR/MODEL.mo', model='MODEL'); \\
             r = m.simulate(t=(0, T_END), dt=T_END/1000)"

examples:
  pdnn-circuit export-modelica -o out                       paper circle QP, N = 3, Nu = 2, ideal
  pdnn-circuit export-modelica --N 5 --Nu 3 --circuit typical --seed 2 -o out
  pdnn-circuit export-modelica problem.npz --sparse -o out --json      (or --qp problem.npz)
"""


def register(sub, circuit_args=cli.circuit_args) -> None:
    """Add the ``export-modelica`` subcommand to the subparsers ``sub``."""
    p = sub.add_parser("export-modelica", help="export the circuit as a Modelica model (package PDNNCircuit)",
                       epilog=_EPILOG, formatter_class=argparse.RawDescriptionHelpFormatter)
    cli.problem_args(p)
    p.add_argument("--sparse", action="store_true", help="the sparse netlist's board (pruned multipliers)")
    p.add_argument("--name", default=None, help="Modelica model name (default PDNN_k<k>_<circuit>_seed<seed>)")
    p.add_argument("--t-end", dest="t_end", type=cli.pos_float, default=None, metavar="SECONDS",
                   help="stop time of the experiment annotation (default 1.5 x the ideal settling time)")
    circuit_args(p)
    cli.programming_args(p)
    p.add_argument("-o", "--output", required=True, metavar="DIR",
                   help="directory to write (created if missing, its parent must exist; each file replaced "
                        "atomically)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    cli.output_args(p, progress=False)
    p.set_defaults(func=_cmd_export_modelica)


def _cmd_export_modelica(args) -> int:
    from pdnn_circuit.cli.common import EXIT_OK, emit_json
    from pdnn_circuit.export.modelica import export_modelica

    import re

    if args.name is not None and not re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*", args.name):
        raise cli.UsageError(f"--name: a Modelica model name is a letter or _ followed by letters, digits "
                             f"or _, got {args.name!r}")

    from pdnn_circuit.core.atomic import out_dir

    out_dir(args.output, "-o/--output")
    qp, source = cli.problem_from_args(args)
    cli.check_t_end(args.t_end, args.circuit)
    res = export_modelica(qp, args.output, circuit=args.circuit, seed=args.seed, sparse=args.sparse,
                          name=args.name, t_end=args.t_end, programming=args.programming)
    if args.json:
        out = res.to_dict()
        out.update(source=source, programming=args.programming)
        emit_json(out)
        return EXIT_OK
    print(f"wrote {res.model_path} (model {res.name}) and the package {res.package_dir}")
    print(f"circuit {res.circuit}, seed {res.seed}, k = {res.k} neurons (n = {res.n}), "
          f"kappa = {res.kappa:.6g} V/unit, {'sparse' if res.sparse else 'dense'}, "
          f"stop time {res.t_end:.6g} s; from {source}")
    return EXIT_OK

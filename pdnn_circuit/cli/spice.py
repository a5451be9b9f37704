"""``pdnn-circuit export-spice``: write the circuit as an ngspice deck.

Registered from :func:`pdnn_circuit.cli.main.build_parser` through :func:`register`.
"""

from __future__ import annotations

import argparse

from pdnn_circuit.cli import common as cli

__all__ = ["register"]

_EPILOG = """\
The deck renders the very circuit the emulator runs (same netlist, same sampled
component values for the seed, same signal scale): B sources for the multipliers,
summers and limiters, 1 F capacitors charged by B current sources for the integrators
(and for band-limited summers), with rails, offsets, gain errors, knee, leak and slew
included. Its .control block runs the .tran and writes the integrator outputs
v(d_1) ... v(d_k) (volts; divide by kappa for problem units) to pdnn_spice.out.

examples:
  pdnn-circuit export-spice -o deck.cir                       paper circle QP, ideal
  pdnn-circuit export-spice --circuit typical --seed 2 --sparse -o deck.cir --json
  pdnn-circuit export-spice --N 5 --Nu 3 -o deck.cir && ngspice -b deck.cir
  pdnn-circuit export-spice qp.npz --sparse -o deck.cir         a QP file (or --qp qp.npz)
"""


def register(sub, circuit_args=cli.circuit_args) -> None:
    """Add the ``export-spice`` subcommand to the subparsers ``sub``."""
    p = sub.add_parser("export-spice", help="export the circuit as an ngspice deck",
                       epilog=_EPILOG, formatter_class=argparse.RawDescriptionHelpFormatter)
    cli.problem_args(p)
    p.add_argument("--sparse", action="store_true", help="prune structurally-zero multipliers")
    p.add_argument("--t-end", dest="t_end", type=cli.pos_float, default=None, metavar="S",
                   help="transient stop time, s (default: 2x the emulator's settling time; "
                        "at most MAX_T_LAMBDA lambda)")
    p.add_argument("--max-step", dest="max_step", type=cli.pos_float, default=None, metavar="S",
                   help="maximum time step, s (default lambda/10)")
    p.add_argument("--tol", type=cli.pos_float, default=1e-6,
                   help="settling tolerance behind the default stop time (default 1e-6)")
    circuit_args(p)
    cli.programming_args(p)
    p.add_argument("-o", "--output", required=True, metavar="deck.cir",
                   help="deck to write (replaced atomically; its folder must exist)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    cli.output_args(p, progress=False)
    p.set_defaults(func=_cmd_export_spice)


def _cmd_export_spice(args) -> int:
    from pdnn_circuit.cli.common import EXIT_OK, UsageError, emit_json
    from pdnn_circuit.export.spice import export_deck

    for flag, v in (("--t-end", args.t_end), ("--max-step", args.max_step)):
        if v is not None and not (v > 0 and v < float("inf")):
            raise UsageError(f"{flag}: must be a finite time > 0 s, got {v:g}")
    if not (args.tol > 0):
        raise UsageError(f"--tol: must be > 0, got {args.tol:g}")
    from pdnn_circuit.core.atomic import atomic_write, out_file

    out_file(args.output, "-o/--output")
    qp, source = cli.problem_from_args(args)
    cli.check_t_end(args.t_end, args.circuit)
    deck = export_deck(qp, circuit=args.circuit, seed=args.seed, sparse=args.sparse, t_end=args.t_end,
                       tol=args.tol, max_step=args.max_step, programming=args.programming)
    with atomic_write(args.output) as fh:
        fh.write(deck.text)
    if args.json:
        out = deck.to_dict()
        out.update(path=args.output, source=source, seed=args.seed, sparse=args.sparse,
                   output_nodes=deck.nodes, programming=deck.board.programming,
                   max_abs_weight=deck.board.max_abs_weight)
        emit_json(out)
        return EXIT_OK
    print(f"wrote {args.output}: ngspice deck, {deck.text.count(chr(10))} lines; from {source}")
    print(f"circuit {deck.model.real.spec.name}, seed {args.seed}, k = {deck.k} neurons (n = {deck.n}), "
          f"kappa = {deck.kappa:.6g} V/unit, {'sparse' if args.sparse else 'dense'}; "
          f".tran to {deck.t_end:.4g} s, max step {deck.max_step:.3g} s")
    print(f"run: ngspice -b {args.output}   (writes pdnn_spice.out: time, v(d_1) ... v(d_{deck.k}))")
    return EXIT_OK

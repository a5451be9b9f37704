"""CLI commands on the circuit: ``report``, ``simulate``, ``montecarlo``.

Registered into ``pdnn-circuit`` by :func:`register` (called from
:func:`pdnn_circuit.cli.main.build_parser`). Exit codes follow :mod:`pdnn_circuit.cli.common`:

* ``report``: 0.
* ``simulate``: 0 when the circuit is quiescent at the end of the run (settled), 3 when
  it is not (``--t-end`` too short, budget spent, diverged).
* ``montecarlo``: 0 when the run completed — the fraction of instances that settled is
  a *result* (``settled_fraction``), not a failure of the command; 3 only when no
  instance settled at all. The closed-loop mode (``--scenario``,
  :mod:`pdnn_circuit.cli.loop_montecarlo`): 3 when some board could not be judged.

Invalid input (bad circuit TOML, unknown nets, bad ranges) gives exit 2 with one line
naming the offending key.
"""

from __future__ import annotations

import argparse
import sys

from pdnn_circuit.cli import common as cli

__all__ = ["register"]

_EPILOG_REPORT = """\
Counts for the paper's circle MPC QP with horizons (N, Nu): the paper's k integrators,
k limiters, 2k² multipliers, 5k summers and 7k + 2k² operations (k = 6Nu + 6N), the
traditional-QP count N⁴ + N + (6Nu+6N)Nu² + (7Nu+6N)³, and the counts of the built
dense and sparse netlists. Netlist operations count inputs − 1 additions per summer.

examples:
  pdnn-circuit report --N 3 --Nu 2
  pdnn-circuit report --N 3 --Nu 2 --json
  pdnn-circuit report --Nu 2 --sweep 3:30 --plot counts.png
  pdnn-circuit report --circuit analog-multiplier      (the parts and values of a spec)
"""

_EPILOG_SIMULATE = """\
Runs the netlist's transient from d = 0 to --t-end (default: twice the settling time)
and records the chosen nets: d (integrators), Md, s, g (limiter outputs), e, MTe, r,
'all', or names such as d[1],e[3]. The CSV has a time column t_s (circuit seconds)
and the nets in problem units; its last row is the circuit's equilibrium (the value
`solve` reports on the same circuit and seed, to the settling tolerance).

examples:
  pdnn-circuit simulate --example paper-circle --circuit typical --csv d.csv --plot fig6.png
  pdnn-circuit simulate qp.npz --nets d[1],d[2],e[1] --t-end 5e-5 --json
  pdnn-circuit simulate --example paper-circle --nets all --csv all.csv

A board that oscillates or diverges is reported unstable (status, JSON "instability":
kind, frequency, growth rate) and still run to t_end; without --t-end the run shows
twice the time it took to judge it, and at least four periods of its mode.

exit codes: 0 settled, 2 invalid input, 3 not quiescent at t_end (or unstable)
"""

_EPILOG_MC = """\
Samples --samples circuit instances (component tolerances of --circuit, seeded by
--seed) and runs each on the QP: distribution of the solution error ‖u − u*‖∞ against
the ideal optimum, of the settling time, and the fraction that settled within the
budget. A progress bar is shown on stderr (not with --json). A board that oscillates
or diverges ends early and is counted in unstable_count (the numpy engine).

examples:
  pdnn-circuit montecarlo --example paper-circle --circuit typical --samples 200 --json
  pdnn-circuit montecarlo --N 5 --Nu 2 --circuit typical --samples 1000 --plot mc.png
  pdnn-circuit montecarlo qp.npz --circuit board.toml --samples 500 --seed 7

exit codes: 0 ran (see settled_fraction), 2 invalid input, 3 no instance settled
"""


def _check_outputs(args, *names) -> None:
    """Refuse an output file (``--csv``, ``--plot``) whose folder does not exist, before the run."""
    from pdnn_circuit.core.atomic import out_file

    for name in names:
        if getattr(args, name, None):
            out_file(getattr(args, name), f"--{name}")


# ---------------------------------------------------------------------- report
def _cmd_report(args) -> int:
    from pdnn_circuit.core import limits
    from pdnn_circuit.studies.report import complexity_report, complexity_sweep, parse_range

    _check_outputs(args, "plot")
    if args.Nu > args.N:
        raise cli.UsageError(f"--Nu: control horizon {args.Nu} exceeds the prediction horizon --N {args.N}")
    cli.check_mpc_size(args.N, args.Nu, f"report --N {args.N} --Nu {args.Nu}", limit="MAX_REPORT_K")
    sweep_range = None
    if args.sweep:
        a, b = parse_range(args.sweep)
        limits.check("MAX_SWEEP", b - a + 1, f"--sweep {args.sweep}: {b - a + 1} horizons, which")
        cli.check_mpc_size(b, min(args.Nu, b), f"--sweep {args.sweep} (N = {b})", limit="MAX_REPORT_K")
        sweep_range = (a, b)
    elif args.plot:
        raise cli.UsageError("report: --plot needs --sweep N_MIN:N_MAX")
    listing = None
    if args.list:  # validated (and built) before any output, with or without --json
        listing = _netlist_listing(args.N, args.Nu, args.list, args.sparse)
    elif args.sparse:
        raise cli.UsageError("report: --sparse needs --list NEURONS")
    spec = None
    if args.circuit is not None:
        from pdnn_circuit.circuit.spec import get_spec

        try:
            spec = get_spec(args.circuit)
        except ValueError as exc:
            raise cli.UsageError(f"--circuit: {exc}") from None
    rep = complexity_report(args.N, args.Nu)
    sweep = complexity_sweep(*sweep_range, args.Nu) if sweep_range else None
    if sweep is not None and args.plot:
        sweep.plot(args.plot)
    if args.json:
        out = rep.to_dict()
        if sweep is not None:
            out.update(sweep.to_dict())
        if listing is not None:
            out["listing"] = listing
        if spec is not None:
            out["parts"] = {"circuit": spec.name, "rows": spec.parts()}
        if args.plot:
            out["plot"] = args.plot
        cli.emit_json(out)
        return cli.EXIT_OK
    if args.markdown:  # Markdown only: tables, the listing as a code block, the plot as an image
        parts = [rep.to_markdown()]
        if listing is not None:
            parts.append("```\n" + listing + "\n```")
        if sweep is not None:
            parts.append(sweep.to_markdown())
        if spec is not None:
            rows = ["| part | key | value | unit | |", "|---|---|---|---|---|"]
            rows += [f"| {r['part']} | `{r['key']}` | {r['value']} | {r['unit']} | {'off' if r['ideal'] else ''} |"
                     for r in spec.parts()]
            parts.append(f"Parts of `{spec.name}`:\n\n" + "\n".join(rows))
        if args.plot:
            parts.append(f"![component and operation counts]({args.plot})")
        print("\n\n".join(parts))
        return cli.EXIT_OK
    print(rep.to_text())
    if listing is not None:
        print()
        print(listing)
    if sweep is not None:
        print()
        print(sweep.to_text())
    if spec is not None:
        print()
        print(spec.parts_text())
    if args.plot:
        print(f"plot         {args.plot}")
    return cli.EXIT_OK


def _netlist_listing(N, Nu, which, sparse):
    """The built netlist of the paper-circle MPC QP, listed per kind and per neuron."""
    from dataclasses import replace

    from pdnn_circuit.loop.examples import mpc_example
    from pdnn_circuit.loop.mpc import PAPER_CIRCLE, structural_pattern
    from pdnn_circuit.circuit.netlist import build_netlist

    cfg = replace(PAPER_CIRCLE, N=N, Nu=Nu)
    lvi = mpc_example("paper-circle", cfg).qp.to_lvi()
    net = build_netlist(lvi, sparse=sparse, pattern=structural_pattern(cfg) if sparse else None)
    if which == "all":
        neurons = list(range(1, net.k + 1))
    else:
        try:
            neurons = [int(x) for x in which.split(",") if x.strip()]
        except ValueError:
            raise cli.UsageError(f"--list: expected neuron numbers like 1,5 or 'all', got {which!r}") from None
        bad = [i for i in neurons if not 1 <= i <= net.k]
        if bad:
            raise cli.UsageError(f"--list: neuron {bad[0]} is not in 1..{net.k}")
    return net.describe(neurons, max_lines=10 ** 6)


# -------------------------------------------------------------------- simulate
def _cmd_simulate(args) -> int:
    from pdnn_circuit.studies.transient import simulate

    _check_outputs(args, "csv", "plot")
    qp, source = cli.problem_from_args(args)
    cli.check_t_end(args.t_end, args.circuit)
    if cli.want_progress(args):
        sys.stderr.write(f"simulate: running the circuit of {source} ...\n")
    tr = simulate(qp, circuit=args.circuit, seed=args.seed, t_end=args.t_end, nets=args.nets, tol=args.tol,
                  sparse=args.sparse, programming=args.programming, engine=cli.engine_from_args(args))
    cli.log.info("simulate: %d steps to t_end = %.4g s in %.3g s", tr.steps, tr.t_end, tr.wall_time)
    if args.csv:
        tr.to_csv(args.csv, units="volts" if args.volts else "problem")
    if args.plot:
        tr.plot(args.plot, duals=args.duals)
    code = cli.EXIT_OK if tr.settled else cli.EXIT_TOLERANCE
    if args.json:
        out = tr.to_dict()
        out.update(source=source, csv=args.csv, plot=args.plot)
        cli.emit_json(out)
        return code
    settle = (f"{tr.settle_time:.4g} s = {tr.settle_time / tr.lam:.4g} λ" if tr.settled else "not settled")
    print(f"problem      {source}: k = {tr.d.size}, n = {tr.n}")
    print(f"circuit      {tr.circuit} (seed {tr.seed}), λ = {tr.lam:g} s, κ = {tr.kappa:.4g} V/unit, tol = {tr.tol:g}")
    print(cli.engine_line(tr.engine))
    print(f"status       {tr.status} ({tr.message})")
    print(f"settle time  {settle} (circuit time); ran to {tr.t_end:.4g} s, {tr.t.size} samples")
    print(f"u            {cli.fmt_vec(tr.d[:tr.n])}")
    print(f"residual     {tr.residual:.3g}   (nominal LVI, ‖P_Ω(d − (Md + p)) − d‖∞)")
    print("peak |V|     " + ", ".join(f"{k} {v:.3g}" for k, v in tr.peak_kind_V.items()))
    print(f"saturated    {', '.join(tr.saturated) if tr.saturated else 'none'}")
    if args.csv:
        print(f"csv          {args.csv} ({len(tr.names)} nets)")
    if args.plot:
        print(f"plot         {args.plot}")
    print(f"wall time    {tr.wall_time:.3g} s (emulation on this computer)")
    return code


# ------------------------------------------------------------------ montecarlo
def _cmd_montecarlo(args) -> int:
    from pdnn_circuit.cli import loop_montecarlo
    from pdnn_circuit.core import limits
    from pdnn_circuit.studies.montecarlo import monte_carlo

    if args.scenario is not None:  # the closed-loop mode
        return loop_montecarlo.run(args)
    loop_montecarlo.resolve_qp_defaults(args)
    _check_outputs(args, "plot")
    limits.check("MAX_SAMPLES", args.samples, f"--samples {args.samples}")
    limits.check("MAX_CHUNK", args.chunk, f"--chunk {args.chunk}")

    qp, source = cli.problem_from_args(args)
    res = monte_carlo(qp, circuit=args.circuit, samples=args.samples, seed=args.seed, tol=args.tol,
                      chunk=args.chunk, progress=cli.want_progress(args), sparse=args.sparse,
                      engine=args.engine, programming=args.programming)
    if args.plot:
        res.plot(args.plot)
    code = cli.EXIT_OK if res.settled.any() else cli.EXIT_TOLERANCE
    if args.json:
        out = res.to_dict()
        out.update(source=source, n=qp.n, k=qp.n + qp.m + qp.meq, plot=args.plot)
        cli.emit_json(out)
        return code
    print(f"problem      {source}: n = {qp.n}, k = {qp.n + qp.m + qp.meq}")
    print(res.to_text())
    if args.plot:
        print(f"plot         {args.plot}")
    return code


# -------------------------------------------------------------------- register
def register(sub, circuit_args=cli.circuit_args) -> None:
    """Add ``report``, ``simulate`` and ``montecarlo`` to the subparsers ``sub``."""
    from pdnn_circuit.cli import loop_montecarlo

    fmt = argparse.RawDescriptionHelpFormatter
    p = sub.add_parser("report", help="component and operation counts: paper vs netlist (dense/sparse)",
                       epilog=_EPILOG_REPORT, formatter_class=fmt)
    p.add_argument("--N", type=cli.pos_int, default=3, help="prediction horizon (default 3)")
    p.add_argument("--Nu", type=cli.pos_int, default=2, help="control horizon (default 2; clipped to ≤ N in a sweep)")
    p.add_argument("--sweep", metavar="N_MIN:N_MAX", help="also tabulate N = N_MIN … N_MAX (Nu fixed)")
    p.add_argument("--plot", metavar="FILE.png", help="log-log plot of the sweep (needs --sweep)")
    p.add_argument("--markdown", action="store_true", help="print only Markdown: the counts table (and the sweep's)")
    p.add_argument("--list", metavar="NEURONS", help="also list the netlist's components of these neurons "
                   "(e.g. 1,5 or all), per kind with their nets")
    p.add_argument("--sparse", action="store_true", help="list the sparse netlist (with --list)")
    p.add_argument("--circuit", default=None, metavar="ideal|typical|analog-multiplier|FILE.toml",
                   help="also list the parts and values of this circuit specification")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    cli.output_args(p, progress=False)
    p.set_defaults(func=_cmd_report)

    p = sub.add_parser("simulate", help="the circuit's transient: waveforms (CSV, PNG) and headroom",
                       epilog=_EPILOG_SIMULATE, formatter_class=fmt)
    cli.problem_args(p, default=None, show_horizons=False)
    circuit_args(p)
    cli.engine_args(p)
    cli.programming_args(p)
    p.add_argument("--t-end", dest="t_end", type=cli.pos_float, default=None, metavar="SECONDS",
                   help="end of the run, circuit seconds (default: 2 × settling time)")
    p.add_argument("--nets", default="d", metavar="d|e|s|all|NAMES",
                   help="nets to record: a family (d, Md, s, g, e, MTe, r), 'all', or names d[1],e[3] (default d)")
    p.add_argument("--csv", metavar="FILE", help="write t_s and the nets (problem units) as CSV")
    p.add_argument("--volts", action="store_true",
                   help="write the CSV in volts instead of problem units (columns named d[1]_V, ...)")
    p.add_argument("--plot", metavar="FILE.png", help="plot d(t) like the paper's Fig. 6")
    p.add_argument("--duals", action="store_true", help="also plot the dual neurons")
    p.add_argument("--tol", type=cli.pos_float, default=1e-6, help="settling tolerance (default 1e-6)")
    p.add_argument("--sparse", action="store_true", help="prune structurally-zero weights")
    p.add_argument("--json", action="store_true", help="print one JSON summary object")
    cli.output_args(p)
    p.set_defaults(func=_cmd_simulate)

    p = sub.add_parser("montecarlo", help="Monte Carlo over circuit instances: solution error, settling time; "
                       "closed-loop tracking-error yield (--scenario)",
                       epilog=_EPILOG_MC + "\n" + loop_montecarlo.EPILOG, formatter_class=fmt)
    cli.problem_args(p, default="paper-circle", show_horizons=False)
    circuit_args(p, default="typical")
    cli.programming_args(p)
    p.add_argument("--samples", type=cli.pos_int, default=1000, help="circuit instances (default 1000)")
    p.add_argument("--chunk", type=cli.pos_int, default=100, help="instances per batched run (default 100)")
    cli.engine_args(p, help_extra="; kernel and emulator are older names of compiled and numpy")
    p.add_argument("--tol", type=cli.pos_float, default=1e-6, help="settling tolerance (default 1e-6)")
    p.add_argument("--sparse", action="store_true", help="prune structurally-zero weights")
    p.add_argument("--plot", metavar="FILE.png", help="histograms of error and settling time")
    p.add_argument("--json", action="store_true", help="print one JSON object (no progress bar)")
    cli.output_args(p)
    loop_montecarlo.add_args(p)
    # None: the QP mode's defaults are filled in later (loop_montecarlo.QP_DEFAULTS), the
    # closed-loop mode takes the scenario's
    p.set_defaults(func=_cmd_montecarlo, **{k: None for k in loop_montecarlo.QP_DEFAULTS})

"""``pdnn-circuit design``: choose λ for stability over a scenario's closed loop."""

from __future__ import annotations

import argparse
import math
import os

from pdnn_circuit.cli.common import nonneg_int, output_args, pos_float

__all__ = ["register"]

_EPILOG = """\
Runs the scenario's closed loop on the board without parasitic poles (the same drawn
component values), linearises the board with its summer, multiplier and op-amp poles
at every sample's equilibrium, and finds the smallest λ at which every sample is
stable; with the margin M the designed value is

    lambda_s = (1 + M) · lambda_c,

i.e. every sample stays stable with every parasitic time constant (1 + M) times longer
than nominal (default M = 1: a factor 2). The search starts at the circuit's λ, walks in
factors of 2 within [--lambda-min, --lambda-max], and bisects to --rtol. The closed
loop then runs at lambda_s with the parasitic poles (--backend; default the
scenario's circuit backend) and reports the worst settling time and the real-time
margin τ / max settle. Progress on stderr (--progress).

examples:
  pdnn-circuit design --circuit analog-multiplier --scenario sim/paper_lane_change.toml
  pdnn-circuit design --circuit typical --scenario paper_circle --check-lambda 1e-6 --json
  pdnn-circuit design --circuit board.toml --scenario run.toml --margin 0.5 --no-verify

exit codes: 0 a λ was designed; 2 invalid input; 3 no λ in the range is stable with the
margin, the closed loop at lambda_s does not settle, or the linearisation cannot tell
"""


def _scenario(text):
    from pdnn_circuit.loop.scenario import default_scenario_path

    if os.path.exists(text) or text.endswith(".toml"):
        return text
    return default_scenario_path(text)


def _cmd_design(args) -> int:
    from dataclasses import replace

    from pdnn_circuit.circuit.spec import get_spec
    from pdnn_circuit.cli.common import EXIT_OK, EXIT_TOLERANCE, UsageError, emit_json, want_progress
    from pdnn_circuit.loop.scenario import load_scenario
    from pdnn_circuit.studies.design import LAMBDA_RANGE, design_scenario

    sc = load_scenario(_scenario(args.scenario))
    spec = get_spec(args.circuit)
    if args.duration is not None:
        sc = replace(sc, duration=args.duration)
    if args.engine is not None:
        sc = replace(sc, engine=args.engine)
    lo = args.lambda_min if args.lambda_min is not None else LAMBDA_RANGE[0]
    hi = args.lambda_max if args.lambda_max is not None else LAMBDA_RANGE[1]
    if not lo < hi:
        raise UsageError(f"--lambda-min {lo:g} must be below --lambda-max {hi:g}")
    if not 0 < args.rtol < 1:
        raise UsageError(f"--rtol: must be in (0, 1), got {args.rtol:g}")
    res = design_scenario(sc, spec, margin=args.margin, lambda_range=(lo, hi), rtol=args.rtol, seed=args.seed,
                          backend=args.backend, verify=not args.no_verify, check_lambdas=args.check_lambda or (),
                          max_wall=args.max_wall, progress=want_progress(args))
    code = EXIT_OK if res.ok else EXIT_TOLERANCE
    seed = sc.seed if args.seed is None else args.seed
    if args.json:
        emit_json(dict(res.to_dict(), scenario=sc.name, circuit=spec.name, seed=seed))
        return code
    steps = max(1, int(round(sc.duration / sc.mpc.tau)))
    print(f"scenario     {sc.name} ({steps} samples of {sc.mpc.tau:g} s), circuit {spec.name} (seed {seed})")
    if res.lambda_s is None:
        print(f"no design    {res.reason}")
    elif not res.ok:
        print(f"not met      {res.reason}")
    if res.lambda_s is None:
        pass
    elif res.limited_by == "no_lags":
        print(f"lambda_s     any λ: {res.reason}")
    else:
        bound = ("stable down to --lambda-min" if res.limited_by == "range"
                 else f"±{res.rtol:.0%}")
        print(f"lambda_s     {res.lambda_s:.4g} s = (1 + {res.margin:g})·lambda_c, lambda_c = {res.lambda_c:.4g} s "
              f"({bound})")
        ls = res.least_stable
        mode = "a real mode" if ls["frequency_Hz"] == 0 else f"a {ls['frequency_Hz'] / 1e6:.4g} MHz mode"
        print(f"least stable sample {ls['sample']} (t = {ls['t_s']:g} s): {mode} at {ls['rate_per_lambda']:.4g}/λ "
              f"({ls['rate_per_s']:.4g}/s) at lambda_s")
        cr = res.critical
        if cr is not None:
            mode = "a real mode" if cr["frequency_Hz"] == 0 else f"a {cr['frequency_Hz'] / 1e6:.4g} MHz mode"
            print(f"critical     sample {cr['sample']} (t = {cr['t_s']:g} s): {mode} at {cr['rate_per_lambda']:.4g}/λ "
                  f"at lambda_c (the mode that limits λ)")
    if res.spec_lambda_stable is not None:
        verdict = "stable at every sample" if res.spec_lambda_stable else "unstable at some sample"
        print(f"circuit λ    {res.spec_lambda:g} s (the specification's): {verdict}")
    for c in res.checks:
        verdict = ("stable with the margin" if c["with_margin"] else "stable, without the margin" if c["stable"]
                   else f"unstable (sample {c['sample']})")
        print(f"λ = {c['lambda']:g} s  {verdict}")
    v = res.verify
    if v is not None:
        margin = f"{v['realtime_margin']:.4g}×" if math.isfinite(v["realtime_margin"] or math.nan) else "not established"
        print(f"closed loop  at lambda_s ({v['backend']}): max settle {v['max_settle_time_s']:.4g} s "
              f"(sample {v['worst_settle_sample']}), real-time margin {margin} against τ = {v['sample_time_s']:g} s, "
              f"failed samples {v['failed_steps']}, rms position error {v['rms_position_error_m']:.4g} m")
    print(f"wall time    {res.wall_time:.3g} s")
    return code


def register(sub) -> None:
    """Add the ``design`` subcommand to the subparsers ``sub``."""
    from pdnn_circuit.studies.design import DEFAULT_MARGIN, DEFAULT_RTOL, LAMBDA_RANGE

    p = sub.add_parser("design", help="choose λ so that the board is stable at every sample of a scenario",
                       epilog=_EPILOG, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--circuit", required=True, metavar="ideal|typical|analog-multiplier|FILE.toml",
                   help="circuit specification (its λ is where the search starts)")
    p.add_argument("--scenario", required=True, metavar="FILE.toml",
                   help="scenario file (or a built-in name: paper_circle, paper_lane_change, ...)")
    p.add_argument("--margin", type=_nonneg_float, default=DEFAULT_MARGIN, metavar="M",
                   help=f"stable with every parasitic time constant (1 + M)× longer (default {DEFAULT_MARGIN:g})")
    p.add_argument("--lambda-min", type=pos_float, metavar="SECONDS",
                   help=f"smallest λ searched (default {LAMBDA_RANGE[0]:g} s)")
    p.add_argument("--lambda-max", type=pos_float, metavar="SECONDS",
                   help=f"largest λ searched (default {LAMBDA_RANGE[1]:g} s)")
    p.add_argument("--rtol", type=pos_float, default=DEFAULT_RTOL,
                   help=f"relative tolerance of lambda_c (default {DEFAULT_RTOL:g})")
    p.add_argument("--check-lambda", type=pos_float, action="append", metavar="SECONDS",
                   help="also report whether this λ is stable at every sample (repeatable; e.g. 1e-6)")
    p.add_argument("--seed", type=nonneg_int, help="board seed (default the scenario's)")
    p.add_argument("--duration", type=pos_float, metavar="S", help="simulated time, s (default the scenario's)")
    p.add_argument("--backend", choices=("fmu", "emulator"),
                   help="circuit backend of the closed loop at lambda_s (default the scenario's, else emulator)")
    p.add_argument("--max-wall", type=pos_float, metavar="SECONDS",
                   help="wall-time budget of one sample on the board without poles (default 300 s)")
    from pdnn_circuit.native.engine import ENGINE_ALIASES, ENGINES

    p.add_argument("--engine", choices=ENGINES + tuple(ENGINE_ALIASES), default=None, metavar="{auto,compiled,numpy}",
                   help="what runs the emulator's boards: auto the compiled circuit core when a C compiler is found, "
                        "else the numpy model; compiled; numpy (default: the scenario's solver.engine, auto)")
    p.add_argument("--no-verify", action="store_true",
                   help="skip the closed loop at lambda_s (no settling times, no real-time margin)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    output_args(p)
    p.set_defaults(func=_cmd_design)


def _nonneg_float(text):
    from pdnn_circuit.cli.common import finite_float

    v = finite_float(text)
    if v < 0:
        raise argparse.ArgumentTypeError(f"must be ≥ 0, got {text}")
    return v


# ------------------------------------------------ the warnings of solve, export-fmu, cosim
def _warn(check, what) -> list:
    from pdnn_circuit.cli.common import log

    text = check.warning(what)
    if text is None:
        return []
    log.warning(text)
    return [text]


def stability_warnings(qp, circuit, *, lam=None, seed=0, sparse=False, precondition=False, kappa=None,
                       engine="numpy") -> list:
    """Warn (stderr, and the returned list for ``--json``) when λ is unstable for the QP
    on this board, or when that could not be checked; nothing for a board without
    parasitic poles or a stable one (:func:`pdnn_circuit.studies.design.check_problem`)."""
    from pdnn_circuit.studies.design import check_problem

    return _warn(check_problem(qp, circuit, lam=lam, seed=seed, sparse=sparse, precondition=precondition,
                               kappa=kappa, engine=engine), "this QP")


def first_sample_warnings(result, circuit) -> list:
    """The warnings of ``cosim``: the first sample as the circuit backend programmed it
    (:func:`pdnn_circuit.studies.design.check_programmed`); nothing for digital solvers."""
    from pdnn_circuit.circuit.spec import get_spec
    from pdnn_circuit.studies.design import check_programmed

    if result.solver not in ("fmu", "emulator"):
        return []
    if not get_spec(circuit).has_lags:
        return []
    first = next((tr for tr in result.transients if tr.k == 0), None)
    return _warn(check_programmed(None if first is None else first.programmed), "the first sample's QP")

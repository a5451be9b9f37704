"""``pdnn-circuit solve``: solve one QP with the PDNN circuit."""

from __future__ import annotations

import argparse

from pdnn_circuit.cli import common
from pdnn_circuit.cli.common import EXIT_OK, EXIT_TOLERANCE, emit_json, fmt_vec, output_args, pos_float

__all__ = ["register"]

_EPILOG = """\
The problem is a .npz file (QP.npz, or --qp FILE.npz) holding W, c and optionally E
with b, lb, ub (missing bounds are ±inf), Aeq with beq, and constant (added to the
objective) — or qpsolvers' keys P, q, G, h, A, b, lb, ub, or OSQP's P, q, A, l, u;
or a built-in MPC problem (--example NAME, horizons --N, --Nu). The
circuit starts discharged (d = 0) and runs until its integrators are quiescent:

    ‖λ ḋ‖₂ ≤ tol·ς,   ς = min(1, max(max|M_ij|, max|p_i|))

(absolute for data of order one or more, relative for problems whose data are all
small), which implies a projection residual ≤ tol·ς on the ideal circuit. A tol below
4·√k·ε·max(1, max|p_i|)/ς cannot be certified in double precision and is refused.

defaults on the ideal circuit (each choice and budget is stated in the output, text and
--json "choices", "budgets", and the reason a run stopped in "stop"):
  equilibration  Ruiz when tol is below what double precision certifies for the
                 problem as posed (but not scaled), or when its stiffness ‖M‖(1 + ‖M‖)
                 exceeds 1e6 and scaling lowers it 10-fold; else the problem as posed
                 (on a board: off, --programming scaled equilibrates it)
  integrator     pwl (exact between limiter switchings, any stiffness) up to k = 400,
                 dopri5 beyond
  t_max          4 × the settle time ln(R/(tol·ς))/ρ estimated from the programmed
                 problem's slowest rate ρ (W's smallest positive eigenvalue, M's smallest
                 singular value), within [1e5 λ, MAX_T_LAMBDA]; pwl runs to 1e5 λ first
                 and estimates it only if it gets there
  steps          1e6 for pwl; for dopri5 twice horizon × stiffness / 3.3 (its steps are
                 stability-bound), within [2e5, 1e7]
A preconditioned answer is "solved" only when its block-relative residual on the
problem as posed is ≤ tol (JSON residual_rel); a run that stops on a budget, or
whose check fails, ends not_settled (exit 3) with what to try.

--programming scaled (default) programs a board with the equilibrated problem, every
weight within multiplier.range, and unscales its output; raw programs the problem as
posed. --json reports the programming and max_abs_weight, the largest |M_ij| programmed.

status: solved (exit 0); not_settled, saturated (settled with nets held at the rails:
not the QP's solution), unstable (the board oscillates or diverges: ended early, with
the mode's frequency and growth rate, JSON "instability"), infeasible, unbounded (exit 3). The digital pre-check (two
LPs on equilibrated rows) reports infeasible/unbounded only when sure; when it cannot
tell, the circuit runs and decides. --no-check skips it. wall_time_s is the emulation's
time (not the pre-check's, reported as pre_check_time_s).

examples:
  pdnn-circuit solve --example paper-circle
  pdnn-circuit solve qp.npz --lambda 1e-7 --tol 1e-9 --json
  pdnn-circuit solve qp.npz --atol 1e-9 --rtol 1e-7
  pdnn-circuit solve --example paper-lane-change --N 5 --Nu 3
  pdnn-circuit solve DUALC1.npz --tol 1e-9 --json
"""


def _cmd_solve(args) -> int:
    from pdnn_circuit.core import limits
    from pdnn_circuit.native.engine import solve

    qp, source = common.problem_from_args(args)
    ideal = args.circuit == "ideal"
    choice = args.precondition or ("auto" if ideal else "off")
    pre = {"off": False, "on": True, "auto": "auto"}[choice]
    if args.t_max is not None:
        limits.check("MAX_T_LAMBDA", args.t_max, f"--t-max {args.t_max:g} λ", unit=" λ")
    sol = solve(qp, lam=args.lam, tol=args.tol, circuit=args.circuit, seed=args.seed,
                check=not args.no_check, max_wall=args.max_wall, sparse=args.sparse,
                method=args.method, precondition=pre, programming=args.programming,
                t_max=None if args.t_max is None else _t_max_s(args), max_steps=args.max_steps,
                atol=args.atol, rtol=args.rtol, engine=common.engine_from_args(args))
    if "tol_from" in sol.extra:  # --atol/--rtol replaced --tol
        args.tol = sol.extra["tol_from"]["tol"]
    code = EXIT_OK if sol.status == "solved" else EXIT_TOLERANCE
    from pdnn_circuit.cli.design import stability_warnings

    applied = sol.extra.get("choices", {}).get("precondition", {}).get("applied")  # what solve ran
    engine = sol.extra.get("engine", {}).get("name")  # the board's equilibrium on the engine that solved
    warnings = stability_warnings(qp, args.circuit, lam=args.lam, seed=args.seed, sparse=args.sparse,
                                  precondition=pre if applied is None else applied,
                                  engine=engine if engine in ("compiled", "numpy") else "numpy")
    if args.json:
        out = sol.to_dict()
        out.update(source=source, n=qp.n, m=qp.m, meq=qp.meq, k=qp.n + qp.m + qp.meq, tol=args.tol,
                   warnings=warnings)
        emit_json(out)
        return code
    print(f"problem      {source}: n = {qp.n}, m = {qp.m}, meq = {qp.meq}, k = {qp.n + qp.m + qp.meq}")
    print(f"circuit      {sol.circuit}, λ = {sol.lam:g} s, tol = {args.tol:g}")
    if sol.extra.get("engine", {}).get("name") in ("compiled", "numpy"):
        print(common.engine_line(sol.extra["engine"]))
    if "max_abs_weight" in sol.extra:
        print(f"programming  {sol.extra['programming']}: max |M_ij| = {sol.extra['max_abs_weight']:.4g} as programmed")
    ch = sol.extra.get("choices", {})
    if ch:
        parts = []
        if "precondition" in ch:
            pc = ch["precondition"]
            parts.append(f"equilibration {'Ruiz' if pc['applied'] else 'none'} ({pc['reason']})")
        if "method" in ch:
            parts.append(f"integrator {ch['method']['name']} ({ch['method']['reason']})")
        print("choices      " + ";\n             ".join(parts))
    b = sol.extra.get("budgets", {})
    if b:
        print(f"budgets      t_max = {b['t_max_lambda']:.3g} λ: {b['t_max_basis']};\n"
              f"             {b['max_steps']} steps: {b['max_steps_basis']}; wall {b['max_wall_s']:g} s")
    stop = sol.extra.get("stop")
    if stop and stop.get("reason") not in ("settled", None) and sol.status == "not_settled":
        print(f"status       {sol.status}")
        print(f"stopped      {stop['reason']}: {stop['text']}" + (f"; {stop['advice']}" if stop["advice"] else ""))
    else:
        print(f"status       {sol.status} ({sol.message})")
    if sol.status in ("solved", "not_settled", "saturated"):
        print(f"u            {fmt_vec(sol.u)}")
        print(f"objective    {sol.objective:.10g}")
        print(f"residual     {sol.residual:.3g}   (‖P_Ω(d − (Md + p)) − d‖∞)")
        if "residual_rel" in sol.extra and sol.extra.get("choices", {}).get("precondition", {}).get("applied"):
            print(f"relative     {sol.extra['residual_rel']:.3g}   (block-relative, on the problem as posed)")
        print(f"violation    {sol.violation:.3g}")
        print(f"settle time  {sol.settle_time:.4g} s = {sol.settle_time_lambda:.4g} λ (circuit time)")
    print(f"wall time    {sol.wall_time * 1e3:.3g} ms (emulation on this computer)")
    return code


def _t_max_s(args) -> float:
    """``--t-max`` (λ) in circuit seconds, at the λ the run will use."""
    from pdnn_circuit.core.ideal import DEFAULT_LAMBDA

    if args.lam is not None:
        return args.t_max * args.lam
    if args.circuit == "ideal":
        return args.t_max * DEFAULT_LAMBDA
    from pdnn_circuit.circuit.spec import get_spec

    return args.t_max * get_spec(args.circuit).lam


def register(sub, circuit_args=common.circuit_args) -> None:
    """Add the ``solve`` subcommand to the subparsers ``sub``."""
    p = sub.add_parser("solve", help="solve one QP with the PDNN circuit", epilog=_EPILOG,
                       formatter_class=argparse.RawDescriptionHelpFormatter)
    common.problem_args(p, default=None, show_horizons=False)
    p.add_argument("--lambda", dest="lam", type=pos_float, default=None, metavar="SECONDS",
                   help="integrator time constant λ = RC (default: the circuit's, 1e-6 s for the presets)")
    p.add_argument("--tol", type=pos_float, default=1e-6,
                   help="settling tolerance: quiescent when ‖λḋ‖₂ ≤ tol·ς (see below; default 1e-6)")
    p.add_argument("--atol", type=pos_float, default=None,
                   help="with --rtol, scipy's form of the criterion: quiescent when ‖λḋ‖₂ ≤ atol + rtol·S, "
                        "S = max(max|M_ij|, max|p_i|); either replaces --tol (the other defaults to 0)")
    p.add_argument("--rtol", type=pos_float, default=None, help="see --atol")
    p.add_argument("--max-wall", type=pos_float, default=60.0, metavar="SECONDS",
                   help="wall-time budget of the emulation (default 60 s)")
    p.add_argument("--t-max", type=pos_float, default=None, metavar="LAMBDAS",
                   help="circuit-time budget in λ (default on the ideal circuit: scaled to the problem, "
                        "see below; on a board 1e5; at most MAX_T_LAMBDA)")
    p.add_argument("--max-steps", type=common.pos_int, default=None, metavar="N",
                   help="integrator step budget (default: 1e6 for pwl, scaled to the problem's stiffness "
                        "for dopri5, 200000 on a board)")
    p.add_argument("--no-check", action="store_true",
                   help="skip the digital feasibility pre-check (an infeasible QP then ends not_settled or saturated)")
    p.add_argument("--sparse", action="store_true", help="prune structurally-zero weights (non-ideal circuits)")
    p.add_argument("--method", choices=("auto", "dopri5", "pwl"), default="auto",
                   help="integrator of the ideal circuit: adaptive Dormand-Prince, exact piecewise-linear, "
                        "or auto (pwl up to k = 400; default)")
    p.add_argument("--precondition", choices=("off", "on", "auto"), default=None,
                   help="program the circuit with the Ruiz-scaled QP and unscale its output (default: auto "
                        "on the ideal circuit, off on a board, whose --programming scaled already "
                        "equilibrates it)")
    circuit_args(p)
    common.engine_args(p)
    common.programming_args(p)
    p.add_argument("--json", action="store_true", help="print one JSON object")
    output_args(p, progress=False)
    p.set_defaults(func=_cmd_solve)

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

--programming scaled (default) programs a board with the equilibrated problem, every
weight within multiplier.range, and unscales its output; raw programs the problem as
posed. --json reports the programming and max_abs_weight, the largest |M_ij| programmed.

status: solved (exit 0); not_settled, saturated (settled with nets held at the rails:
not the QP's solution), infeasible, unbounded (exit 3). The digital pre-check (two
LPs on equilibrated rows) reports infeasible/unbounded only when sure; when it cannot
tell, the circuit runs and decides. --no-check skips it. wall_time_s is the emulation's
time (not the pre-check's, reported as pre_check_time_s).

examples:
  pdnn-circuit solve --example paper-circle
  pdnn-circuit solve qp.npz --lambda 1e-7 --tol 1e-9 --json
  pdnn-circuit solve qp.npz --atol 1e-9 --rtol 1e-7
  pdnn-circuit solve --example paper-lane-change --N 5 --Nu 3
"""


def _cmd_solve(args) -> int:
    from pdnn_circuit.circuit.solve import solve

    qp, source = common.problem_from_args(args)
    pre = {"off": False, "on": True, "auto": "auto"}[args.precondition]
    sol = solve(qp, lam=args.lam, tol=args.tol, circuit=args.circuit, seed=args.seed,
                check=not args.no_check, max_wall=args.max_wall, sparse=args.sparse,
                method=args.method, precondition=pre, programming=args.programming,
                atol=args.atol, rtol=args.rtol)
    if "tol_from" in sol.extra:  # --atol/--rtol replaced --tol
        args.tol = sol.extra["tol_from"]["tol"]
    code = EXIT_OK if sol.status == "solved" else EXIT_TOLERANCE
    from pdnn_circuit.cli.design import stability_warnings

    warnings = stability_warnings(qp, args.circuit, lam=args.lam, seed=args.seed, sparse=args.sparse,
                                         precondition=pre)
    if args.json:
        out = sol.to_dict()
        out.update(source=source, n=qp.n, m=qp.m, meq=qp.meq, k=qp.n + qp.m + qp.meq, tol=args.tol,
                   warnings=warnings)
        emit_json(out)
        return code
    print(f"problem      {source}: n = {qp.n}, m = {qp.m}, meq = {qp.meq}, k = {qp.n + qp.m + qp.meq}")
    print(f"circuit      {sol.circuit}, λ = {sol.lam:g} s, tol = {args.tol:g}")
    if "max_abs_weight" in sol.extra:
        print(f"programming  {sol.extra['programming']}: max |M_ij| = {sol.extra['max_abs_weight']:.4g} as programmed")
    print(f"status       {sol.status} ({sol.message})")
    if sol.status in ("solved", "not_settled", "saturated"):
        print(f"u            {fmt_vec(sol.u)}")
        print(f"objective    {sol.objective:.10g}")
        print(f"residual     {sol.residual:.3g}   (‖P_Ω(d − (Md + p)) − d‖∞)")
        print(f"violation    {sol.violation:.3g}")
        print(f"settle time  {sol.settle_time:.4g} s = {sol.settle_time_lambda:.4g} λ (circuit time)")
    print(f"wall time    {sol.wall_time * 1e3:.3g} ms (emulation on this computer)")
    return code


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
    p.add_argument("--no-check", action="store_true",
                   help="skip the digital feasibility pre-check (an infeasible QP then ends not_settled or saturated)")
    p.add_argument("--sparse", action="store_true", help="prune structurally-zero weights (non-ideal circuits)")
    p.add_argument("--method", choices=("auto", "dopri5", "pwl"), default="auto",
                   help="integrator of the ideal circuit: adaptive Dormand-Prince, exact piecewise-linear, "
                        "or auto (pwl up to k = 400; default)")
    p.add_argument("--precondition", choices=("off", "on", "auto"), default="off",
                   help="program the circuit with the Ruiz-scaled QP and unscale its output (default off)")
    circuit_args(p)
    common.programming_args(p)
    p.add_argument("--json", action="store_true", help="print one JSON object")
    output_args(p, progress=False)
    p.set_defaults(func=_cmd_solve)

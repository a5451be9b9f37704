"""CLI command ``peer``: a folder of peer QPs (Maros–Mészáros format) on the ideal circuit."""

from __future__ import annotations

import argparse

__all__ = ["register"]

_EPILOG = """\
Runs every .npz of DIR (keys W, c, E, b, lb, ub, optionally Aeq, beq, x_ref,
objective_ref, constant) on the ideal circuit with the exact piecewise-linear
integrator, preconditioned (Ruiz equilibration of the KKT matrix) unless
--no-precondition, and once more the other way round for the before/after columns.

columns: status; objective error |f - f_ref| / max(1, |f_ref|); max constraint
violation; settling time in λ with and without preconditioning (">T" = not settled by
circuit time T); peak |net| of the ideal transient (the range the rails must hold) with
and without; wall time.

examples:
  pdnn-circuit peer ../shared/peer/maros_meszaros
  pdnn-circuit peer ../shared/peer/maros_meszaros --json --plot peer.png

exit codes: 0 every problem settled and correct (objective error and violation
<= 1e-6); 2 invalid input; 3 otherwise (not settled, wrong, infeasible, unbounded)
"""


def _fmt(v, spec=".3g", none="—"):
    return none if v is None else format(v, spec)


def _settle(s, t):
    if s is not None:
        return f"{s:.4g}"
    return f">{t:.3g}" if t is not None else "—"


def _plot(rows, path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    names = [r.name for r in rows]
    x = np.arange(len(rows))
    fig, axes = plt.subplots(2, 1, figsize=(10, 6.5), sharex=True)
    for ax, (a, b, label) in zip(axes, [("settle_lambda_plain", "settle_lambda", "settling time / λ"),
                                        ("peak_net_plain", "peak_net", "peak |net| (units)")]):
        def val(r, key, tkey=None):
            v = getattr(r, key)
            if v is None and tkey:
                v = getattr(r, tkey)
            return np.nan if v is None or v <= 0 else v
        ta = "t_reached_lambda_plain" if a.startswith("settle") else None
        tb = "t_reached_lambda" if b.startswith("settle") else None
        ax.bar(x - 0.2, [val(r, a, ta) for r in rows], 0.4, label="plain")
        ax.bar(x + 0.2, [val(r, b, tb) for r in rows], 0.4, label="preconditioned")
        ax.set_yscale("log")
        ax.set_ylabel(label)
        ax.legend(fontsize=8)
    axes[-1].set_xticks(x, names, rotation=60, ha="right", fontsize=8)
    axes[0].set_title("Maros–Mészáros peer set on the ideal PDNN circuit")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def _cmd_peer(args) -> int:
    import sys
    from pathlib import Path

    from . import limits
    from .cli import EXIT_OK, EXIT_TOLERANCE, _emit_json, log, want_progress
    from .peer import load_peer, run_problem, summary

    limits.check("MAX_T_LAMBDA", args.t_max, f"--t-max {args.t_max:g} λ", unit=" λ")
    folder = Path(args.dir)
    if not folder.is_dir():
        raise ValueError(f"{folder}: not a folder")
    files = sorted(folder.glob("*.npz"))
    if not files:
        raise ValueError(f"{folder}: no .npz problems")
    problems = []
    for f in files:  # every problem is read (and refused, naming its file) before any runs
        try:
            problems.append(load_peer(f))
        except (ValueError, TypeError, KeyError, IndexError, OSError, EOFError) as exc:
            text = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
            raise ValueError(text if str(f) in text else f"{f}: {text}") from None
    show = want_progress(args)
    rows = []
    for i, prob in enumerate(problems):
        if show:
            sys.stderr.write(f"[{i + 1}/{len(problems)}] {prob.name}\n")
        row = run_problem(prob, precondition=not args.no_precondition, tol=args.tol,
                          t_max_lambda=args.t_max, max_wall=args.max_wall,
                          max_wall_plain=args.max_wall_plain, compare=not args.no_compare,
                          native_equalities=args.native_equalities)[0]
        log.info("peer: %s %s in %.3g s", prob.name, row.status, row.wall_s)
        rows.append(row)
    summ = summary(rows)
    summ.update(tol=args.tol, t_max_lambda=args.t_max, precondition=not args.no_precondition,
                wall_s=sum(r.wall_s + (r.wall_plain_s if r.wall_plain_s != r.wall_s else 0.0) for r in rows))
    if args.plot:
        _plot(rows, args.plot)
    code = EXIT_OK if summ["all_correct"] else EXIT_TOLERANCE
    if args.json:
        _emit_json({"rows": [r.to_dict() for r in rows], "summary": summ})
        return code
    head = (f"{'problem':9s} {'n':>3s} {'m':>4s} {'meq':>3s} {'status':11s} {'obj err':>8s} "
            f"{'viol':>8s} {'settle/λ plain':>14s} {'settle/λ prec':>13s} {'peak plain':>10s} "
            f"{'peak prec':>9s} {'wall s':>6s}")
    print(head)
    for r in rows:
        flag = "" if r.correct else "  ✗"
        print(f"{r.name:9s} {r.n:3d} {r.m:4d} {r.meq:3d} {r.status:11s} {_fmt(r.objective_error, '8.1e'):>8s} "
              f"{_fmt(r.violation, '8.1e'):>8s} "
              f"{_settle(r.settle_lambda_plain, r.t_reached_lambda_plain):>14s} "
              f"{_settle(r.settle_lambda, r.t_reached_lambda):>13s} {_fmt(r.peak_net_plain, '10.3g'):>10s} "
              f"{_fmt(r.peak_net, '9.3g'):>9s} {r.wall_s:6.2f}{flag}")
    print(f"summary: {summ['correct']}/{summ['total']} settled and correct "
          f"({summ['settled']} settled; tol {args.tol:g}, budget {args.t_max:g} λ)")
    return code


def register(sub, circuit_args) -> None:
    p = sub.add_parser("peer", help="run a folder of peer QPs (Maros–Mészáros .npz) on the ideal circuit",
                       epilog=_EPILOG, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("dir", metavar="DIR", help="folder of .npz problems")
    p.add_argument("--json", action="store_true", help="print one JSON object {rows, summary}")
    p.add_argument("--plot", metavar="FILE.png", help="bar chart of settling time and peak net")
    p.add_argument("--no-precondition", action="store_true",
                   help="report the plain (unscaled) circuit; preconditioning is on by default")
    p.add_argument("--no-compare", action="store_true", help="skip the before/after comparison run")
    p.add_argument("--native-equalities", action="store_true",
                   help="turn pairs of opposite rows into native equalities (free multipliers)")
    from .cli import output_args, pos_float

    p.add_argument("--tol", type=pos_float, default=1e-9, help="settling tolerance (default 1e-9)")
    p.add_argument("--t-max", type=pos_float, default=1e6, metavar="LAMBDAS",
                   help="circuit-time budget per problem, in λ (default 1e6; at most MAX_T_LAMBDA)")
    p.add_argument("--max-wall", type=pos_float, default=60.0, metavar="S",
                   help="wall-time budget of the reported run per problem (default 60 s)")
    p.add_argument("--max-wall-plain", type=pos_float, default=10.0, metavar="S",
                   help="wall-time budget of the comparison run per problem (default 10 s)")
    output_args(p)
    p.set_defaults(func=_cmd_peer)

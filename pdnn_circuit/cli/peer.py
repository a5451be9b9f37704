"""CLI command ``peer``: a folder of peer QPs (Maros–Mészáros format) on the ideal circuit."""

from __future__ import annotations

import argparse

from pdnn_circuit.cli import common

__all__ = ["register"]

_EPILOG = """\
Runs every .npz of DIR (keys W, c, E, b, lb, ub, optionally Aeq, beq, x_ref,
objective_ref, constant) on the ideal circuit with the exact piecewise-linear
integrator, preconditioned (Ruiz equilibration of the KKT matrix) unless
--no-precondition, and once more the other way round for the before/after columns.

columns: status; objective error |f - f_ref| / max(1, |f_ref|); max constraint
violation; settling time in λ with and without preconditioning (">T" = not settled by
circuit time T); peak |net| of the ideal transient (the range the rails must hold) with
and without; wall time. In the --plot chart a hollow hatched bar with ▲ is such a
lower bound (not settled), a filled bar a measurement.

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


_SERIES = (("plain", "_plain", -0.2, "C0"), ("preconditioned", "", 0.2, "C1"))


def _bar_value(row, panel, suffix):
    """``(value, is_lower_bound)`` of one bar; ``(nan, False)`` where there is nothing.

    A run that did not settle has only a lower bound: its settling time is at least the
    circuit time it reached, and its peak |net| at least the peak of the transient so far.
    """
    settle = getattr(row, f"settle_lambda{suffix}")
    reached = getattr(row, f"t_reached_lambda{suffix}")
    v = settle if panel == "settle" else getattr(row, f"peak_net{suffix}")
    bound = settle is None
    if panel == "settle" and bound:
        v = reached
    if v is None or not v > 0:
        return float("nan"), False
    return float(v), bound


def peer_figure(rows):
    """Bar chart of settling time / λ and peak |net| per problem, plain and preconditioned.

    Measurements are filled bars; a run that did not settle gives only a lower bound
    (:func:`_bar_value`), drawn as a hollow hatched bar with an arrow up and its own legend
    entry. Returns ``(figure, drawn)`` with ``drawn[panel][kind][series]`` the problem
    names drawn as ``kind`` (``"measured"`` or ``"lower_bound"``) in ``panel``
    (``"settle"``, ``"peak"``).
    """
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt
    import numpy as np

    names = [r.name for r in rows]
    x = np.arange(len(rows))
    fig, axes = plt.subplots(2, 1, figsize=(max(6.0, 0.5 * len(rows) + 2.5), 6.5), sharex=True)
    drawn = {}
    for ax, (panel, label) in zip(axes, [("settle", "settling time / λ"), ("peak", "peak |net| (units)")]):
        drawn[panel] = {"measured": {}, "lower_bound": {}}
        for series, suffix, dx, color in _SERIES:
            vals = [_bar_value(r, panel, suffix) for r in rows]
            meas = np.array([v if not b else np.nan for v, b in vals])
            low = np.array([v if b else np.nan for v, b in vals])
            ax.bar(x + dx, meas, 0.4, color=color, label=series)
            if np.any(np.isfinite(low)):
                ax.bar(x + dx, low, 0.4, fill=False, edgecolor=color, hatch="///", lw=1.0,
                       label=f"{series}: not settled (lower bound)")
                ax.plot(x[np.isfinite(low)] + dx, low[np.isfinite(low)], "^", color=color, ms=6,
                        label="_nolegend_")
            drawn[panel]["measured"][series] = [n for n, v in zip(names, meas) if np.isfinite(v)]
            drawn[panel]["lower_bound"][series] = [n for n, v in zip(names, low) if np.isfinite(v)]
        ax.set_yscale("log")
        ax.set_ylabel(label)
        ax.grid(axis="y", alpha=0.3)
    axes[-1].set_xticks(x, names, rotation=60, ha="right", fontsize=8)
    handles = {}
    for ax in axes:  # one legend for both panels: every series that appears in either
        for h, lab in zip(*ax.get_legend_handles_labels()):
            handles.setdefault(lab, h)
    order = [lab for s, _, _, _ in _SERIES for lab in (s, f"{s}: not settled (lower bound)") if lab in handles]
    fig.legend([handles[lab] for lab in order], order, loc="upper center", ncol=2, fontsize=8.5,
               frameon=False, title="peer QPs on the ideal PDNN circuit (hollow ▲: the true value is higher)",
               title_fontsize=9)
    fig.tight_layout(rect=(0, 0, 1, 1 - 0.75 / fig.get_figheight()))
    return fig, drawn


def _plot(rows, path):
    """Write :func:`peer_figure` to ``path`` (PNG); returns what it drew."""
    import matplotlib.pyplot as plt

    fig, drawn = peer_figure(rows)
    from pdnn_circuit.core.atomic import atomic_savefig

    atomic_savefig(fig, path, dpi=120)  # a complete PNG or none
    plt.close(fig)
    return drawn


def _cmd_peer(args) -> int:
    import sys
    from pathlib import Path

    from pdnn_circuit.core import limits
    from pdnn_circuit.cli.common import EXIT_OK, EXIT_TOLERANCE, emit_json, log, want_progress
    from pdnn_circuit.studies.peer import load_peer, run_problem, summary

    if args.t_max is not None:
        limits.check("MAX_T_LAMBDA", args.t_max, f"--t-max {args.t_max:g} λ", unit=" λ")
    if args.plot:
        from pdnn_circuit.core.atomic import out_file

        out_file(args.plot, "--plot")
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
        emit_json({"rows": [r.to_dict() for r in rows], "summary": summ})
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
          f"({summ['settled']} settled; tol {args.tol:g}, budget "
          f"{'scaled to each problem' if args.t_max is None else format(args.t_max, 'g') + ' λ'})")
    return code


def register(sub, circuit_args=common.circuit_args) -> None:
    """Add the ``peer`` subcommand to the subparsers ``sub``."""
    p = sub.add_parser("peer", help="run a folder of peer QPs (Maros–Mészáros .npz) on the ideal circuit",
                       epilog=_EPILOG, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("dir", metavar="DIR", help="folder of .npz problems")
    p.add_argument("--json", action="store_true", help="print one JSON object {rows, summary}")
    p.add_argument("--plot", metavar="FILE.png",
                   help="bar chart of settling time and peak net (hollow bars: not settled, a lower bound)")
    p.add_argument("--no-precondition", action="store_true",
                   help="report the plain (unscaled) circuit; preconditioning is on by default")
    p.add_argument("--no-compare", action="store_true", help="skip the before/after comparison run")
    p.add_argument("--native-equalities", action="store_true",
                   help="turn pairs of opposite rows into native equalities (free multipliers)")
    pos_float = common.pos_float
    p.add_argument("--tol", type=pos_float, default=1e-9, help="settling tolerance (default 1e-9)")
    p.add_argument("--t-max", type=pos_float, default=None, metavar="LAMBDAS",
                   help="circuit-time budget per problem, in λ (default: scaled to each problem as "
                        "solve does, see pdnn-circuit solve --help; at most MAX_T_LAMBDA)")
    p.add_argument("--max-wall", type=pos_float, default=60.0, metavar="S",
                   help="wall-time budget of the reported run per problem (default 60 s)")
    p.add_argument("--max-wall-plain", type=pos_float, default=10.0, metavar="S",
                   help="wall-time budget of the comparison run per problem (default 10 s)")
    common.output_args(p)
    p.set_defaults(func=_cmd_peer)

"""Settling time in λ of the ideal circuit programmed raw vs scaled (multiplier range 1).

Usage::

    python benchmarks/programming_settle.py [--tol 1e-6] [--N 3 5 10 20 30]

For each built-in MPC example (``paper-circle``, ``paper-lane-change``) at its own horizons
and at ``N`` = 3, 5, 10, 20, 30 (``Nu`` = min(2, N)), eq. (32) is integrated exactly
(:func:`pdnn_circuit.core.pwl.integrate_pwl`) from ``d = 0`` until quiescent:

* raw — the LVI as posed, ``‖λḋ‖₂ ≤ tol·ς`` (what ``solve`` does on the ideal circuit);
* scaled — the LVI that :func:`pdnn_circuit.circuit.board.lower` programs on multipliers of
  range 1 (``M̃ = c T M T``), with the circuit's own test on its programmed state,
  ``‖λḋ̃‖₂ ≤ tol̃·ς̃`` (:meth:`~pdnn_circuit.circuit.board.Board.quiescence_tol`: what the
  emulator, the kernel and the FMU stop on);
* scaled, read-out — the same run stopped by the problem-unit test on the unscaled read-out,
  ``‖T ⊙ λḋ̃‖₂ ≤ tol·ς`` (the same motion as raw's test measures).

Prints a Markdown table: max |M_ij| raw, T's range, c, the three settling times and the
error of the scaled read-out against the raw solution.
"""

from __future__ import annotations

import argparse
from dataclasses import replace

import numpy as np

from pdnn_circuit.circuit.board import lower
from pdnn_circuit.circuit.spec import get_spec
from pdnn_circuit.core.pwl import integrate_pwl
from pdnn_circuit.loop.examples import mpc_example
from pdnn_circuit.loop.mpc import PAPER_CIRCLE, PAPER_LANE_CHANGE

T_END = 1e5  # λ


def _settle(lvi, tol, weights=None):
    run = integrate_pwl(lvi, np.zeros(lvi.k), t_end=T_END, settle_tol=tol, weights=weights,
                        max_steps=2_000_000, max_wall=600.0)
    t = float(run.settle_time[0]) if run.status == "settled" else float("nan")
    return t, np.asarray(run.y).reshape(-1)


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--tol", type=float, default=1e-6)
    ap.add_argument("--N", type=int, nargs="*", default=[3, 5, 10, 20, 30])
    args = ap.parse_args(argv)
    mdac = get_spec("ideal").with_(mul_range=1.0)
    print("| problem | k | max \\|M_ij\\| raw | T range | c | raw t/λ | scaled t/λ | scaled, read-out t/λ "
          "| ‖u_scaled − u_raw‖∞ |")
    print("|---|---|---|---|---|---|---|---|---|")
    for name, base in (("paper-circle", PAPER_CIRCLE), ("paper-lane-change", PAPER_LANE_CHANGE)):
        for N in [None, *args.N]:
            cfg = base if N is None else replace(base, N=N, Nu=min(base.Nu, N))
            qp = mpc_example(name, cfg).qp
            lvi = qp.to_lvi()
            board = lower(lvi, mdac)
            eq = board.equilibration
            t_raw, d_raw = _settle(lvi, args.tol * lvi.settle_scale)
            tol_s = board.quiescence_tol(args.tol) * board.lvi.settle_scale
            t_sc, d_sc = _settle(board.lvi, tol_s)
            t_ro, _ = _settle(board.lvi, args.tol * lvi.settle_scale, weights=eq.T)
            err = float(np.max(np.abs(board.unscale(d_sc)[:qp.n] - d_raw[:qp.n])))
            label = f"{name} (example)" if N is None else f"{name}, N = {N}"
            print(f"| {label} | {lvi.k} | {np.max(np.abs(lvi.M)):.3g} | [{eq.T.min():.3g}, 1] | {eq.c:.3g} "
                  f"| {t_raw:.4g} | {t_sc:.4g} | {t_ro:.4g} | {err:.2g} |", flush=True)


if __name__ == "__main__":
    main()

"""The compiled core's stiff integrator against ngspice on a k = 138 board.

The MPC QP of the paper's circle at N = 20, N_u = 3 (k = 138; stiffness bound 3·10⁴ per λ,
where the explicit core spends its step budget in the first few λ) on the ideal board with the sparse netlist (the 1176 multipliers of the nonzero weights):
the deck of :mod:`pdnn_circuit.export.spice` run in ngspice, and the ctypes kernel with
``integrator="stiff"`` stepped to the same stop time in 40 communication steps.
Tolerances as :func:`pdnn_circuit.crosscheck.ngspice.crosscheck_ngspice` argues them:
the transient within a tube of half a λ in time and 0.1 % of the peak integrator output
(the two tools find limiter corners at slightly different times), the final state within
1e-6 (problem units: both are at the equilibrium to about the settling tolerance 1e-9).
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from helpers import require_tool


@pytest.mark.slow
def test_stiff_kernel_follows_ngspice_at_k138():
    require_tool("ngspice")
    require_tool("gcc")
    from pdnn_circuit.crosscheck.common import tube_violations
    from pdnn_circuit.crosscheck.ngspice import run_ngspice
    from pdnn_circuit.export.spice import board_model, build_deck, stop_time
    from pdnn_circuit.loop.examples import mpc_example
    from pdnn_circuit.loop.mpc import PAPER_CIRCLE
    from pdnn_circuit.native.kernel import CircuitKernel

    qp = mpc_example("paper-circle", replace(PAPER_CIRCLE, N=20, Nu=3)).qp
    board = board_model(qp, "ideal", sparse=True)
    ker = CircuitKernel(qp, "ideal", tol=1e-9, integrator="stiff", sparse=True)
    try:
        lam, kap = ker.spec.lam, ker.kappa
        assert kap == pytest.approx(board.kappa, rel=1e-15)
        first = ker.solve(ker.lowered.lvi, h=1e5 * lam, cold=True)
        assert first.settled
        t_end = stop_time(first.settle_time, lam)
        ker.discharge()
        ts = np.linspace(0.0, t_end, 41)
        ds = [np.zeros(board.k)]
        for h in np.diff(ts):
            ker.step(float(h))
            ds.append(ker.outputs().d)
        d_ker = np.array(ds)
    finally:
        ker.close()
    t_sp, V_sp = run_ngspice(build_deck(board, t_end=float(t_end)), timeout=1800.0)
    d_sp = V_sp / kap
    peak = float(np.max(np.abs(d_sp)))
    assert tube_violations(t_sp, d_sp, ts, d_ker, value_tol=1e-3 * peak, time_tol=0.5 * lam) == 0
    assert np.max(np.abs(d_ker[-1] - d_sp[-1])) <= 1e-6

"""The stiff integrator's step control on a long-horizon MPC QP (k = 180).

Next to a limiter's switching the step-size controller proposes 5x the step that just
passed; the stiff step does not grow right after a rejection, else it is rejected again
and again (each rejection costing a factorisation). Measured on the first sample of the
circle at N = 20 from its offset start: 2045 steps with the growth, 722 without; the
settle times agree to 5e-6 relative.
"""

from __future__ import annotations

import numpy as np
import pytest

from helpers import require_tool


@pytest.mark.slow  # the kernel's build for k = 180 (gcc) and about a second of steps
def test_stiff_cold_n20_sample_settles_without_rejection_cascade():
    require_tool("gcc")
    from pdnn_circuit.loop.mpc import build_qp
    from pdnn_circuit.loop.plant import tracking_error
    from pdnn_circuit.loop.scenario import default_scenario_path, load_scenario
    from pdnn_circuit.native.kernel import CircuitKernel

    sc = load_scenario(default_scenario_path("circle_N20"))
    ref = sc.make_trajectory().reference(0.0)
    qp = build_qp(tracking_error(np.asarray(sc.pose0, dtype=float), ref), np.zeros(2), ref.v, ref.omega,
                  sc.mpc).qp
    ker = CircuitKernel(qp, "ideal", seed=0, tol=sc.tol, integrator="stiff")
    try:
        out = ker.solve(ker.lowered.lvi, h=1000 * ker.spec.lam, cold=True)
    finally:
        ker.close()
    assert out.settled
    assert out.steps < 1000, f"{out.steps} steps"
    assert abs(out.settle_time / 5.7317e-5 - 1) < 1e-3  # as with the growth (5.73168e-5 s)
